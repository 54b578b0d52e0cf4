"""The paper's benchmarks as specifications: validated dataclasses whose
defaults are the paper's values (section 6), each turned into a
:class:`~ancf_models.model.mechanism.Mechanism` by :meth:`mechanism`; each is a
:class:`~ancf_models.model.specification.Specification`.

The paper's parameter values live here and nowhere else.
"""
from __future__ import annotations

import dataclasses
import warnings
from dataclasses import field

from ..errors import BadInput
from ..model import checks
from ..model.laws import Constant, ExponentialRise, Piecewise
from ..model.mechanism import (
    MODES_DEPRECATED,
    Beam,
    Clamp,
    Mechanism,
    Moment,
    Pin,
    PinToGround,
    PlacedBeam,
    PointForce,
    PointMass,
    RigidBody,
    Slider,
)
from ..model.outputs import ChordAngle, ChordDeflection, Coordinate, Displacement, TransverseDeflection
from ..model.refs import BeamPoint, BodyPoint, NodeRef
from ..model.specification import Specification

#: Standard gravity (m/s^2), the pendulum's default.
STANDARD_GRAVITY = 9.81


def beam_of(spec: Specification) -> Beam:
    """The :class:`~ancf_models.model.mechanism.Beam` of a one-beam specification, from those of
    its fields that a Beam has (the others keep the Beam's defaults; a deprecated ``modes``, which
    the specification warned of, carried without a second warning)."""
    own = {f.name for f in dataclasses.fields(spec)}
    given = {f.name: getattr(spec, f.name) for f in dataclasses.fields(Beam) if f.name in own}
    modes = given.pop("modes", None)
    return Beam(**given).carrying(modes)


def warn_modes(spec: Specification, modes) -> None:
    """The :class:`DeprecationWarning` of a specification's deprecated ``modes`` field, when it is set."""
    if modes is not None:
        warnings.warn(MODES_DEPRECATED.format(field=f"{type(spec).__name__}.modes"), DeprecationWarning,
                      stacklevel=4)


def paper_crank() -> Beam:
    """The crankshaft of section 6.2: 3 elements (3 modes in the FFR engine by default: its option
    ``modes``, docs/ffr.md)."""
    return Beam(length=0.152, area=7.854e-5, second_moment_of_area=4.909e-10,
                density=2770.0, youngs_modulus=1.0e9, elements=3)


def paper_rod() -> Beam:
    """The connecting rod of section 6.2: the crank's section and density, E = 0.5e8; 8 elements
    (5 modes in the FFR engine by default)."""
    return dataclasses.replace(paper_crank(), length=0.304, youngs_modulus=0.5e8, elements=8)


class Pendulum(Specification):
    """The free-falling flexible pendulum of section 6.1.

    A beam released from rest along +x, pinned at x = 0 (position only),
    falling under gravity (m/s^2) along -y.  Beam fields as in
    :class:`~ancf_models.model.mechanism.Beam`.  ``initial_angle`` (rad, default 0:
    horizontal as in the paper) turns the straight, stress-free beam about
    the pin before release, counter-clockwise positive (-pi/2 hangs down).
    ``modes``: deprecated (a DeprecationWarning; the FFR engine's option ``modes``, whose default
    for the pendulum's beam is the paper's 10, docs/ffr.md).  ``tip_mass`` (kg, >= 0; default 0, the paper's case): a
    :class:`~ancf_models.model.mechanism.PointMass` at the tip (a payload); with one, the
    specification's name is ``pendulum-tip-mass``.
    Outputs: ``angle`` (rad; it starts at ``initial_angle`` wrapped into
    (-pi, pi]) and
    ``tip_deflection`` (m), see :mod:`ancf_models.model.outputs`.
    """

    length: float = 0.4
    area: float = 0.0018
    second_moment_of_area: float = 1.215e-8
    density: float = 5540.0
    youngs_modulus: float = 1.0e9
    elements: int = 10
    gravity: float = STANDARD_GRAVITY
    initial_angle: float = 0.0
    modes: int | None = field(default=None, compare=False, repr=False)   # deprecated
    tip_mass: float = 0.0

    kind = "pendulum"
    #: Default end time (s) of a run.
    default_t_end = 1.0

    @property
    def name(self) -> str:
        """``pendulum``, or ``pendulum-tip-mass`` with a tip mass."""
        return f"{self.kind}-tip-mass" if self.tip_mass else self.kind

    def __post_init__(self):
        warn_modes(self, self.modes)
        self.beam  # validates the beam fields
        object.__setattr__(self, "gravity", checks.real("gravity", self.gravity))
        object.__setattr__(self, "initial_angle", checks.real("initial_angle", self.initial_angle))
        object.__setattr__(self, "tip_mass", checks.non_negative("tip_mass", self.tip_mass))

    @property
    def beam(self) -> Beam:
        """The pendulum's beam."""
        return beam_of(self)

    def mechanism(self) -> Mechanism:
        """The pendulum as a mechanism description."""
        pin, tip = NodeRef("beam", 0), NodeRef("beam", -1)
        return Mechanism(
            beams=(PlacedBeam("beam", self.beam, angle=self.initial_angle),),
            joints=(PinToGround(pin),),
            gravity=(0.0, -self.gravity),
            outputs=(ChordAngle("angle", pin, tip),
                     TransverseDeflection("tip_deflection", pin, tip)),
            point_masses=(PointMass(tip, self.tip_mass),) if self.tip_mass else ())


