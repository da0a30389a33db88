"""
Transition topologies and the paper's random initialisation within them.

left-to-right is the Bakis model: from state i the chain may stay, or move to i+1 or i+2;
the last state is absorbing and every chain starts in state 0. EM multiplies transition
counts by the current transition matrix, so these structural zeros survive every iteration.
"""
import numpy as np

TOPOLOGIES = ('left-to-right', 'ergodic')
BAKIS_MAX_JUMP = 2


def check_topology(topology):
    """Return topology if it is known, else raise ValueError."""
    if topology not in TOPOLOGIES:
        raise ValueError(f'topology must be one of {TOPOLOGIES}, got {topology!r}')
    return topology


def transition_mask(n_states, topology):
    """Boolean (N, N) mask of the transitions the topology allows."""
    if topology == 'ergodic':
        return np.ones((n_states, n_states), dtype=bool)
    i, j = np.indices((n_states, n_states))
    return (j >= i) & (j - i <= BAKIS_MAX_JUMP)


def start_mask(n_states, topology):
    """Boolean (N,) mask of the states a chain may start in."""
    mask = np.zeros(n_states, dtype=bool)
    if topology == 'ergodic':
        mask[:] = True
    else:
        mask[0] = True
    return mask


def free_chain_parameters(n_states, topology):
    """
    Start and transition probabilities of one chain that may vary: (allowed - 1) per row.

    Each distribution sums to one; left-to-right fixes the start in state 0 (no free start
    parameter) and has rows of at most BAKIS_MAX_JUMP + 1 entries, the last state absorbing.
    """
    rows = transition_mask(n_states, topology).sum(axis=1)
    return int(np.sum(rows - 1) + start_mask(n_states, topology).sum() - 1)


def min_frames(n_states, topology):
    """Frames a training sequence needs so that every state can own at least one frame."""
    return int(n_states) if topology == 'left-to-right' else 1


def random_transmat(n_states, topology, rng):
    """Random row-stochastic matrix with uniform(0, 1) values on the allowed transitions."""
    A = rng.uniform(0.0, 1.0, (n_states, n_states)) * transition_mask(n_states, topology)
    return A / A.sum(axis=1, keepdims=True)


def random_startprob(n_states, topology, rng):
    """Random start distribution on the allowed start states."""
    p = rng.uniform(0.0, 1.0, n_states) * start_mask(n_states, topology)
    return p / p.sum()
