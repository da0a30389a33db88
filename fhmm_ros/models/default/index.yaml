# fhmm_ros motion-model library: one .npz of float64 arrays per model (read with
# numpy allow_pickle=False). Written by fhmm_ros.library.save_library.
format: fhmm_ros-motion-library
schema_version: 1
description: 'Default fhmm_ros library: one HMM (20 left-to-right states) per HDM05 class, all takes
  of actors bd, bk, dg at 30 Hz, 100 EM iterations, variance floor 0.03 rad^2, observing joint positions
  and velocities (over 4 frames, x 0.2 s), each take also replayed at x0.8/1.25 speed, EM started from
  equal runs of each take, also observing the body tilt (channels body_tilt_x, body_tilt_y, x 4; a stream
  without them is scored on the joints alone), recognition scoring each joint by a Student-t of 10 degrees
  of freedom, seed 0. Regenerate with python -m fhmm_ros.tools.build_default_library.'
attribution: ATTRIBUTION.md
recognition:
  without_tilt:
    offsets: {depositFloorR: 0.0, elbowToKnee1RepsLelbowStart: 0.0, grabHighR: 0.0, hopBothLegs1hops: 0.0,
      jogLeftCircle4StepsRstart: 0.0, kickLFront1Reps: 0.0, lieDownFloor: 0.0, rotateArmsBothBackward1Reps: 0.0,
      sneak2StepsLStart: 0.0, squat1Reps: 0.0, throwBasketball: 0.0}
    variance_scale: 0.5
    threshold: {segment: -21.430391379613603, window: -35.53355417643056, continuous: -50.97720909782066}
    lag_s: 0.375
    continuous: {switch: 1.0e-05, scale: 0.03, entry: start, end_switch: 0.001}
    segment_switching: {switch: 1.0e-05, scale: 0.03, entry: start, end_switch: 0.01, min_segment_s: 0.6,
      merge_s: 0.0, merge_nats: 0.0}
  offsets: {depositFloorR: 0.0, elbowToKnee1RepsLelbowStart: 0.0, grabHighR: 0.0, hopBothLegs1hops: 0.0,
    jogLeftCircle4StepsRstart: 0.0, kickLFront1Reps: 0.0, lieDownFloor: 0.0, rotateArmsBothBackward1Reps: 0.0,
    sneak2StepsLStart: 0.0, squat1Reps: 0.0, throwBasketball: 0.0}
  variance_scale: 0.5
  threshold: {segment: -28.711740283968297, window: -47.67627173214684, continuous: -62.98337435702402}
  lag_s: 0.25
  continuous: {switch: 1.0e-05, scale: 0.03, entry: uniform, end_switch: 0.01}
  segment_switching: {switch: 1.0e-05, scale: 0.03, entry: start, end_switch: 0.01, min_segment_s: 0.6,
    merge_s: 0.0, merge_nats: 0.0}
  normaliser: none
  window_s: 0.5
  window_scales: [1.0, 3.0, 6.0]
  unknown_quantile: 0.02
  chosen_by: leave-one-performer-out (fhmm_ros.experiments.lopo); offsets and thresholds from the held-out
    scores of the folds trained on all but one performer
  train_arguments: [--model, hmm, --states, '20', --iterations, '100', --seed, '0', --topology, left-to-right,
    --min-covar, '0.03', --short-takes, skip, --velocity-span, '4', --velocity-weight, '0.2', --emission-dof,
    '10', --init, segments, --speeds, '0.8', '1.25', --body-tilt, '4']
  unscored: [head_pan, head_tilt, l_el, l_hip_yaw, r_el, r_hip_yaw]
  lopo:
    choice: HMM-20 floor 0.03 + velocity 4x0.2, segments init, tempos x0.8/1.25, body tilt x4, Student-t
      10, not scoring head_pan,head_tilt,l_el,l_hip_yaw,r_el,r_hip_yaw / none / window 0.5+1.5+3 s
    figures:
      take_accuracy: 1.0
      takes: 188
      take_right: 188
      worst_class: depositFloorR
      window_accuracy: 0.9414
      window_right: 1847
      window_results: 1962
      window_accuracy_thresholded: 0.9154
      window_false_unknown: 0.0275
      segment_accuracy: 0.8796
      segments: 191
      segment_take_accuracy: 0.9468
      boundary_error_median_s: 0.2333
      switching_segment_accuracy: 0.9711
      switching_segments: 173
      switching_segment_take_accuracy: 0.9894
      switching_boundary_error_median_s: 0.0333
      continuous_accuracy: 0.9302
      continuous_accuracy_thresholded: 0.9103
      continuous_segment_accuracy: 0.895
      continuous_segments: 181
      continuous_boundary_error_median_s: 0.0333
      false_unknown_takes: 0.0106
      false_label_takes: 0.8191
      false_label_window: 0.9159
      continuous_false_unknown: 0.0245
      continuous_false_label: 0.9297
      variance_scale_by_fold: {bd: 0.35, bk: 0.7, dg: 1.0}
      by_fold:
        bd: {takes: 62/62, window: 0.944, switching: 50/53}
        bk: {takes: 65/65, window: 0.927, switching: 63/65}
        dg: {takes: 61/61, window: 0.962, switching: 55/55}
      joints_alone: {take_right: 188, window_accuracy: 0.9225}
      seed_1: {take_right: 188, window_accuracy: 0.9397, switching_segments: 179/183, continuous_accuracy: 0.9407}
    before_variance_scale:
      window_accuracy: 0.9368
      window_right: 1838
      window_accuracy_thresholded: 0.9108
      segment_accuracy: 0.8756
      switching_segment_accuracy: 0.9713
      switching_segments: 174
      continuous_accuracy: 0.9164
      continuous_segment_accuracy: 0.9222
      by_fold:
        bd: {takes: 62/62, window: 0.936}
        bk: {takes: 65/65, window: 0.921}
        dg: {takes: 61/61, window: 0.962}
      joints_alone: {take_right: 188, window_accuracy: 0.9195}
    stage_8_unscored:
      first_round:
        inner_sum: {none: 5.558, hip_yaw: 5.569, head: 5.586, head_pan: 5.604, elbows: 5.632, head+elbows: 5.676}
        outer_window: {none: 0.913, hip_yaw: 0.911, head: 0.919, head_pan: 0.923, elbows: 0.934, head+elbows: 0.942}
      second_round:
        inner_sum: {hip_yaw: 5.71, hip_roll: 5.681, ank_pitch: 5.681, nothing: 5.676, ank_roll: 5.672,
          sho_roll: 5.66, hip_pitch: 5.653, knee: 5.602, tilt: 5.504, sho_pitch: 4.939}
        outer_window: {hip_yaw: 0.937, hip_roll: 0.942, ank_pitch: 0.941, nothing: 0.942, ank_roll: 0.937,
          sho_roll: 0.926, hip_pitch: 0.94, knee: 0.925, tilt: 0.917, sho_pitch: 0.82}
      command: evaluate_lopo --screen --settings hmm:20@0.03+v4x0.2+t10+seg+x0.8,1.25+b4+uJOINT,... --windows
        0.5+1.5+3, then evaluate_lopo --settings (the choice) --windows 0.5+1.5+3 --merge <stage 7 whole
        run>
    before_unscored:
      take_accuracy: 1.0
      takes: 188
      take_right: 188
      worst_class: depositFloorR
      window_accuracy: 0.9128
      window_right: 1791
      window_results: 1962
      window_accuracy_thresholded: 0.8986
      window_false_unknown: 0.0148
      segment_accuracy: 0.8656
      segments: 186
      segment_take_accuracy: 0.9255
      boundary_error_median_s: 0.2333
      switching_segment_accuracy: 0.9767
      switching_segments: 172
      switching_segment_take_accuracy: 0.984
      switching_boundary_error_median_s: 0.0333
      continuous_accuracy: 0.9098
      continuous_accuracy_thresholded: 0.8976
      continuous_segment_accuracy: 0.8925
      continuous_segments: 186
      continuous_boundary_error_median_s: 0.0667
      false_unknown_takes: 0.0053
      false_label_takes: 0.8883
      false_label_window: 0.9482
      continuous_false_unknown: 0.0148
      continuous_false_label: 0.9497
      by_fold:
        bd: {takes: 62/62, window: 0.916}
        bk: {takes: 65/65, window: 0.902}
        dg: {takes: 61/61, window: 0.928}
      joints_alone: {take_right: 185, window_accuracy: 0.8563}
    stage_7_windows:
      inner_sum: {0.5+1.5+3: 5.558, 1+2: 5.551, 0.5+1+3: 5.55, 0.75+1.5+3: 5.549, 1+1.5+3: 5.538, 1+2+4: 5.49,
        1+1.5+3+5: 5.489, 1.5+3: 5.475}
      outer_window: {0.5+1.5+3: 0.913, 1+2: 0.91, 0.5+1+3: 0.918, 0.75+1.5+3: 0.914, 1+1.5+3: 0.91, 1+2+4: 0.891,
        1+1.5+3+5: 0.893, 1.5+3: 0.879}
      whole_protocol:
        1+1.5+3: {window: 0.9103, window_thresholded: 0.8986, label_segments: 0.8763, switching_segments: 0.9767,
          continuous: 0.9098, continuous_segments: 0.8925, joints_alone_window: 0.8588}
        0.5+1.5+3: {window: 0.9128, window_thresholded: 0.8986, label_segments: 0.8656, switching_segments: 0.9767,
          continuous: 0.9098, continuous_segments: 0.8925, joints_alone_window: 0.8563}
      command: evaluate_lopo --screen --settings hmm:20@0.03+v4x0.2+t10+seg+x0.8,1.25+b4 --windows 1+1.5+3
        0.5+1+3 0.75+1.5+3 1+2 1+2+4 1.5+3 0.5+1.5+3 1+1.5+3+5, then evaluate_lopo --settings (the same)
        --windows 0.5+1.5+3 --merge <the whole run of 1+1.5+3>
    stage_6_tilt:
      inner_sum: {none: 5.343, x0.5: 5.414, x1: 5.478, x2: 5.527, x4: 5.538, x8: 5.489}
      outer:
        none: {takes: 185, window: 0.867}
        x0.5: {takes: 185, window: 0.893}
        x1: {takes: 186, window: 0.894}
        x2: {takes: 187, window: 0.897}
        x4: {takes: 188, window: 0.91}
        x8: {takes: 186, window: 0.901}
      command: evaluate_lopo --screen --settings hmm:20@0.03+v4x0.2+t10+seg+x0.8,1.25+bW --windows 1+1.5+3
    before_tilt: {take_accuracy: 0.984, takes: 188, take_right: 185, take_accuracy_raw: 0.984, worst_class: sneak2StepsLStart,
      window_accuracy: 0.867, window_accuracy_thresholded: 0.8558, window_false_unknown: 0.0112, segment_accuracy: 0.8421,
      segments: 190, segment_take_accuracy: 0.9202, boundary_error_median_s: 0.15, segment_time_accuracy: 0.8275,
      true_boundaries: 164, boundary_within_0.5s: 0.9003, continuous_false_unknown: 0.0122, continuous_false_label: 0.9359,
      continuous_accuracy: 0.9057, continuous_accuracy_thresholded: 0.895, continuous_segment_accuracy: 0.9458,
      continuous_segments: 166, continuous_segment_take_accuracy: 0.9362, continuous_boundary_error_median_s: 0.0333,
      switching_segment_accuracy: 0.949, switching_segments: 157, switching_segment_take_accuracy: 0.883,
      switching_boundary_error_median_s: 0.0667, false_unknown_takes: 0.0053, false_label_takes: 0.9043,
      false_label_window: 0.9646}
    nested: {take_accuracy: 0.984, takes: 188, take_right: 185, take_accuracy_raw: 0.984, worst_class: sneak2StepsLStart,
      window_accuracy: 0.8685, window_accuracy_thresholded: 0.8568, window_false_unknown: 0.0117, segment_accuracy: 0.8377,
      segments: 191, segment_take_accuracy: 0.9309, boundary_error_median_s: 0.1667, segment_time_accuracy: 0.8274,
      true_boundaries: 164, boundary_within_0.5s: 0.9081, continuous_false_unknown: 0.0107, continuous_false_label: 0.9359,
      continuous_accuracy: 0.9037, continuous_accuracy_thresholded: 0.894, continuous_segment_accuracy: 0.9512,
      continuous_segments: 164, continuous_segment_take_accuracy: 0.9309, continuous_boundary_error_median_s: 0.05,
      switching_segment_accuracy: 0.956, switching_segments: 159, switching_segment_take_accuracy: 0.9043,
      switching_boundary_error_median_s: 0.0667, false_unknown_takes: 0.0053, false_label_takes: 0.9255,
      false_label_window: 0.9656}
    candidates: ['HMM-20 floor 0.03 + velocity 4x0.2, segments init, Student-t 10', 'HMM-20 floor 0.03
        + velocity 4x0.2, segments init, tempos x0.8/1.25, Student-t 10', 'HMM-20 floor 0.03 + velocity
        4x0.2, segments init, tempos x0.67/0.8/1.25/1.5, Student-t 10']
    windows: [1+1.5+3]
    iterations: 100
    command: 'evaluate_lopo --settings hmm:20@0.03+v4x0.2+t10+seg+x0.8,1.25 --windows 1+1.5+3 --cache
      --jobs 2 --merge <stage 4>, then the same with +x0.67,0.8,1.25,1.5 merged (stage 5, session 11:
      every take also replayed faster and slower, train --speeds)'
    stage_5_tempos:
      inner_sum: {none: 5.286, x0.8/1.25: 5.343, x0.67/0.8/1.25/1.5: 5.3}
      outer:
        none: {takes: 184, window: 0.865, switching_segments: 0.97, continuous: 0.9, sneak: 6/9}
        x0.8/1.25: {takes: 185, window: 0.867, switching_segments: 0.949, continuous: 0.906, sneak: 6/9}
        x0.67/0.8/1.25/1.5: {takes: 184, window: 0.884, switching_segments: 0.953, continuous: 0.888,
          sneak: 6/9}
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
      switching_segment_accuracy: 0.949
      switching_segments: 157
      switching_segment_take_accuracy: 0.883
      switching_boundary_error_median_s: 0.0667
      parameters_by_fold:
        bd: {switch: 0.001, scale: 0.01, entry: start, end_switch: 0.01}
        bk: {switch: 0.0001, scale: 0.03, entry: start, end_switch: 0.01}
        dg: {switch: 0.01, scale: 0.01, entry: start, end_switch: null}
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
  sha256: 266e1b273868ad79257d57480f5f7e7572caf8fd6f469c85e64e007238efb5a9
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll, body_tilt_x, body_tilt_y]
  features: {velocity_span: 4, velocity_weight: 0.2, tilt_weight: 4.0}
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
    speeds: [0.8, 1.25]
    init: segments
    final_log_likelihood: 32012.195183677115
    final_log_likelihood_per_frame: 19.99512503665029
    durations: {mean_frames: 88.94444444444444, std_frames: 14.99063493660189, min_frames: 64.0, max_frames: 116.0,
      mean_s: 2.964814814814815, std_s: 0.499687831220063, min_s: 2.1333333333333333, max_s: 3.8666666666666667,
      n_takes: 18}
    end_states:
    - [16, 0.163718]
    - [17, 0.169597]
    - [18, 0.333351]
    - [19, 0.333333]
