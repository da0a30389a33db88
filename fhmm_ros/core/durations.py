"""
How long a motion lasts and where it ends: training-take statistics stored in a library.

A library model may carry the statistics of its training takes (provenance 'durations': mean,
std, min, max, in frames and seconds, written by duration_stats); a generator asks for
typical_frames(), which uses them, else the mean take length from the provenance's 'frames' and
'takes' (every library the trainer wrote has them), else expected_frames() of the model.
expected_frames() is the number of frames a chain takes, on average, to go from its start
distribution to its absorbing state (the mean first passage time, I - Q solved on the transient
states), the longest over the chains; a chain without an absorbing state contributes the sum of
its expected stays 1 / (1 - a_ii).

A left-to-right chain need not end in its last state: a take ends wherever the motion does
(HDM05's squat takes end in states (14, 11) or (9, 11), rarely (14, 14)). end_states() is the
mean posterior of the joint state at the last frame of the training takes; stored as
'end_states' (a list of [s_1, ..., s_M, weight]), it is the end a timed generator aims for.
generation_stats() returns both entries, to be added to a model's provenance by the trainer.
"""
import numpy as np

ABSORBING_ATOL = 1e-12  # a_ii above 1 - this counts as absorbing (as in core.generation)
KEYS = ('mean_frames', 'std_frames', 'min_frames', 'max_frames', 'mean_s', 'std_s', 'min_s',
        'max_s', 'n_takes')


def duration_stats(lengths, rate_hz):
    """Return {mean,std,min,max}_{frames,s} and n_takes of take lengths (frames) at rate_hz."""
    n = np.asarray(lengths, dtype=float)
    if n.ndim != 1 or n.size == 0 or np.any(n < 1) or not np.all(np.isfinite(n)):
        raise ValueError(f'lengths must be a non-empty list of positive frame counts, got '
                         f'{lengths!r}')
    rate = float(rate_hz)
    if not rate > 0:
        raise ValueError(f'rate_hz must be positive, got {rate_hz}')
    frames = {'mean': float(n.mean()), 'std': float(n.std()), 'min': float(n.min()),
              'max': float(n.max())}
    out = {f'{k}_frames': v for k, v in frames.items()}
    out.update({f'{k}_s': v / rate for k, v in frames.items()})
    out['n_takes'] = int(n.size)
    return out


def chain_expected_frames(startprob, transmat):
    """Mean frames from the start distribution until absorption (+1 for the absorbing frame)."""
    pi, A = np.asarray(startprob, float), np.asarray(transmat, float)
    absorbing = np.diag(A) >= 1.0 - ABSORBING_ATOL
    if not absorbing.any():
        stays = 1.0 / np.maximum(1.0 - np.diag(A), ABSORBING_ATOL)
        return float(stays.sum())
    transient = ~absorbing
    Q = A[np.ix_(transient, transient)]
    try:   # t = (I - Q)^-1 1: expected frames spent in transient states from each of them
        t = np.linalg.solve(np.eye(len(Q)) - Q, np.ones(len(Q)))
    except np.linalg.LinAlgError:
        return float('inf')
    return float(pi[transient] @ t + 1.0)


def expected_frames(model):
    """Return the model's expected motion length in frames (the slowest chain)."""
    startprobs, transmats = model.chain_parameters()
    return max(chain_expected_frames(pi, A) for pi, A in zip(startprobs, transmats))


def stored_stats(provenance):
    """Return a library model's stored duration statistics, or None if it has none/bad ones."""
    stats = (provenance or {}).get('durations')
    if not isinstance(stats, dict):
        return None
    try:
        mean = float(stats['mean_frames'])
    except (KeyError, TypeError, ValueError):
        return None
    return stats if np.isfinite(mean) and mean >= 1 else None


def provenance_mean_frames(provenance):
    """Return frames / number of takes of a trainer's provenance, or None."""
    provenance = provenance or {}
    try:
        mean = float(provenance['frames']) / len(provenance['takes'])
    except (KeyError, TypeError, ValueError, ZeroDivisionError):
        return None
    return mean if np.isfinite(mean) and mean >= 1 else None


def typical_frames(model, provenance=None, max_frames=10000):
    """Frames to generate: the stored mean take length, else the provenance's, else the model's."""
    stats = stored_stats(provenance)
    frames = float(stats['mean_frames']) if stats else provenance_mean_frames(provenance)
    if frames is None:
        frames = expected_frames(model)
    if not np.isfinite(frames):
        frames = max_frames
    return int(min(max(round(frames), 2), max_frames))


def end_states(model, sequences, min_weight=1e-4):
    """Mean joint-state posterior at the last frame of the sequences, as (K,) weights."""
    total = None
    for X in sequences:
        last = np.asarray(model.posteriors(X).gamma[-1], dtype=float).reshape(-1)
        total = last if total is None else total + last
    if total is None:
        raise ValueError('end_states needs at least one sequence')
    total = np.where(total / total.sum() >= min_weight, total, 0.0)
    return total / total.sum()


def generation_stats(model, sequences, rate_hz):
    """Return {'durations': ..., 'end_states': [[s_1, .., s_M, w], ...]} of training takes."""
    sequences = [np.asarray(X, dtype=float) for X in sequences]
    startprobs, _ = model.chain_parameters()
    sizes = [len(p) for p in startprobs]
    weights = end_states(model, sequences)
    rows = [[int(i) for i in np.unravel_index(k, sizes)] + [round(float(weights[k]), 6)]
            for k in np.flatnonzero(weights)]
    return {'durations': duration_stats([len(X) for X in sequences], rate_hz),
            'end_states': rows}


def stored_end_weights(model, provenance):
    """Return the (K,) end weights stored in a provenance, or None if absent or unusable."""
    rows = (provenance or {}).get('end_states')
    startprobs, _ = model.chain_parameters()
    sizes = [len(p) for p in startprobs]
    if not isinstance(rows, list) or not rows:
        return None
    e = np.zeros(int(np.prod(sizes)))
    try:
        for row in rows:
            *state, weight = row
            e[np.ravel_multi_index([int(i) for i in state], sizes)] += float(weight)
    except (TypeError, ValueError):
        return None
    if not np.all(np.isfinite(e)) or np.any(e < 0) or not e.sum() > 0:
        return None
    return e / e.sum()


def final_state_weights(model):
    """
    Return the (K,) end weights a model's transitions alone imply (the stored ones' fallback).

    A left-to-right chain (no transition back, a_ij = 0 for j < i) ends in its last state;
    any other chain may end anywhere (equal weight). The joint weights are their product, in
    the joint-state order of chain_parameters (chain 0 slowest), summing to 1.
    """
    _, transmats = model.chain_parameters()
    joint = np.ones(1)
    for A in transmats:
        A = np.asarray(A, dtype=float)
        if np.all(np.tril(A, -1) == 0):
            w = np.zeros(len(A))
            w[-1] = 1.0
        else:
            w = np.full(len(A), 1.0 / len(A))
        joint = np.outer(joint, w).ravel()
    return joint


def stored_or_final_end_weights(model, provenance):
    """Return the (K,) end weights stored in a provenance, else final_state_weights(model)."""
    stored = stored_end_weights(model, provenance)
    return final_state_weights(model) if stored is None else stored
