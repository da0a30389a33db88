# Settings of the default model library (fhmm_ros/models/default/), read by
# python -m fhmm_ros.tools.build_default_library: change them here, in one place, then
# rebuild the library and commit it. The description in its index is written from them.
model: hmm                   # fhmm or hmm (chosen by leave-one-performer-out, below)
chains: 1
states: 20                   # per chain
topology: left-to-right
iterations: 100              # EM iterations, exactly (tol: null)
tol: null
seed: 0
exemplars: all               # takes per class: all, or a number drawn with the seed
short_takes: skip            # takes shorter than the states cannot train: skip, listed
rate_hz: 30.0
min_covar: 0.03              # variance floor in rad^2 (chosen by leave-one-performer-out)
velocity_span: 4             # the models also observe joint velocities over 4 frames (LOPO)
velocity_weight: 0.2         # seconds: velocity (rad/s) x 0.2 is what the models see
emission_dof: 10             # recognition scores each joint by a Student-t of 10 dof (LOPO)
data_name: HDM05
licence: CC-BY-SA-3.0
# The recognizer's calibration written into the index (fhmm_ros.experiments.lopo): unknown
# thresholds, cut lag and offsets from the held-out scores of LOPO folds trained with these
# settings; window length and normaliser as the protocol chose them; `lopo` is copied into the
# index as the record of how the settings were chosen (figures of the evaluate_lopo run).
recognition:
  normaliser: none
  window_s: 1.0
  window_scales: [1.0, 2.0]   # window mode scores a 1 s and a 2 s window together (LOPO)
  lopo:
    choice: HMM-20 floor 0.03 + velocity 4x0.2, Student-t 10 / none / window 1+2 s
    figures:
      take_accuracy: 0.9894
      takes: 188
      take_right: 186
      take_accuracy_raw: 0.9894
      worst_class: sneak2StepsLStart
      window_accuracy: 0.8527
      window_accuracy_thresholded: 0.842
      window_false_unknown: 0.0133
      segment_accuracy: 0.8116
      segment_take_accuracy: 0.9468
      segment_time_accuracy: 0.7939
      segments: 207
      true_boundaries: 164
      boundary_error_median_s: 0.1667
      boundary_within_0.5s: 0.8787
      continuous_false_unknown: 0.0127
      continuous_false_label: 0.9338
      continuous_accuracy: 0.8445
      continuous_accuracy_thresholded: 0.8338
      continuous_segment_accuracy: 0.8763
      continuous_segments: 186
      continuous_segment_take_accuracy: 0.9468
      continuous_boundary_error_median_s: 0.0333
      switching_segment_accuracy: 0.9382
      switching_segments: 178
      switching_segment_take_accuracy: 0.9787
      switching_boundary_error_median_s: 0.0333
      false_unknown_takes: 0.0106
      false_label_takes: 0.9309
      false_label_window: 0.9595
    nested:
      take_accuracy: 0.9894
      takes: 188
      take_right: 186
      take_accuracy_raw: 0.9894
      worst_class: sneak2StepsLStart
      window_accuracy: 0.8542
      window_accuracy_thresholded: 0.8456
      window_false_unknown: 0.0117
      segment_accuracy: 0.8146
      segment_take_accuracy: 0.9415
      segment_time_accuracy: 0.794
      segments: 205
      true_boundaries: 164
      boundary_error_median_s: 0.1667
      boundary_within_0.5s: 0.8525
      continuous_false_unknown: 0.0127
      continuous_false_label: 0.9338
      continuous_accuracy: 0.8445
      continuous_accuracy_thresholded: 0.8338
      continuous_segment_accuracy: 0.8763
      continuous_segments: 186
      continuous_segment_take_accuracy: 0.9468
      continuous_boundary_error_median_s: 0.0333
      false_unknown_takes: 0.0106
      false_label_takes: 0.9309
      false_label_window: 0.9595
    candidates:
    - HMM-20 floor 0.03 + velocity 4x0.2, Student-t 10
    windows:
    - 1.0
    - 1+2
    - 1+1.5+3
    - 1+4
    - 1+2+4
    iterations: 100
    command: 'evaluate_lopo --settings hmm:20@0.03+v4x0.2+t10 --windows 1 1+2 1+1.5+3 1+4 1+2+4 --cache
      --jobs 1, merged with the same at --windows 1+2 after segment mode''s switching boundaries were added
      (stage 2, session 6: window scales for the setting that stage 1 chose among 17 candidates at window
      1, session 5)'
    # segment mode with boundaries: switching and continuous mode: their parameters chosen on
    # each fold's inner folds over lopo.CONTINUOUS_GRID, which since session 7 holds an
    # end-state hazard (end_switch) and switch 1e-5; run at --windows 1+2 (the continuous_*
    # and switching_* figures above come from that run)
    segment_switching:
      switching_segment_accuracy: 0.9382
      switching_segments: 178
      switching_segment_take_accuracy: 0.9787
      switching_boundary_error_median_s: 0.0333
      parameters_by_fold:
        bd:
          switch: 0.0001
          scale: 0.1
          entry: start
          end_switch: null
        bk:
          switch: 0.001
          scale: 0.03
          entry: start
          end_switch: null
        dg:
          switch: 1.0e-05
          scale: 0.03
          entry: start
          end_switch: null
      continuous_by_fold:
        bd:
          switch: 1.0e-05
          scale: 0.03
          entry: start
          end_switch: 0.001
        bk:
          switch: 1.0e-05
          scale: 0.1
          entry: uniform
          end_switch: null
        dg:
          switch: 1.0e-05
          scale: 0.03
          entry: start
          end_switch: null
    # nested over both stages: each fold picks by its inner folds among the 17 settings at
    # window 1 s and the window candidates of HMM-20 and HMM-15 + velocity 4x0.2 + t10
    nested_both_stages:
      take_accuracy: 0.984
      take_right: 185
      worst_class: sneak2StepsLStart
      window_accuracy: 0.8445
      segment_accuracy: 0.8141
      segment_take_accuracy: 0.9202
      continuous_accuracy: 0.841
      continuous_segment_accuracy: 0.8541
    # stage 1 (session 5): the model settings, chosen among 17 candidates at window 1 s
    stage_1:
      choice: HMM-20 floor 0.03 + velocity 4x0.2, Student-t 10 / none / window 1 s
      candidates:
      - HMM-15 floor 0.03 + velocity 4x0.1
      - HMM-15 floor 0.03 + velocity 4x0.2
      - HMM-15 floor 0.03 + velocity 4x0.2, Student-t 10
      - HMM-15 floor 0.03 + velocity 4x0.2, Student-t 5
      - HMM-15 floor 0.03 + velocity 8x0.2
      - HMM-20 floor 0.03
      - HMM-20 floor 0.03 + velocity 4x0.1
      - HMM-20 floor 0.03 + velocity 4x0.1, Student-t 5
      - HMM-20 floor 0.03 + velocity 4x0.2
      - HMM-20 floor 0.03 + velocity 4x0.2, Student-t 10
      - HMM-20 floor 0.03 + velocity 4x0.2, Student-t 20
      - HMM-20 floor 0.03 + velocity 4x0.2, Student-t 3
      - HMM-20 floor 0.03 + velocity 4x0.2, Student-t 5
      - HMM-20 floor 0.03 + velocity 8x0.1
      - HMM-20 floor 0.03 + velocity 8x0.2
      - HMM-20 floor 0.03 + velocity 8x0.2, Student-t 10
      - HMM-20 floor 0.03 + velocity 8x0.2, Student-t 5
      windows:
      - 1.0
      command: 'evaluate_lopo --settings (17 candidates over three merged runs: the 8 of session 4 and 9 with
        Student-t scoring) --windows 1 --cache --jobs 2 --merge'
