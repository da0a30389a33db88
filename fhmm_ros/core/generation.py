"""
Motion generation from a trained model: greedy (paper Fig. 6), timed, sampled, or replayed.

Greedy generation, per chain m: start in argmax_i pi_m(i); stay d_i = round(1 / (1 - a_ii))
frames (half rounds up, at least 1); move to argmax_{j != i} a_ij; stop at the chain's
terminal state. The output frame is sum_m means_[m, s_t^(m)] (a GaussianHMM is one chain).

Terminal state: a state that cannot be left (a_ij = 0 for every j != i, e.g. the absorbing
last state of a left-to-right chain). Its expected stay 1 / (1 - a_ii) is infinite, so it
emits exactly one frame and the chain stops. Chains of an FHMM stop at different times; one
that has stopped keeps its terminal state (it is absorbing) until the longest chain ends.
A chain with no terminal state (ergodic) stops when greedy would re-enter a state it has
already visited, i.e. after one pass of its deterministic cycle. Without n_frames the output
is capped at max_frames (a near-absorbing a_ii = 1 - 1e-9 asks for 1e9 frames); with n_frames
it has exactly n_frames frames: cut short, or held in the final states.

Timed generation (expected_generate, fixed_length_viterbi) runs the joint chain, whose
transition matrix is kron(A_1, ..., A_M) in the C order of state_means(), for exactly T frames
(the class's typical duration) with no observations, from the start distribution to a
weighting of the end states (end_weights: the joint states where the training takes end, or
the last states, or none). Both chains must arrive by frame T, so they stay in step.
expected_generate: forward-backward without observations, gamma_t(s) proportional to
(pi' A^(t-1))(s) * (A^(T-t) e)(s), and the output E[y_t] = sum_s gamma_t(s) mu(s).
fixed_length_viterbi: the most likely joint path of T frames ending with weight e(s_T).
median_path: per chain and frame, the median state of that chain's marginal of gamma_t
(states are ordered on a left-to-right chain, and conditioned on the end its marginal moves
forward, so the medians form a path): each state is entered when the chain has entered it
with probability one half. It keeps the full means of single states (the expected output
averages poses of different phases, which flattens a kick into a sway) and the timing of
the conditioned chains; shaping smooths its steps.
polyline_generate: the poses of median_path's runs (one knot per run of frames in the same
joint state, at the run's centre frame) joined by straight segments. Progress along the
polyline (arc length in the output space) is a mix: 1 - minjerk of it keeps the knots' times
(piecewise linear in time), minjerk of it follows a minimum-jerk law over the T frames (at rest
at both ends). The path goes through every pose the median path holds, in the same order, but
moves between them instead of jumping, so shaping has less to bend.
barycenter_generate: the DTW barycenter (core.barycenter) of n motions drawn from the model
under the same conditioning (each the means along a joint path of T frames sampled from the
posterior given the end: forward from pi with transitions a_ij beta_{t+1}(j) / beta_t(i)),
started from polyline_generate. DTW RMS is how generated motion is judged against people; the
barycenter is the motion closest to the model's own motions in that sense, and it averages
poses only after aligning them in time, so it keeps more of the amplitude than the expected
output (docs/results.md). The draws use a fixed seed: the same model gives the same motion.
Probabilities are scaled at every step (forward-backward) or kept as logs (Viterbi).
"""
from fhmm_ros.core.barycenter import dtw_barycenter
from fhmm_ros.core.base import check_random_state
import numpy as np

ABSORBING_ATOL = 1e-12  # a_ii above 1 - this counts as absorbing (no way out)
MAX_FRAMES = 10000  # cap of an unbounded greedy run (5.5 min at 30 Hz)
POLYLINE_MINJERK = 0.25   # share of polyline progress on a minimum-jerk law (docs/results.md)
BARYCENTER_SAMPLES = 20   # conditioned motions averaged by barycenter_generate (docs/results.md)
BARYCENTER_ITERATIONS = 3   # DBA iterations from the polyline start


def chain_parameters(model):
    """Return validated per-chain (startprobs, transmats, means) lists of an HMM or FHMM."""
    startprobs, transmats = model.chain_parameters()
    return startprobs, transmats, model.chain_means()


def stay_duration(a_ii):
    """Frames spent in a state with self-transition a_ii: round(1 / (1 - a_ii)), half up."""
    if a_ii >= 1.0 - ABSORBING_ATOL:
        return None  # absorbing: infinite expected stay
    return max(1, int(np.floor(1.0 / (1.0 - a_ii) + 0.5)))


