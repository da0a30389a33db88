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
    choice: HMM-20 floor 0.03 + velocity 4x0.2 / none / window 1 s
    figures:
      take_accuracy: 0.9309
      takes: 188
      take_right: 175
      take_accuracy_raw: 0.9309
      worst_class: kickLFront1Reps
      window_accuracy: 0.8002
      window_accuracy_thresholded: 0.7915
      window_false_unknown: 0.0189
      segment_accuracy: 0.624
      segment_take_accuracy: 0.8298
      segment_time_accuracy: 0.6797
      segments: 242
      true_boundaries: 164
      boundary_error_median_s: 0.2333
      boundary_within_0.5s: 0.8435
      continuous_false_unknown: 0.0117
      continuous_false_label: 0.9708
      continuous_accuracy: 0.7895
      continuous_accuracy_thresholded: 0.7875
      continuous_segment_accuracy: 0.7576
      continuous_segments: 165
      continuous_segment_take_accuracy: 0.7606
      continuous_boundary_error_median_s: 0.1333
      false_unknown_takes: 0.0106
      false_label_takes: 0.9787
      false_label_window: 0.959
    nested:
      take_accuracy: 0.9468
      takes: 188
      take_right: 178
      take_accuracy_raw: 0.9468
      worst_class: sneak2StepsLStart
      window_accuracy: 0.8002
      window_accuracy_thresholded: 0.7956
      window_false_unknown: 0.0087
      segment_accuracy: 0.6652
      segment_take_accuracy: 0.7979
      segment_time_accuracy: 0.6921
      segments: 224
      true_boundaries: 164
      boundary_error_median_s: 0.1667
      boundary_within_0.5s: 0.8553
      continuous_false_unknown: 0.0097
      continuous_false_label: 0.9785
      continuous_accuracy: 0.8277
      continuous_accuracy_thresholded: 0.8201
      continuous_segment_accuracy: 0.8118
      continuous_segments: 170
      continuous_segment_take_accuracy: 0.7979
      continuous_boundary_error_median_s: 0.0667
      false_unknown_takes: 0.016
      false_label_takes: 0.9734
      false_label_window: 0.9805
    candidates:
    - HMM-15 floor 0.03 + velocity 4x0.1
    - HMM-15 floor 0.03 + velocity 4x0.2
    - HMM-15 floor 0.03 + velocity 8x0.2
    - HMM-20 floor 0.03
    - HMM-20 floor 0.03 + velocity 4x0.1
    - HMM-20 floor 0.03 + velocity 4x0.2
    - HMM-20 floor 0.03 + velocity 8x0.1
    - HMM-20 floor 0.03 + velocity 8x0.2
    windows:
    - 1.0
    iterations: 100
    command: python -m fhmm_ros.tools.evaluate_lopo ../shared/data/hdm05 --settings hmm:20@0.03+v4x0.2 hmm:20@0.03+v4
      hmm:15@0.03+v4 hmm:15@0.03+v4x0.2 hmm:20@0.03 --windows 1, then --settings hmm:20@0.03+v8x0.2 hmm:20@0.03+v8
      hmm:15@0.03+v8x0.2 --merge (two runs merged)
