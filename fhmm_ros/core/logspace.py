"""
Exact inference in log space: used whenever the scaled recursions (chains.py) cannot keep a state.

Every quantity is a log-probability, so no value underflows, whatever the dynamic range
between states (a tight variance makes poses 1 rad apart differ by thousands of nats). Each
chain contraction log sum_i A[i, j] exp(x_i) is a log-sum-exp over the non-zero entries of A
only, shifted by its own exact maximum per output (i.e. per (j, other chains' states)), so
the largest term is exp(0) = 1 and every other term is exact or below 1e-308 of it: the
result has full relative precision. Sparse A (left-to-right: 3 entries per row) makes a step
cost O(K * nnz_m / N_m) instead of O(K * N_m). Posteriors are exponentiated only once
normalised (each two-slice term is a probability <= 1), so no shift is needed there.
"""
import numpy as np
from scipy.special import logsumexp

BLOCK = 1 << 20   # elements of a (frames, non-zeros, rest) temporary for two-slice counts


class LogTransitions:
    """The non-zero entries of one (N, N) transition matrix, grouped by destination state."""

    def __init__(self, A):
        A = np.asarray(A, dtype=float)
        self.n = A.shape[0]
        dst, src = np.nonzero(A.T)             # sorted by destination, then source
        self.src, self.dst = src, dst
        with np.errstate(divide='ignore'):
            self.log_w = np.log(A[src, dst])
        self.cols, self.starts = np.unique(dst, return_index=True)
        self.segment = np.searchsorted(self.cols, dst)   # group of each non-zero
        self.all_cols = len(self.cols) == self.n

    def transposed(self):
        """Return the chain read backwards: sum_j A[i, j] x_j contracts with A'."""
        A = np.zeros((self.n, self.n))
        A[self.src, self.dst] = np.exp(self.log_w)
        return LogTransitions(A.T)

    def contract(self, x):
        """Return log sum_i A[i, j] exp(x[b, i, r]) for x (B, N, R): (B, N, R)."""
        terms = x[:, self.src, :] + self.log_w[None, :, None]
        if not len(self.src):
            return np.full_like(x, -np.inf)
        peak = np.maximum.reduceat(terms, self.starts, axis=1)
        shift = np.where(peak > -np.inf, peak, 0.0)
        with np.errstate(divide='ignore'):
            out = shift + np.log(np.add.reduceat(np.exp(terms - shift[:, self.segment]),
                                                 self.starts, axis=1))
        if self.all_cols:
            return out
        full = np.full(x.shape, -np.inf)
        full[:, self.cols] = out
        return full


def log_transitions(transmats):
    """Forward and backward LogTransitions of every chain."""
    fwd = [LogTransitions(A) for A in transmats]
    return fwd, [t.transposed() for t in fwd]


def log_step(la, trans, sizes):
    """Return log sum_{s'} prod_m A_m[s'_m, s_m] exp(la(s')) for flat (B, K) log vectors."""
    B = la.shape[0]
    x = la
    for n, t in zip(sizes, trans):
        # Contract the leading chain axis and append the new one: after M contractions the
        # axes are back in their original order (as chains.step does).
        x = t.contract(x.reshape(B, n, -1)).transpose(0, 2, 1)
    return x.reshape(B, -1)


def contract_axis(x, trans, axis):
    """Contract chain `axis` of (B, N_1, ..., N_M) log tensors with trans, keeping axis order."""
    moved = np.moveaxis(x, 1 + axis, 1)
    shape = moved.shape
    out = trans.contract(moved.reshape(shape[0], shape[1], -1)).reshape(shape)
    return np.moveaxis(out, 1, 1 + axis)


def log_start(startprobs):
    """Return log pi(s) = sum_m log pi_m[s_m], flat (K,) in C order."""
    with np.errstate(divide='ignore'):
        lp = np.zeros(1)
        for pi in startprobs:
            lp = np.add.outer(lp, np.log(pi)).reshape(-1)
    return lp


def log_forward(log_b, startprobs, transmats):
    """Log forward variables log P(y_1..y_t, S_t = s), (T, K), and log P(Y)."""
    la, _, log_p, _ = forward_batch([log_b], startprobs, transmats, backward=False)
    return la[:len(log_b), 0], float(log_p[0])


