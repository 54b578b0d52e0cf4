"""Input checks shared by every specification.

Each check raises :class:`~ancf_models.errors.BadInput` (a ValueError) naming the parameter and the allowed range,
so that bad input is rejected when a specification is made, before any
solver runs.  Checks of the file system (folders, writable files) are
:mod:`ancf_models.runtime.path_checks`, outside the model.
"""
from __future__ import annotations

import math
import numbers

from ..errors import PATH_SHOWN, SHOWN, BadInput, cut, nearest, shown

#: ``shown``, ``cut``, ``nearest`` and the limits on quoting are defined with the errors (:mod:`ancf_models.errors`) and
#: offered here with the checks that use them.
__all__ = ["PATH_SHOWN", "SHOWN", "cut", "nearest", "shown", "positive", "non_negative", "real", "integer_at_least",
           "vector2", "one_of"]


def positive(name: str, value) -> float:
    """Return ``value`` as float if it is a finite number > 0, else raise."""
    number = real(name, value)
    if not number > 0.0:
        raise BadInput(f"{name} must be a finite number > 0, got {shown(value)}")
    return number


def non_negative(name: str, value) -> float:
    """Return ``value`` as float if it is a finite number >= 0, else raise."""
    number = real(name, value)
    if not number >= 0.0:
        raise BadInput(f"{name} must be a finite number >= 0, got {shown(value)}")
    return number


def real(name: str, value) -> float:
    """Return ``value`` as float if it is a finite real number, else raise."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise BadInput(f"{name} must be a finite real number, got {shown(value)}")
    number = float(value)
    if not math.isfinite(number):
        raise BadInput(f"{name} must be a finite real number, got {shown(value)}")
    return number


def integer_at_least(name: str, value, minimum: int) -> int:
    """Return ``value`` if it is an integer >= ``minimum``, else raise.

    Floats with an integral value (``10.0``) are accepted; ``10.5`` is not.
    """
    if isinstance(value, bool):
        raise BadInput(f"{name} must be an integer >= {minimum}, got {shown(value)}")
    if isinstance(value, numbers.Integral):
        number = int(value)
    elif isinstance(value, numbers.Real) and math.isfinite(value) and float(value).is_integer():
        number = int(float(value))
    else:
        raise BadInput(f"{name} must be an integer >= {minimum}, got {shown(value)}")
    if number < minimum:
        raise BadInput(f"{name} must be an integer >= {minimum}, got {shown(value)}")
    return number


def vector2(name: str, value) -> tuple[float, float]:
    """Return ``value`` as a pair of finite floats, else raise."""
    try:
        x, y = value
    except (TypeError, ValueError):
        raise BadInput(f"{name} must be a pair (x, y) of finite numbers, got {shown(value)}") from None
    return real(f"{name}[0]", x), real(f"{name}[1]", y)


def one_of(name: str, value, allowed) -> str:
    """Return ``value`` if it is one of ``allowed``, else raise naming the choices."""
    if value not in allowed:
        choices = ", ".join(repr(a) for a in allowed)
        raise BadInput(f"{name} must be one of {choices}, got {shown(value)}")
    return value
