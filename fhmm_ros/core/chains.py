"""
Exact inference on M independent Markov chains whose joint state emits each frame.

Numerics: scaled probabilities where they are exact, log space (logspace.py) where they are
not, decided by one invariant checked at every frame.

Invariant (KEPT): at every frame t, every joint state s that is reachable in exact arithmetic
(from pi's support through A's non-zeros, see Reachability) has an unnormalised filtered
value a_t(s) = pred_t(s) * b_t(s) >= FLOOR = M K tiny / eps (tiny: the smallest normal
float, eps: the machine epsilon). Every term the recursions can lose to underflow is below
tiny, at most M K of them reach one entry, so under KEPT each kept entry, and hence log P(Y),
the posteriors (gamma_{t-1} = alpha_{t-1} A (gamma_t / pred_t), with pred_t >= FLOOR so the
ratio cannot overflow) and the two-slice counts, has relative error O(eps) per frame. Floats
never create a positive value from a zero product, so a_t > 0 only on reachable states, and
KEPT holds iff the count of entries >= FLOOR equals the count of reachable states: a check
that catches every dropped reachable state, whatever it would have done later. A sequence
that breaks KEPT at any frame is recomputed entirely in log space, which is exact for any
dynamic range. Emissions enter as exp(log b_t - max over reachable states of log b_t), so
the best reachable state has b = 1 and a frame far from every reachable state (a
wrong-class motion) does not by itself break KEPT. The joint state lives in an
(N_1, ..., N_M) tensor; one transition step contracts each chain's axis with its own A_m in
turn, O(K sum_m N_m) for K = prod_m N_m, never building the joint transition matrix
(Ghahramani & Jordan 1997, sec. 3.1).
"""

from fhmm_ros.core import logspace
import numpy as np

TINY = np.finfo(float).tiny
EPS = np.finfo(float).eps


def floor(sizes):
    """FLOOR of the invariant KEPT for chains of these sizes: M K tiny / eps."""
    return len(sizes) * float(np.prod(sizes)) * TINY / EPS


def step(a, transmats, sizes):
    """
    One prediction step on flat joint vectors a (S, K): sum_{s'} prod_m A_m[s'_m, s_m] a(s').

    S sequences are stepped together. Contracting the first chain axis and appending the new
    one cycles the chain axes back into their original order after M contractions, with one
    (batched) matrix product per chain.
    """
    if len(sizes) == 1:
        return a @ transmats[0]
    S = a.shape[0]
    for n, A in zip(sizes, transmats):
        a = a.reshape(S, n, -1).transpose(0, 2, 1) @ A
    return a.reshape(S, -1)


def step_back(x, transmats, sizes):
    """One backward step on flat joint vectors x (S, K): sum_s prod_m A_m[s'_m, s_m] x(s)."""
    if len(sizes) == 1:
        return x @ transmats[0].T
    S = x.shape[0]
    for n, A in zip(sizes, transmats):
        x = x.reshape(S, n, -1).transpose(0, 2, 1) @ A.T
    return x.reshape(S, -1)


def propagate_except(x, transmats, skip):
    """Propagate (T, N_1..N_M) through every chain but chain `skip`, keeping axis order."""
    for m, A in enumerate(transmats):
        if m != skip:
            x = np.moveaxis(np.tensordot(x, A, axes=([1 + m], [0])), -1, 1 + m)
    return x


def joint_startprob(startprobs):
    """pi(s) = prod_m pi_m[s_m] as a flat (K,) vector in C order."""
    p = np.ones(1)
    for pi in startprobs:
        p = np.multiply.outer(p, pi).reshape(-1)
    return p


def scaled_emissions(log_b, reachable):
    """
    Split (..., K) log-densities into exp(log_b - peak) and peak, peak = max over reachable.

    reachable: (..., K) bool broadcastable to log_b. Unreachable states (whose filtered value
    is exactly zero) are capped at exp(0) so that no product overflows.
    """
    peak = np.max(np.where(reachable, log_b, -np.inf), axis=-1)
    return np.exp(np.minimum(log_b - peak[..., None], 0.0)), peak