def is_terminal(A, i):
    """Tell whether state i of transition matrix A cannot be left."""
    others = np.delete(A[i], i)
    return others.size == 0 or float(others.max()) <= ABSORBING_ATOL


def greedy_chain_path(startprob, transmat, n_frames=None, max_frames=MAX_FRAMES):
    """
    Greedy state path of one chain (paper Fig. 6) as a 1-D int array.

    Without n_frames the path ends at the terminal state (one frame there), when the greedy
    successor was visited before, or at max_frames (a state with a_ii within 1e-6 of 1 would
    otherwise stay for a million frames); with n_frames it has at most n_frames frames.
    """
    A = np.asarray(transmat, dtype=float)
    s = int(np.argmax(startprob))
    limit = int(max_frames) if n_frames is None else int(n_frames)
    runs, total, visited = [], 0, set()
    while total < limit:
        visited.add(s)
        if is_terminal(A, s):
            runs.append((s, 1))
            break
        d = stay_duration(A[s, s])
        d = limit - total if d is None else int(min(d, limit - total))
        runs.append((s, d))
        total += d
        others = A[s].copy()
        others[s] = -np.inf
        s = int(np.argmax(others))
        if n_frames is None and s in visited:
            break
    states, durations = zip(*runs)
    return np.repeat(np.asarray(states, dtype=int), durations)


def greedy_states(model, n_frames=None, max_frames=MAX_FRAMES):
    """
    Greedy joint state path (T, M) of a FactorialHMM or GaussianHMM (M = 1).

    T is n_frames when given, else the length of the longest chain's greedy path (at most
    max_frames); chains that end earlier hold their last state.
    """
    if n_frames is not None and int(n_frames) < 1:
        raise ValueError(f'n_frames must be >= 1 or None, got {n_frames}')
    if int(max_frames) < 1:
        raise ValueError(f'max_frames must be >= 1, got {max_frames}')
    startprobs, transmats, _ = chain_parameters(model)
    paths = [greedy_chain_path(pi, A, n_frames, max_frames)
             for pi, A in zip(startprobs, transmats)]
    T = int(n_frames) if n_frames is not None else max(len(p) for p in paths)
    states = np.empty((T, len(paths)), dtype=int)
    for m, p in enumerate(paths):
        states[:len(p), m] = p
        states[len(p):, m] = p[-1]
    return states


def emit_means(model, states):
    """Noise-free output sum_m means_[m, states[t, m]] for a (T, M) or (T,) state path."""
    _, _, means = chain_parameters(model)
    states = np.asarray(states, dtype=int)
    if states.ndim == 1:
        states = states[:, None]
    if states.ndim != 2 or states.shape[1] != len(means):
        raise ValueError(f'states must have shape (T, {len(means)}), got {states.shape}')
    return sum(W[states[:, m]] for m, W in enumerate(means))


def greedy_generate(model, n_frames=None, return_states=False, max_frames=MAX_FRAMES):
    """
    Greedy deterministic motion (T, D) of paper Fig. 6; optionally also the (T, M) states.

    n_frames=None lets the chains run to their terminal states, at most max_frames frames
    (see the module docstring).
    """
    states = greedy_states(model, n_frames, max_frames)
    X = emit_means(model, states)
    return (X, states) if return_states else X


def sample_generate(model, n_frames, random_state=None, return_states=False):
    """
    Stochastic motion (n_frames, D) drawn from the model, output noise included.

    States come back as (n_frames, M) for both model types (M = 1 for a GaussianHMM).
    """
    X, states = model.sample(int(n_frames), random_state=check_random_state(random_state))
    states = np.asarray(states, dtype=int).reshape(len(X), -1)
    return (X, states) if return_states else X


def viterbi_generate(model, X, return_states=False):
    """
    Reproduce an observed performance X (T, D): the means along its Viterbi state path.

    This is the model's noise-free version of X, frame-aligned with it.
    """
    states = np.asarray(model.predict(X), dtype=int).reshape(len(X), -1)
    Y = emit_means(model, states)
    return (Y, states) if return_states else Y


# -- timed generation on the joint chain -------------------------------------------------------
def joint_transmat(transmats):
    """Return kron(A_1, ..., A_M): the joint transition matrix in the C order of state_means."""
    A = np.ones((1, 1))
    for B in transmats:
        A = np.kron(A, np.asarray(B, dtype=float))
    return A


def joint_startprob(startprobs):
    """Return the joint start distribution prod_m pi_m in C order."""
    p = np.ones(1)
    for pi in startprobs:
        p = np.multiply.outer(p, np.asarray(pi, dtype=float)).reshape(-1)
    return p


