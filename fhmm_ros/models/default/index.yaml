# fhmm_ros motion-model library: one .npz of float64 arrays per model (read with
# numpy allow_pickle=False). Written by fhmm_ros.library.save_library.
format: fhmm_ros-motion-library
schema_version: 1
description: 'Default fhmm_ros library: one HMM (20 left-to-right states) per HDM05 class, all takes
  of actors bd, bk, dg at 30 Hz, 100 EM iterations, variance floor 0.03 rad^2, observing joint positions
  and velocities (over 4 frames, x 0.2 s), EM started from equal runs of each take, recognition scoring
  each joint by a Student-t of 10 degrees of freedom, seed 0. Regenerate with python -m fhmm_ros.tools.build_default_library.'
attribution: ATTRIBUTION.md
recognition:
  offsets: {depositFloorR: 0.0, elbowToKnee1RepsLelbowStart: 0.0, grabHighR: 0.0, hopBothLegs1hops: 0.0,
    jogLeftCircle4StepsRstart: 0.0, kickLFront1Reps: 0.0, lieDownFloor: 0.0, rotateArmsBothBackward1Reps: 0.0,
    sneak2StepsLStart: 0.0, squat1Reps: 0.0, throwBasketball: 0.0}
  threshold: {segment: -20.89668190014205, window: -28.793044678767163, continuous: -35.14883882361193}
  lag_s: 0.75
  continuous: {switch: 1.0e-05, scale: 0.03, entry: start, end_switch: 0.01}
  segment_switching: {switch: 0.0001, scale: 0.03, entry: start, end_switch: 0.001}
  normaliser: none
  window_s: 1.0
  window_scales: [1.0, 1.5, 3.0]
  unknown_quantile: 0.02
  chosen_by: leave-one-performer-out (fhmm_ros.experiments.lopo); offsets and thresholds from the held-out
    scores of the folds trained on all but one performer
  train_arguments: [--model, hmm, --states, '20', --iterations, '100', --seed, '0', --topology, left-to-right,
    --min-covar, '0.03', --short-takes, skip, --velocity-span, '4', --velocity-weight, '0.2', --emission-dof,
    '10', --init, segments]
  lopo:
    choice: HMM-20 floor 0.03 + velocity 4x0.2, segments init, Student-t 10 / none / window 1+1.5+3 s
    figures: {take_accuracy: 0.9787, takes: 188, take_right: 184, take_accuracy_raw: 0.9787, worst_class: sneak2StepsLStart,
      window_accuracy: 0.8649, window_accuracy_thresholded: 0.8542, window_false_unknown: 0.0107, segment_accuracy: 0.8432,
      segments: 185, segment_take_accuracy: 0.9043, boundary_error_median_s: 0.2, segment_time_accuracy: 0.8212,
      true_boundaries: 164, boundary_within_0.5s: 0.8762, continuous_false_unknown: 0.0117, continuous_false_label: 0.9333,
      continuous_accuracy: 0.9001, continuous_accuracy_thresholded: 0.8904, continuous_segment_accuracy: 0.9515,
      continuous_segments: 165, continuous_segment_take_accuracy: 0.9362, continuous_boundary_error_median_s: 0.05,
      switching_segment_accuracy: 0.9695, switching_segments: 164, switching_segment_take_accuracy: 0.9521,
      switching_boundary_error_median_s: 0.0333, false_unknown_takes: 0.0053, false_label_takes: 0.9202,
      false_label_window: 0.9631}
    nested: {take_accuracy: 0.9787, takes: 188, take_right: 184, take_accuracy_raw: 0.9787, worst_class: sneak2StepsLStart,
      window_accuracy: 0.8573, window_accuracy_thresholded: 0.8486, window_false_unknown: 0.0112, segment_accuracy: 0.8238,
      segments: 193, segment_take_accuracy: 0.9149, boundary_error_median_s: 0.2, segment_time_accuracy: 0.8076,
      true_boundaries: 164, boundary_within_0.5s: 0.895, continuous_false_unknown: 0.0117, continuous_false_label: 0.9333,
      continuous_accuracy: 0.9001, continuous_accuracy_thresholded: 0.8904, continuous_segment_accuracy: 0.9515,
      continuous_segments: 165, continuous_segment_take_accuracy: 0.9362, continuous_boundary_error_median_s: 0.05,
      switching_segment_accuracy: 0.9695, switching_segments: 164, switching_segment_take_accuracy: 0.9521,
      switching_boundary_error_median_s: 0.0333, false_unknown_takes: 0.0053, false_label_takes: 0.9202,
      false_label_window: 0.9626}
    candidates: ['HMM-20 floor 0.03 + velocity 4x0.2, segments init, Student-t 10']
    windows: [1+2, 1+1.5+3, 1+2+4]
    iterations: 100
    command: 'evaluate_lopo --settings hmm:20@0.03+v4x0.2+t10+seg --windows 1+2 1+1.5+3 1+2+4 --cache
      --jobs 2 (stage 4, session 10: window scales again for the segments-start models; shipped in session
      11, once core.bank scored three windows for less than two had cost)'
    stage_4_windows:
      inner_sum: {1+2: 5.267, 1+1.5+3: 5.286, 1+2+4: 5.261}
    stage_2_windows:
      choice: 1+2
      windows: [1.0, 1+2, 1+1.5+3, 1+4, 1+2+4]
      command: 'evaluate_lopo --settings hmm:20@0.03+v4x0.2+t10 --windows 1 1+2 1+1.5+3 1+4 1+2+4 --cache
        --jobs 1, merged with the same at --windows 1+2 after segment mode''s switching boundaries were
        added (stage 2, session 6: window scales for the setting that stage 1 chose among 17 candidates
        at window 1, session 5)'
    segment_switching:
      switching_segment_accuracy: 0.9695
      switching_segments: 164
      switching_segment_take_accuracy: 0.9521
      switching_boundary_error_median_s: 0.0333
      parameters_by_fold:
        bd: {switch: 0.0001, scale: 0.03, entry: start, end_switch: 0.001}
        bk: {switch: 1.0e-05, scale: 0.03, entry: start, end_switch: 0.01}
        dg: {switch: 0.0001, scale: 0.03, entry: start, end_switch: 0.001}
      continuous_by_fold:
        bd: {switch: 1.0e-05, scale: 0.03, entry: start, end_switch: 0.01}
        bk: {switch: 1.0e-05, scale: 0.03, entry: start, end_switch: 0.01}
        dg: {switch: 1.0e-05, scale: 0.03, entry: start, end_switch: 0.001}
    stage_3_init:
      rule: segments if its inner sum >= the mean inner sum of random init over seeds 0-2
      inner_sum: {random_seed_0: 5.288, random_seed_1: 5.209, random_seed_2: 5.24, random_mean: 5.246,
        segments: 5.267}
      outer:
        random_seed_0: {takes: 186, window: 0.853, switching_segments: 0.938, continuous: 0.845, sneak: 8/9}
        random_seed_1: {takes: 186, window: 0.854, switching_segments: 0.903, continuous: 0.835, sneak: 7/9}
        random_seed_2: {takes: 184, window: 0.861, switching_segments: 0.959, continuous: 0.907, sneak: 6/9}
        segments: {takes: 184, window: 0.841, switching_segments: 0.97, continuous: 0.9, sneak: 6/9}
      command: 'evaluate_lopo --settings hmm:20@0.03+v4x0.2+t10+seg --windows 1+2 --cache --jobs 2; the
        same without +seg at --seed 1 and --seed 2 (seed 0: session 8); nested below: each fold picks
        between random (seed 0) and segments by its inner folds'
      nested: {take_accuracy: 0.984, takes: 188, take_right: 185, take_accuracy_raw: 0.984, worst_class: sneak2StepsLStart,
        window_accuracy: 0.8456, window_accuracy_thresholded: 0.8349, window_false_unknown: 0.0133, segment_accuracy: 0.7971,
        segment_take_accuracy: 0.9468, segment_time_accuracy: 0.8064, segments: 207, true_boundaries: 164,
        boundary_error_median_s: 0.1667, boundary_within_0.5s: 0.9509, continuous_false_unknown: 0.0127,
        continuous_false_label: 0.9338, continuous_accuracy: 0.8797, continuous_accuracy_thresholded: 0.869,
        continuous_segment_accuracy: 0.9398, continuous_segments: 166, continuous_segment_take_accuracy: 0.9309,
        continuous_boundary_error_median_s: 0.0333, switching_segment_accuracy: 0.9422, switching_segments: 173,
        switching_segment_take_accuracy: 0.9628, switching_boundary_error_median_s: 0.0333, false_unknown_takes: 0.0106,
        false_label_takes: 0.9255, false_label_window: 0.9595}
    nested_both_stages: {take_accuracy: 0.984, take_right: 185, worst_class: sneak2StepsLStart, window_accuracy: 0.8445,
      segment_accuracy: 0.8141, segment_take_accuracy: 0.9202, continuous_accuracy: 0.841, continuous_segment_accuracy: 0.8541}
    stage_1:
      choice: HMM-20 floor 0.03 + velocity 4x0.2, Student-t 10 / none / window 1 s
      candidates: [HMM-15 floor 0.03 + velocity 4x0.1, HMM-15 floor 0.03 + velocity 4x0.2, 'HMM-15 floor
          0.03 + velocity 4x0.2, Student-t 10', 'HMM-15 floor 0.03 + velocity 4x0.2, Student-t 5', HMM-15
          floor 0.03 + velocity 8x0.2, HMM-20 floor 0.03, HMM-20 floor 0.03 + velocity 4x0.1, 'HMM-20
          floor 0.03 + velocity 4x0.1, Student-t 5', HMM-20 floor 0.03 + velocity 4x0.2, 'HMM-20 floor
          0.03 + velocity 4x0.2, Student-t 10', 'HMM-20 floor 0.03 + velocity 4x0.2, Student-t 20', 'HMM-20
          floor 0.03 + velocity 4x0.2, Student-t 3', 'HMM-20 floor 0.03 + velocity 4x0.2, Student-t 5',
        HMM-20 floor 0.03 + velocity 8x0.1, HMM-20 floor 0.03 + velocity 8x0.2, 'HMM-20 floor 0.03 +
          velocity 8x0.2, Student-t 10', 'HMM-20 floor 0.03 + velocity 8x0.2, Student-t 5']
      windows: [1.0]
      command: 'evaluate_lopo --settings (17 candidates over three merged runs: the 8 of session 4 and
        9 with Student-t scoring) --windows 1 --cache --jobs 2 --merge'
