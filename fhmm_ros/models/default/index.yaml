# fhmm_ros motion-model library: one .npz of float64 arrays per model (read with
# numpy allow_pickle=False). Written by fhmm_ros.library.save_library.
format: fhmm_ros-motion-library
schema_version: 1
description: 'Default fhmm_ros library: one HMM (20 left-to-right states) per HDM05 class, all takes
  of actors bd, bk, dg at 30 Hz, 100 EM iterations, variance floor 0.03 rad^2, seed 0. Regenerate with
  python -m fhmm_ros.tools.build_default_library.'
attribution: ATTRIBUTION.md
recognition:
  offsets: {depositFloorR: 0.0, elbowToKnee1RepsLelbowStart: 0.0, grabHighR: 0.0, hopBothLegs1hops: 0.0,
    jogLeftCircle4StepsRstart: 0.0, kickLFront1Reps: 0.0, lieDownFloor: 0.0, rotateArmsBothBackward1Reps: 0.0,
    sneak2StepsLStart: 0.0, squat1Reps: 0.0, throwBasketball: 0.0}
  threshold: {segment: -27.262023421359267, window: -35.96134066030445}
  lag_s: 0.5
  normaliser: none
  window_s: 1.0
  unknown_quantile: 0.02
  chosen_by: leave-one-performer-out (fhmm_ros.experiments.lopo); offsets and thresholds from the held-out
    scores of the folds trained on all but one performer
  train_arguments: [--model, hmm, --states, '20', --iterations, '100', --seed, '0', --topology, left-to-right,
    --min-covar, '0.03', --short-takes, skip]
  lopo:
    choice: HMM-20 floor 0.03 / none / window 1 s
    figures: {take_accuracy: 0.883, takes: 188, take_right: 166, take_accuracy_raw: 0.883, worst_class: sneak2StepsLStart,
      window_accuracy: 0.7375, window_accuracy_thresholded: 0.736, window_false_unknown: 0.0061, segment_accuracy: 0.6413,
      segment_take_accuracy: 0.8138, segment_time_accuracy: 0.6742, segments: 223, true_boundaries: 164,
      boundary_error_median_s: 0.2, boundary_within_0.5s: 0.882, false_unknown_takes: 0.0053, false_label_takes: 0.9681,
      false_label_window: 0.9872}
    nested: {take_accuracy: 0.883, takes: 188, take_right: 166, take_accuracy_raw: 0.883, worst_class: sneak2StepsLStart,
      window_accuracy: 0.7375, window_accuracy_thresholded: 0.736, window_false_unknown: 0.0061, segment_accuracy: 0.6413,
      segment_take_accuracy: 0.8138, segment_time_accuracy: 0.6742, segments: 223, true_boundaries: 164,
      boundary_error_median_s: 0.2, boundary_within_0.5s: 0.882, false_unknown_takes: 0.0053, false_label_takes: 0.9681,
      false_label_window: 0.9872}
    candidates: [FHMM 2x15 floor 0.01, FHMM 2x15 floor 0.03, FHMM 2x15 floor 0.1, FHMM 3x10 floor 0.03,
      HMM-15 floor 0.03, HMM-20 floor 0.03]
    windows: [1.0, 2.0]
    iterations: 100
    command: python -m fhmm_ros.tools.evaluate_lopo ../shared/data/hdm05 --settings fhmm:2x15@0.03 hmm:20@0.03
      fhmm:2x15@0.01 fhmm:2x15@0.1 hmm:15@0.03 fhmm:3x10@0.03 --windows 1 2 (two runs merged with --merge)
models:
- label: depositFloorR
  file: depositFloorR.npz
  sha256: 52353395e19b50797bda0ca28534b0603f32fc52d569609d22340792bff7aae1
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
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
    final_log_likelihood: 11652.421084851054
    final_log_likelihood_per_frame: 7.278214294098097
    durations: {mean_frames: 88.94444444444444, std_frames: 14.99063493660189, min_frames: 64.0, max_frames: 116.0,
      mean_s: 2.964814814814815, std_s: 0.499687831220063, min_s: 2.1333333333333333, max_s: 3.8666666666666667,
      n_takes: 18}
    end_states:
    - [6, 0.111111]
    - [7, 0.111111]
    - [12, 0.055542]
    - [14, 0.111115]
    - [15, 0.166676]
    - [19, 0.444444]
