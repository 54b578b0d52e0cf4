"""How the solver reports that it failed."""
from __future__ import annotations


class SolverFailure(RuntimeError):
    """A solve failed, diverged or produced non-finite values.

    ``time`` is the simulated time (s) reached (or the load factor of a static
    solve), ``cause`` what went wrong, in one line.  The package's reference
    engine turns it into its own error (``ancf_models.errors.SimulationError``).
    """

    def __init__(self, time: float, cause: str):
        self.time, self.cause = float(time), cause
        super().__init__(f"failed at t = {time:.6g}: {cause}")
