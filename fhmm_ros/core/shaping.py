"""
Shaping a generated path into a trajectory a joint controller accepts: limits, rest, time.

A generated motion is a path X (T, J) at the model rate. shape() returns positions Q on the
same uniform grid, and velocities and accelerations that are their central differences
(zero at the first and last point), such that, by finite differences of Q:

- Q stays inside the joint limits;
- the motion starts and ends at rest: the first two and the last two points coincide;
- |velocity| <= velocity_margin * max_velocity (never at the limit), |acceleration| <=
  max_acceleration and |jerk| <= max_jerk.

Method: Q is the least-squares closest trajectory to X under those linear constraints (a
convex quadratic programme, solved per joint by ADMM with one shared factorisation), so the
motion keeps its duration and is bent only where it is too fast, too abrupt or outside a
limit. Human joint motion peaks near 180 rad/s^2 (median over HDM05 takes at 30 Hz), far
above what a 30 rad/s^2 controller accepts; time-stretching alone would double or triple
every duration, so the shaping smooths instead: a move too large for its time is made
smaller, not slower (holding a pose is always feasible, so the programme always has a
solution). ADMM ends slightly outside its constraints, so it aims at SAFETY times each limit
and the result is checked by finite differences; should that check fail, ADMM is run to a
tolerance ten times tighter (down to 1e-5), and only then is the path stretched by 10 % and
solved again (Shaped.time_scale says by how
much; it stayed 1.0 for every model we tried).
"""
from dataclasses import dataclass

from fhmm_ros.core.filtering import lowpass
import numpy as np
from scipy import sparse
from scipy.sparse.linalg import splu

VELOCITY_MARGIN = 0.9   # peak speed at most this fraction of max_velocity
SAFETY = 0.97           # the solver aims at 97 % of each limit (ADMM ends slightly outside)
TIME_STEP = 1.1         # an infeasible path is stretched by 10 % per round
MAX_ROUNDS = 30


@dataclass(frozen=True)
class Shaped:
    """Positions, velocities, accelerations (T, J) at times (T,) s; the time scale applied."""

    positions: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray
    times: np.ndarray
    time_scale: float = 1.0

    @property
    def duration(self):
        """Return the time of the last point."""
        return float(self.times[-1])


def finite_differences(Q, rate_hz):
    """Forward differences of sampled positions: velocity, acceleration and jerk arrays."""
    dt = 1.0 / float(rate_hz)
    V = np.diff(Q, axis=0) / dt
    A = np.diff(V, axis=0) / dt
    return V, A, np.diff(A, axis=0) / dt


def derivatives(Q, rate_hz):
    """Central-difference velocities and accelerations of Q, zero at the first and last point."""
    dt = 1.0 / float(rate_hz)
    V = np.zeros_like(Q)
    A = np.zeros_like(Q)
    if len(Q) > 2:
        V[1:-1] = (Q[2:] - Q[:-2]) / (2 * dt)
        A[1:-1] = (Q[2:] - 2 * Q[1:-1] + Q[:-2]) / dt ** 2
    return V, A


def difference_operator(n, order):
    """Sparse (n - order, n) matrix of order-th forward differences."""
    D = sparse.identity(n, format='csr')
    for _ in range(order):
        D = (D[1:] - D[:-1]).tocsr()
    return D


def _constraints(n, rate, lower, upper, limits):
    """Rows M (scaled) and their per-joint bounds (lo, hi), each (rows, J)."""
    dt = 1.0 / rate
    J = len(lower)
    blocks, lo, hi = [sparse.identity(n, format='csr')], [np.tile(lower, (n, 1))], \
        [np.tile(upper, (n, 1))]
    for order, limit in zip((1, 2, 3), limits):
        scale = limit * dt ** order
        D = difference_operator(n, order) / scale
        b = np.ones((D.shape[0], J))
        if order == 1:     # at rest over the first and the last step
            b[0] = b[-1] = 0.0
        blocks.append(D)
        lo.append(-b)
        hi.append(b)
    return sparse.vstack(blocks).tocsc(), np.vstack(lo), np.vstack(hi)


def closest_within_limits(X, rate_hz, lower, upper, limits, rho=0.1, n_iter=5000, tol=3e-3,
                          dual_tol=None):
    """
    Positions Q (n, J) near X (least squares) whose differences keep within the limits.

    Solves min 1/2 ||Q - X||^2 s.t. lower <= Q <= upper, |D1 Q| <= v dt, |D2 Q| <= a dt^2,
    |D3 Q| <= j dt^3, D1 Q = 0 on the first and last step, by ADMM (scaled form; the rows are
    scaled to unit bounds, one sparse factorisation of I + rho M'M serves every joint and
    iteration). It stops when every scaled constraint holds within tol (and, with dual_tol,
    when the iterates have settled, i.e. at the optimum): a generator needs feasibility, and
    the early stop leaves Q within about 0.02 rad of the optimum on the default library.
    Returns (Q, largest constraint violation in units of its bound).
    """
    n = len(X)
    M, lo, hi = _constraints(n, float(rate_hz), lower, upper, limits)
    solve = splu((sparse.identity(n) + rho * (M.T @ M)).tocsc()).solve
    Q = np.array(X, dtype=float)
    z = np.clip(M @ Q, lo, hi)
    w = np.zeros_like(z)
    scale = np.maximum(np.abs(hi - lo), 1.0)
    for _ in range(int(n_iter)):
        Q = solve(X + rho * (M.T @ (z - w)))
        MQ = M @ Q
        z_old = z
        z = np.clip(MQ + w, lo, hi)
        w += MQ - z
        primal = np.abs(MQ - z).max()
        dual = rho * np.abs(z - z_old).max()
        if primal < tol and (dual_tol is None or dual < dual_tol):
            break
    MQ = M @ Q
    excess = np.maximum(MQ - hi, lo - MQ) / scale
    return Q, float(max(excess.max(), 0.0))