def end_weights(model, end=None):
    """
    Return the (K,) weight of each joint state at the last frame.

    end: None (no constraint: all ones), 'last' (every chain in its last state), or a (K,)
    array of non-negative weights (e.g. where the training takes end, see core.durations).
    """
    startprobs, _ = model.chain_parameters()
    sizes = [len(p) for p in startprobs]
    K = int(np.prod(sizes))
    if end is None:
        return np.ones(K)
    if isinstance(end, str):
        if end != 'last':
            raise ValueError(f"end must be None, 'last' or a ({K},) array, got {end!r}")
        e = np.zeros(K)
        e[np.ravel_multi_index([n - 1 for n in sizes], sizes)] = 1.0
        return e
    e = np.asarray(end, dtype=float).reshape(-1)
    if e.shape != (K,) or not np.all(np.isfinite(e)) or np.any(e < 0) or not e.sum() > 0:
        raise ValueError(f'end weights must be a non-negative ({K},) array with a positive '
                         f'sum, got shape {np.shape(end)}')
    return e / e.sum()


def _check_frames(n_frames):
    n = int(n_frames)
    if n < 1:
        raise ValueError(f'n_frames must be >= 1, got {n_frames}')
    return n


def timed_messages(model, n_frames, end=None):
    """
    Return (pi, A, alpha (T, K), beta (T, K)) of T frames without observations.

    alpha_t = pi' A^t (a distribution), beta_t proportional to A^(T-1-t) e (end weights e).
    Raises ValueError when no path of T frames reaches a state of positive end weight.
    """
    T = _check_frames(n_frames)
    startprobs, transmats = model.chain_parameters()
    A, pi, e = joint_transmat(transmats), joint_startprob(startprobs), end_weights(model, end)
    alpha = np.empty((T, len(pi)))
    alpha[0] = pi
    for t in range(1, T):   # prior predictive pi' A^t, a distribution at every t
        alpha[t] = alpha[t - 1] @ A
    beta = np.empty_like(alpha)
    beta[-1] = e
    for t in range(T - 2, -1, -1):   # beta_t = A beta_{t+1}, rescaled (only ratios matter)
        b = A @ beta[t + 1]
        peak = b.max()
        if not peak > 0:
            raise ValueError(f'no path of {T} frames reaches the end states')
        beta[t] = b / peak
    return pi, A, alpha, beta


def timed_posteriors(model, n_frames, end=None):
    """
    Joint-state marginals (T, K) of T frames without observations, conditioned on the end.

    Raises ValueError when no path of T frames reaches a state of positive end weight.
    """
    T = _check_frames(n_frames)
    _, _, alpha, beta = timed_messages(model, T, end)
    gamma = alpha * beta
    z = gamma.sum(axis=1, keepdims=True)
    if not np.all(z > 0):
        raise ValueError(f'no path of {T} frames reaches the end states')
    return gamma / z


def expected_generate(model, n_frames, end=None, return_posteriors=False):
    """Return E[y_t] (T, D) of T frames ending in the end states (module docstring)."""
    gamma = timed_posteriors(model, n_frames, end)
    X = gamma @ model.state_means()
    return (X, gamma) if return_posteriors else X


def fixed_length_viterbi(model, n_frames, end=None):
    """Return the most likely joint state path (T, M) of T frames, weighted by end at frame T."""
    T = _check_frames(n_frames)
    startprobs, transmats = model.chain_parameters()
    sizes = [len(p) for p in startprobs]
    with np.errstate(divide='ignore'):
        log_A = np.log(joint_transmat(transmats))
        delta = np.log(joint_startprob(startprobs))
        log_e = np.log(end_weights(model, end))
    back = np.empty((T, len(delta)), dtype=int)
    for t in range(1, T):   # delta_t(j) = max_i delta_{t-1}(i) + log a_ij
        scores = delta[:, None] + log_A
        back[t] = np.argmax(scores, axis=0)
        delta = scores[back[t], np.arange(len(delta))]
    final = delta + log_e
    if not np.isfinite(final.max()):
        raise ValueError(f'no path of {T} frames reaches the end states')
    path = np.empty(T, dtype=int)
    path[-1] = int(np.argmax(final))
    for t in range(T - 1, 0, -1):
        path[t - 1] = back[t, path[t]]
    return np.stack(np.unravel_index(path, sizes), axis=1)


def viterbi_length_generate(model, n_frames, end=None, return_states=False):
    """Means along fixed_length_viterbi: T frames, piecewise constant, chains in step."""
    states = fixed_length_viterbi(model, n_frames, end)
    X = emit_means(model, states)
    return (X, states) if return_states else X