models:
- label: depositFloorR
  file: depositFloorR.npz
  sha256: 4fe33fb3703ea300080370b8382a3dc496e33315cca2997a5a71618e831537ba
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
  features: {velocity_span: 4, velocity_weight: 0.2}
  emission: {family: student_t, dof: 10.0}
  provenance:
    data: HDM05
    takes: [HDM_bd_depositFloorR_001_120.amc, HDM_bd_depositFloorR_002_120.amc, HDM_bd_depositFloorR_003_120.amc,
      HDM_bd_depositFloorR_004_120.amc, HDM_bd_depositFloorR_005_120.amc, HDM_bd_depositFloorR_006_120.amc,
      HDM_bk_depositFloorR_007_120.amc, HDM_bk_depositFloorR_008_120.amc, HDM_bk_depositFloorR_009_120.amc,
      HDM_bk_depositFloorR_010_120.amc, HDM_bk_depositFloorR_011_120.amc, HDM_bk_depositFloorR_012_120.amc,
      HDM_dg_depositFloorR_013_120.amc, HDM_dg_depositFloorR_014_120.amc, HDM_dg_depositFloorR_015_120.amc,
      HDM_dg_depositFloorR_016_120.amc, HDM_dg_depositFloorR_017_120.amc, HDM_dg_depositFloorR_018_120.amc]
    frames: 1601
    exemplars: all
    iterations: 100
    max_iterations: 100
    tol: null
    seed: 0
    trainer: fhmm_ros.tools.train
    min_covar: 0.03
    init: segments
    final_log_likelihood: 30610.39354973549
    final_log_likelihood_per_frame: 19.11954625217707
    durations: {mean_frames: 88.94444444444444, std_frames: 14.99063493660189, min_frames: 64.0, max_frames: 116.0,
      mean_s: 2.964814814814815, std_s: 0.499687831220063, min_s: 2.1333333333333333, max_s: 3.8666666666666667,
      n_takes: 18}
    end_states:
    - [16, 0.114378]
    - [17, 0.218941]
    - [18, 0.333347]
    - [19, 0.333334]
