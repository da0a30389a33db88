"""
A model of some of its observation columns, the others integrated out.

Every model here has a diagonal covariance (one variance per column and state, or per column
for an FHMM), and recognition's Student-t (core.scoring) is a product over columns too. So
integrating columns out of a frame's density leaves the density of the other columns with
those columns dropped, and the marginal model is the model with them sliced away: exact, not
an approximation. A library whose models observe the body's tilt scores a stream that has no
tilt this way (fhmm_ros.library.Library.marginal).
"""
import copy

from fhmm_ros.core.fhmm import FactorialHMM
import numpy as np


def check_columns(columns, n_features):
    """Return columns as a non-empty int array of distinct indices below n_features (or raise)."""
    cols = np.asarray(columns)
    if cols.ndim != 1 or cols.size == 0 or not np.issubdtype(cols.dtype, np.integer):
        raise ValueError(f'columns must be a non-empty list of indices, got {columns!r}')
    if cols.min() < 0 or cols.max() >= n_features or len(set(cols.tolist())) != cols.size:
        raise ValueError(f'columns must be distinct indices in [0, {n_features}), got '
                         f'{cols.tolist()}')
    return cols.astype(int)


def marginal(model, columns):
    """Return a copy of a fitted model observing only `columns` of its observations."""
    cols = check_columns(columns, model.n_features)
    out = copy.deepcopy(model)
    if isinstance(model, FactorialHMM):
        if isinstance(model.means_, np.ndarray):
            out.means_ = np.ascontiguousarray(model.means_[..., cols])
        else:                                 # chains of different sizes: one array each
            out.means_ = [np.ascontiguousarray(np.asarray(m)[:, cols]) for m in model.means_]
        out.covars_ = np.ascontiguousarray(np.asarray(model.covars_)[cols])
    else:
        out.means_ = np.ascontiguousarray(np.asarray(model.means_)[:, cols])
        out.covars_ = np.ascontiguousarray(np.asarray(model.covars_)[:, cols])
    floor = np.asarray(model.min_covar)
    if floor.ndim == 1:                       # one floor per column: keep those kept
        out.min_covar = floor[cols].copy()
    return out
