"""An independent NumPy/SciPy solver for planar mechanisms of ANCF beams.

It takes its own plain description of the problem and imports only NumPy, SciPy and the
standard library:

- :mod:`.description`: the problem as frozen dataclasses (beams as meshes, rigid bodies,
  point masses, joints, loads with their time laws as plain callables) and the settings
  of a run (:class:`~.description.Integration`, :class:`~.description.LoadStepping`);
- :mod:`.element`: the beam element of sections 2-3 of the paper (eqs. 2, 8,
  12, 14 with the misprints corrected and its analytic tangent, 17, 19, 23,
  24), vectorised over elements;
- :mod:`.constraints`: the linear joints of section 4, eliminated once,
  ``q = q_ref + T z``;
- :mod:`.assembly`: the reduced equations ``M z'' = F(z, z', t)`` with a
  constant, banded mass matrix (:mod:`.banded`; products through :mod:`.operators`);
- :mod:`.residual`: that system's residual and tangent for Newton, evaluated in place;
- :mod:`.integrators`: fixed-step generalized-alpha, Radau IIA of order 5 with error control on
  banded matrices (:mod:`.radau`), or ``solve_ivp``;
- :mod:`.static`: equilibrium by Newton's method with load stepping;
- :mod:`.linear`: natural modes about the reference configuration;
- :mod:`.failure`: :class:`SolverFailure`, raised when a solve fails, and :class:`InvalidInput`
  (a ValueError), raised before solving when the problem or the options cannot be solved as given.

It imports nothing of the package :mod:`ancf_models` (and never Exudyn):
:class:`ancf_models.engines.reference_engine.ReferenceEngine` describes the package's mechanisms
for it (:mod:`ancf_models.engines.reference_engine.describe`) and puts it behind the package's
engine interface.  Its own tests, in ``tests/reference_solver/``, run without ancf_models.
"""
from .assembly import System
from .failure import InvalidInput, SolverFailure
from .integrators import integrate
from .static import solve_static

__all__ = ["InvalidInput", "System", "SolverFailure", "integrate", "solve_static"]
