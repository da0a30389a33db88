"""
Exact inference on M independent Markov chains whose joint state emits each frame.

Numerics: scaled probabilities, certified exact by a bound on what they lose; log space
(logspace.py) for the sequences the bound does not certify.

The scaled forward pass stores alpha_t = a_t / c_t, a_t = pred_t * b_t, c_t = sum a_t, with
b_t = exp(log b_t - peak_t), peak_t the maximum of log b_t over the joint states reachable
at t in exact arithmetic (from pi's support through A's non-zeros, see Reachability), so
b_t <= 1 on every reachable state. Entries with a_t(s) < FLOOR = M K tiny / eps (tiny: the
smallest normal float, eps: the machine epsilon) are set to zero ("dropped"). Every term
the recursions lose to underflow is below tiny and at most M K of them reach one entry, so
every kept entry is exact to O(eps) relative and the computed pass is exactly the sum over
the paths that avoid dropped entries. Let e_t >= 0 be the missing forward mass, relative to
the computed normalisers. Then e_t = delta_t + b_t * (A' e_{t-1}) / c_t, where delta_t is
the mass dropped at t, bounded entry-wise by (pred_t(s) + M K tiny) * exp(log b_t(s) -
peak_t) / c_t; A' preserves mass and b_t <= 1 on reachable states (the only ones e_t can
occupy), so

    E_t = delta_t + E_{t-1} / c_t >= sum_s e_t(s)        (computed in log space),

and log P(Y) lies in [L, L + log(1 + E_T)] for the scaled value L, while the posteriors of
every frame are off by at most E_T / (1 + E_T) in total variation. (A frame whose kept mass
would fall below FLOOR is rescaled by a lower shift, the best state still held; reachable
states above it are capped at b = 1 and counted in delta_t, and c_t in E's recursion becomes
c_t / max b_t over the reachable states: see scaled_update.)

Invariant (CERTIFIED): a sequence's scaled results are used only if E_T <= eps, i.e. the
dropped mass is below one rounding error of the result; otherwise the whole sequence is
recomputed in log space, which is exact for any dynamic range. No threshold is tuned: FLOOR
and eps come from the float format. E never decreases (c_t <= 1), so a pass can give up at
the first frame where E_t > eps. Because every kept entry has pred_t >= FLOOR, the smoothing
ratio gamma_t / pred_t <= 1 / FLOOR cannot overflow (gamma_{t-1} = alpha_{t-1} A (gamma_t /
pred_t)). A frame far from every reachable state (a wrong-class motion) rescales through
peak_t instead of underflowing. The joint state lives in an (N_1, ..., N_M) tensor; one
transition step contracts each chain's axis with its own A_m in turn, O(K sum_m N_m) for
K = prod_m N_m, never building the joint transition matrix (Ghahramani & Jordan 1997,
sec. 3.1).
"""

import math

from fhmm_ros.core import logspace
import numpy as np

TINY = np.finfo(float).tiny
EPS = np.finfo(float).eps
LOG_EPS = float(np.log(EPS))


def floor(sizes):
    """FLOOR below which a scaled entry is dropped (module docstring): M K tiny / eps."""
    return len(sizes) * float(np.prod(sizes)) * TINY / EPS


def _precise_delta(pred, log_b, shift, drop, lost, log_c):
    """Return log sum over `drop` of (pred + lost) exp(log b - shift) / c, per row."""
    with np.errstate(divide='ignore', invalid='ignore'):
        bound = np.where(drop, np.log(pred + lost) + log_b - shift[..., None], -np.inf)
        top = bound.max(axis=-1)
        ref = np.maximum(top, -1e300)
        log_delta = ref + np.log(np.exp(bound - ref[..., None]).sum(axis=-1)) - log_c
    return np.where(top > -np.inf, log_delta, -np.inf)


