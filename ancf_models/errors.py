"""The package's two kinds of failure: bad input and a failed simulation.

- :class:`BadInput` (a ``ValueError``): the input cannot be run, found by the package's checks
  before any solver runs (a parameter outside its range, an unknown name, a file that cannot be
  written); its message names the parameter and the allowed range.
- :class:`SimulationError`: a solver failed, diverged, was cut short or produced non-finite values;
  any other exception raised inside an engine (a ValueError of NumPy, SciPy or Exudyn included)
  reaches the user as one, as an internal error (:meth:`ancf_models.engines.base.Engine.run`).
"""
from __future__ import annotations

import difflib
import reprlib


class BadInput(ValueError):
    """Input the package refuses, raised by its checks before anything runs; the message names the
    parameter (or key path, or command-line argument) and the value or the allowed range."""


class SimulationError(RuntimeError):
    """A solver failed, diverged, was cut short or produced non-finite values.

    ``engine`` names the engine, ``time`` the simulated time (s) reached (or the
    load factor of a static solve; None when not known), ``cause`` what went wrong.
    No result is returned alongside it.
    """

    def __init__(self, engine: str, time: float | None, cause: str):
        self.engine, self.time, self.cause = engine, time, cause
        where = "" if time is None else f" at t = {time:.6g}"
        super().__init__(f"{engine} engine failed{where}: {cause}")

    def __reduce__(self):
        # rebuilt from its three fields (the default would pass only the message): a failure in
        # a worker process reaches the parent as itself, not as a broken pool
        return type(self), (self.engine, self.time, self.cause)


# ---------------------------------------------------------------- quoting a bad value
#: The most characters of a bad value that an error message quotes (of a path: PATH_SHOWN).
SHOWN = 60
PATH_SHOWN = 200


def shown(value, limit: int = SHOWN) -> str:
    """``repr(value)``, cut to its first ``limit`` characters (marked with "...") when longer, so
    that an error message never repeats a long bad value in full; a long or deeply nested list,
    tuple or dict is not even built in full."""
    text = repr(value[:limit + 1]) if isinstance(value, (str, bytes)) else _SHORT.repr(value)
    return text if len(text) <= limit else text[:limit - 3] + "..."


def nearest(value, choices) -> str:
    """`` (did you mean 'pendulum'?)``: the nearest of ``choices`` to the text ``value``
    (:func:`difflib.get_close_matches`), to end a message refusing ``value``; empty where none is near."""
    if not isinstance(value, str):
        return ""
    found = difflib.get_close_matches(value[:SHOWN], [str(c) for c in choices], n=1, cutoff=0.6)
    return f" (did you mean {found[0]!r}?)" if found else ""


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
