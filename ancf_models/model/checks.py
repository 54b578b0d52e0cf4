"""Input checks shared by every specification.

Each check raises ``ValueError`` naming the parameter and the allowed range,
so that bad input is rejected when a specification is made, before any
solver runs.  Checks of the file system (folders, writable files) are
:mod:`ancf_models.runtime.path_checks`, outside the model.
"""
from __future__ import annotations

import math
import numbers
import reprlib

from ..errors import BadInput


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


#: The most characters of a bad value that an error message quotes (of a path: PATH_SHOWN).
SHOWN = 60
PATH_SHOWN = 200


def shown(value, limit: int = SHOWN) -> str:
    """``repr(value)``, cut to its first ``limit`` characters (marked with "...") when longer, so
    that an error message never repeats a long bad value in full; a long or deeply nested list,
    tuple or dict is not even built in full."""
    text = repr(value[:limit + 1]) if isinstance(value, (str, bytes)) else _SHORT.repr(value)
    return text if len(text) <= limit else text[:limit - 3] + "..."


def cut(text: str, limit: int = SHOWN) -> str:
    """``text`` as it is, or its first ``limit`` characters (marked with "...") when longer: for
    text an error message shows bare (a key path, a list of names)."""
    text = text if len(text) <= limit else text[:limit - 3] + "..."
    return text if text.isprintable() else repr(text)[1:-1]     # control characters escaped


def _short_repr():
    short = reprlib.Repr()
    short.maxlevel, short.maxstring, short.maxother, short.maxlong = 3, SHOWN, SHOWN, SHOWN
    short.maxlist = short.maxtuple = short.maxdict = short.maxset = 6
    return short


_SHORT = _short_repr()
