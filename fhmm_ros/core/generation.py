"""
Motion generation from a trained model: greedy (paper Fig. 6), sampled, or Viterbi-replayed.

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
"""
from fhmm_ros.core.base import check_random_state
import numpy as np

ABSORBING_ATOL = 1e-12  # a_ii above 1 - this counts as absorbing (no way out)
MAX_FRAMES = 10000  # cap of an unbounded greedy run (5.5 min at 30 Hz)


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
