"""An independent NumPy/SciPy solver for planar mechanisms of ANCF beams.

- :mod:`.element`: the beam element of sections 2-3 of the paper (eqs. 2, 8,
  12, 14 with the misprints corrected and its analytic tangent, 17, 19, 23,
  24), vectorised over elements;
- :mod:`.constraints`: the linear joints of section 4, eliminated once,
  ``q = q_ref + T z``;
- :mod:`.assembly`: the reduced equations ``M z'' = F(z, z', t)`` with a
  constant, banded mass matrix (:mod:`.banded`);
- :mod:`.integrators`: fixed-step generalized-alpha, or ``solve_ivp``;
- :mod:`.static`: equilibrium by Newton's method with load stepping.

It does not use Exudyn; :class:`ancf_models.engines.reference_engine.ReferenceEngine`
puts it behind the package's engine interface.
"""
from .assembly import System
from .integrators import integrate
from .static import solve_static

__all__ = ["System", "integrate", "solve_static"]