- label: elbowToKnee1RepsLelbowStart
  file: elbowToKnee1RepsLelbowStart.npz
  sha256: 1053e75e437131d1db979e6e497069fb06dc4a4b642ef27c74f322ede55a17ab
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll, body_tilt_x, body_tilt_y]
  features: {velocity_span: 4, velocity_weight: 0.2, tilt_weight: 4.0}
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
    speeds: [0.8, 1.25]
    init: segments
    final_log_likelihood: 13073.245370720515
    final_log_likelihood_per_frame: 19.310554461920997
    durations: {mean_frames: 37.611111111111114, std_frames: 7.910182529772684, min_frames: 25.0, max_frames: 49.0,
      mean_s: 1.2537037037037038, std_s: 0.2636727509924228, min_s: 0.8333333333333334, max_s: 1.6333333333333333,
      n_takes: 18}
    end_states:
    - [16, 0.222055]
    - [17, 0.277728]
    - [18, 0.3335]
    - [19, 0.166717]
- label: grabHighR
  file: grabHighR.npz
  sha256: 0461487a2f2fe52b6af66001a7abc3a29e3abc2a29ef48d891b6f7eb133d504e
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll, body_tilt_x, body_tilt_y]
  features: {velocity_span: 4, velocity_weight: 0.2, tilt_weight: 4.0}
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
    speeds: [0.8, 1.25]
    init: segments
    final_log_likelihood: 24429.9054704097
    final_log_likelihood_per_frame: 25.005020952312897
    durations: {mean_frames: 61.0625, std_frames: 9.343906771260082, min_frames: 43.0, max_frames: 85.0,
      mean_s: 2.035416666666667, std_s: 0.31146355904200274, min_s: 1.4333333333333333, max_s: 2.8333333333333335,
      n_takes: 16}
    end_states:
    - [16, 0.0625]
    - [17, 0.1875]
    - [18, 0.499992]
    - [19, 0.250008]
