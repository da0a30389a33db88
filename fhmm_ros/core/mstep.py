"""
M-step updates (Ghahramani & Jordan 1997, sec. 3): each a closed form in expected counts.

Statistics are summed over all frames of all sequences. S_t is the concatenation of the M
chains' one-hot state vectors (length sum_m N_m).
"""
import numpy as np

OCCUPIED = 1e-10  # expected frames below which a state is treated as unvisited


def update_chain_means(sum_SS, sum_SY, old_means, blocks):
    """
    W_new = argmin_W tr(W' sum <S S'> W) - 2 tr(W' sum <S> y'): G&J's W update, per chain.

    The indicator blocks each sum to one, so sum <S S'> is singular (rank sum N_m - M + 1);
    the minimum-norm minimiser is taken (numpy's rank cutoff, eps x size). Unvisited states
    keep their old means, which cannot change the likelihood; removing them leaves a
    direction that moves a constant between two chains almost flat (curvature ~ the removed
    occupancy). lstsq applies the SVD to sum <S> y' before dividing by the singular values,
    so such a direction costs at most rounding; pinv(sum <S S'>) @ sum <S> y' would lose
    eps |sum <S> y'| / curvature in every direction (nats of expected log-likelihood on real
    takes, docs/performance.md).
    """
    occupied = np.diag(sum_SS) > OCCUPIED
    W = np.concatenate(old_means, axis=0).copy()
    idx = np.flatnonzero(occupied)
    if idx.size:
        W[idx] = np.linalg.lstsq(sum_SS[np.ix_(idx, idx)], sum_SY[idx], rcond=None)[0]
    return [W[a:b] for a, b in blocks]


def update_shared_covars(sum_yy, sum_SY, sum_SS, chain_means, n_frames, min_covar):
    """
    C_new = diag((1/T) sum_t <(y_t - W'S_t)^2>), floored at min_covar.

    The expected squared residual y^2 - 2 y W'<S> + diag(W'<S S'>W) equals the paper's
    (1/T) sum_t [y_t y_t' - W<S_t> y_t'] at the W optimum and stays non-negative elsewhere.
    """
    W = np.concatenate(chain_means, axis=0)
    resid = sum_yy - 2.0 * np.sum(W * sum_SY, axis=0) + np.einsum('id,ij,jd->d', W, sum_SS, W)
    return np.maximum(resid / n_frames, min_covar)


def update_transmat(counts, old_transmat):
    """
    A_new[i, j] = sum_t xi_t(i, j) / sum_t gamma_{t-1}(i); rows never left keep their old values.

    Counts are products with the old A, so A's structural zeros (left-to-right) stay zero.
    """
    totals = counts.sum(axis=1, keepdims=True)
    return np.where(totals > OCCUPIED, counts / np.where(totals > 0, totals, 1.0), old_transmat)


def update_startprob(first_frame_counts):
    """pi_new = mean over sequences of <S_1>."""
    return first_frame_counts / first_frame_counts.sum()


def update_state_means(sum_gamma, sum_gamma_y, old_means):
    """HMM: mu_k = sum_t gamma_t(k) y_t / sum_t gamma_t(k); unvisited states keep theirs."""
    occupied = sum_gamma > OCCUPIED
    means = old_means.copy()
    means[occupied] = sum_gamma_y[occupied] / sum_gamma[occupied, None]
    return means


def update_state_covars(sum_gamma, sum_gamma_y, sum_gamma_yy, means, old_covars, min_covar):
    """HMM: sigma^2_k = sum_t gamma_t(k) (y_t - mu_k)^2 / sum_t gamma_t(k), floored."""
    occupied = sum_gamma > OCCUPIED
    covars = old_covars.copy()
    g = sum_gamma[occupied, None]
    mu = means[occupied]
    var = (sum_gamma_yy[occupied] - 2.0 * mu * sum_gamma_y[occupied] + g * mu * mu) / g
    covars[occupied] = var
    return np.maximum(covars, min_covar)
