"""An independent NumPy/SciPy solver for planar mechanisms of ANCF beams.

- :mod:`.element`: the beam element of sections 2-3 of the paper (eqs. 2, 8,
  12, 14 with the misprints corrected and its analytic tangent, 17, 19, 23,
  24), vectorised over elements;
- :mod:`.constraints`: the linear joints of section 4, eliminated once,
  ``q = q_ref + T z``;
- :mod:`.assembly`: the reduced equations ``M z'' = F(z, z', t)`` with a
  constant, banded mass matrix (:mod:`.banded`; products through :mod:`.operators`);
- :mod:`.residual`: that system's residual and tangent for Newton, evaluated in place;
- :mod:`.integrators`: fixed-step generalized-alpha, or ``solve_ivp``;
- :mod:`.static`: equilibrium by Newton's method with load stepping;
- :mod:`.linear`: natural modes about the reference configuration;
- :mod:`.failure`: :class:`SolverFailure`, raised when a solve fails.

Of the package :mod:`ancf_models` it uses only the model description
(:mod:`ancf_models.model`), and it never imports Exudyn; :class:`ancf_models.engines.reference_engine.ReferenceEngine`
puts it behind the package's engine interface.
"""
from .assembly import System
from .failure import SolverFailure
from .integrators import integrate
from .static import solve_static

__all__ = ["System", "SolverFailure", "integrate", "solve_static"]