class _ChainReach:
    """Reachable sets R_t of one chain: R_0 = supp(pi), R_{t+1} = successors of R_t."""

    def __init__(self, pi, A):
        self.allowed = np.asarray(A) > 0
        self.sets = [np.asarray(pi) > 0]
        self.seen = {self.sets[0].tobytes(): 0}
        self.cycle = None      # (first index of the cycle, period) once a set repeats

    def _grow(self, n_frames):
        """Extend the sets until n_frames are known or the sequence of sets repeats."""
        while self.cycle is None and len(self.sets) < n_frames:
            nxt = self.allowed[self.sets[-1]].any(axis=0)
            key = nxt.tobytes()
            if key in self.seen:   # finitely many sets: the sequence is eventually periodic
                first = self.seen[key]
                self.cycle = (first, len(self.sets) - first)
            else:
                self.seen[key] = len(self.sets)
                self.sets.append(nxt)

    def index(self, frames):
        """Index into self.sets of each frame number in the int array `frames`."""
        self._grow(int(frames.max()) + 1 if frames.size else 0)
        if self.cycle is None:
            return frames
        first, period = self.cycle
        return np.where(frames < first, frames, first + (frames - first) % period)


class Reachability:
    """
    Joint states reachable in exact arithmetic at each frame (outer product of chain sets).

    Terminates on any chain: a chain's sets are generated until one repeats (cycles,
    periodic and ergodic chains included), then indexed periodically.
    """

    def __init__(self, startprobs, transmats):
        self._chains = [_ChainReach(pi, A) for pi, A in zip(startprobs, transmats)]

    def masks(self, start, stop):
        """Return (stop - start, K) bool: reachable joint states at frames start..stop-1."""
        frames = np.arange(start, stop)
        mask = np.ones((len(frames), 1), dtype=bool)
        for c in self._chains:
            idx = c.index(frames)
            rows = np.array(c.sets)[idx]
            mask = (mask[:, :, None] & rows[:, None, :]).reshape(len(frames), -1)
        return mask

    def counts(self, start, stop):
        """Return (stop - start,) int: number of reachable joint states at each frame."""
        frames = np.arange(start, stop)
        out = np.ones(len(frames), dtype=np.int64)
        for c in self._chains:
            idx = c.index(frames)
            out *= np.array([s.sum() for s in c.sets])[idx]
        return out


def reachability(startprobs, transmats, n_frames=None):
    """Return a callable t -> (K,) bool of the joint states reachable at frame t."""
    reach = Reachability(startprobs, transmats)
    return lambda t: reach.masks(t, t + 1)[0]


class Posteriors:
    """Exact posteriors of one sequence: joint gamma and the per-chain sufficient statistics."""

    def __init__(self, gamma, log_likelihood, transmats, shape, alpha=None, ratio=None,
                 counts=None):
        full = (-1,) + tuple(shape)
        self.shape = tuple(shape)
        self.log_likelihood = float(log_likelihood)
        self.gamma = np.ascontiguousarray(gamma).reshape(full)  # P(S_t = s | Y)
        self._transmats = transmats
        self._alpha = None if alpha is None else np.ascontiguousarray(alpha).reshape(full)
        self._ratio = None if ratio is None else np.ascontiguousarray(ratio).reshape(full)
        self._counts = counts  # two-slice counts computed in log space, when used

    @classmethod
    def from_log_space(cls, arrays, transmats, sizes):
        """Posteriors from logspace.posterior_arrays' (gamma, counts, log P(Y))."""
        gamma, counts, log_p = arrays
        return cls(gamma, log_p, transmats, sizes, counts=counts)

    def chain_marginals(self, m):
        """<S_t^(m)>: (T, N_m) posterior of chain m alone."""
        axes = tuple(a for a in range(1, self.gamma.ndim) if a != 1 + m)
        return self.gamma.sum(axis=axes) if axes else self.gamma

    def cross_moment(self, m, n):
        """sum_t <S_t^(m) S_t^(n)'>: (N_m, N_n), exact through the joint posterior."""
        if m == n:
            return np.diag(self.chain_marginals(m).sum(axis=0))
        axes = tuple(a for a in range(1, self.gamma.ndim) if a not in (1 + m, 1 + n))
        pair = self.gamma.sum(axis=axes).sum(axis=0)
        return pair if m < n else pair.T

    def two_slice_counts(self, m):
        """
        sum_t P(s^(m)_{t-1} = i, s^(m)_t = j | Y): (N_m, N_m), through the joint transition.

        xi^m(i, j) = A_m[i, j] sum_t sum_{s_-m} [prod_{l != m} A_l alpha_{t-1}](i, s_-m) *
        r_t(j, s_-m), with r_t = gamma_t / pred_t (= b_t beta_t / c_t), vectorised over t.
        """
        if self._counts is not None:
            return self._counts[m]
        shape = self.shape
        if self.gamma.shape[0] < 2:
            return np.zeros((shape[m], shape[m]))
        pred = propagate_except(self._alpha[:-1], self._transmats, m)
        pred = np.moveaxis(pred, 1 + m, -1).reshape(-1, shape[m])
        r = np.moveaxis(self._ratio[1:], 1 + m, -1).reshape(-1, shape[m])
        return self._transmats[m] * (pred.T @ r)


