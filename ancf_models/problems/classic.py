"""Classic large-deformation benchmarks of planar beams, beside the paper's.

:class:`FlexiblePendulum`: the very flexible pendulum of Berzeri & Shabana ("Development of
simple models for the elastic forces in the absolute nodal co-ordinate formulation", Journal of
Sound and Vibration 235 (2000) 539-565), the large-deformation twin of the paper's pendulum: the
same section and density, 1.2 m long, E = 0.7 MPa, released horizontal under gravity.  It bends
so far (its tip passes within a few tenths of a metre of the pin's vertical) that a deflection
measured from the slope at the pin is ill-conditioned, so its outputs are the tip's position in
the global frame, which any code has (nodal slopes or not), and the chord angle.

:class:`RollUp`: a cantilever rolled up by an end moment, the first check of a beam element
for large rotations (e.g. Simo & Vu-Quoc, "A three-dimensional finite-strain rod model. Part II",
Computer Methods in Applied Mechanics and Engineering 58 (1986) 79-116, section 7.1).  Under a
moment M at its free end a shear-rigid beam bends to a circular arc of curvature M / (E I) with no
axial strain (the axial force is zero everywhere): at M = 2 pi E I / L the beam is a full circle
and its tip is back at the clamp.  The exact tip displacements are :func:`rolled_up_tip`.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..model import checks
from ..model.laws import Constant
from ..model.mechanism import Clamp, Mechanism, Moment, PlacedBeam
from ..model.outputs import ChordAngle, Coordinate, Displacement
from ..model.refs import NodeRef
from .paper import ClampedBeam, Pendulum


class FlexiblePendulum(Pendulum):
    """The very flexible pendulum of Berzeri & Shabana (2000): the paper's pendulum (a beam
    released from rest along +x, pinned at x = 0, falling under gravity along -y) with their
    length 1.2 m and Young's modulus 0.7e6 N/m^2 (section 0.0018 m^2, 1.215e-8 m^4, 5540 kg/m^3
    as the paper's), on 32 elements by default.  Every field as :class:`Pendulum`'s.

    Outputs: ``angle`` (rad, the chord from the pin to the tip, as the pendulum's), ``tip_x`` and
    ``tip_y`` (m, the tip's position in the global frame, the pin at the origin).
    """

    length: float = 1.2
    youngs_modulus: float = 0.7e6
    elements: int = 32

    kind = "flexible-pendulum"

    def mechanism(self) -> Mechanism:
        """The pendulum's mechanism with the tip's global position as its outputs."""
        pin, tip = NodeRef("beam", 0), NodeRef("beam", -1)
        return dataclasses.replace(super().mechanism(), outputs=(
            ChordAngle("angle", pin, tip), Coordinate("tip_x", tip, axis=0), Coordinate("tip_y", tip, axis=1)))


class RollUp(ClampedBeam):
    """A cantilever clamped at the origin along +x, rolled up by a moment at its free end.

    The moment is ``turns`` 2 pi E I / L (N m, counter-clockwise positive): ``turns`` = 1 rolls the
    beam into a full circle of radius L / (2 pi).  The beam's fields and defaults are
    :class:`~ancf_models.problems.paper.ClampedBeam`'s (steel, 1 m, square 10 mm section, 16
    elements).  Outputs ``tip_x_displacement`` and ``tip_y_displacement`` (m, from the undeformed
    tip, global axes; at one turn -L and 0).  A static case: its load path is labelled by the turns,
    the load factors times ``turns``.
    """

    turns: float = 1.0

    kind = "roll-up"

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "turns", checks.non_negative("turns", self.turns))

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