def log_likelihood(log_b_chunks, startprobs, transmats):
    """Return log P(Y) in O(K) memory over chunks of (T_i, K) log-densities."""
    sizes = [len(p) for p in startprobs]
    fwd, _ = log_transitions(transmats)
    la = None
    for log_b in log_b_chunks:
        for row in log_b:
            la = (log_start(startprobs) + row)[None] if la is None else (
                log_step(la, fwd, sizes) + row)
    return float(logsumexp(la[0]))


def forward_batch(log_bs, startprobs, transmats, backward=True):
    """
    Log forward (and backward) variables of several sequences stepped together.

    Returns la (T, S, K), lbeta (T, S, K) or None, log P(Y) (S,) and the padded log_b
    (T, S, K). Shorter sequences are padded; lbeta restarts at 0 at each one's last frame.
    """
    sizes = [len(p) for p in startprobs]
    fwd, bwd = log_transitions(transmats)
    lengths = np.array([len(x) for x in log_bs])
    S, T, K = len(log_bs), int(lengths.max()), int(np.prod(sizes))
    log_b = np.zeros((T, S, K))
    for i, x in enumerate(log_bs):
        log_b[:len(x), i] = x
    la = np.empty((T, S, K))
    la[0] = log_start(startprobs) + log_b[0]
    for t in range(1, T):
        la[t] = log_step(la[t - 1], fwd, sizes) + log_b[t]     # alpha_t = b_t A' alpha_{t-1}
    log_p = np.array([logsumexp(la[n - 1, i]) for i, n in enumerate(lengths)])
    if not backward:
        return la, None, log_p, log_b
    lbeta = np.zeros((T, S, K))
    ends = {int(n) - 1: np.flatnonzero(lengths == n) for n in np.unique(lengths)}
    for t in range(T - 1, 0, -1):
        lbeta[t - 1] = log_step(log_b[t] + lbeta[t], bwd, sizes)  # beta_{t-1} = A b_t beta_t
        if t - 1 in ends:
            lbeta[t - 1, ends[t - 1]] = 0.0
    return la, lbeta, log_p, log_b


def two_slice_counts(la, lq, log_p, shape, fwd, m):
    """
    sum_t P(s^(m)_{t-1} = i, s^(m)_t = j | Y) for one sequence, (N_m, N_m).

    xi^m_t(i, j) = exp(p_{t-1}(i, rest) + log A_m[i, j] + q_t(j, rest) - log P(Y)) summed
    over rest and t, with p = log alpha propagated through every chain but m and q = log b +
    log beta; each term is a probability, so it is exponentiated directly.
    """
    T = la.shape[0]
    n = shape[m]
    counts = np.zeros((n, n))
    if T < 2:
        return counts
    trans = fwd[m]
    p = la[:-1].reshape((T - 1,) + shape)
    for other, t in enumerate(fwd):
        if other != m:
            p = contract_axis(p, t, other)
    p = np.moveaxis(p, 1 + m, 1).reshape(T - 1, n, -1)
    q = np.moveaxis(lq[1:].reshape((T - 1,) + shape), 1 + m, 1).reshape(T - 1, n, -1)
    step = max(1, BLOCK // max(1, len(trans.src) * p.shape[2]))
    total = np.zeros(len(trans.src))
    for a in range(0, T - 1, step):
        terms = (p[a:a + step, trans.src] + q[a:a + step, trans.dst]
                 + (trans.log_w - log_p)[None, :, None])
        total += np.exp(terms).sum(axis=(0, 2))
    counts[trans.src, trans.dst] = total
    return counts


def posterior_arrays_batch(log_bs, startprobs, transmats):
    """Exact gamma (T_i, K), per-chain two-slice counts and log P(Y) of each sequence."""
    sizes = [len(p) for p in startprobs]
    shape = tuple(sizes)
    fwd, _ = log_transitions(transmats)
    la, lbeta, log_p, log_b = forward_batch(log_bs, startprobs, transmats)
    out = []
    for i, x in enumerate(log_bs):
        n = len(x)
        a, lb = la[:n, i], lbeta[:n, i]
        gamma = np.exp(a + lb - log_p[i])
        lq = log_b[:n, i] + lb
        counts = [two_slice_counts(a, lq, log_p[i], shape, fwd, m) for m in range(len(sizes))]
        out.append((gamma, counts, float(log_p[i])))
    return out


def posterior_arrays(log_b, startprobs, transmats):
    """Exact gamma (T, K), per-chain two-slice counts and log P(Y) of one sequence."""
    return posterior_arrays_batch([log_b], startprobs, transmats)[0]