- label: hopBothLegs1hops
  file: hopBothLegs1hops.npz
  sha256: a521308c940477d7567368673190f8d3c0f585f5d0abd826843ef7c917bbfe3d
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll, body_tilt_x, body_tilt_y]
  features: {velocity_span: 4, velocity_weight: 0.2, tilt_weight: 4.0}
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
    speeds: [0.8, 1.25]
    init: segments
    final_log_likelihood: 6687.074675693034
    final_log_likelihood_per_frame: 10.116603140231518
    durations: {mean_frames: 25.423076923076923, std_frames: 4.970474957363244, min_frames: 20.0, max_frames: 38.0,
      mean_s: 0.8474358974358974, std_s: 0.1656824985787748, min_s: 0.6666666666666666, max_s: 1.2666666666666666,
      n_takes: 26}
    end_states:
    - [16, 0.038462]
    - [17, 0.461538]
    - [18, 0.115385]
    - [19, 0.384615]
- label: jogLeftCircle4StepsRstart
  file: jogLeftCircle4StepsRstart.npz
  sha256: faf6e48c8efb4596e7c5c2231bafd720be98f1255d7948857348ed8b1eb8fd6c
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll, body_tilt_x, body_tilt_y]
  features: {velocity_span: 4, velocity_weight: 0.2, tilt_weight: 4.0}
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
    speeds: [0.8, 1.25]
    init: segments
    final_log_likelihood: 12034.046883802066
    final_log_likelihood_per_frame: 19.254475014083305
    durations: {mean_frames: 62.5, std_frames: 7.736278174936576, min_frames: 50.0, max_frames: 76.0,
      mean_s: 2.0833333333333335, std_s: 0.25787593916455254, min_s: 1.6666666666666667, max_s: 2.533333333333333,
      n_takes: 10}
    end_states:
    - [19, 1.0]