#: Moment laws of section 6.2 by name.
MOMENT_LAWS = ("eq45", "eq46")
#: Radius of gyration (m) of the slider block of a slider-crank with a slider of mass: its
#: moment of inertia is ``slider_mass * SLIDER_GYRATION**2`` (it turns freely on its pin, so the
#: value does not change the motion).
SLIDER_GYRATION = 0.01


class SliderCrank(Specification):
    """The flexible slider-crank of section 6.2.

    Crank and rod start collinear along +x; the crank is pinned to ground at
    the origin, its tip pinned to the rod's start (slopes independent), the
    rod's end on a massless slider on the x axis.  A moment (N m,
    counter-clockwise) at the crank's ground end drives it:
    ``moment = "eq45"``: ``M0 (1 - exp(-t / tau))``; ``"eq46"``: the same for
    t <= t_c, zero after.  ``moment_amplitude`` M0 (N m),
    ``moment_time_constant`` tau (s), ``moment_cutoff`` t_c (s), ``gravity``
    (m/s^2) along -y, none by default.  ``slider_mass`` (kg, >= 0; default 0: the paper's
    massless slider): a slider block of that mass, a :class:`~ancf_models.model.mechanism.RigidBody`
    ``slider`` on the guide, pinned to the rod's end (name ``slider-crank-eq45-slider-mass``).
    Outputs ``crank_angle`` (rad), ``slider_x`` (m) and ``rod_midpoint_deflection`` (m).
    """

    crank: Beam = field(default_factory=paper_crank)
    rod: Beam = field(default_factory=paper_rod)
    moment: str = "eq45"
    moment_amplitude: float = 0.01
    moment_time_constant: float = 0.167
    moment_cutoff: float = 0.7
    gravity: float = 0.0
    slider_mass: float = 0.0

    kind = "slider-crank"
    #: Default end time (s) of a run.
    default_t_end = 2.0

    @property
    def name(self) -> str:
        """``slider-crank-eq45`` or ``slider-crank-eq46``: the kind and the moment law (and
        ``-slider-mass`` with a slider of mass)."""
        return f"{self.kind}-{self.moment}" + ("-slider-mass" if self.slider_mass else "")

    def __post_init__(self):
        for name in ("crank", "rod"):
            if not isinstance(getattr(self, name), Beam):
                raise BadInput(f"{name} must be a Beam, got {getattr(self, name)!r}")
        checks.one_of("moment", self.moment, MOMENT_LAWS)
        object.__setattr__(self, "moment_amplitude", checks.real("moment_amplitude", self.moment_amplitude))
        object.__setattr__(self, "moment_time_constant",
                           checks.positive("moment_time_constant", self.moment_time_constant))
        object.__setattr__(self, "moment_cutoff", checks.positive("moment_cutoff", self.moment_cutoff))
        object.__setattr__(self, "gravity", checks.real("gravity", self.gravity))
        object.__setattr__(self, "slider_mass", checks.non_negative("slider_mass", self.slider_mass))

    def moment_law(self):
        """The driving moment's law (N m against time in s)."""
        rise = ExponentialRise(self.moment_amplitude, self.moment_time_constant)
        if self.moment == "eq45":
            return rise
        return Piecewise((rise, Constant(0.0)), (self.moment_cutoff,))

    def mechanism(self) -> Mechanism:
        """The slider-crank as a mechanism description."""
        crank = PlacedBeam("crank", self.crank)
        rod = PlacedBeam("rod", self.rod, start=(self.crank.length, 0.0))
        rod_start, rod_end = NodeRef("rod", 0), NodeRef("rod", -1)
        slider: NodeRef | BodyPoint = rod_end
        bodies: tuple[RigidBody, ...] = ()
        if self.slider_mass:
            block = RigidBody("slider", self.slider_mass, self.slider_mass * SLIDER_GYRATION**2,
                              position=(self.crank.length + self.rod.length, 0.0))
            slider, bodies = BodyPoint("slider"), (block,)
        return Mechanism(
            beams=(crank, rod), bodies=bodies,
            joints=(PinToGround(NodeRef("crank", 0)),
                    Pin(NodeRef("crank", -1), rod_start),
                    Slider(slider, direction=0.0)) + ((Pin(rod_end, slider),) if bodies else ()),
            loads=(Moment(NodeRef("crank", 0), self.moment_law()),),
            gravity=(0.0, -self.gravity),
            outputs=(ChordAngle("crank_angle", NodeRef("crank", 0), NodeRef("crank", -1)),
                     Coordinate("slider_x", rod_end, axis=0),
                     ChordDeflection("rod_midpoint_deflection", rod_start, rod_end,
                                     BeamPoint("rod", 0.5))))