def scaled_update(pred, log_b, peak, reachable, lowest, lost, precise=True, flush=True):
    """
    One certified scaled filtering step on (..., K) predictions, vectorised over the rest.

    Return (alpha, log c, shift, log r, log delta): the normalised kept values, the log
    normaliser, the emission shift used (log P grows by log c + shift), log(c_t / max b_t over
    the reachable states) (E_{t-1} is divided by it) and the log of the bound on the mass
    dropped now, relative to c (module docstring). lost: M K tiny. precise=False bounds each
    row with a drop by K (FLOOR + tiny + lost) (cheaper, looser) instead of summing
    (pred + lost) exp(log b - shift) over its dropped entries in log space. reachable=None:
    every state is reachable. flush=False keeps the dropped entries' partial values (a
    filter that is never smoothed needs no zeros; the bound counts their whole value as
    missing all the same). A row whose kept mass would fall below FLOOR is rescaled by the
    best state it still holds (pred >= FLOOR, or any normal pred when flush=False) instead:
    the reachable states that then exceed b = 1 are capped and their deficit enters delta.
    """
    # peak may be (..., 1): one shift for every filter of a row, one exp per model.
    # Unreachable states may exceed the peak: capped at exp(0) (their pred is exactly 0).
    b = np.exp(np.minimum(log_b - np.asarray(peak)[..., None], 0.0))
    a = pred * b
    low = a < lowest
    drop = low if reachable is None else low & reachable
    if not precise:
        # K entries at most, each below FLOOR + tiny + lost: a bound for any row with a drop.
        held = a.shape[-1] * (lowest * (1.0 + 4.0 * EPS) + TINY + 1.01 * lost)
    if flush:
        np.putmask(a, low, 0.0)
    c = a.sum(axis=-1)
    if c.min() >= lowest:        # the common case: no rescaling, shift = peak
        log_c = np.log(c)
        alpha = a * (1.0 / c)[..., None]
        shift = np.broadcast_to(peak, c.shape)
        if not drop.any():
            return alpha, log_c, shift, log_c, np.full(c.shape, -np.inf)
        if precise:
            log_delta = _precise_delta(pred, np.broadcast_to(log_b, pred.shape), shift, drop,
                                       lost, log_c)
        else:
            log_delta = np.where(drop.any(axis=-1), math.log(held) - log_c, -np.inf)
        return alpha, log_c, shift, log_c, log_delta
    dead = ~(c >= lowest)       # everything dropped (or NaN): rescale these rows
    log_b = np.broadcast_to(log_b, pred.shape)
    reachable = True if reachable is None else reachable
    shift = np.array(np.broadcast_to(peak, c.shape), dtype=float)
    # Rescale by the best state still held with full precision: pred >= FLOOR when dropped
    # entries are zeroed (smoothing needs kept pred >= FLOOR), any normal pred otherwise.
    support = lowest if flush else TINY
    shift[dead] = np.where(pred[dead] >= support, log_b[dead], -np.inf).max(axis=-1)
    redo = pred[dead] * np.exp(np.minimum(log_b[dead] - shift[dead][:, None], 0.0))
    low[dead] = redo < lowest
    if flush:
        redo[low[dead]] = 0.0
    a[dead] = redo
    c[dead] = redo.sum(axis=-1)
    drop = drop | ((low | (log_b > shift[..., None])) & reachable & dead[..., None])
    with np.errstate(divide='ignore', invalid='ignore'):
        log_c = np.log(c)
        alpha = a / np.where(c > 0.0, c, 1.0)[..., None]
        log_r = log_c - (peak - shift)
        if precise:
            log_delta = _precise_delta(pred, log_b, shift, drop, lost, log_c)
        else:
            log_delta = np.where(drop.any(axis=-1), math.log(held) - log_c, -np.inf)
            log_delta[dead] = _precise_delta(pred[dead], log_b[dead], shift[dead], drop[dead],
                                             lost, log_c[dead])
    return alpha, log_c, shift, log_r, log_delta


def grow_bound(log_E, log_r, log_delta):
    """Return log E_t = log(delta_t + E_{t-1} / r_t), r_t = c_t / max b_t (module docstring)."""
    return np.logaddexp(log_delta, log_E - log_r)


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


def reachable_peak(log_b, reachable):
    """Return peak_t = max of (..., K) log-densities over the reachable states (..., K bool)."""
    return np.max(np.where(reachable, log_b, -np.inf), axis=-1)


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

    def period(self):
        """Return (first frame of the cycle, its period), generating sets until one repeats."""
        while self.cycle is None:
            self._grow(len(self.sets) + 1)
        return self.cycle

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

    def cycles(self):
        """Return each chain's (first frame of its cycle of reachable sets, period)."""
        return [c.period() for c in self._chains]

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


def reachable_table(models_chains):
    """
    Reachable joint states of several models at every frame, as one periodic table.

    models_chains: list of (startprobs, transmats). Returns (start, period, masks) with masks
    (n_models, start + period, K) bool; frame t reads row t if t < start + period, else row
    start + (t - start) % period (see table_rows).
    """
    reaches = [Reachability(sp, tm) for sp, tm in models_chains]
    cycles = [cycle for r in reaches for cycle in r.cycles()]
    start = max(first for first, _ in cycles)
    period = int(np.lcm.reduce([p for _, p in cycles]))
    return start, period, np.stack([r.masks(0, start + period) for r in reaches])