- label: kickLFront1Reps
  file: kickLFront1Reps.npz
  sha256: a5e169f1f5e8dc06bad8eae3cef6e12e415a9be7befc8c6a54bbece3ea2c3e19
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll, body_tilt_x, body_tilt_y]
  features: {velocity_span: 4, velocity_weight: 0.2, tilt_weight: 4.0}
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
    speeds: [0.8, 1.25]
    init: segments
    final_log_likelihood: 7986.131781990004
    final_log_likelihood_per_frame: 8.12424392877925
    durations: {mean_frames: 54.611111111111114, std_frames: 12.702313388989376, min_frames: 33.0, max_frames: 90.0,
      mean_s: 1.8203703703703704, std_s: 0.42341044629964586, min_s: 1.1, max_s: 3.0, n_takes: 18}
    end_states:
    - [16, 0.166668]
    - [17, 0.333335]
    - [18, 0.111112]
    - [19, 0.388885]
- label: lieDownFloor
  file: lieDownFloor.npz
  sha256: 9c342571f4a2873e9c929e6368ef4145be944cc0735445d1526726aaa0446e38
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll, body_tilt_x, body_tilt_y]
  features: {velocity_span: 4, velocity_weight: 0.2, tilt_weight: 4.0}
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
    speeds: [0.8, 1.25]
    init: segments
    final_log_likelihood: 39473.13467406918
    final_log_likelihood_per_frame: 15.987498855435067
    durations: {mean_frames: 176.35714285714286, std_frames: 36.22668145137768, min_frames: 116.0, max_frames: 226.0,
      mean_s: 5.878571428571429, std_s: 1.207556048379256, min_s: 3.8666666666666667, max_s: 7.533333333333333,
      n_takes: 14}
    end_states:
    - [14, 0.071429]
    - [16, 0.285714]
    - [17, 0.285714]
    - [18, 0.071429]
    - [19, 0.285714]
