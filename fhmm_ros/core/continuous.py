"""
Continuous recognition: one switching model over a library, filtered online.

A label chain c_t over the C models of a bank switches rarely; under each label its own
model's (product) state chain runs. Together they are one HMM over (c, s) pairs:

    P(c, s | c', s') = (1 - rho) [c = c'] A_c(s', s) + rho (1 / C) entry_c(s),
    P(c_1, s_1) = (1 / C) entry_c(s),        emission [b_c(y, s) exp(offset_c)]^kappa,

rho the per-frame switch hazard, entry_c where a model is entered (its start distribution:
motions start at their start; 'uniform' per chain; or a mix of both), kappa the emission
scale: the models treat 30 Hz frames as independent, so their log-likelihood differences
grow far faster than the evidence does; kappa < 1 weighs them against the switch prior.
Its forward filter gives P(c_t | y_1..t) online at O(sum_c K_c) per frame (each model's
transitions stay factorised: chains are contracted one by one, no joint matrix is built):

    alpha_t(c, s) = b_c(y_t, s) [(1 - rho) (A_c' alpha_{t-1}(c))(s) + (rho / C) entry_c(s)]

(alpha_{t-1} normalised, so the switch term needs no sum). Where the current run of a label
began is filtered alongside (track_entry): m_t(c, s) = E[first frame of the run | c_t = c,
s_t = s, y_1..t] follows the same two paths, the emission cancelling in the ratio:

    m_t(c, s) pred_t(c, s) = (1 - rho) (A_c' (alpha_{t-1} m_{t-1})(c))(s)
                             + (rho / C) entry_c(s) t

and E[start of the run | c_t = c, y_1..t] = sum_s P(s_t = s | c_t = c, y_1..t) m_t(c, s).
Exits (end_switch, end_weights): motions played back to back end before the next one starts,
and most end where their training takes did (durations.end_states). With end_switch set, the
hazard depends on the state: rho_c(s) = rho + (end_switch - rho) e_c(s), e_c the model's end
weights scaled to a maximum of 1 (none given: 1 everywhere), so a run is cut cheaply once its
model has reached an end state and dearly inside it (a motion's own later phases are not
taken for the start of another). The switch mass is then S_t = sum_c,s rho_c(s) alpha_{t-1}(c, s):

    alpha_t(c, s) = b_c(y_t, s) [(A_c' ((1 - rho_c) alpha_{t-1}(c)))(s) + (S_t / C) entry_c(s)]

and end_switch=None is the state-independent hazard above (S_t = rho).
Numerics: log space throughout (logspace.py's exact per-output shifts), normalised every
frame, so nothing underflows whatever the gap between models: exact for any dynamic range,
no bound to carry.
"""
from fhmm_ros.core import logspace
from fhmm_ros.core.bank import group_log_step, GroupLogTransitions
import numpy as np

ENTRIES = ('start', 'uniform')


def _logsumexp(x):
    """Return log sum exp(x) over the last axis, shifted by its maximum (a finite one)."""
    top = x.max(axis=-1)
    return np.log(np.exp(x - top[..., None]).sum(axis=-1)) + top


def entry_distribution(model, entry):
    """Return per-chain entry distributions: 'start', 'uniform' or w in [0, 1] (w uniform)."""
    startprobs, _ = model.chain_parameters()
    if isinstance(entry, str):
        if entry not in ENTRIES:
            raise ValueError(f'entry must be one of {ENTRIES} or a share in [0, 1], '
                             f'got {entry!r}')
        w = 0.0 if entry == 'start' else 1.0
    else:
        w = float(entry)
        if not 0.0 <= w <= 1.0:
            raise ValueError(f'entry share must lie in [0, 1], got {entry!r}')
    return [(1.0 - w) * np.asarray(p, dtype=float) + w / len(p) for p in startprobs]


