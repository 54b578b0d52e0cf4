"""Errors raised by engines."""
from __future__ import annotations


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
