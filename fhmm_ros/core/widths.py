"""
A fitted model whose variances are all scaled by one factor: how wide recognition scores it.

EM fits each state's variance to the training performers. A library trained on several
people holds, in every variance, the differences between those people as well as each
one's own repetitions; how much of that width helps to tell motions apart for a person it
never saw is a calibration question (fhmm_ros.experiments.lopo chooses the factor on held-out
performers). Scaling a variance by c scales the squared scale of recognition's Student-t
(core.scoring) by c as well; means, transitions and the training are untouched.
"""
import copy
import math

import numpy as np


def check_factor(factor):
    """Return factor as a float, or raise ValueError unless it is finite and positive."""
    try:
        value = float(factor)
    except (TypeError, ValueError):
        value = math.nan
    if isinstance(factor, bool) or not (math.isfinite(value) and value > 0):
        raise ValueError(f'a variance scale must be a positive number, got {factor!r}')
    return value


def scaled_variances(model, factor):
    """Return a copy of a fitted model with every variance multiplied by factor."""
    factor = check_factor(factor)
    out = copy.deepcopy(model)
    out.covars_ = np.asarray(model.covars_, dtype=float) * factor
    return out