- label: elbowToKnee1RepsLelbowStart
  file: elbowToKnee1RepsLelbowStart.npz
  sha256: e6953fa3c4ec5f0dcf375a1b759d6d4cc08d7c4b82358d2f223e1c6bd4e1b37d
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
  features: {velocity_span: 4, velocity_weight: 0.2}
  emission: {family: student_t, dof: 10.0}
  provenance:
    data: HDM05
    takes: [HDM_bd_elbowToKnee1RepsLelbowStart_001_120.amc, HDM_bd_elbowToKnee1RepsLelbowStart_002_120.amc,
      HDM_bd_elbowToKnee1RepsLelbowStart_003_120.amc, HDM_bd_elbowToKnee1RepsLelbowStart_004_120.amc,
      HDM_bd_elbowToKnee1RepsLelbowStart_005_120.amc, HDM_bd_elbowToKnee1RepsLelbowStart_006_120.amc,
      HDM_bk_elbowToKnee1RepsLelbowStart_007_120.amc, HDM_bk_elbowToKnee1RepsLelbowStart_008_120.amc,
      HDM_bk_elbowToKnee1RepsLelbowStart_009_120.amc, HDM_bk_elbowToKnee1RepsLelbowStart_010_120.amc,
      HDM_bk_elbowToKnee1RepsLelbowStart_011_120.amc, HDM_bk_elbowToKnee1RepsLelbowStart_012_120.amc,
      HDM_dg_elbowToKnee1RepsLelbowStart_013_120.amc, HDM_dg_elbowToKnee1RepsLelbowStart_014_120.amc,
      HDM_dg_elbowToKnee1RepsLelbowStart_015_120.amc, HDM_dg_elbowToKnee1RepsLelbowStart_016_120.amc,
      HDM_dg_elbowToKnee1RepsLelbowStart_017_120.amc, HDM_dg_elbowToKnee1RepsLelbowStart_018_120.amc]
    frames: 677
    exemplars: all
    iterations: 100
    max_iterations: 100
    tol: null
    seed: 0
    trainer: fhmm_ros.tools.train
    min_covar: 0.03
    init: segments
    final_log_likelihood: 12394.106750670806
    final_log_likelihood_per_frame: 18.307395495820984
    durations: {mean_frames: 37.611111111111114, std_frames: 7.910182529772684, min_frames: 25.0, max_frames: 49.0,
      mean_s: 1.2537037037037038, std_s: 0.2636727509924228, min_s: 0.8333333333333334, max_s: 1.6333333333333333,
      n_takes: 18}
    end_states:
    - [16, 0.111075]
    - [17, 0.27795]
    - [18, 0.222259]
    - [19, 0.388716]