def forward_backward(log_bs, startprobs, transmats):
    """
    Exact posteriors of several sequences, stepped together through time.

    log_bs: list of (T_i, K) log-densities. Forward: alpha_t = b_t * pred_t / c_t with
    pred_t = A' alpha_{t-1}; log P(Y) = sum_t log c_t + peak_t. Smoothing: r_t = gamma_t /
    pred_t, gamma_{t-1} = alpha_{t-1} * A r_t, starting from gamma = alpha at each sequence's
    own end (shorter sequences are padded). Sequences that break the invariant KEPT (module
    docstring) at any frame are recomputed together in log space. Returns a list of Posteriors.
    """
    sizes = [len(p) for p in startprobs]
    lengths = np.array([len(x) for x in log_bs])
    S, T, K = len(log_bs), int(lengths.max()), int(np.prod(sizes))
    log_b = np.zeros((T, S, K))
    for i, x in enumerate(log_bs):
        log_b[:len(x), i] = x
    reach = Reachability(startprobs, transmats)
    b, peak = scaled_emissions(log_b, reach.masks(0, T)[:, None, :])
    n_reach = reach.counts(0, T)
    lowest = floor(sizes)
    alpha = np.empty_like(b)
    preds = np.empty_like(b)
    c = np.empty((T, S))
    kept = np.ones(S, dtype=bool)
    pred = np.tile(joint_startprob(startprobs), (S, 1))
    with np.errstate(divide='ignore', invalid='ignore', over='ignore'):
        for t in range(T):
            if t:
                pred = step(alpha[t - 1], transmats, sizes)
            preds[t] = pred
            a = pred * b[t]
            kept &= (np.count_nonzero(a >= lowest, axis=1) == n_reach[t]) | (t >= lengths)
            ct = a.sum(axis=1)
            c[t] = ct
            alpha[t] = a / np.where(ct > 0.0, ct, 1.0)[:, None]
        gamma = np.empty_like(b)
        ratio = np.zeros_like(b)
        ends = {int(n) - 1: np.flatnonzero(lengths == n) for n in np.unique(lengths)}
        gamma[-1] = alpha[-1]
        for t in range(T - 1, 0, -1):
            # Under KEPT pred_t >= FLOOR wherever gamma_t > 0: the ratio is bounded by 1 / FLOOR.
            seen = gamma[t] > 0.0
            ratio[t] = np.where(seen, gamma[t] / np.where(seen, preds[t], 1.0), 0.0)
            g = alpha[t - 1] * step_back(ratio[t], transmats, sizes)
            gamma[t - 1] = g / g.sum(axis=1, keepdims=True)
            if t - 1 in ends:
                gamma[t - 1, ends[t - 1]] = alpha[t - 1, ends[t - 1]]
    out = [None] * S
    redo = np.flatnonzero(~kept)
    if redo.size:
        arrays = logspace.posterior_arrays_batch([log_bs[i] for i in redo], startprobs,
                                                 transmats)
        for i, arr in zip(redo, arrays):
            out[i] = Posteriors.from_log_space(arr, transmats, sizes)
    for i in np.flatnonzero(kept):
        n = lengths[i]
        log_p = np.sum(np.log(c[:n, i])) + np.sum(peak[:n, i])
        out[i] = Posteriors(gamma[:n, i], log_p, transmats, sizes, alpha=alpha[:n, i],
                            ratio=ratio[:n, i])
    return out


