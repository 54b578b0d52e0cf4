"""The floating frame of reference formulation (FFR, section 5 of the paper) as an engine.

Each beam is a flexible body: a frame (``R``, ``theta``, eq. 31 and 34) and
modal elastic coordinates, the lowest bending modes of the beam's own linear
mesh in its frame; eq. 43 gives the global nodal coordinates, so that every
output is defined as for the ANCF engines, and the inertia shape integrals of
eq. 35, computed once, give the mass matrix and the quadratic velocity terms.
Reference conditions: a beam with a node fixed to ground (a pin or a clamp) has
its frame clamped there (position and slope direction: the paper's pendulum,
"rigidly attached to its end at the pin joint"), any other beam the chord frame
of eq. 39-41 (the connecting rod, pinned at both ends).  Joints stay
constraints with multipliers (index-3 generalized-alpha, analytic Jacobian).
Geometric stiffening (the default) comes from every axial load through the
shortening of bending (:mod:`.stiffening`); every run measures how far it went
outside the small-deformation range of its modes.

- :mod:`.options`: ``modes``, ``stiffening`` ("geometric" or "none"), ...;
- :mod:`.beam`: the linear beam's element matrices;
- :mod:`.body`: one body: reference conditions, modes, eq. 43, the invariants,
  unit-load geometric matrices;
- :mod:`.points`: where joints and loads act; the joints' rows and the loads;
- :mod:`.stiffening`: what ``"geometric"`` includes;
- :mod:`.system`: the mechanism's bodies and their layout;
- :mod:`.residual` and :mod:`.jacobian`: the equations and their Jacobian;
- :mod:`.solver`: generalized-alpha at index 3, statics;
- :mod:`.run`: :class:`FFREngine`.
"""
from .run import FFREngine

__all__ = ["FFREngine"]