- label: elbowToKnee1RepsLelbowStart
  file: elbowToKnee1RepsLelbowStart.npz
  sha256: 5e3874717ef1da8b8cf4d6558e273311e854f7118a554d2cc64052afc3c5bfa9
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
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
    final_log_likelihood: 5490.849247083536
    final_log_likelihood_per_frame: 8.110560187715711
    durations: {mean_frames: 37.611111111111114, std_frames: 7.910182529772684, min_frames: 25.0, max_frames: 49.0,
      mean_s: 1.2537037037037038, std_s: 0.2636727509924228, min_s: 0.8333333333333334, max_s: 1.6333333333333333,
      n_takes: 18}
    end_states:
    - [2, 0.055556]
    - [6, 0.277775]
    - [7, 0.055558]
    - [9, 0.055535]
    - [13, 0.166687]
    - [14, 0.111111]
    - [15, 0.055556]
    - [18, 0.111111]
    - [19, 0.111111]
- label: grabHighR
  file: grabHighR.npz
  sha256: a77540d0aa79abce0918fa6a43da0c0e93aa8cdad1a634f114d9559076a33c94
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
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
    final_log_likelihood: 10285.54267619727
    final_log_likelihood_per_frame: 10.52767930009956
    durations: {mean_frames: 61.0625, std_frames: 9.343906771260082, min_frames: 43.0, max_frames: 85.0,
      mean_s: 2.035416666666667, std_s: 0.31146355904200274, min_s: 1.4333333333333333, max_s: 2.8333333333333335,
      n_takes: 16}
    end_states:
    - [4, 0.061608]
    - [6, 0.181789]
    - [7, 0.066225]
    - [8, 0.002861]
    - [11, 0.062504]
    - [18, 0.062501]
    - [19, 0.562513]
- label: hopBothLegs1hops
  file: hopBothLegs1hops.npz
  sha256: 5a99f11c011ee00da66ae96b6f0a6517edaa74b5238305ddf1f93fae73652b09
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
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
    final_log_likelihood: 4178.155942536224
    final_log_likelihood_per_frame: 6.320962091582789
    durations: {mean_frames: 25.423076923076923, std_frames: 4.970474957363244, min_frames: 20.0, max_frames: 38.0,
      mean_s: 0.8474358974358974, std_s: 0.1656824985787748, min_s: 0.6666666666666666, max_s: 1.2666666666666666,
      n_takes: 26}
    end_states:
    - [4, 0.038462]
    - [10, 0.038462]
    - [15, 0.038462]
    - [17, 0.770296]
    - [19, 0.114318]
- label: jogLeftCircle4StepsRstart
  file: jogLeftCircle4StepsRstart.npz
  sha256: 59ee5b70e823bcf5b39290e8357b031604edce291b5fe57a4937080b528608ca
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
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
    final_log_likelihood: 5163.5968685195
    final_log_likelihood_per_frame: 8.2617549896312
    durations: {mean_frames: 62.5, std_frames: 7.736278174936576, min_frames: 50.0, max_frames: 76.0,
      mean_s: 2.0833333333333335, std_s: 0.25787593916455254, min_s: 1.6666666666666667, max_s: 2.533333333333333,
      n_takes: 10}
    end_states:
    - [10, 0.3]
    - [19, 0.7]
- label: kickLFront1Reps
  file: kickLFront1Reps.npz
  sha256: b70e95b70a5b99e3d616e826cb6b5b956558be8e16d4f74f1a65a8deef610836
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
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
    final_log_likelihood: 3737.917300465851
    final_log_likelihood_per_frame: 3.8025608346549857
    durations: {mean_frames: 54.611111111111114, std_frames: 12.702313388989376, min_frames: 33.0, max_frames: 90.0,
      mean_s: 1.8203703703703704, std_s: 0.42341044629964586, min_s: 1.1, max_s: 3.0, n_takes: 18}
    end_states:
    - [4, 0.166666]
    - [8, 0.111111]
    - [12, 0.055048]
    - [14, 0.055653]
    - [15, 0.222632]
    - [16, 0.222222]
    - [18, 0.055556]
    - [19, 0.111111]
