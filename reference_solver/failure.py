"""How the solver reports that it failed, or that what it was given cannot be solved."""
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


class InvalidInput(ValueError):
    """The problem or the options cannot be solved as given (an unknown option, a value outside its
    range, a joint or load the solver does not have, a mechanism without free coordinates), raised
    before anything is integrated.  The package's reference engine turns it into its own bad input
    (``ancf_models.errors.BadInput``); a ValueError of any other kind from inside the solver is a
    failure of the solver, not of its input."""
