"""
DTW barycenter averaging (DBA, Petitjean, Ketterlin & Gancarski 2011): an average trajectory.

The barycenter Z (T, D) of sequences S_1..S_n locally minimises sum_k DTW(Z, S_k), the total
squared-distance cost of core.dtw. Each iteration aligns every sequence to Z by DTW and
replaces each frame Z_i by the mean of all the frames aligned to it; the total cost never
rises. Unlike the frame-by-frame mean, it averages poses only after aligning them in time, so
sequences that do the same thing at different moments do not flatten each other.
"""
from fhmm_ros.core.dtw import dtw
import numpy as np


def dba_step(Z, sequences):
    """Return one DBA update of Z (T, D) and the total DTW cost of Z before it."""
    acc = np.zeros_like(Z)
    count = np.zeros(len(Z))
    total = 0.0
    for S in sequences:
        cost, path = dtw(Z, S)
        total += cost
        np.add.at(acc, path[:, 0], S[path[:, 1]])
        np.add.at(count, path[:, 0], 1.0)
    return acc / count[:, None], total     # every frame of Z is on every path: count >= n


def dtw_barycenter(init, sequences, n_iter=5):
    """Return the DBA barycenter (T, D) of sequences [(T_k, D)], starting from init (T, D)."""
    Z = np.array(init, dtype=float)
    seqs = [np.asarray(S, dtype=float) for S in sequences]
    if Z.ndim != 2 or not seqs or any(S.ndim != 2 or S.shape[1] != Z.shape[1] for S in seqs):
        raise ValueError(f'init must be (T, D) and sequences a non-empty list of (T_k, D) '
                         f'arrays, got {Z.shape} and {[np.shape(S) for S in seqs]}')
    if int(n_iter) < 0:
        raise ValueError(f'n_iter must be >= 0, got {n_iter}')
    for _ in range(int(n_iter)):
        Z, _ = dba_step(Z, seqs)
    return Z