- label: grabHighR
  file: grabHighR.npz
  sha256: f897992bdff6544d8dd189f4a713b65f6aad97da5954d33baa1c6cd5ade730c7
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
  features: {velocity_span: 4, velocity_weight: 0.2}
  emission: {family: student_t, dof: 10.0}
  provenance:
    data: HDM05
    takes: [HDM_bd_grabHighR_001_120.amc, HDM_bd_grabHighR_002_120.amc, HDM_bd_grabHighR_003_120.amc,
      HDM_bd_grabHighR_004_120.amc, HDM_bk_grabHighR_005_120.amc, HDM_bk_grabHighR_006_120.amc, HDM_bk_grabHighR_007_120.amc,
      HDM_bk_grabHighR_008_120.amc, HDM_bk_grabHighR_009_120.amc, HDM_bk_grabHighR_010_120.amc, HDM_dg_grabHighR_011_120.amc,
      HDM_dg_grabHighR_012_120.amc, HDM_dg_grabHighR_013_120.amc, HDM_dg_grabHighR_014_120.amc, HDM_dg_grabHighR_015_120.amc,
      HDM_dg_grabHighR_016_120.amc]
    frames: 977
    exemplars: all
    iterations: 100
    max_iterations: 100
    tol: null
    seed: 0
    trainer: fhmm_ros.tools.train
    min_covar: 0.03
    init: segments
    final_log_likelihood: 22840.887448761947
    final_log_likelihood_per_frame: 23.378595136910896
    durations: {mean_frames: 61.0625, std_frames: 9.343906771260082, min_frames: 43.0, max_frames: 85.0,
      mean_s: 2.035416666666667, std_s: 0.31146355904200274, min_s: 1.4333333333333333, max_s: 2.8333333333333335,
      n_takes: 16}
    end_states:
    - [16, 0.0625]
    - [17, 0.187487]
    - [18, 0.499987]
    - [19, 0.250026]
