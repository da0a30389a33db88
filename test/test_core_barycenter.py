"""DTW barycenter averaging against a brute-force alignment over every warping path."""
from fhmm_ros.core.barycenter import dba_step, dtw_barycenter
import numpy as np
import pytest


def warping_paths(n, m):
    """Return every path from (0, 0) to (n - 1, m - 1) by steps (1, 0), (0, 1), (1, 1)."""
    if n == 1 and m == 1:
        return [[(0, 0)]]
    out = []
    for di, dj in ((1, 0), (0, 1), (1, 1)):
        if n - di >= 1 and m - dj >= 1:
            out += [p + [(n - 1, m - 1)] for p in warping_paths(n - di, m - dj)]
    return out


def brute_force_alignment(Z, S):
    """Return the cheapest warping path of Z and S (squared Euclidean cost) and its cost."""
    def cost(path):
        return sum(float(((Z[i] - S[j]) ** 2).sum()) for i, j in path)
    best = min(warping_paths(len(Z), len(S)), key=cost)
    return best, cost(best)


def test_one_step_averages_the_frames_the_best_alignments_give_each_frame():
    rng = np.random.default_rng(0)
    Z = rng.normal(size=(4, 2))
    seqs = [rng.normal(size=(n, 2)) for n in (3, 4, 5)]
    total, sums, counts = 0.0, np.zeros_like(Z), np.zeros(len(Z))
    for S in seqs:
        path, c = brute_force_alignment(Z, S)
        total += c
        for i, j in path:
            sums[i] += S[j]
            counts[i] += 1
    Z1, before = dba_step(Z, seqs)
    assert before == pytest.approx(total)
    np.testing.assert_allclose(Z1, sums / counts[:, None], atol=1e-12)


def test_iterations_never_raise_the_total_dtw_cost():
    rng = np.random.default_rng(1)
    base = np.cumsum(rng.normal(size=(20, 3)), axis=0)
    seqs = [base[np.sort(rng.integers(0, 20, size=n))] + 0.3 * rng.normal(size=(n, 3))
            for n in (15, 20, 25, 30)]
    Z = np.repeat(base[:1], 20, axis=0)
    costs = []
    for _ in range(6):
        Z, c = dba_step(Z, seqs)
        costs.append(c)
    assert all(b <= a + 1e-9 for a, b in zip(costs, costs[1:]))
    assert costs[-1] < costs[0]


def test_a_start_equal_to_every_sequence_is_a_fixed_point():
    S = np.random.default_rng(2).normal(size=(6, 2))
    np.testing.assert_allclose(dtw_barycenter(S, [S, S.copy()], n_iter=3), S)


def test_a_step_done_early_and_late_stays_a_step():
    # the frame-wise mean of the two holds 0.5 for six frames; aligned, both are one step
    early = np.r_[np.zeros(2), np.ones(8)][:, None]
    late = np.r_[np.zeros(8), np.ones(2)][:, None]
    assert np.sum(((early + late) / 2) == 0.5) == 6
    Z = dtw_barycenter(np.linspace(0, 1, 10)[:, None], [early, late], n_iter=5)
    np.testing.assert_array_equal(Z[:, 0], np.r_[np.zeros(5), np.ones(5)])


def test_bad_shapes_and_iterations_are_refused():
    with pytest.raises(ValueError, match='sequences'):
        dtw_barycenter(np.zeros((3, 2)), [np.zeros((3, 1))])
    with pytest.raises(ValueError, match='sequences'):
        dtw_barycenter(np.zeros((3, 2)), [])
    with pytest.raises(ValueError, match='n_iter'):
        dtw_barycenter(np.zeros((3, 2)), [np.zeros((3, 2))], n_iter=-1)