def length_groups(lengths, spread=1.25):
    """Group sequence indices by similar length so batching pads at most ~25% extra frames."""
    order = np.argsort(lengths, kind='stable')
    groups, current = [], []
    for i in order:
        if current and lengths[i] > spread * lengths[current[0]]:
            groups.append(current)
            current = []
        current.append(int(i))
    return groups + [current]


def batched_posteriors(log_bs, startprobs, transmats):
    """Exact posteriors of many sequences (in input order), batched by similar length."""
    out = [None] * len(log_bs)
    for group in length_groups([len(x) for x in log_bs]):
        for i, post in zip(group, forward_backward([log_bs[i] for i in group], startprobs,
                                                   transmats)):
            out[i] = post
    return out


def posteriors(log_b, startprobs, transmats):
    """Exact posteriors of one sequence from its (T, K) log-densities."""
    return forward_backward([log_b], startprobs, transmats)[0]


def log_likelihood(log_b_chunks, startprobs, transmats, exact_chunks=None):
    """
    Return log P(Y) by the scaled forward pass in O(K) memory, over chunks of log_b.

    exact_chunks: a callable returning the chunks again, used to recompute log P(Y) in log
    space as soon as a frame breaks the invariant KEPT (module docstring). Without it the
    log-space pass runs on the chunks directly (they must then be re-iterable).
    """
    sizes = [len(p) for p in startprobs]
    reach = Reachability(startprobs, transmats)
    lowest = floor(sizes)
    a = None
    total = 0.0
    offset = 0
    for log_b in log_b_chunks:
        n = log_b.shape[0]
        b, peak = scaled_emissions(log_b, reach.masks(offset, offset + n))
        n_reach = reach.counts(offset, offset + n)
        norms = np.empty(n)
        for t in range(n):
            pred = joint_startprob(startprobs)[None] if a is None else step(a, transmats, sizes)
            a = pred * b[t]
            if np.count_nonzero(a >= lowest) != n_reach[t]:
                chunks = log_b_chunks if exact_chunks is None else exact_chunks()
                return logspace.log_likelihood(chunks, startprobs, transmats)
            norms[t] = a.sum()
            a = a / norms[t]
        offset += n
        total += float(np.sum(np.log(norms)) + np.sum(peak))
    return float(total)


def viterbi(log_b, startprobs, transmats):
    """
    Most likely joint state path (max-product, chain by chain); returns (log P*, (T, M) path).

    The max over the previous joint state s' factorises like the sum: maximise over s'_1 with
    A_1, then s'_2 with A_2, and so on, keeping one back-pointer table per chain.
    """
    shape = tuple(len(p) for p in startprobs)
    M = len(shape)
    T = log_b.shape[0]
    with np.errstate(divide='ignore'):
        log_A = [np.log(A) for A in transmats]
        delta = (np.log(joint_startprob(startprobs)) + log_b[0]).reshape(shape)
    pointers = np.empty((T, M) + shape, dtype=np.int16 if max(shape) < 2 ** 15 else np.intp)
    for t in range(1, T):
        x = delta
        for m, la in enumerate(log_A):
            # x axes: (s_1..s_{m}, s'_{m+1}..s'_M) with s'_m at position m -> maximise it.
            moved = np.moveaxis(x, m, -1)[..., :, None] + la  # (..., s'_m, s_m)
            pointers[t, m] = np.moveaxis(moved.argmax(axis=-2), -1, m)
            x = np.moveaxis(moved.max(axis=-2), -1, m)
        delta = x + log_b[t].reshape(shape)
    best = float(delta.max())
    state = list(np.unravel_index(int(delta.argmax()), shape))
    path = np.empty((T, M), dtype=int)
    path[-1] = state
    for t in range(T - 1, 0, -1):
        for m in range(M - 1, -1, -1):
            state[m] = int(pointers[t, m][tuple(state)])
        path[t - 1] = state
    return best, path