- label: hopBothLegs1hops
  file: hopBothLegs1hops.npz
  sha256: a571f7aedb44a1c641e6b62ab7233ae65159b7ff81137f6e3a3f202e36e70618
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
  features: {velocity_span: 4, velocity_weight: 0.2}
  emission: {family: student_t, dof: 10.0}
  provenance:
    data: HDM05
    takes: [HDM_bd_hopBothLegs1hops_001_120.amc, HDM_bd_hopBothLegs1hops_002_120.amc, HDM_bd_hopBothLegs1hops_003_120.amc,
      HDM_bd_hopBothLegs1hops_004_120.amc, HDM_bd_hopBothLegs1hops_006_120.amc, HDM_bd_hopBothLegs1hops_007_120.amc,
      HDM_bd_hopBothLegs1hops_008_120.amc, HDM_bd_hopBothLegs1hops_009_120.amc, HDM_bd_hopBothLegs1hops_010_120.amc,
      HDM_bd_hopBothLegs1hops_011_120.amc, HDM_bd_hopBothLegs1hops_012_120.amc, HDM_bk_hopBothLegs1hops_013_120.amc,
      HDM_bk_hopBothLegs1hops_014_120.amc, HDM_bk_hopBothLegs1hops_015_120.amc, HDM_bk_hopBothLegs1hops_016_120.amc,
      HDM_bk_hopBothLegs1hops_017_120.amc, HDM_bk_hopBothLegs1hops_018_120.amc, HDM_bk_hopBothLegs1hops_019_120.amc,
      HDM_bk_hopBothLegs1hops_021_120.amc, HDM_dg_hopBothLegs1hops_022_120.amc, HDM_dg_hopBothLegs1hops_023_120.amc,
      HDM_dg_hopBothLegs1hops_024_120.amc, HDM_dg_hopBothLegs1hops_025_120.amc, HDM_dg_hopBothLegs1hops_027_120.amc,
      HDM_dg_hopBothLegs1hops_028_120.amc, HDM_dg_hopBothLegs1hops_030_120.amc]
    frames: 661
    exemplars: all
    iterations: 100
    max_iterations: 100
    tol: null
    seed: 0
    trainer: fhmm_ros.tools.train
    skipped_short_takes: [HDM_bd_hopBothLegs1hops_005_120.amc, HDM_bk_hopBothLegs1hops_020_120.amc, HDM_dg_hopBothLegs1hops_026_120.amc,
      HDM_dg_hopBothLegs1hops_029_120.amc]
    min_covar: 0.03
    init: segments
    final_log_likelihood: 6521.428094376046
    final_log_likelihood_per_frame: 9.866003168496288
    durations: {mean_frames: 25.423076923076923, std_frames: 4.970474957363244, min_frames: 20.0, max_frames: 38.0,
      mean_s: 0.8474358974358974, std_s: 0.1656824985787748, min_s: 0.6666666666666666, max_s: 1.2666666666666666,
      n_takes: 26}
    end_states:
    - [16, 0.038462]
    - [17, 0.461529]
    - [18, 0.115385]
    - [19, 0.384625]
- label: jogLeftCircle4StepsRstart
  file: jogLeftCircle4StepsRstart.npz
  sha256: 9115729e29ca6bfea5ecca1e652bd64d6f9c4e8a190c9c06824c0cae9a009250
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
  features: {velocity_span: 4, velocity_weight: 0.2}
  emission: {family: student_t, dof: 10.0}
  provenance:
    data: HDM05
    takes: [HDM_bd_jogLeftCircle4StepsRstart_001_120.amc, HDM_bd_jogLeftCircle4StepsRstart_002_120.amc,
      HDM_bk_jogLeftCircle4StepsRstart_003_120.amc, HDM_bk_jogLeftCircle4StepsRstart_004_120.amc, HDM_bk_jogLeftCircle4StepsRstart_005_120.amc,
      HDM_bk_jogLeftCircle4StepsRstart_006_120.amc, HDM_bk_jogLeftCircle4StepsRstart_007_120.amc, HDM_dg_jogLeftCircle4StepsRstart_008_120.amc,
      HDM_dg_jogLeftCircle4StepsRstart_009_120.amc, HDM_dg_jogLeftCircle4StepsRstart_010_120.amc]
    frames: 625
    exemplars: all
    iterations: 100
    max_iterations: 100
    tol: null
    seed: 0
    trainer: fhmm_ros.tools.train
    min_covar: 0.03
    init: segments
    final_log_likelihood: 11494.007867160839
    final_log_likelihood_per_frame: 18.39041258745734
    durations: {mean_frames: 62.5, std_frames: 7.736278174936576, min_frames: 50.0, max_frames: 76.0,
      mean_s: 2.0833333333333335, std_s: 0.25787593916455254, min_s: 1.6666666666666667, max_s: 2.533333333333333,
      n_takes: 10}
    end_states:
    - [19, 1.0]