- label: rotateArmsBothBackward1Reps
  file: rotateArmsBothBackward1Reps.npz
  sha256: b64920f053175789d0f8d686aafa7bb7182c19be6b1cb4d37c26c16dba0960ff
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll, body_tilt_x, body_tilt_y]
  features: {velocity_span: 4, velocity_weight: 0.2, tilt_weight: 4.0}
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
    speeds: [0.8, 1.25]
    init: segments
    final_log_likelihood: 6115.000908496593
    final_log_likelihood_per_frame: 23.162882229153762
    durations: {mean_frames: 26.4, std_frames: 4.882622246293481, min_frames: 22.0, max_frames: 36.0,
      mean_s: 0.88, std_s: 0.16275407487644938, min_s: 0.7333333333333333, max_s: 1.2, n_takes: 10}
    end_states:
    - [17, 0.4]
    - [18, 0.2]
    - [19, 0.4]
- label: sneak2StepsLStart
  file: sneak2StepsLStart.npz
  sha256: 3cb28b336d9a85ca8b863b337ec3eabf11caaffd73c166a0c361e9734906ab49
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll, body_tilt_x, body_tilt_y]
  features: {velocity_span: 4, velocity_weight: 0.2, tilt_weight: 4.0}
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
    speeds: [0.8, 1.25]
    init: segments
    final_log_likelihood: 15934.462149997862
    final_log_likelihood_per_frame: 27.857451311185073
    durations: {mean_frames: 63.55555555555556, std_frames: 7.7618885318102135, min_frames: 54.0, max_frames: 77.0,
      mean_s: 2.1185185185185187, std_s: 0.25872961772700714, min_s: 1.8, max_s: 2.566666666666667, n_takes: 9}
    end_states:
    - [17, 0.333333]
    - [18, 0.222222]
    - [19, 0.444445]
