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
        if not len(self.src):
            return np.full_like(x, -np.inf)
        terms = x[:, self.src, :]
        terms += self.log_w[None, :, None]
        # The exact maximum of each output's terms; a -inf one (no finite term) becomes a
        # huge finite shift so that exp(-inf - shift) = 0 and the output stays -inf.
        shift = np.maximum(np.maximum.reduceat(terms, self.starts, axis=1), -1e300)
        terms -= shift[:, self.segment]
        np.exp(terms, out=terms)
        with np.errstate(divide='ignore'):
            out = np.log(np.add.reduceat(terms, self.starts, axis=1))
        out += shift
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


def two_slice_counts(la, lq, log_p, shape, fwd, m, starts):
    """
    Per-sequence sum_t P(s^(m)_{t-1} = i, s^(m)_t = j | Y): a list of (N_m, N_m) arrays.

    la: (F, K) log alpha_{t-1} and lq: (F, K) log b_t + log beta_t of F frame pairs of
    several sequences, one after the other (sequence k's pairs start at starts[k]); log_p:
    (F,) log P(Y) of each pair's sequence. xi^m_t(i, j) = exp(p_{t-1}(i, rest) + log A_m[i, j]
    + q_t(j, rest) - log P(Y)) summed over rest and t, with p = log alpha propagated through
    every chain but m; each term is a probability, so it is exponentiated directly.
    """
    F = la.shape[0]
    n = shape[m]
    trans = fwd[m]
    per_frame = np.zeros((F, len(trans.src)))
    if F:
        p = la.reshape((F,) + shape)
        for other, t in enumerate(fwd):
            if other != m:
                p = contract_axis(p, t, other)
        p = np.moveaxis(p, 1 + m, 1).reshape(F, n, -1)
        q = np.moveaxis(lq.reshape((F,) + shape), 1 + m, 1).reshape(F, n, -1)
        q = q - log_p[:, None, None]
        step = max(1, BLOCK // max(1, len(trans.src) * p.shape[2]))
        for a in range(0, F, step):
            terms = p[a:a + step, trans.src]
            terms += q[a:a + step, trans.dst]
            terms += trans.log_w[None, :, None]
            per_frame[a:a + step] = np.exp(terms, out=terms).sum(axis=2)
    out = []
    bounds = list(starts) + [F]
    for a, b in zip(bounds[:-1], bounds[1:]):
        counts = np.zeros((n, n))
        counts[trans.src, trans.dst] = per_frame[a:b].sum(axis=0)
        out.append(counts)
    return out


def posterior_arrays_batch(log_bs, startprobs, transmats):
    """Exact gamma (T_i, K), per-chain two-slice counts and log P(Y) of each sequence."""
    sizes = [len(p) for p in startprobs]
    shape = tuple(sizes)
    fwd, _ = log_transitions(transmats)
    la, lbeta, log_p, log_b = forward_batch(log_bs, startprobs, transmats)
    lengths = np.array([len(x) for x in log_bs])
    gammas = [np.exp(la[:n, i] + lbeta[:n, i] - log_p[i]) for i, n in enumerate(lengths)]
    prev = np.concatenate([la[:n - 1, i] for i, n in enumerate(lengths)])
    nxt = np.concatenate([log_b[1:n, i] + lbeta[1:n, i] for i, n in enumerate(lengths)])
    pair_log_p = np.repeat(log_p, lengths - 1)
    starts = np.concatenate([[0], np.cumsum(lengths - 1)[:-1]])
    counts = [two_slice_counts(prev, nxt, pair_log_p, shape, fwd, m, starts)
              for m in range(len(sizes))]
    return [(g, [c[i] for c in counts], float(log_p[i])) for i, g in enumerate(gammas)]


def posterior_arrays(log_b, startprobs, transmats):
    """Exact gamma (T, K), per-chain two-slice counts and log P(Y) of one sequence."""
    return posterior_arrays_batch([log_b], startprobs, transmats)[0]
