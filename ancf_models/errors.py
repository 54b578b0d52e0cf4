"""The package's two kinds of failure: bad input and a failed simulation.

- :class:`BadInput` (a ``ValueError``): the input cannot be run, found by the package's checks
  before any solver runs (a parameter outside its range, an unknown name, a file that cannot be
  written); its message names the parameter and the allowed range.
- :class:`SimulationError`: a solver failed, diverged, was cut short or produced non-finite values;
  any other exception raised inside an engine (a ValueError of NumPy, SciPy or Exudyn included)
  reaches the user as one, as an internal error (:meth:`ancf_models.engines.base.Engine.run`).
"""
from __future__ import annotations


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
