"""Classic large-deformation benchmarks of planar beams, beside the paper's.

:class:`RollUp`: a cantilever rolled up by an end moment, the first check of a beam element
for large rotations (e.g. Simo & Vu-Quoc, "A three-dimensional finite-strain rod model. Part II",
Computer Methods in Applied Mechanics and Engineering 58 (1986) 79-116, section 7.1).  Under a
moment M at its free end a shear-rigid beam bends to a circular arc of curvature M / (E I) with no
axial strain (the axial force is zero everywhere): at M = 2 pi E I / L the beam is a full circle
and its tip is back at the clamp.  The exact tip displacements are :func:`rolled_up_tip`.
"""
from __future__ import annotations

import math

import numpy as np

from ..model import checks
from ..model.laws import Constant
from ..model.mechanism import Beam, Clamp, Mechanism, Moment, PlacedBeam
from ..model.outputs import Displacement
from ..model.refs import NodeRef
from ..model.specification import Specification
from .paper import beam_of


class RollUp(Specification):
    """A cantilever clamped at the origin along +x, rolled up by a moment at its free end.

    The moment is ``turns`` 2 pi E I / L (N m, counter-clockwise positive): ``turns`` = 1 rolls the
    beam into a full circle of radius L / (2 pi).  Defaults: steel (E = 2.1e11 N/m^2, 7850 kg/m^3),
    1 m long, square 10 mm section, 16 elements.  Outputs ``tip_x_displacement`` and
    ``tip_y_displacement`` (m, from the undeformed tip, global axes; at one turn -L and 0).  A
    static case: its load path is labelled by the turns, the load factors times ``turns``.
    """

    length: float = 1.0
    area: float = 1.0e-4
    second_moment_of_area: float = 1.0e-8 / 12.0
    density: float = 7850.0
    youngs_modulus: float = 2.1e11
    elements: int = 16
    turns: float = 1.0

    kind = "roll-up"

    def __post_init__(self):
        self.beam  # validates the beam fields
        object.__setattr__(self, "turns", checks.non_negative("turns", self.turns))

    @property
    def beam(self) -> Beam:
        """The rolled-up beam."""
        return beam_of(self)

    def load_path(self) -> tuple[str, float]:
        """The load path is labelled by the turns: the load factors times ``turns``."""
        return "turns", self.turns

    @property
    def tip_moment(self) -> float:
        """M = turns 2 pi E I / L (N m), counter-clockwise."""
        return self.turns * 2.0 * math.pi * self.beam.bending_stiffness / self.length

    def mechanism(self) -> Mechanism:
        """The rolled-up cantilever as a mechanism description."""
        tip = NodeRef("beam", -1)
        return Mechanism(
            beams=(PlacedBeam("beam", self.beam),),
            joints=(Clamp(NodeRef("beam", 0)),),
            loads=(Moment(tip, Constant(self.tip_moment)),),
            outputs=(Displacement("tip_x_displacement", tip, axis=0),
                     Displacement("tip_y_displacement", tip, axis=1)))


def rolled_up_tip(length: float, turns) -> tuple:
    """The exact tip displacements (m) ``(x, y)`` from the undeformed tip of a cantilever of
    ``length`` (m) along +x rolled up by ``turns`` (array-like; the moment over 2 pi E I / L): an arc
    of angle ``phi = 2 pi turns``, ``x = L (sin(phi) / phi - 1)``, ``y = L (1 - cos(phi)) / phi``
    (both 0 at no load)."""
    phi = 2.0 * math.pi * np.asarray(turns, dtype=float)
    small = np.abs(phi) < 1e-8
    safe = np.where(small, 1.0, phi)
    x = np.where(small, -phi**2 / 6.0, np.sin(safe) / safe - 1.0)
    y = np.where(small, phi / 2.0, (1.0 - np.cos(safe)) / safe)
    return length * x, length * y


def roll_up_exact(spec: RollUp, load_values) -> dict:
    """:func:`rolled_up_tip` of ``spec`` at each value of its load path ``load_values`` (turns), as
    its outputs: ``{"tip_x_displacement": ..., "tip_y_displacement": ...}`` (m)."""
    x, y = rolled_up_tip(spec.length, load_values)
    return {"tip_x_displacement": x, "tip_y_displacement": y}