- label: lieDownFloor
  file: lieDownFloor.npz
  sha256: eb9e0bb9d43931a08c2e8be6c93a60fd976ad31d7cde3f56f02e3c9b0a45548f
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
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
    final_log_likelihood: 11941.70081347585
    final_log_likelihood_per_frame: 4.836654845474221
    durations: {mean_frames: 176.35714285714286, std_frames: 36.22668145137768, min_frames: 116.0, max_frames: 226.0,
      mean_s: 5.878571428571429, std_s: 1.207556048379256, min_s: 3.8666666666666667, max_s: 7.533333333333333,
      n_takes: 14}
    end_states:
    - [10, 0.214286]
    - [11, 0.071429]
    - [16, 0.285714]
    - [18, 0.142857]
    - [19, 0.285714]
- label: rotateArmsBothBackward1Reps
  file: rotateArmsBothBackward1Reps.npz
  sha256: 7377f59a93e2e051de1b277de7836989596904bbbbc5421a8f395c48f2cacda7
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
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
    final_log_likelihood: 2520.1119019564367
    final_log_likelihood_per_frame: 9.545878416501655
    durations: {mean_frames: 26.4, std_frames: 4.882622246293481, min_frames: 22.0, max_frames: 36.0,
      mean_s: 0.88, std_s: 0.16275407487644938, min_s: 0.7333333333333333, max_s: 1.2, n_takes: 10}
    end_states:
    - [7, 0.4]
    - [13, 0.300001]
    - [15, 0.199999]
    - [19, 0.1]
- label: sneak2StepsLStart
  file: sneak2StepsLStart.npz
  sha256: 819a8978165156d5f51f5da8097e7cfae262e139c15de10e98da3a2e212ff996
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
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
    final_log_likelihood: 6507.82111443554
    final_log_likelihood_per_frame: 11.377309640621574
    durations: {mean_frames: 63.55555555555556, std_frames: 7.7618885318102135, min_frames: 54.0, max_frames: 77.0,
      mean_s: 2.1185185185185187, std_s: 0.25872961772700714, min_s: 1.8, max_s: 2.566666666666667, n_takes: 9}
    end_states:
    - [4, 0.111112]
    - [7, 0.333326]
    - [15, 0.111112]
    - [18, 0.222225]
    - [19, 0.222225]
- label: squat1Reps
  file: squat1Reps.npz
  sha256: 4c53ecb9cb9669d358ff8fa51d8471fa21a5bb67e657df2766bca2b614a6a47a
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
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
    final_log_likelihood: 15202.180424200471
    final_log_likelihood_per_frame: 9.80153476737619
    durations: {mean_frames: 43.083333333333336, std_frames: 4.757304325397361, min_frames: 34.0, max_frames: 54.0,
      mean_s: 1.4361111111111111, std_s: 0.1585768108465787, min_s: 1.1333333333333333, max_s: 1.8, n_takes: 36}
    end_states:
    - [13, 0.333333]
    - [15, 0.333333]
    - [19, 0.333333]
- label: throwBasketball
  file: throwBasketball.npz
  sha256: 9123e74eeeede65a59fc5860d967b86ec22442b68a0ed287a363f7187d25e524
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll]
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
    final_log_likelihood: 5686.983318694056
    final_log_likelihood_per_frame: 6.943813575939018
    durations: {mean_frames: 91.0, std_frames: 18.55322673343433, min_frames: 71.0, max_frames: 121.0,
      mean_s: 3.033333333333333, std_s: 0.6184408911144776, min_s: 2.3666666666666667, max_s: 4.033333333333333,
      n_takes: 9}
    end_states:
    - [13, 0.333333]
    - [16, 0.110929]
    - [17, 0.111236]
    - [19, 0.444502]