class _Group:
    """Models of one chain shape: stacked (G, K) log alpha and log transitions."""

    def __init__(self, models, entry):
        params = [m.chain_parameters() for m in models]
        self.sizes = [len(p) for p in params[0][0]]
        self.log_trans = [GroupLogTransitions(np.stack([p[1][c] for p in params]))
                          for c in range(len(self.sizes))]
        self.log_entry = np.stack([logspace.log_start(entry_distribution(m, entry))
                                   for m in models])                      # (G, K)

    def log_step(self, la):
        """Return log (A_c' x(c)) for (G, B, K) log vectors, chain by chain."""
        return group_log_step(self.sizes, self.log_trans, la)


class ContinuousScorer:
    """
    Forward filter of the switching model over a bank of models: P(c_t | y_1..t).

    update() takes one frame's per-model log-densities (BankScorer.log_densities) and returns
    the class posterior. After it, ``log_predictive`` (C,) holds each class's predictive
    log-density of that frame under the scaled emissions, log p(y_t | c_t = c, y_1..t-1), and
    ``log_evidence`` the whole model's log p(y_t | y_1..t-1) (both unnormalised when
    scale != 1: [b exp(offset)]^scale is not a density). reset() restarts the filter from
    its prior. track_entry=True also filters where each label's current run began
    (run_start()), at the cost of one more transition step per frame.
    """

    def __init__(self, models, switch=0.01, entry='start', offsets=None, scale=1.0,
                 track_entry=False, end_switch=None, end_weights=None):
        models = list(models)
        if not models:
            raise ValueError('models is empty: a continuous scorer needs at least one model')
        if not 0.0 < float(switch) < 1.0:
            raise ValueError(f'switch (per-frame switch probability) must lie in (0, 1), '
                             f'got {switch!r}')
        self.switch = float(switch)
        self.scale = float(scale)
        if not self.scale > 0:
            raise ValueError(f'scale (emission scale) must be positive, got {scale!r}')
        self.n_models = len(models)
        self.offsets = (np.zeros(self.n_models) if offsets is None
                        else np.asarray(offsets, dtype=float))
        if self.offsets.shape != (self.n_models,) or not np.all(np.isfinite(self.offsets)):
            raise ValueError(f'offsets must be {self.n_models} finite numbers')
        keys = {}
        for i, m in enumerate(models):
            keys.setdefault(tuple(len(p) for p in m.chain_parameters()[0]), []).append(i)
        self._groups = [(np.array(idx), _Group([models[i] for i in idx], entry))
                        for idx in keys.values()]
        self._scaled_offsets = [self.scale * self.offsets[idx, None] for idx, _ in self._groups]
        self._log_stay = float(np.log1p(-self.switch))
        self._log_switch = float(np.log(self.switch) - np.log(self.n_models))
        self._log_prior = -float(np.log(self.n_models))
        self._stay, self._switch_each = 1.0 - self.switch, self.switch / self.n_models
        self.track_entry = bool(track_entry)
        self.end_switch = None if end_switch is None else float(end_switch)
        self._hazards = None
        if self.end_switch is not None:
            if not 0.0 < self.end_switch < 1.0:
                raise ValueError(f'end_switch (per-frame switch probability at an end state) '
                                 f'must lie in (0, 1), got {end_switch!r}')
            self._hazards = self._log_hazards(models, end_weights)
        self.reset()

    def _log_hazards(self, models, end_weights):
        """Per group (log rho_c(s), log(1 - rho_c(s))), both (G, K)."""
        given = [None] * self.n_models if end_weights is None else list(end_weights)
        if len(given) != self.n_models:
            raise ValueError(f'end_weights must hold one entry per model ({self.n_models})')
        out = []
        for idx, g in self._groups:
            K = int(np.prod(g.sizes))
            rows = []
            for i in idx:
                e = np.ones(K) if given[i] is None else np.asarray(given[i], dtype=float)
                if e.shape != (K,) or not np.all(np.isfinite(e)) or np.any(e < 0) or \
                        not e.max() > 0:
                    raise ValueError(f'end weights of model {i} must be {K} non-negative '
                                     f'numbers, not all 0')
                rows.append(self.switch + (self.end_switch - self.switch) * e / e.max())
            rho = np.array(rows)
            out.append((np.log(rho), np.log1p(-rho)))
        return out

    def reset(self):
        """Forget the stream: the next frame starts from (1 / C) entry_c."""
        self._alpha = None            # per group (G, K) log alpha, normalised over all groups
        self._log_m = None            # per group (G, K) log m_t (frames counted from 1)
        self.frames = 0
        self.posterior = np.full(self.n_models, 1.0 / self.n_models)
        self.log_predictive = np.zeros(self.n_models)
        self.log_evidence = 0.0

    def update(self, log_bs):
        """
        Add one frame given its per-model (K_m,) log-densities; return P(c_t | y_1..t).

        log_bs: a sequence of (K_m,) arrays, or one (C, K) array when every K_m is K.
        """
        stacked = isinstance(log_bs, np.ndarray)
        log_class = np.empty(self.n_models)
        joint, log_m = [], []
        log_t = np.log(self.frames + 1.0)
        with np.errstate(divide='ignore', invalid='ignore'):
            if self._hazards is not None and self._alpha is not None:
                log_mass = _logsumexp(np.concatenate([(a + h[0]).ravel() for a, h
                                                      in zip(self._alpha, self._hazards)]))
                log_switch = float(log_mass) - np.log(self.n_models)
                stays = np.empty(self.n_models)     # log P(c_t = c, no switch | y_1..t-1)
            for k, (idx, g) in enumerate(self._groups):
                rows = log_bs[idx] if stacked else np.array([log_bs[i] for i in idx])
                log_b = self.scale * rows + self._scaled_offsets[k]
                if self._alpha is None:
                    pred = self._log_prior + g.log_entry
                    if self.track_entry:
                        log_m.append(np.zeros_like(pred))     # every run starts at frame 1
                else:   # stay in c and move through A_c, or switch: rho / C, entered by entry_c
                    if self._hazards is None:
                        switch = self._log_switch + g.log_entry
                        la = self._alpha[k][:, None]
                        log_stay = self._log_stay
                    else:   # a state's own hazard: stay (1 - rho_c(s)), switch S_t / C
                        switch = log_switch + g.log_entry
                        kept = self._alpha[k] + self._hazards[k][1]
                        stays[idx] = _logsumexp(kept)
                        la = kept[:, None]
                        log_stay = 0.0
                    if self.track_entry:     # alpha and alpha * m in one batched step
                        la = np.concatenate([la, la + self._log_m[k][:, None]], axis=1)
                    stepped = log_stay + g.log_step(la)
                    pred = np.logaddexp(stepped[:, 0], switch)
                    if self.track_entry:
                        lm = np.logaddexp(stepped[:, 1], switch + log_t) - pred
                        log_m.append(np.where(pred > -np.inf, lm, 0.0))   # unreachable: any
                la = pred + log_b
                log_class[idx] = _logsumexp(la)     # finite: every entry_c has support
                joint.append(la)
            # P(c_t = c | y_1..t-1): A_c's rows and entry_c sum to 1, so no sum over states.
            if self._hazards is None or self._alpha is None:
                log_prior_class = np.log(self._stay * self.posterior + self._switch_each)
            else:
                log_prior_class = np.logaddexp(stays, log_switch)
        norm = float(_logsumexp(log_class))
        self._alpha = [la - norm for la in joint]
        self._log_m = log_m or None
        self.log_evidence = norm
        self.log_predictive = log_class - log_prior_class
        self.posterior = np.exp(log_class - norm)
        self.frames += 1
        return self.posterior

    def run_start(self, c):
        """
        Return E[first frame of the current run | c_t = c, y_1..t], frames counted from 0.

        Only with track_entry=True; 0 before any frame.
        """
        if not self.track_entry:
            raise ValueError('run_start needs track_entry=True')
        if self._alpha is None:
            return 0.0
        for k, (idx, _) in enumerate(self._groups):
            where = np.flatnonzero(idx == c)
            if where.size:
                la, lm = self._alpha[k][where[0]], self._log_m[k][where[0]]
                w = np.exp(la - _logsumexp(la))
                return float(np.sum(w * np.exp(lm))) - 1.0
        raise IndexError(f'class {c} out of range (0..{self.n_models - 1})')
