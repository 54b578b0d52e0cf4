"""A flexible beam on a hub with inertia, driven by a torque: the free counterpart of the spin-up
beam (:mod:`.kane`), whose hub angle is prescribed instead.

Kane's beam is clamped to the rim of a rigid hub that turns freely on a pin at its centre.  A
torque on the hub spins it up and stops at a cut-off time; afterwards hub and beam coast, keeping
their angular momentum, while the beam vibrates in its centrifugal field.
"""
from __future__ import annotations

from ..model import checks
from ..model.laws import Constant, ExponentialRise, Piecewise
from ..model.mechanism import ClampToBody, Mechanism, Moment, PinToGround, PlacedBeam, RigidBody
from ..model.outputs import AngularVelocity, BodyAngle, TransverseDeflection
from ..model.refs import BodyPoint, NodeRef
from .kane import KaneBeam


class HubBeam(KaneBeam):
    """Kane's beam (L = 10 m, a = 4e-4 m^2, I = 2e-7 m^4, rho = 3000 kg/m^3, E = 7e10 N/m^2,
    10 elements) clamped along +x to the rim of a hub of radius ``hub_radius`` (m), mass
    ``hub_mass`` (kg) and moment of inertia ``hub_inertia`` (kg m^2) about its centre (by default a
    uniform disc of 0.5 m, 800 kg, 100 kg m^2, a fifth of the beam's 460 kg m^2 about the axis),
    which is pinned to ground at the origin; no gravity.

    The torque on the hub (N m, counter-clockwise) is ``torque (1 - exp(-t / torque_time_constant))``
    up to ``torque_cutoff`` (s) and zero after.  ``elements``,
    ``stiffness_damping`` (s) and the beam's fields as in :class:`~ancf_models.model.mechanism.Beam`.
    Outputs: ``hub_angle`` (rad), ``hub_rate`` (rad/s) and ``tip_deflection`` (m, the tip's
    displacement normal to the beam's root slope, in the frame clamped to the hub).
    """

    hub_radius: float = 0.5
    hub_mass: float = 800.0
    hub_inertia: float = 100.0
    torque: float = 200.0
    torque_time_constant: float = 1.0
    torque_cutoff: float = 4.0

    kind = "hub-beam"
    #: Default end time (s), step (s) and sample interval (s) of a run (docs/rigid-bodies.md).
    default_t_end = 8.0
    default_step = 1e-2
    default_sample = 1e-2

    def __post_init__(self):
        super().__post_init__()
        self.hub   # and the hub's
        object.__setattr__(self, "hub_radius", checks.non_negative("hub_radius", self.hub_radius))
        object.__setattr__(self, "torque", checks.real("torque", self.torque))
        for name in ("torque_time_constant", "torque_cutoff"):
            object.__setattr__(self, name, checks.positive(name, getattr(self, name)))

    @property
    def hub(self) -> RigidBody:
        """The hub, centred at the origin."""
        return RigidBody("hub", self.hub_mass, self.hub_inertia)

    def torque_law(self):
        """The torque's law (N m against time in s)."""
        return Piecewise((ExponentialRise(self.torque, self.torque_time_constant), Constant(0.0)),
                         (self.torque_cutoff,))

    def mechanism(self) -> Mechanism:
        """The hub and beam as a mechanism description."""
        root, tip = NodeRef("beam", 0), NodeRef("beam", -1)
        return Mechanism(
            beams=(PlacedBeam("beam", self.beam, start=(self.hub_radius, 0.0)),), bodies=(self.hub,),
            joints=(PinToGround(BodyPoint("hub")), ClampToBody(root, BodyPoint("hub", (self.hub_radius, 0.0)))),
            loads=(Moment(BodyPoint("hub"), self.torque_law()),),
            outputs=(BodyAngle("hub_angle", "hub"), AngularVelocity("hub_rate", "hub"),
                     TransverseDeflection("tip_deflection", root, tip)))