def table_rows(frames, start, period):
    """Row of reachable_table's masks that holds each frame number in `frames`."""
    frames = np.asarray(frames)
    return np.where(frames < start, frames, start + (frames - start) % period)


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
    own end (shorter sequences are padded). Sequences the bound does not certify (module
    docstring) are recomputed together in log space. Returns a list of Posteriors.
    """
    sizes = [len(p) for p in startprobs]
    lengths = np.array([len(x) for x in log_bs])
    S, T, K = len(log_bs), int(lengths.max()), int(np.prod(sizes))
    log_b = np.zeros((T, S, K))
    for i, x in enumerate(log_bs):
        log_b[:len(x), i] = x
    reach = Reachability(startprobs, transmats)
    masks = reach.masks(0, T)
    peak = reachable_peak(log_b, masks[:, None, :])
    lowest, lost = floor(sizes), len(sizes) * K * TINY
    alpha = np.empty_like(log_b)
    preds = np.empty_like(log_b)
    log_c = np.zeros((T, S))
    log_E = np.full(S, -np.inf)
    certified = np.ones(S, dtype=bool)
    pred = np.tile(joint_startprob(startprobs), (S, 1))
    with np.errstate(divide='ignore', invalid='ignore', over='ignore'):
        for t in range(T):
            if t:
                pred = step(alpha[t - 1], transmats, sizes)
            preds[t] = pred
            alpha[t], lc, shift, log_r, log_delta = scaled_update(pred, log_b[t], peak[t],
                                                                  masks[t], lowest, lost)
            live = t < lengths
            log_c[t] = np.where(live, lc + shift, 0.0)
            log_E = np.where(live, grow_bound(log_E, log_r, log_delta), log_E)
            certified &= ~(log_E > LOG_EPS)
            if not certified.any():
                break      # every sequence goes to log space: the scaled pass is not needed
        gamma = np.empty_like(alpha)
        ratio = np.zeros_like(alpha)
        ends = {int(n) - 1: np.flatnonzero(lengths == n) for n in np.unique(lengths)}
        gamma[-1] = alpha[-1]
        for t in range(T - 1 if certified.any() else 0, 0, -1):
            # pred_t >= FLOOR wherever gamma_t > 0 (module docstring): the ratio is finite.
            seen = gamma[t] > 0.0
            ratio[t] = np.where(seen, gamma[t] / np.where(seen, preds[t], 1.0), 0.0)
            g = alpha[t - 1] * step_back(ratio[t], transmats, sizes)
            gamma[t - 1] = g / g.sum(axis=1, keepdims=True)
            if t - 1 in ends:
                gamma[t - 1, ends[t - 1]] = alpha[t - 1, ends[t - 1]]
    out = [None] * S
    redo = np.flatnonzero(~certified)
    if redo.size:
        arrays = logspace.posterior_arrays_batch([log_bs[i] for i in redo], startprobs,
                                                 transmats)
        for i, arr in zip(redo, arrays):
            out[i] = Posteriors.from_log_space(arr, transmats, sizes)
    for i in np.flatnonzero(certified):
        n = lengths[i]
        log_p = np.sum(log_c[:n, i])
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
    Return log P(Y) by the certified scaled forward pass in O(K) memory, over chunks of log_b.

    exact_chunks: a callable returning the chunks again, used to recompute log P(Y) in log
    space as soon as the bound on the dropped mass exceeds eps (module docstring). Without
    it the chunks must be re-iterable (e.g. a list).
    """
    sizes = [len(p) for p in startprobs]
    K = int(np.prod(sizes))
    reach = Reachability(startprobs, transmats)
    lowest, lost = floor(sizes), len(sizes) * K * TINY
    alpha = None
    log_E = -np.inf
    total = 0.0
    offset = 0
    with np.errstate(divide='ignore', invalid='ignore'):
        for log_b in log_b_chunks:
            n = log_b.shape[0]
            masks = reach.masks(offset, offset + n)
            peak = reachable_peak(log_b, masks)
            for t in range(n):
                pred = (joint_startprob(startprobs)[None] if alpha is None
                        else step(alpha, transmats, sizes))
                alpha, log_c, shift, log_r, log_delta = scaled_update(
                    pred, log_b[t:t + 1], peak[t:t + 1], masks[t], lowest, lost)
                log_E = grow_bound(log_E, log_r[0], log_delta[0])
                if not log_E <= LOG_EPS:
                    chunks = log_b_chunks if exact_chunks is None else exact_chunks()
                    return logspace.log_likelihood(chunks, startprobs, transmats)
                total += log_c[0] + shift[0]
            offset += n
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