- label: squat1Reps
  file: squat1Reps.npz
  sha256: dbff6d6f6497125aed3a03bcacb1f2b6482f8bfd603fe217bb5df2a0272d00a0
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll, body_tilt_x, body_tilt_y]
  features: {velocity_span: 4, velocity_weight: 0.2, tilt_weight: 4.0}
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
    speeds: [0.8, 1.25]
    init: segments
    final_log_likelihood: 32654.1886882059
    final_log_likelihood_per_frame: 21.05363551786325
    durations: {mean_frames: 43.083333333333336, std_frames: 4.757304325397361, min_frames: 34.0, max_frames: 54.0,
      mean_s: 1.4361111111111111, std_s: 0.1585768108465787, min_s: 1.1333333333333333, max_s: 1.8, n_takes: 36}
    end_states:
    - [17, 0.333333]
    - [18, 0.333333]
    - [19, 0.333334]
- label: throwBasketball
  file: throwBasketball.npz
  sha256: a1a8e2e421f0bc12652622c52c1f515b497c81d1d41b84782f00817db5598947
  type: hmm
  chains: 1
  states: 20
  topology: left-to-right
  rate_hz: 30.0
  licence: CC-BY-SA-3.0
  joint_names: [head_pan, head_tilt, l_sho_pitch, l_sho_roll, l_el, r_sho_pitch, r_sho_roll, r_el, l_hip_yaw,
    l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll, r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee,
    r_ank_pitch, r_ank_roll, body_tilt_x, body_tilt_y]
  features: {velocity_span: 4, velocity_weight: 0.2, tilt_weight: 4.0}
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
    speeds: [0.8, 1.25]
    init: segments
    final_log_likelihood: 13869.24410582409
    final_log_likelihood_per_frame: 16.9343639875752
    durations: {mean_frames: 91.0, std_frames: 18.55322673343433, min_frames: 71.0, max_frames: 121.0,
      mean_s: 3.033333333333333, std_s: 0.6184408911144776, min_s: 2.3666666666666667, max_s: 4.033333333333333,
      n_takes: 9}
    end_states:
    - [14, 0.111111]
    - [15, 0.111111]
    - [17, 0.333333]
    - [18, 0.222222]
    - [19, 0.222222]