class ClampedBeam(Specification):
    """A beam clamped at the origin along +x, of steel by default (E = 2.1e11 N/m^2, 7850 kg/m^3), 1 m
    long, square 10 mm section, 16 elements: the fields the static benchmarks share (:class:`Cantilever`,
    :class:`~ancf_models.problems.classic.RollUp`), each adding its load."""

    length: float = 1.0
    area: float = 1.0e-4
    second_moment_of_area: float = 1.0e-8 / 12.0
    density: float = 7850.0
    youngs_modulus: float = 2.1e11
    elements: int = 16

    def __post_init__(self):
        self.beam  # validates the beam fields

    @property
    def beam(self) -> Beam:
        """The clamped beam."""
        return beam_of(self)


class Cantilever(ClampedBeam):
    """A cantilever clamped at the origin along +x under a dead tip force along -y.

    The large-deflection static benchmark with an exact answer, the elastica
    (:mod:`ancf_models.problems.elastica`): ``load_parameter`` = P L^2 / (E I).
    The beam's fields and defaults are :class:`ClampedBeam`'s (steel, 1 m, square 10 mm
    section, 16 elements).  Outputs ``tip_x_displacement`` and
    ``tip_y_displacement`` (m, from the undeformed tip, global axes; both
    negative under load).
    """

    load_parameter: float = 10.0

    kind = "cantilever"

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "load_parameter", checks.non_negative("load_parameter", self.load_parameter))

    def load_path(self) -> tuple[str, float]:
        """The load path is labelled by the load parameter: the load factors times ``load_parameter``."""
        return "load_parameter", self.load_parameter

    @property
    def tip_force(self) -> float:
        """P = load_parameter E I / L^2 (N), acting along -y."""
        return self.load_parameter * self.beam.bending_stiffness / self.length**2

    def mechanism(self) -> Mechanism:
        """The cantilever as a mechanism description."""
        tip = NodeRef("beam", -1)
        return Mechanism(
            beams=(PlacedBeam("beam", self.beam),),
            joints=(Clamp(NodeRef("beam", 0)),),
            loads=(PointForce(tip, (0.0, -self.tip_force)),),
            outputs=(Displacement("tip_x_displacement", tip, axis=0),
                     Displacement("tip_y_displacement", tip, axis=1)))
