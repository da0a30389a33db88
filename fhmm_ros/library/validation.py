"""
What a model or an index entry must satisfy before the library accepts it.

The core checks its own parameters (model.validate()); here come the limits the recognizer
needs on top (scoreable magnitudes), label rules and typed index fields. Errors are
LibraryErrors naming the file and the field.
"""
from fhmm_ros.library.errors import LibraryError
import numpy as np

RESERVED_LABELS = ('unknown',)   # what the recognizer publishes when no model fits
MAX_LABEL_CHARS = 128
TYPES = ('fhmm', 'hmm')
# Emission parameters the recognizer can score in float64: smaller variances or larger means
# pass the core's checks (finite, positive) but overflow 1/variance or mean^2/variance into
# inf and every score into NaN. Training floors variances at 1e-3.
MIN_VARIANCE = 1e-12
MAX_ABS_MEAN = 1e6


def check_model(model, path):
    """Validate a model's parameters: the core's boundary checks, then scoreable magnitudes."""
    try:
        model.validate()
    except ValueError as exc:
        field_name = str(exc).split(' ', 1)[0].split('[', 1)[0].rstrip('_') or None
        raise LibraryError(path, field_name, str(exc)) from None
    covars, means = np.asarray(model.covars_, float), np.asarray(model.means_, float)
    if covars.min() < MIN_VARIANCE:
        raise LibraryError(path, 'covars', f'variances must be at least {MIN_VARIANCE:g}, got '
                           f'{covars.min():.3g} (smaller ones make every score NaN)')
    if np.abs(means).max() > MAX_ABS_MEAN:
        raise LibraryError(path, 'means', f'means must lie within +-{MAX_ABS_MEAN:g}, got '
                           f'{np.abs(means).max():.3g}')


def require(entry, key, kind, path, where):
    if key not in entry:
        raise LibraryError(path, f'{where}.{key}', 'missing field')
    value = entry[key]
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    if not isinstance(value, kind) or isinstance(value, bool) and kind is not bool:
        raise LibraryError(path, f'{where}.{key}',
                           f'expected {kind.__name__}, got {type(value).__name__} {value!r}')
    return value


def check_label(label, path, where):
    if not label or len(label) > MAX_LABEL_CHARS or not label.isprintable():
        raise LibraryError(path, where, f'label must be 1..{MAX_LABEL_CHARS} printable '
                           f'characters, got {label!r}')
    if label.strip().lower() in RESERVED_LABELS:
        raise LibraryError(path, where, f'label {label!r} is reserved (the recognizer publishes '
                           'it when no model fits)')
    return label
