"""The floating frame of reference formulation (FFR, section 5 of the paper) as an engine.

Each beam is a flexible body: a frame (``R``, ``theta``, eq. 31 and 34) and
modal elastic coordinates; the beam's own ANCF mesh, expressed in its frame,
is the finite-element model, and eq. 43 gives the global nodal coordinates,
so that the mass matrix and the quadratic velocity terms follow from the
constant mass matrix of eq. 8 and every output is defined as for the ANCF
engines.  Reference conditions: a beam with a node fixed to ground (a pin or a
clamp) has its frame clamped there (position and slope direction: the
paper's pendulum, "rigidly attached to its end at the pin joint"), any other
beam the chord frame of eq. 39-41 (both end nodes on the frame's x axis: the
connecting rod, pinned at both ends).  Joints stay constraints with
multipliers (index-3 generalized-alpha).

- :mod:`.options`: ``modes``, ``stiffening`` ("geometric" or "none"), ...;
- :mod:`.body`: one body: reference conditions, modes, eq. 43, mass matrices
  (eq. 8 route and eq. 35 route), geometric stiffness;
- :mod:`.system`: the mechanism's bodies, joints, loads and residual;
- :mod:`.solver`: generalized-alpha at index 3, statics;
- :mod:`.run`: :class:`FFREngine`.
"""
from .run import FFREngine

__all__ = ["FFREngine"]