- label: kickLFront1Reps
  file: kickLFront1Reps.npz
  sha256: 1dc89e52fe6ab616bcde47c3d97270e866c791251cedbc2a36c003d72f9622ed
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
  features: {velocity_span: 4, velocity_weight: 0.2}
  emission: {family: student_t, dof: 10.0}
  provenance:
    data: HDM05
    takes: [HDM_bd_kickLFront1Reps_001_120.amc, HDM_bd_kickLFront1Reps_002_120.amc, HDM_bd_kickLFront1Reps_003_120.amc,
      HDM_bd_kickLFront1Reps_004_120.amc, HDM_bd_kickLFront1Reps_005_120.amc, HDM_bd_kickLFront1Reps_006_120.amc,
      HDM_bk_kickLFront1Reps_007_120.amc, HDM_bk_kickLFront1Reps_008_120.amc, HDM_bk_kickLFront1Reps_009_120.amc,
      HDM_bk_kickLFront1Reps_010_120.amc, HDM_bk_kickLFront1Reps_011_120.amc, HDM_bk_kickLFront1Reps_012_120.amc,
      HDM_dg_kickLFront1Reps_013_120.amc, HDM_dg_kickLFront1Reps_014_120.amc, HDM_dg_kickLFront1Reps_015_120.amc,
      HDM_dg_kickLFront1Reps_016_120.amc, HDM_dg_kickLFront1Reps_017_120.amc, HDM_dg_kickLFront1Reps_018_120.amc]
    frames: 983
    exemplars: all
    iterations: 100
    max_iterations: 100
    tol: null
    seed: 0
    trainer: fhmm_ros.tools.train
    min_covar: 0.03
    init: segments
    final_log_likelihood: 8882.16026962814
    final_log_likelihood_per_frame: 9.035768331259552
    durations: {mean_frames: 54.611111111111114, std_frames: 12.702313388989376, min_frames: 33.0, max_frames: 90.0,
      mean_s: 1.8203703703703704, std_s: 0.42341044629964586, min_s: 1.1, max_s: 3.0, n_takes: 18}
    end_states:
    - [14, 0.111151]
    - [16, 0.111111]
    - [17, 0.333333]
    - [18, 0.111111]
    - [19, 0.333293]
- label: lieDownFloor
  file: lieDownFloor.npz
  sha256: ec23894fe85cceb95fec7bef535eb8545a74e9ff7c0bfe8579822057822eb6dd
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
  features: {velocity_span: 4, velocity_weight: 0.2}
  emission: {family: student_t, dof: 10.0}
  provenance:
    data: HDM05
    takes: [HDM_bd_lieDownFloor_001_120.amc, HDM_bd_lieDownFloor_002_120.amc, HDM_bd_lieDownFloor_003_120.amc,
      HDM_bd_lieDownFloor_004_120.amc, HDM_bk_lieDownFloor_005_120.amc, HDM_bk_lieDownFloor_006_120.amc,
      HDM_bk_lieDownFloor_007_120.amc, HDM_bk_lieDownFloor_008_120.amc, HDM_bk_lieDownFloor_009_120.amc,
      HDM_bk_lieDownFloor_010_120.amc, HDM_dg_lieDownFloor_011_120.amc, HDM_dg_lieDownFloor_012_120.amc,
      HDM_dg_lieDownFloor_013_120.amc, HDM_dg_lieDownFloor_014_120.amc]
    frames: 2469
    exemplars: all
    iterations: 100
    max_iterations: 100
    tol: null
    seed: 0
    trainer: fhmm_ros.tools.train
    min_covar: 0.03
    init: segments
    final_log_likelihood: 36384.08387865501
    final_log_likelihood_per_frame: 14.736364470901178
    durations: {mean_frames: 176.35714285714286, std_frames: 36.22668145137768, min_frames: 116.0, max_frames: 226.0,
      mean_s: 5.878571428571429, std_s: 1.207556048379256, min_s: 3.8666666666666667, max_s: 7.533333333333333,
      n_takes: 14}
    end_states:
    - [13, 0.071428]
    - [16, 0.285714]
    - [18, 0.357143]
    - [19, 0.285714]
