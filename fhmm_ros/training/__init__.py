"""
Training: from labelled takes to model libraries, between the core and the tools.

data      takes and bags -> labelled sequences, exemplar choice, licences
fit       the one model factory (specs such as 'fhmm:2x15', 'hmm:15') and the one fit policy
jobs      the one job runner: in-process, joblib (loky) processes, or a Dask cluster; tqdm
selection model order per class by BIC or held-out likelihood
hybrid    the hybrid rule: HMM-space distances, nearest neighbours, held-out thresholds
extend    add a class to a library without retraining the others
build     libraries from data: plain, selected, hybrid; provenance

Nothing here imports rclpy or the tools; every task run by jobs is a pure function of its
arguments (spec, data, seed), so results do not depend on where or how many workers run it.
"""