def median_path(model, n_frames, end=None):
    """Return the (T, M) path of each chain's posterior-median state (module docstring)."""
    gamma = timed_posteriors(model, n_frames, end)
    startprobs, _ = model.chain_parameters()
    sizes = [len(p) for p in startprobs]
    joint = gamma.reshape((len(gamma),) + tuple(sizes))
    states = np.empty((len(gamma), len(sizes)), dtype=int)
    for m in range(len(sizes)):
        others = tuple(k + 1 for k in range(len(sizes)) if k != m)
        cdf = np.cumsum(joint.sum(axis=others), axis=1)
        states[:, m] = np.argmax(cdf >= 0.5 - 1e-12, axis=1)
    return states


def median_generate(model, n_frames, end=None, return_states=False):
    """Means along median_path: T frames, piecewise constant, chains in step."""
    states = median_path(model, n_frames, end)
    X = emit_means(model, states)
    return (X, states) if return_states else X


# -- a path through the poses of the median path -----------------------------------------------
def median_knots(model, n_frames, end=None):
    """Return (times (R,), poses (R, D)): median_path's runs, at their centre frames."""
    states = median_path(model, n_frames, end)
    change = np.flatnonzero(np.any(states[1:] != states[:-1], axis=1)) + 1
    starts = np.concatenate([[0], change])
    stops = np.concatenate([change, [len(states)]])
    return 0.5 * (starts + stops - 1), emit_means(model, states[starts])


def minimum_jerk(x):
    """Return the minimum-jerk time law 10 x^3 - 15 x^4 + 6 x^5 of x in [0, 1]."""
    x = np.asarray(x, dtype=float)
    return x ** 3 * (10.0 - 15.0 * x + 6.0 * x * x)


def polyline_generate(model, n_frames, end=None, minjerk=POLYLINE_MINJERK, return_knots=False):
    """Motion (T, D) along the polyline of median_knots (module docstring); also the knots."""
    T = _check_frames(n_frames)
    mix = float(minjerk)
    if not 0.0 <= mix <= 1.0:
        raise ValueError(f'minjerk must be in [0, 1], got {minjerk!r}')
    times, poses = median_knots(model, T, end)
    step = np.sqrt(((poses[1:] - poses[:-1]) ** 2).sum(axis=1))
    arc = np.concatenate([[0.0], np.cumsum(step)])        # arc length at each knot
    if not arc[-1] > 0:                                   # one pose only: hold it
        X = np.repeat(poses[:1], T, axis=0)
        return (X, (times, poses)) if return_knots else X
    t = np.arange(T, dtype=float)
    law = minimum_jerk(t / (T - 1)) if T > 1 else np.zeros(1)
    progress = (1.0 - mix) * np.interp(t, times, arc) + mix * arc[-1] * law
    moving = np.concatenate([[True], step > 0])           # a repeated pose adds no length
    X = np.stack([np.interp(progress, arc[moving], poses[moving, d])
                  for d in range(poses.shape[1])], axis=1)
    return (X, (times, poses)) if return_knots else X


# -- the DTW barycenter of conditioned motions --------------------------------------------------
def conditioned_paths(model, n_frames, n_samples, end=None, random_state=0):
    """Return (n_samples, T) joint-state paths drawn given T frames and the end weights."""
    T = _check_frames(n_frames)
    n = int(n_samples)
    if n < 1:
        raise ValueError(f'n_samples must be >= 1, got {n_samples}')
    rng = check_random_state(random_state)
    pi, A, _, beta = timed_messages(model, T, end)
    cum_start = np.cumsum(pi * beta[0])
    paths = np.empty((n, T), dtype=int)
    paths[:, 0] = np.searchsorted(cum_start, rng.random(n) * cum_start[-1], side='right')
    for t in range(1, T):   # P(s_t = j | s_{t-1} = i, end) proportional to a_ij beta_t(j)
        w = A[paths[:, t - 1]] * beta[t]
        cum = np.cumsum(w, axis=1)
        u = rng.random(n) * cum[:, -1]
        paths[:, t] = (cum <= u[:, None]).sum(axis=1)
    return np.minimum(paths, len(pi) - 1)


def barycenter_generate(model, n_frames, end=None, n_samples=BARYCENTER_SAMPLES,
                        n_iter=BARYCENTER_ITERATIONS, random_state=0):
    """Return the DTW barycenter (T, D) of conditioned motions (module docstring)."""
    T = _check_frames(n_frames)
    paths = conditioned_paths(model, T, n_samples, end, random_state)
    means = model.state_means()
    start = polyline_generate(model, T, end)
    return dtw_barycenter(start, [means[p] for p in paths], n_iter)