- label: rotateArmsBothBackward1Reps
  file: rotateArmsBothBackward1Reps.npz
  sha256: 9d85a09eee924777b7bb65102c8ffd1e1a6fea6274739781ab25210b60028830
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
  features: {velocity_span: 4, velocity_weight: 0.2}
  emission: {family: student_t, dof: 10.0}
  provenance:
    data: HDM05
    takes: [HDM_bd_rotateArmsBothBackward1Reps_001_120.amc, HDM_bd_rotateArmsBothBackward1Reps_002_120.amc,
      HDM_bd_rotateArmsBothBackward1Reps_003_120.amc, HDM_bd_rotateArmsBothBackward1Reps_004_120.amc,
      HDM_bk_rotateArmsBothBackward1Reps_005_120.amc, HDM_bk_rotateArmsBothBackward1Reps_006_120.amc,
      HDM_bk_rotateArmsBothBackward1Reps_007_120.amc, HDM_bk_rotateArmsBothBackward1Reps_008_120.amc,
      HDM_dg_rotateArmsBothBackward1Reps_009_120.amc, HDM_dg_rotateArmsBothBackward1Reps_010_120.amc]
    frames: 264
    exemplars: all
    iterations: 100
    max_iterations: 100
    tol: null
    seed: 0
    trainer: fhmm_ros.tools.train
    min_covar: 0.03
    init: segments
    final_log_likelihood: 5898.275468045333
    final_log_likelihood_per_frame: 22.341952530474746
    durations: {mean_frames: 26.4, std_frames: 4.882622246293481, min_frames: 22.0, max_frames: 36.0,
      mean_s: 0.88, std_s: 0.16275407487644938, min_s: 0.7333333333333333, max_s: 1.2, n_takes: 10}
    end_states:
    - [17, 0.100009]
    - [18, 0.599991]
    - [19, 0.3]
- label: sneak2StepsLStart
  file: sneak2StepsLStart.npz
  sha256: 8c345fb7fdbd2c54e0d1ae157691165341e3c033780abfdfb1d3c435b1225ae4
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
  features: {velocity_span: 4, velocity_weight: 0.2}
  emission: {family: student_t, dof: 10.0}
  provenance:
    data: HDM05
    takes: [HDM_bd_sneak2StepsLStart_001_120.amc, HDM_bd_sneak2StepsLStart_002_120.amc, HDM_bd_sneak2StepsLStart_003_120.amc,
      HDM_bk_sneak2StepsLStart_004_120.amc, HDM_bk_sneak2StepsLStart_005_120.amc, HDM_dg_sneak2StepsLStart_007_120.amc,
      HDM_dg_sneak2StepsLStart_008_120.amc, HDM_dg_sneak2StepsLStart_009_120.amc, HDM_dg_sneak2StepsLStart_010_120.amc]
    frames: 572
    exemplars: all
    iterations: 100
    max_iterations: 100
    tol: null
    seed: 0
    trainer: fhmm_ros.tools.train
    min_covar: 0.03
    init: segments
    final_log_likelihood: 14679.940433707166
    final_log_likelihood_per_frame: 25.664231527460082
    durations: {mean_frames: 63.55555555555556, std_frames: 7.7618885318102135, min_frames: 54.0, max_frames: 77.0,
      mean_s: 2.1185185185185187, std_s: 0.25872961772700714, min_s: 1.8, max_s: 2.566666666666667, n_takes: 9}
    end_states:
    - [18, 0.555556]
    - [19, 0.444444]
