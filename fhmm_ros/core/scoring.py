"""
How recognition scores a frame under a state: Gaussian, or a heavy-tailed Student-t.

The models are fitted by EM as Gaussians (mean, diagonal variance per state). A person the
library never saw often holds one or two joints far from every training performer (arms on
the hips in a kick, a wider stance): under a Gaussian that one joint's squared z-score
dominates the frame's log-density and the whole take goes to the broadest model. An
Emission with `dof` scores each joint of a frame with a Student-t of the fitted mean and of
the fitted variance as its squared scale,

    log t(y_d) = log G((v+1)/2) - log G(v/2) - log(v pi)/2 - log(s_d^2)/2
                 - (v+1)/2 log(1 + (y_d - mu_d)^2 / (v s_d^2)),

a proper density per joint (product over joints, as the Gaussian) whose penalty grows with
the log of the squared error instead of the square: small deviations are scored almost as
the Gaussian does, a gross one costs a bounded few nats. dof=None is the Gaussian, every
library's behaviour before this module. Every recognition path (Library.classify, the
stream engine's filters, continuous mode, the LOPO protocol) scores through one Emission per
library, stored in its index (key `emission`; absent: Gaussian).
"""
from dataclasses import dataclass
import math

from fhmm_ros.core import _checks, chains
from fhmm_ros.core.emissions import log_gaussian_diag
import numpy as np

RECORD = 'emission'      # the key of a model entry's emission in a library index
CHUNK = 4096             # frames per block of densities when scoring a long sequence
PRODUCT = 8              # joints per product in the live path (frame_log_densities)


@dataclass(frozen=True)
class Emission:
    """Per-joint density of a frame: Gaussian (dof None) or Student-t with dof degrees."""

    dof: float = None

    def __post_init__(self):
        if self.dof is not None:
            try:
                dof = float(self.dof)
            except (TypeError, ValueError):
                dof = math.nan
            if isinstance(self.dof, bool) or not (math.isfinite(dof) and dof > 0):
                raise ValueError(f'dof must be a positive number (or None: Gaussian), got '
                                 f'{self.dof!r}')
            object.__setattr__(self, 'dof', dof)

    @property
    def gaussian(self):
        """Tell whether frames are scored by the models' own Gaussians."""
        return self.dof is None

    def describe(self):
        """Return a short text, e.g. 'Student-t (5 dof)' or 'Gaussian'."""
        return 'Gaussian' if self.gaussian else f'Student-t ({self.dof:g} dof)'

    def to_record(self):
        """Return the index entry (None for the Gaussian: the index as before)."""
        return None if self.gaussian else {'family': 'student_t', 'dof': self.dof}

    @classmethod
    def from_record(cls, record):
        """Build from an index entry (None or absent: Gaussian); ValueError if malformed."""
        if record is None:
            return cls()
        if not isinstance(record, dict) or record.get('family') not in ('gaussian',
                                                                        'student_t'):
            raise ValueError(f'emission must be {{family: student_t, dof: N}} or '
                             f'{{family: gaussian}}, got {record!r}')
        if record['family'] == 'gaussian':
            return cls()
        try:
            return cls(float(record['dof']))
        except (KeyError, TypeError, ValueError) as err:
            raise ValueError(f'emission {record!r}: a student_t needs a positive dof') from err

    def terms(self, means, covars):
        """Precompute the Student-t's per-state terms of states (K, D) mean / variance."""
        if self.gaussian:
            raise ValueError('the Gaussian needs no terms: core.emissions scores it')
        means, covars = np.asarray(means, float), np.asarray(covars, float)
        nu = self.dof
        const = means.shape[1] * (math.lgamma((nu + 1) / 2) - math.lgamma(nu / 2)
                                  - 0.5 * math.log(nu * math.pi))
        return means, 1.0 / (nu * covars), const - 0.5 * np.log(covars).sum(-1)

    def log_densities(self, X, means, covars, terms=None):
        """Return (T, K) log-densities of frames X (T, D) under states (K, D) mean / variance."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        if self.gaussian:
            return log_gaussian_diag(X, np.asarray(means, float), np.asarray(covars, float))
        means, scaled, const = self.terms(means, covars) if terms is None else terms
        z2 = (X[:, None, :] - means[None]) ** 2 * scaled[None]
        return const - 0.5 * (self.dof + 1) * np.log1p(z2).sum(-1)

    def frame_log_densities(self, y, terms):
        """
        Return the Student-t's (K,) log-densities of one frame y (D,): the live path.

        The sum over joints of log(1 + z) is taken as the log of products of PRODUCT joints'
        factors (one log per PRODUCT joints instead of one per joint: the log is most of the
        cost). Each factor is >= 1, so a product cannot underflow; a frame far enough off for a
        product to overflow (joints some 1e19 scales off) is summed joint by joint instead.
        """
        means, scaled, const = terms
        z = np.subtract(y, means)
        z *= z
        z *= scaled
        z += 1.0
        K, D = z.shape
        whole = D - D % PRODUCT
        logs = np.log(np.multiply.reduce(z[:, :whole].reshape(K, whole // PRODUCT, PRODUCT),
                                         axis=2))
        total = logs.sum(axis=1)
        if whole < D:
            total += np.log(np.multiply.reduce(z[:, whole:], axis=1))
        if not np.isfinite(total).all():   # an overflowing product (or a NaN frame)
            total = np.log(z).sum(axis=1)
        return const - (0.5 * (self.dof + 1)) * total

    def score(self, model, X):
        """Return log P(X | model) of one (T, D) sequence with frames scored this way."""
        if self.gaussian:
            return model.score(X)
        X = _checks.as_sequence(X, model.n_features)
        startprobs, transmats = model.chain_parameters()
        terms = self.terms(model.state_means(), model.state_covars())

        def blocks():
            return (self.log_densities(X[i:i + CHUNK], None, None, terms)
                    for i in range(0, len(X), CHUNK))
        return chains.log_likelihood(blocks(), startprobs, transmats, exact_chunks=blocks)
