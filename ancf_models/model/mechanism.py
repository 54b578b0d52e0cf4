"""A planar mechanism of straight ANCF beams, described as data.

The description says *what* the mechanism is (beams, rigid bodies and point masses, joints,
loads, outputs);
an engine (:mod:`ancf_models.engines`) decides *how* to form and solve its
equations.  Nothing here imports a solver.

Conventions: SI units; the plane is x-y with gravity usually along -y; angles
in rad, counter-clockwise positive; every beam is straight and stress-free in
its reference configuration, which is also the initial configuration (at
rest, or in the rigid motion ``Mechanism.initial_motion``).  Beam ``b`` with ``n`` elements has
nodes ``0 .. n``; each node carries
the ANCF coordinates ``[x, y, dx/ds, dy/ds]`` (position and slope, the slope
a unit vector along the beam in the reference configuration).  Rigid bodies and point
masses are :mod:`~ancf_models.model.bodies`, joints :mod:`~ancf_models.model.joints` (both re-exported here).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import field, fields
from typing import Union

import numpy as np

from ..errors import BadInput
from . import checks
from .bodies import PointMass, RigidBody, frame_point
from .input_limits import MAX_ELEMENTS, MAX_NAME
from .joints import JOINTS, Clamp, ClampToBody, Joint, Pin, PinToGround, Slider, joined
from .kinematics import point_position
from .laws import LAWS, Constant, Law, breakpoints, evaluate
from .outputs import OUTPUTS, check_output
from .places import check_coincide, check_resolution
from .redundancy import check_redundant_body_joints, check_redundant_joints
from .refs import BeamPoint, BodyPoint, BodyRef, NodeRef
from .specification import Specification
from .values import Value

#: The warning of a deprecated ``modes`` (``field``: where it was given).
MODES_DEPRECATED = ("{field} is deprecated: the FFR's modes are its engine option, options={{'modes': n}} or "
                    "{{'modes': {{beam name: n}}}} (--option modes=N, modes.BEAM=N); docs/ffr.md")


class Beam(Value):
    """Material and mesh of one straight beam.

    length (m), area (m^2), second_moment_of_area (m^4), density (kg/m^3),
    youngs_modulus (N/m^2), elements (number of equal finite elements, >= 1),
    stiffness_damping (s, >= 0, default 0: undamped as in the paper): a
    strain-rate (Kelvin-Voigt) damping, the axial force gets
    ``stiffness_damping * E a * d(strain)/dt`` and the bending moment
    ``stiffness_damping * E I * d(curvature)/dt``.
    modes: deprecated (a :class:`DeprecationWarning` when given): the FFR's modes are its engine
    option, ``options={"modes": {beam name: n}}`` (docs/ffr.md); a beam's ``modes`` is still taken by
    the FFR where the run's options do not set them, but it is not part of the beam: it is neither
    compared, hashed nor shown, so two beams that differ only in it are equal.
    At most :data:`~ancf_models.model.input_limits.MAX_ELEMENTS` elements (in a whole mechanism too).
    """

    length: float
    area: float
    second_moment_of_area: float
    density: float
    youngs_modulus: float
    elements: int
    stiffness_damping: float = 0.0
    modes: int | None = field(default=None, compare=False, repr=False)

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "modes":
                if value is not None:
                    object.__setattr__(self, f.name, checks.integer_at_least("modes", value, 1))
                    warnings.warn(MODES_DEPRECATED.format(field="Beam.modes"), DeprecationWarning, stacklevel=3)
            elif f.name == "elements":
                elements = checks.integer_at_least("elements", value, 1)
                if elements > MAX_ELEMENTS:
                    raise BadInput(f"elements must be at most {MAX_ELEMENTS}, got {elements}")
                object.__setattr__(self, f.name, elements)
            elif f.name == "stiffness_damping":
                object.__setattr__(self, f.name, checks.non_negative(f.name, value))
            else:
                object.__setattr__(self, f.name, checks.positive(f.name, value))
        l = self.element_length   # and the entries of the element matrices (eq. 8, A2): no engine's overflow
        derived = {"density * area": self.mass_per_length, "youngs_modulus * area": self.axial_stiffness,
                   "youngs_modulus * second_moment_of_area": self.bending_stiffness,
                   "stiffness_damping * youngs_modulus * area": self.stiffness_damping * self.axial_stiffness,
                   "density * area * l^3": self.mass_per_length * l * l * l,
                   "youngs_modulus * area * l": self.axial_stiffness * l,
                   "youngs_modulus * area / l": self.axial_stiffness / l,
                   "youngs_modulus * second_moment_of_area / l^3": self.bending_stiffness / l / l / l}
        for name, value in derived.items():
            if not (math.isfinite(value) and (value > 0.0 or name.startswith("stiffness_damping"))):
                raise BadInput(f"{name} must be a finite number > 0 (the fields are too large or too small "
                                 f"together; l = length / elements, the element's length), got {value!r}")

    @property
    def mass_per_length(self) -> float:
        """rho * a (kg/m)."""
        return self.density * self.area

    @property
    def axial_stiffness(self) -> float:
        """E * a (N)."""
        return self.youngs_modulus * self.area

    @property
    def bending_stiffness(self) -> float:
        """E * I (N m^2)."""
        return self.youngs_modulus * self.second_moment_of_area

    @property
    def element_length(self) -> float:
        """length / elements (m)."""
        return self.length / self.elements

    def meshed(self, elements: int) -> Beam:
        """The same beam on ``elements`` elements (a deprecated ``modes`` carried over, without a
        second warning)."""
        return Beam(self.length, self.area, self.second_moment_of_area, self.density, self.youngs_modulus,
                    elements, self.stiffness_damping).carrying(self.modes)

    def carrying(self, modes: int | None) -> Beam:
        """This beam with the deprecated ``modes`` (None: none), checked but not warned of: for a
        specification that warned of its own deprecated field."""
        if modes is not None:
            modes = checks.integer_at_least("modes", modes, 1)
        beam = Beam(self.length, self.area, self.second_moment_of_area, self.density, self.youngs_modulus,
                    self.elements, self.stiffness_damping)
        object.__setattr__(beam, "modes", modes)
        return beam


class PlacedBeam(Value):
    """A beam named ``name``, starting at ``start`` (m) along direction ``angle`` (rad)."""

    name: str
    beam: Beam
    start: tuple = (0.0, 0.0)
    angle: float = 0.0

    def __post_init__(self):
        if not isinstance(self.name, str) or not 0 < len(self.name) <= MAX_NAME:
            raise BadInput(f"beam name must be a string of 1 to {MAX_NAME} characters, "
                             f"got {checks.shown(self.name)}")
        if not isinstance(self.beam, Beam):
            raise BadInput(f"beam {self.name!r}: beam must be a Beam, got {type(self.beam).__name__}")
        object.__setattr__(self, "start", checks.vector2(f"{self.name}.start", self.start))
        object.__setattr__(self, "angle", checks.real(f"{self.name}.angle", self.angle))

    def reference_nodes(self) -> np.ndarray:
        """Reference coordinates ``[x, y, x', y']`` of nodes 0..n, shape (n+1, 4)."""
        n = self.beam.elements
        s = np.linspace(0.0, self.beam.length, n + 1)
        c, si = math.cos(self.angle), math.sin(self.angle)
        out = np.empty((n + 1, 4))
        out[:, 0] = self.start[0] + s * c
        out[:, 1] = self.start[1] + s * si
        out[:, 2] = c
        out[:, 3] = si
        return out


__all__ = ["JOINTS", "LOADS", "Beam", "Clamp", "ClampToBody", "Joint", "Load", "Mechanism", "Moment", "Pin",
           "PinToGround", "PlacedBeam", "PointForce", "PointMass", "RigidBody", "RigidMotion", "Slider",
           "SpringDamper", "loaded"]


# ---------------------------------------------------------------- loads
class Moment(Value):
    """A concentrated moment ``law(t)`` (N m, counter-clockwise positive) at a node, a
    :class:`BeamPoint` (eq. 23) or a rigid body (any :class:`BodyPoint` of it)."""

    node: object
    law: Law


class PointForce(Value):
    """A dead force ``law(t) * vector`` (N) at a node, a :class:`BeamPoint` (eq. 17) or a
    :class:`BodyPoint`; ``vector`` fixed in space."""

    node: object
    vector: tuple
    law: Law = Constant(1.0)

    def __post_init__(self):
        object.__setattr__(self, "vector", checks.vector2("vector", self.vector))


class SpringDamper(Value):
    """A linear Cartesian spring-damper between two nodes (eq. 24).

    The force on ``node_b`` is ``k (r_a - r_b - d0) + c (v_a - v_b)``, with ``d0``
    the reference offset ``r_a - r_b`` so that the reference configuration is
    stress-free; ``stiffness`` k (N/m), ``damping`` c (N s/m).
    """

    node_a: NodeRef
    node_b: NodeRef
    stiffness: float
    damping: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "stiffness", checks.non_negative("stiffness", self.stiffness))
        object.__setattr__(self, "damping", checks.non_negative("damping", self.damping))


Load = Union[Moment, PointForce, SpringDamper]
#: The load types every engine implements.
LOADS = (Moment, PointForce, SpringDamper)


def loaded(load) -> tuple:
    """The places a load acts at, in field order."""
    if isinstance(load, SpringDamper):
        return load.node_a, load.node_b
    return (load.node,)


# ---------------------------------------------------------------- initial motion
class RigidMotion(Value):
    """An initial rigid motion: angular velocity ``angular_velocity`` (rad/s, counter-clockwise)
    about the point ``center`` (m) plus a translation ``velocity`` (m/s).

    Every material point at ``r`` moves at ``velocity + angular_velocity k x (r - center)``;
    every slope ``r'`` turns at ``angular_velocity k x r'``.
    """

    angular_velocity: float = 0.0
    center: tuple = (0.0, 0.0)
    velocity: tuple = (0.0, 0.0)

    def __post_init__(self):
        object.__setattr__(self, "angular_velocity", checks.real("angular_velocity", self.angular_velocity))
        object.__setattr__(self, "center", checks.vector2("center", self.center))
        object.__setattr__(self, "velocity", checks.vector2("velocity", self.velocity))

    def nodal_velocities(self, reference: np.ndarray) -> np.ndarray:
        """``[vx, vy, vx', vy']`` (m/s, 1/s) of nodes with reference coordinates ``reference`` (..., 4)."""
        w = self.angular_velocity
        out = np.empty_like(np.asarray(reference, dtype=float))
        out[..., 0] = self.velocity[0] - w * (reference[..., 1] - self.center[1])
        out[..., 1] = self.velocity[1] + w * (reference[..., 0] - self.center[0])
        out[..., 2] = -w * reference[..., 3]
        out[..., 3] = w * reference[..., 2]
        return out


# ---------------------------------------------------------------- mechanism
class Mechanism(Specification):
    """Beams, rigid bodies, point masses, joints, loads, gravity (m/s^2, a vector) and outputs of
    a planar mechanism.

    ``bodies`` are :class:`RigidBody`\\ s, ``point_masses`` :class:`PointMass`\\ es, ``joints`` of
    :data:`JOINTS`, ``loads`` of :data:`LOADS` and ``outputs`` of
    :data:`ancf_models.model.outputs.OUTPUTS`; anything else is rejected with a ValueError
    naming the field, and so is a place on a beam or body that does not exist.  Beams and
    bodies have unique names.  ``initial_motion`` (a :class:`RigidMotion`, default None: at
    rest) sets the initial velocities of every beam and body; the initial configuration is the
    reference one.  A body needs no joint: one without is free (under gravity it falls).  Every
    engine reports the outputs the same way, from the nodal coordinates and the bodies'
    frames.  A mechanism is its own specification (no default end time: a run gives one).
    """

    beams: tuple[PlacedBeam, ...]
    joints: tuple[Joint, ...] = ()
    loads: tuple[Load, ...] = ()
    gravity: tuple[float, float] = (0.0, 0.0)
    outputs: tuple = ()
    initial_motion: RigidMotion | None = None
    bodies: tuple[RigidBody, ...] = ()
    point_masses: tuple[PointMass, ...] = ()

    def mechanism(self) -> Mechanism:
        """The mechanism itself."""
        return self

    def __post_init__(self):
        for name in ("beams", "joints", "loads", "outputs", "bodies", "point_masses"):
            value = getattr(self, name)
            if not isinstance(value, (tuple, list)):
                raise BadInput(f"{name} must be a tuple or list, got {checks.shown(value)}")
            object.__setattr__(self, name, tuple(value))
        object.__setattr__(self, "gravity", checks.vector2("gravity", self.gravity))
        if not self.beams:
            raise BadInput("a mechanism needs at least one beam")
        for k, placed in enumerate(self.beams):
            if not isinstance(placed, PlacedBeam):
                raise BadInput(f"beams[{k}] must be a PlacedBeam, got {type(placed).__name__}")
        names = [b.name for b in self.beams] + [b.name for b in self.bodies if isinstance(b, RigidBody)]
        if len(set(names)) != len(names):
            raise BadInput(f"beam and body names must be unique, got {checks.shown(names)}")
        elements = sum(b.beam.elements for b in self.beams)
        if elements > MAX_ELEMENTS:
            raise BadInput(f"beams: a mechanism has at most {MAX_ELEMENTS} elements in all, got {elements}")
        kinds = (("bodies", RigidBody), ("point_masses", PointMass), ("joints", JOINTS), ("loads", LOADS),
                 ("outputs", OUTPUTS))
        for name, allowed in kinds:
            allowed = allowed if isinstance(allowed, tuple) else (allowed,)
            for k, item in enumerate(getattr(self, name)):
                if not isinstance(item, allowed):
                    raise BadInput(f"{name}[{k}] must be one of {', '.join(t.__name__ for t in allowed)}, "
                                     f"got {type(item).__name__}")
        check_resolution(self)
        for k, joint in enumerate(self.joints):
            places = joined(joint)
            for place in places:
                try:
                    self.place(place)
                except ValueError as error:
                    raise BadInput(f"joints[{k}] ({type(joint).__name__}): {error}") from None
            if len(places) == 2:
                check_coincide(self, k, joint, *places)
        for k, load in enumerate(self.loads):
            if isinstance(load, SpringDamper):
                for f in ("node_a", "node_b"):
                    ref = getattr(load, f)
                    if not isinstance(ref, NodeRef):
                        raise BadInput(f"loads[{k}].{f} must be a NodeRef (a SpringDamper joins two beam nodes), "
                                         f"got {checks.shown(ref)}")
                    self.node(ref)
                continue
            if not isinstance(load.node, (NodeRef, BeamPoint, BodyPoint)):
                raise BadInput(f"{type(load).__name__} acts at a NodeRef, a BeamPoint or a BodyPoint, "
                                 f"got {checks.shown(load.node)}")
            self.place(load.node)
            if not isinstance(load.law, LAWS):
                raise BadInput(f"{type(load).__name__}.law must be one of "
                                 f"{', '.join(t.__name__ for t in LAWS)}, got {type(load.law).__name__}")
        for mass in self.point_masses:
            self.place(mass.where)
        if self.initial_motion is not None and not isinstance(self.initial_motion, RigidMotion):
            raise BadInput(f"initial_motion must be None or a RigidMotion, got {type(self.initial_motion).__name__}")
        self._check_initial_motion()
        check_redundant_joints(self)
        check_redundant_body_joints(self)
        for k, out in enumerate(self.outputs):
            try:
                check_output(self, out)
            except ValueError as error:
                raise BadInput(f"outputs[{k}] ({type(out).__name__}): {error}") from None
        out_names = [o.name for o in self.outputs]
        if len(set(out_names)) != len(out_names):
            raise BadInput(f"output names must be unique, got {checks.shown(out_names)}")

    @property
    def length_scale(self) -> float:
        """The mechanism's length (m): its longest beam's, the scale of its checks of places."""
        return max(p.beam.length for p in self.beams)

    def _check_initial_motion(self) -> None:
        """ValueError unless the initial motion (rest, or ``initial_motion``) fits every joint: fixed positions stay,
        fixed slopes and angles stay (a driven clamp's turn at its law's initial rate), sliders move along
        their guides (a driven one at its law's initial rate).  Pins and clamps to bodies fit any one rigid
        motion of the whole."""
        moving = self.initial_motion is not None
        if not moving and not any(isinstance(j, (Clamp, Slider)) and j.driven for j in self.joints):
            return   # at rest, and nothing is driven: nothing to check
        velocities = self.initial_velocities() if moving else {}
        scale = 1e-9 * max(1.0, max((np.abs(v).max() for v in velocities.values()), default=0.0))
        for k, joint in enumerate(self.joints):
            if isinstance(joint, (Pin, ClampToBody)):
                continue
            place = joint.node
            state = self.reference_state(self.state_of(place))
            rate = velocities[self.state_of(place)] if moving else np.zeros(4)
            v = self.velocity(place, rate[None])[0]
            if isinstance(joint, Slider):
                drive = float(evaluate(joint.position, 0.0, 1)) if joint.position is not None else None
                wrong = abs(v @ joint.normal) if drive is None else np.abs(v - drive * joint.tangent).max()
            else:
                wrong = np.abs(v).max()
                if isinstance(joint, Clamp):
                    slope = state[2:]
                    drive = float(evaluate(joint.angle, 0.0, 1)) if joint.angle is not None else 0.0
                    wrong = max(wrong, np.abs(rate[2:] - drive * np.array([-slope[1], slope[0]])).max())
            if wrong > scale:
                raise BadInput(f"the initial motion does not fit joints[{k}] ({type(joint).__name__} at "
                                 f"{place}): a driven joint's law must start at the rate of the initial "
                                 f"motion (0 from rest), and a rotation's center lie on the fixed places")

    def beam(self, name: str) -> PlacedBeam:
        """The placed beam called ``name``."""
        for b in self.beams:
            if b.name == name:
                return b
        raise BadInput(f"unknown beam {name!r}; beams are {[b.name for b in self.beams]}")

    def body(self, name: str) -> RigidBody:
        """The rigid body called ``name``."""
        for b in self.bodies:
            if b.name == name:
                return b
        raise BadInput(f"unknown body {name!r}; bodies are {[b.name for b in self.bodies] or 'none'}")

    def node(self, ref: NodeRef) -> NodeRef:
        """``ref`` with a non-negative index, checked against the mesh."""
        if not isinstance(ref, NodeRef):
            raise BadInput(f"a beam node (NodeRef) was expected, got {ref!r}")
        n = self.beam(ref.beam).beam.elements
        index = ref.index + n + 1 if ref.index < 0 else ref.index
        if not 0 <= index <= n:
            raise BadInput(f"node index {checks.shown(ref.index)} out of range for beam {ref.beam!r} "
                             f"with {n} elements (allowed {-(n + 1)} .. {n})")
        return NodeRef(ref.beam, index)

    def place(self, where):
        """``where`` (a NodeRef, BeamPoint, BodyPoint or BodyRef) checked against the mechanism: a
        node with a non-negative index, the others as they are; ValueError naming what is missing."""
        if isinstance(where, NodeRef):
            return self.node(where)
        if isinstance(where, BeamPoint):
            self.beam(where.beam)
        elif isinstance(where, (BodyPoint, BodyRef)):
            self.body(where.body)
        else:
            raise BadInput(f"a place must be a NodeRef, BeamPoint or BodyPoint, got {where!r}")
        return where

    def state_of(self, where):
        """What an engine reports for a node or a body point: the node itself, or the body's BodyRef."""
        return BodyRef(where.body) if isinstance(where, BodyPoint) else self.node(where)

    def reference(self, ref: NodeRef) -> np.ndarray:
        """Reference coordinates ``[x, y, x', y']`` of a node."""
        ref = self.node(ref)
        return self.beam(ref.beam).reference_nodes()[ref.index]

    def reference_state(self, ref) -> np.ndarray:
        """Reference coordinates of a node, or the reference frame ``[x, y, cos, sin]`` of a body (BodyRef)."""
        if isinstance(ref, BodyRef):
            return self.body(ref.body).frame()
        return self.reference(ref)

    def position(self, where) -> np.ndarray:
        """Reference position (m) of a node, a point along a beam or a point of a body."""
        if isinstance(where, BodyPoint):
            return frame_point(self.body(where.body).frame(), where.local)
        if isinstance(where, BeamPoint):
            start, end, xi, length = self.element_of(where)
            return point_position(self.reference(start), self.reference(end), xi, length)
        return self.reference(where)[:2]

    def velocity(self, where, rate: np.ndarray) -> np.ndarray:
        """Velocity (m/s) per sample of a node or body point from the ``rate`` of its node's coordinates
        or of its body's frame (shape (samples, 4))."""
        if isinstance(where, BodyPoint):
            return frame_point(rate, where.local)
        return np.asarray(rate)[:, :2]

    def all_nodes(self) -> list:
        """Every node of every beam, in beam order, then node order."""
        return [NodeRef(b.name, i) for b in self.beams for i in range(b.beam.elements + 1)]

    def all_states(self) -> list:
        """Every node (:meth:`all_nodes`), then every rigid body's :class:`BodyRef`: all an engine reports."""
        return self.all_nodes() + [BodyRef(b.name) for b in self.bodies]

    def element_of(self, point: BeamPoint) -> tuple:
        """``(NodeRef start, NodeRef end, xi, element length)`` of the element holding ``point``."""
        beam = self.beam(point.beam).beam
        n = beam.elements
        k = min(int(math.floor(point.fraction * n)), n - 1)
        xi = point.fraction * n - k
        return NodeRef(point.beam, k), NodeRef(point.beam, k + 1), xi, beam.element_length

    def element_point(self, where) -> tuple:
        """``(beam name, element index, local x in m)`` of a NodeRef or BeamPoint
        (a beam's last node is the end of its last element)."""
        if isinstance(where, BeamPoint):
            start, _, xi, length = self.element_of(where)
            return where.beam, start.index, xi * length
        ref = self.node(where)
        beam = self.beam(ref.beam).beam
        if ref.index < beam.elements:
            return ref.beam, ref.index, 0.0
        return ref.beam, beam.elements - 1, beam.element_length

    def laws(self) -> tuple:
        """Every time law of the mechanism: of its loads and of its driven joints."""
        return (tuple(ld.law for ld in self.loads if isinstance(ld, (Moment, PointForce)))
                + tuple(j.angle for j in self.joints if isinstance(j, Clamp) and j.driven)
                + tuple(j.position for j in self.joints if isinstance(j, Slider) and j.driven))

    def jump_times(self) -> tuple:
        """Times (s) at which any law jumps or changes its formula, sorted."""
        return tuple(sorted({t for law in self.laws() for t in breakpoints(law)}))

    def initial_velocities(self) -> dict:
        """NodeRef -> initial ``[vx, vy, vx', vy']`` of every node and BodyRef -> initial rate of its frame
        ``[vx, vy, -w sin, w cos]`` of every body (zero when at rest)."""
        refs = self.all_states()
        if self.initial_motion is None:
            return {ref: np.zeros(4) for ref in refs}
        reference = np.array([self.reference_state(ref) for ref in refs])
        return dict(zip(refs, self.initial_motion.nodal_velocities(reference)))

