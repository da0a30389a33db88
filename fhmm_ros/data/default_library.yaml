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
    choice: HMM-20 floor 0.03 / none / window 1 s
    figures:
      take_accuracy: 0.883
      takes: 188
      take_right: 166
      take_accuracy_raw: 0.883
      worst_class: sneak2StepsLStart
      window_accuracy: 0.7375
      window_accuracy_thresholded: 0.736
      window_false_unknown: 0.0061
      segment_accuracy: 0.6413
      segment_take_accuracy: 0.8138
      segment_time_accuracy: 0.6742
      segments: 223
      true_boundaries: 164
      boundary_error_median_s: 0.2
      boundary_within_0.5s: 0.882
      false_unknown_takes: 0.0053
      false_label_takes: 0.9681
      false_label_window: 0.9872
    nested:
      take_accuracy: 0.883
      takes: 188
      take_right: 166
      take_accuracy_raw: 0.883
      worst_class: sneak2StepsLStart
      window_accuracy: 0.7375
      window_accuracy_thresholded: 0.736
      window_false_unknown: 0.0061
      segment_accuracy: 0.6413
      segment_take_accuracy: 0.8138
      segment_time_accuracy: 0.6742
      segments: 223
      true_boundaries: 164
      boundary_error_median_s: 0.2
      boundary_within_0.5s: 0.882
      false_unknown_takes: 0.0053
      false_label_takes: 0.9681
      false_label_window: 0.9872
    candidates:
    - FHMM 2x15 floor 0.01
    - FHMM 2x15 floor 0.03
    - FHMM 2x15 floor 0.1
    - FHMM 3x10 floor 0.03
    - HMM-15 floor 0.03
    - HMM-20 floor 0.03
    windows:
    - 1.0
    - 2.0
    iterations: 100
    command: python -m fhmm_ros.tools.evaluate_lopo ../shared/data/hdm05 --settings fhmm:2x15@0.03 hmm:20@0.03
      fhmm:2x15@0.01 fhmm:2x15@0.1 hmm:15@0.03 fhmm:3x10@0.03 --windows 1 2 (two runs merged with --merge)
