# Settings of the default model library (fhmm_ros/models/default/), read by
# python -m fhmm_ros.tools.build_default_library: change them here, in one place, then
# rebuild the library and commit it. The description in its index is written from them.
model: fhmm                  # fhmm or hmm
chains: 2
states: 15                   # per chain
topology: left-to-right
iterations: 100              # EM iterations, exactly (tol: null)
tol: null
seed: 0
exemplars: all               # takes per class: all, or a number drawn with the seed
short_takes: skip            # takes shorter than the states cannot train: skip, listed
rate_hz: 30.0
min_covar: null              # variance floor in rad^2; null: the core's default
data_name: HDM05
licence: CC-BY-SA-3.0