def shape(X, rate_hz, lower, upper, max_velocity=6.0, max_acceleration=30.0, max_jerk=600.0,
          cutoff_hz=None, order=4, velocity_margin=VELOCITY_MARGIN):
    """Return a Shaped trajectory of path X (T, J) at rate_hz (see the module docstring)."""
    X = np.asarray(X, dtype=float)
    if X.ndim != 2 or len(X) < 1 or not np.all(np.isfinite(X)):
        raise ValueError(f'X must be a finite, non-empty (T, J) array, got shape {X.shape}')
    rate = float(rate_hz)
    limits = np.array([max_velocity * velocity_margin, max_acceleration, max_jerk], float)
    if not rate > 0 or not np.all(limits > 0):
        raise ValueError('rate_hz, max_velocity, max_acceleration and max_jerk must be positive')
    lower = np.asarray(lower, float)
    upper = np.asarray(upper, float)
    X = np.clip(X, lower, upper)
    if cutoff_hz and len(X) > 1:
        X = np.clip(lowpass(X, rate, cutoff_hz, order), lower, upper)
    if len(X) < 4 or np.ptp(X, axis=0).max() == 0.0:   # too short to move at rest, or still
        Q = np.repeat(X.mean(axis=0, keepdims=True), max(len(X), 4), axis=0)
        return Shaped(Q, np.zeros_like(Q), np.zeros_like(Q), np.arange(len(Q)) / rate)
    n, tol = len(X), 3e-3
    for _ in range(MAX_ROUNDS):
        path = X if n == len(X) else resample(X, n)
        Q, _ = closest_within_limits(path, rate, lower, upper, SAFETY * limits, tol=tol)
        Q = np.clip(Q, lower, upper)
        Q[0], Q[-1] = Q[1], Q[-2]                 # exactly at rest over the end steps
        fv, fa, fj = finite_differences(Q, rate)
        V, A = derivatives(Q, rate)
        peaks = np.array([max(np.abs(fv).max(), np.abs(V).max()),
                          max(np.abs(fa).max(), np.abs(A).max()), np.abs(fj).max()])
        if np.all(peaks <= limits):
            return Shaped(Q, V, A, np.arange(n) / rate, time_scale=(n - 1) / (len(X) - 1))
        if tol > 1e-5:        # ADMM stopped too early: solve more tightly first
            tol /= 10.0
            continue
        n = int(np.ceil((n - 1) * TIME_STEP)) + 1     # still outside: take longer
    raise ValueError(f'could not meet the limits within {MAX_ROUNDS} rounds (peaks {peaks})')


def resample(X, n):
    """Stretch a path X (T, J) to n frames by linear interpolation over the same span."""
    u = np.linspace(0.0, len(X) - 1.0, int(n))
    k = np.minimum(np.floor(u).astype(int), len(X) - 2)
    f = (u - k)[:, None]
    return X[k] * (1 - f) + X[k + 1] * f


def lead_in(q_from, q_to, rate_hz, min_duration=1.0, max_velocity=6.0, max_acceleration=30.0,
            max_jerk=800.0, velocity_margin=VELOCITY_MARGIN):
    """
    Minimum-jerk move q_from -> q_to at rest at both ends, sampled from t = 0 to its end.

    Per joint q = q_from + d (10 x^3 - 15 x^4 + 6 x^5), x = t / D; peak speed 1.875 d / D,
    acceleration 5.774 d / D^2, jerk 60 d / D^3: D is the shortest whole number of frames,
    at least min_duration, that keeps all three within the limits.
    """
    q0, q1 = np.asarray(q_from, float), np.asarray(q_to, float)
    finite = np.all(np.isfinite(q0)) and np.all(np.isfinite(q1))
    if q0.shape != q1.shape or q0.ndim != 1 or not finite:
        raise ValueError(f'q_from and q_to must be finite (J,) arrays, got {q0.shape} and '
                         f'{q1.shape}')
    rate = float(rate_hz)
    d = q1 - q0
    dist = float(np.abs(d).max()) if d.size else 0.0
    need = max(float(min_duration), 1.875 * dist / (max_velocity * velocity_margin),
               np.sqrt(10.0 / np.sqrt(3.0) * dist / max_acceleration),
               np.cbrt(60.0 * dist / max_jerk), 2.0 / rate)
    n = int(np.ceil(need * rate - 1e-9))
    D = n / rate
    t = np.arange(n + 1) / rate
    x = t / D
    s = x ** 3 * (10 - 15 * x + 6 * x * x)
    ds = 30 * x * x * (1 - x) ** 2 / D
    dds = 60 * x * (1 - x) * (1 - 2 * x) / D ** 2
    Q = q0 + s[:, None] * d
    Q[-1] = q1
    return Shaped(Q, ds[:, None] * d, dds[:, None] * d, t)