- label: squat1Reps
  file: squat1Reps.npz
  sha256: a697dedcd1fd20387b919be3454c0269cb83236869fa096dae80e4be3f9ae30a
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
  features: {velocity_span: 4, velocity_weight: 0.2}
  emission: {family: student_t, dof: 10.0}
  provenance:
    data: HDM05
    takes: [HDM_bd_squat1Reps_001_120.amc, HDM_bd_squat1Reps_002_120.amc, HDM_bd_squat1Reps_003_120.amc,
      HDM_bd_squat1Reps_004_120.amc, HDM_bd_squat1Reps_005_120.amc, HDM_bd_squat1Reps_006_120.amc, HDM_bd_squat1Reps_007_120.amc,
      HDM_bd_squat1Reps_008_120.amc, HDM_bd_squat1Reps_009_120.amc, HDM_bd_squat1Reps_010_120.amc, HDM_bd_squat1Reps_011_120.amc,
      HDM_bd_squat1Reps_012_120.amc, HDM_bk_squat1Reps_013_120.amc, HDM_bk_squat1Reps_014_120.amc, HDM_bk_squat1Reps_015_120.amc,
      HDM_bk_squat1Reps_016_120.amc, HDM_bk_squat1Reps_017_120.amc, HDM_bk_squat1Reps_018_120.amc, HDM_bk_squat1Reps_019_120.amc,
      HDM_bk_squat1Reps_020_120.amc, HDM_bk_squat1Reps_021_120.amc, HDM_bk_squat1Reps_022_120.amc, HDM_bk_squat1Reps_023_120.amc,
      HDM_bk_squat1Reps_024_120.amc, HDM_dg_squat1Reps_025_120.amc, HDM_dg_squat1Reps_026_120.amc, HDM_dg_squat1Reps_027_120.amc,
      HDM_dg_squat1Reps_028_120.amc, HDM_dg_squat1Reps_029_120.amc, HDM_dg_squat1Reps_030_120.amc, HDM_dg_squat1Reps_031_120.amc,
      HDM_dg_squat1Reps_032_120.amc, HDM_dg_squat1Reps_033_120.amc, HDM_dg_squat1Reps_034_120.amc, HDM_dg_squat1Reps_035_120.amc,
      HDM_dg_squat1Reps_036_120.amc]
    frames: 1551
    exemplars: all
    iterations: 100
    max_iterations: 100
    tol: null
    seed: 0
    trainer: fhmm_ros.tools.train
    min_covar: 0.03
    init: segments
    final_log_likelihood: 32127.946619510814
    final_log_likelihood_per_frame: 20.714343403939917
    durations: {mean_frames: 43.083333333333336, std_frames: 4.757304325397361, min_frames: 34.0, max_frames: 54.0,
      mean_s: 1.4361111111111111, std_s: 0.1585768108465787, min_s: 1.1333333333333333, max_s: 1.8, n_takes: 36}
    end_states:
    - [17, 0.32248]
    - [18, 0.333333]
    - [19, 0.344187]
- label: throwBasketball
  file: throwBasketball.npz
  sha256: 100fd89bbe65dd10d0bf9ce4fe1cb3740144ba75170cec0728b83c78b1bdba25
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
  features: {velocity_span: 4, velocity_weight: 0.2}
  emission: {family: student_t, dof: 10.0}
  provenance:
    data: HDM05
    takes: [HDM_bd_throwBasketball_001_120.amc, HDM_bd_throwBasketball_002_120.amc, HDM_bd_throwBasketball_003_120.amc,
      HDM_bk_throwBasketball_004_120.amc, HDM_bk_throwBasketball_005_120.amc, HDM_bk_throwBasketball_006_120.amc,
      HDM_dg_throwBasketball_007_120.amc, HDM_dg_throwBasketball_008_120.amc, HDM_dg_throwBasketball_009_120.amc]
    frames: 819
    exemplars: all
    iterations: 100
    max_iterations: 100
    tol: null
    seed: 0
    trainer: fhmm_ros.tools.train
    min_covar: 0.03
    init: segments
    final_log_likelihood: 13801.958764812542
    final_log_likelihood_per_frame: 16.85220850404462
    durations: {mean_frames: 91.0, std_frames: 18.55322673343433, min_frames: 71.0, max_frames: 121.0,
      mean_s: 3.033333333333333, std_s: 0.6184408911144776, min_s: 2.3666666666666667, max_s: 4.033333333333333,
      n_takes: 9}
    end_states:
    - [15, 0.111111]
    - [18, 0.333333]
    - [19, 0.555556]
