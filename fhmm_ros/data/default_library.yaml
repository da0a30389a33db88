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
  lopo:
    choice: HMM-20 floor 0.03 + velocity 4x0.2, Student-t 10 / none / window 1 s
    figures:
      take_accuracy: 0.9894
      takes: 188
      take_right: 186
      take_accuracy_raw: 0.9894
      worst_class: sneak2StepsLStart
      window_accuracy: 0.8191
      window_accuracy_thresholded: 0.8109
      window_false_unknown: 0.0138
      segment_accuracy: 0.7668
      segment_take_accuracy: 0.9787
      segment_time_accuracy: 0.7982
      segments: 223
      true_boundaries: 164
      boundary_error_median_s: 0.1333
      boundary_within_0.5s: 0.9466
      continuous_false_unknown: 0.0138
      continuous_false_label: 0.9354
      continuous_accuracy: 0.844
      continuous_accuracy_thresholded: 0.8328
      continuous_segment_accuracy: 0.8698
      continuous_segments: 192
      continuous_segment_take_accuracy: 0.9574
      continuous_boundary_error_median_s: 0.0667
      false_unknown_takes: 0.0106
      false_label_takes: 0.9309
      false_label_window: 0.9538
    nested:
      take_accuracy: 0.984
      takes: 188
      take_right: 185
      take_accuracy_raw: 0.984
      worst_class: sneak2StepsLStart
      window_accuracy: 0.8129
      window_accuracy_thresholded: 0.8073
      window_false_unknown: 0.0097
      segment_accuracy: 0.7692
      segment_take_accuracy: 0.9681
      segment_time_accuracy: 0.7993
      segments: 221
      true_boundaries: 164
      boundary_error_median_s: 0.1333
      boundary_within_0.5s: 0.9592
      continuous_false_unknown: 0.0102
      continuous_false_label: 0.9656
      continuous_accuracy: 0.841
      continuous_accuracy_thresholded: 0.8313
      continuous_segment_accuracy: 0.8541
      continuous_segments: 185
      continuous_segment_take_accuracy: 0.9149
      continuous_boundary_error_median_s: 0.1
      false_unknown_takes: 0.0106
      false_label_takes: 0.9309
      false_label_window: 0.9723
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
    iterations: 100
    command: 'evaluate_lopo --settings (17 candidates over three merged runs: the 8 of session 4 and 9 with
      Student-t scoring) --windows 1 --cache --jobs 2 --merge'
