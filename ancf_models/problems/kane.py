"""The spin-up beam of Kane, Ryan & Banerjee (1987): where linear FFR fails and ANCF does not.

A cantilever clamped to a hub whose rotation is prescribed: the hub spins up
smoothly to ``final_spin`` over ``spin_up_time`` and then turns steadily.  The
beam is stiffened by its centrifugal tension; a floating frame of reference
model with linear modes lacks that stiffening and diverges once the spin
passes its first bending frequency.
"""
from __future__ import annotations

from dataclasses import field

from ..model import checks
from ..model.laws import SpinUp
from ..model.mechanism import Beam, Clamp, Mechanism, PlacedBeam, RigidMotion
from ..model.outputs import AxialDisplacement, SlopeAngle, TransverseDeflection
from ..model.refs import NodeRef
from ..model.specification import Specification
from .paper import beam_of, warn_modes


class KaneBeam(Specification):
    """The beam of Kane, Ryan & Banerjee, the fields of every model built on it (:class:`SpinUpBeam`,
    :class:`~ancf_models.problems.hub.HubBeam`): L = 10 m, a = 4e-4 m^2, I = 2e-7 m^4,
    rho = 3000 kg/m^3, E = 7e10 N/m^2 (EA = 2.8e7 N, EI = 1.4e4 N m^2, rho a = 1.2 kg/m),
    10 elements, ``stiffness_damping`` (s) 0: undamped; ``modes`` deprecated (a DeprecationWarning; the
    FFR engine's option ``modes``, whose default for this beam is 10, docs/ffr.md)."""

    length: float = 10.0
    area: float = 4.0e-4
    second_moment_of_area: float = 2.0e-7
    density: float = 3000.0
    youngs_modulus: float = 7.0e10
    elements: int = 10
    modes: int | None = field(default=None, compare=False, repr=False)   # deprecated
    stiffness_damping: float = 0.0

    def __post_init__(self):
        warn_modes(self, self.modes)
        self.beam  # validates the beam fields

    @property
    def beam(self) -> Beam:
        """The beam."""
        return beam_of(self)


class SpinUpBeam(KaneBeam):
    """Kane's beam: L = 10 m, a = 4e-4 m^2, I = 2e-7 m^4, rho = 3000 kg/m^3, E = 7e10 N/m^2
    (EA = 2.8e7 N, EI = 1.4e4 N m^2, rho a = 1.2 kg/m), clamped at the hub's axis (hub
    radius 0) along +x, no gravity.

    ``final_spin`` (rad/s, default 6) reached in ``spin_up_time`` (s, default 15; 0:
    spinning rigidly at ``final_spin`` from the start) by the law
    :class:`~ancf_models.model.laws.SpinUp`; ``elements``,
    ``stiffness_damping`` (s, default 0: undamped) and the beam's fields as in
    :class:`~ancf_models.model.mechanism.Beam`.  Outputs: ``hub_angle``
    (rad, the clamp's slope direction), ``tip_deflection`` (m, the tip's displacement
    normal to the hub direction, in the hub frame) and ``tip_axial_displacement`` (m,
    along the hub direction, minus L).
    """

    final_spin: float = 6.0
    spin_up_time: float = 15.0

    kind = "spin-up-beam"
    #: Default end time (s) and sample interval (s) of a run.
    default_t_end = 20.0
    default_sample = 1e-2
    #: Default step (s) spinning up, chosen with the default mesh from the measured convergence
    #: (docs/spin-up.md) ...
    SPIN_UP_STEP = 1e-2
    #: ... and started at constant spin: the sudden start rings the beam's bending and axial
    #: modes, which the spin-up's step misses (docs/accuracy.md).
    CONSTANT_SPIN_STEP = 1e-4

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "final_spin", checks.real("final_spin", self.final_spin))
        object.__setattr__(self, "spin_up_time", checks.non_negative("spin_up_time", self.spin_up_time))

    @property
    def default_step(self) -> float:
        """The step (s) of a run when none is given: :attr:`SPIN_UP_STEP`, or
        :attr:`CONSTANT_SPIN_STEP` when ``spin_up_time`` is 0."""
        return self.SPIN_UP_STEP if self.spin_up_time > 0.0 else self.CONSTANT_SPIN_STEP

    def mechanism(self) -> Mechanism:
        """The spin-up beam as a mechanism description."""
        hub, tip = NodeRef("beam", 0), NodeRef("beam", -1)
        rigid = RigidMotion(angular_velocity=self.final_spin) if self.spin_up_time == 0.0 else None
        return Mechanism(
            beams=(PlacedBeam("beam", self.beam),),
            joints=(Clamp(hub, angle=SpinUp(self.final_spin, self.spin_up_time)),),
            outputs=(SlopeAngle("hub_angle", hub), TransverseDeflection("tip_deflection", hub, tip),
                     AxialDisplacement("tip_axial_displacement", hub, tip)),
            initial_motion=rigid)
