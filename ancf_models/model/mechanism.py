"""A planar mechanism of straight ANCF beams, described as data.

The description says *what* the mechanism is (beams, joints, loads, outputs);
an engine (:mod:`ancf_models.engines`) decides *how* to form and solve its
equations.  Nothing here imports a solver.

Conventions: SI units; the plane is x-y with gravity usually along -y; angles
in rad, counter-clockwise positive; every beam is straight and stress-free in
its reference configuration, which is also the initial configuration (at
rest, or in the rigid motion ``Mechanism.initial_motion``).  Beam ``b`` with ``n`` elements has
nodes ``0 .. n``; each node carries
the ANCF coordinates ``[x, y, dx/ds, dy/ds]`` (position and slope, the slope
a unit vector along the beam in the reference configuration).
"""
from __future__ import annotations

import math
from dataclasses import fields
from typing import Union

import numpy as np

from . import checks
from .laws import LAWS, Constant, Law, breakpoints, evaluate
from .limits import MAX_ELEMENTS, MAX_NAME
from .outputs import OUTPUTS, check_output
from .redundancy import check_redundant_joints
from .refs import BeamPoint, NodeRef
from .specification import Specification
from .values import Value


class Beam(Value):
    """Material and mesh of one straight beam.

    length (m), area (m^2), second_moment_of_area (m^4), density (kg/m^3),
    youngs_modulus (N/m^2), elements (number of equal finite elements, >= 1),
    stiffness_damping (s, >= 0, default 0: undamped as in the paper): a
    strain-rate (Kelvin-Voigt) damping, the axial force gets
    ``stiffness_damping * E a * d(strain)/dt`` and the bending moment
    ``stiffness_damping * E I * d(curvature)/dt``.
    modes (None or an integer >= 1): how many elastic modes represent the beam in a
    modal engine (the floating frame of reference formulation, ``engine="ffr"``);
    None leaves the choice to the engine; the ANCF engines ignore it.
    At most :data:`~ancf_models.model.limits.MAX_ELEMENTS` elements (in a whole mechanism too).
    """

    length: float
    area: float
    second_moment_of_area: float
    density: float
    youngs_modulus: float
    elements: int
    stiffness_damping: float = 0.0
    modes: int | None = None

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "modes":
                if value is not None:
                    object.__setattr__(self, f.name, checks.integer_at_least("modes", value, 1))
            elif f.name == "elements":
                elements = checks.integer_at_least("elements", value, 1)
                if elements > MAX_ELEMENTS:
                    raise ValueError(f"elements must be at most {MAX_ELEMENTS}, got {elements}")
                object.__setattr__(self, f.name, elements)
            elif f.name == "stiffness_damping":
                object.__setattr__(self, f.name, checks.non_negative(f.name, value))
            else:
                object.__setattr__(self, f.name, checks.positive(f.name, value))
        derived = {"density * area": self.mass_per_length, "youngs_modulus * area": self.axial_stiffness,
                   "youngs_modulus * second_moment_of_area": self.bending_stiffness,
                   "stiffness_damping * youngs_modulus * area": self.stiffness_damping * self.axial_stiffness}
        for name, value in derived.items():
            if not (math.isfinite(value) and (value > 0.0 or name.startswith("stiffness_damping"))):
                raise ValueError(f"{name} must be a finite number > 0 (the fields are too large or too small "
                                 f"together), got {value!r}")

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


class PlacedBeam(Value):
    """A beam named ``name``, starting at ``start`` (m) along direction ``angle`` (rad)."""

    name: str
    beam: Beam
    start: tuple = (0.0, 0.0)
    angle: float = 0.0

    def __post_init__(self):
        if not isinstance(self.name, str) or not 0 < len(self.name) <= MAX_NAME:
            raise ValueError(f"beam name must be a string of 1 to {MAX_NAME} characters, "
                             f"got {checks.shown(self.name)}")
        if not isinstance(self.beam, Beam):
            raise ValueError(f"beam {self.name!r}: beam must be a Beam, got {type(self.beam).__name__}")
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


# ---------------------------------------------------------------- joints
class PinToGround(Value):
    """The node's position is fixed where it is; its slope is free (eq. 27 with ground)."""

    node: NodeRef


class Clamp(Value):
    """The node's position and slope are fixed where they are.

    With ``angle`` (a law, rad, counter-clockwise, 0 at t = 0) the clamp is driven:
    the node's position stays fixed and the direction of its slope is the reference
    direction turned by ``angle(t)``; the slope's length (the axial strain at the
    node) stays free, as a real clamp allows.
    """

    node: NodeRef
    angle: Law | None = None

    def __post_init__(self):
        _check_drive("Clamp.angle", self.angle, "rad")

    @property
    def driven(self) -> bool:
        """Whether the slope's direction follows a law."""
        return self.angle is not None


class Pin(Value):
    """Two coincident nodes keep equal positions; their slopes stay independent (eq. 27)."""

    node_a: NodeRef
    node_b: NodeRef


class Slider(Value):
    """The node moves on a straight guide through its reference position.

    ``direction`` (rad) is the guide's angle from +x; the node's displacement
    normal to it is zero.  The slider itself is massless.  With ``position`` (a law,
    m, 0 at t = 0) the slider is driven: the node's displacement along the guide is
    ``position(t)``, so its position is prescribed.
    """

    node: NodeRef
    direction: float = 0.0
    position: Law | None = None

    def __post_init__(self):
        object.__setattr__(self, "direction", checks.real("direction", self.direction))
        _check_drive("Slider.position", self.position, "m")

    @property
    def driven(self) -> bool:
        """Whether the node's position along the guide follows a law."""
        return self.position is not None

    @property
    def normal(self) -> np.ndarray:
        """Unit normal of the guide, k x t."""
        return np.array([-math.sin(self.direction), math.cos(self.direction)])

    @property
    def tangent(self) -> np.ndarray:
        """Unit direction of the guide."""
        return np.array([math.cos(self.direction), math.sin(self.direction)])


def _check_drive(name: str, law, unit: str) -> None:
    """ValueError unless ``law`` is None or a law that is 0 at t = 0 (the reference
    configuration is the initial one)."""
    if law is None:
        return
    if not isinstance(law, LAWS):
        raise ValueError(f"{name} must be None or one of {', '.join(t.__name__ for t in LAWS)}, "
                         f"got {type(law).__name__}")
    start = float(evaluate(law, 0.0))
    if abs(start) > 1e-12:
        raise ValueError(f"{name} must be 0 at t = 0 (the reference configuration is the initial one), "
                         f"got {start!r} {unit}")


Joint = Union[PinToGround, Clamp, Pin, Slider]
#: The joint types every engine implements.
JOINTS = (PinToGround, Clamp, Pin, Slider)


# ---------------------------------------------------------------- loads
class Moment(Value):
    """A concentrated moment ``law(t)`` (N m, counter-clockwise positive) at a node
    or a :class:`BeamPoint` (eq. 23)."""

    node: object
    law: Law


class PointForce(Value):
    """A dead force ``law(t) * vector`` (N) at a node or a :class:`BeamPoint` (eq. 17);
    ``vector`` fixed in space."""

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
    """Beams, joints, loads, gravity (m/s^2, a vector) and outputs of a planar mechanism.

    ``joints`` are of :data:`JOINTS`, ``loads`` of :data:`LOADS` and ``outputs``
    of :data:`ancf_models.model.outputs.OUTPUTS`; anything else is rejected
    with a ValueError naming the field.  ``initial_motion`` (a
    :class:`RigidMotion`, default None: at rest) sets the initial velocities; the
    initial configuration is the reference one.  Every engine reports the outputs the
    same way, from the nodal coordinates.  A mechanism is its own specification (no
    default end time: a run gives one).
    """

    beams: tuple[PlacedBeam, ...]
    joints: tuple[Joint, ...] = ()
    loads: tuple[Load, ...] = ()
    gravity: tuple[float, float] = (0.0, 0.0)
    outputs: tuple = ()
    initial_motion: RigidMotion | None = None

    def mechanism(self) -> Mechanism:
        """The mechanism itself."""
        return self

    def __post_init__(self):
        for name in ("beams", "joints", "loads", "outputs"):
            value = getattr(self, name)
            if not isinstance(value, (tuple, list)):
                raise ValueError(f"{name} must be a tuple or list, got {checks.shown(value)}")
            object.__setattr__(self, name, tuple(value))
        object.__setattr__(self, "gravity", checks.vector2("gravity", self.gravity))
        if not self.beams:
            raise ValueError("a mechanism needs at least one beam")
        for k, placed in enumerate(self.beams):
            if not isinstance(placed, PlacedBeam):
                raise ValueError(f"beams[{k}] must be a PlacedBeam, got {type(placed).__name__}")
        names = [b.name for b in self.beams]
        if len(set(names)) != len(names):
            raise ValueError(f"beam names must be unique, got {checks.shown(names)}")
        elements = sum(b.beam.elements for b in self.beams)
        if elements > MAX_ELEMENTS:
            raise ValueError(f"beams: a mechanism has at most {MAX_ELEMENTS} elements in all, got {elements}")
        for name, allowed in (("joints", JOINTS), ("loads", LOADS), ("outputs", OUTPUTS)):
            for k, item in enumerate(getattr(self, name)):
                if not isinstance(item, allowed):
                    raise ValueError(f"{name}[{k}] must be one of {', '.join(t.__name__ for t in allowed)}, "
                                     f"got {type(item).__name__}")
        for name in ("joints", "loads"):
            for k, item in enumerate(getattr(self, name)):
                for f in fields(item):
                    if f.name.startswith("node_") or (f.name == "node" and name == "joints"):
                        ref = getattr(item, f.name)
                        if not isinstance(ref, NodeRef):
                            raise ValueError(f"{name}[{k}].{f.name} must be a NodeRef, got {checks.shown(ref)}")
                        self.node(ref)
        for load in self.loads:
            if isinstance(load, (Moment, PointForce)):
                if isinstance(load.node, BeamPoint):
                    self.beam(load.node.beam)
                elif isinstance(load.node, NodeRef):
                    self.node(load.node)
                else:
                    raise ValueError(f"{type(load).__name__} acts at a NodeRef or a BeamPoint, "
                                     f"got {checks.shown(load.node)}")
                if not isinstance(load.law, LAWS):
                    raise ValueError(f"{type(load).__name__}.law must be one of "
                                     f"{', '.join(t.__name__ for t in LAWS)}, got {type(load.law).__name__}")
        if self.initial_motion is not None and not isinstance(self.initial_motion, RigidMotion):
            raise ValueError(f"initial_motion must be None or a RigidMotion, got {type(self.initial_motion).__name__}")
        self._check_initial_motion()
        for pin in (j for j in self.joints if isinstance(j, Pin)):
            a, b = self.reference(pin.node_a)[:2], self.reference(pin.node_b)[:2]
            if not np.allclose(a, b, rtol=0.0, atol=1e-12 * (1.0 + np.abs(a).max())):
                raise ValueError(f"pinned nodes {pin.node_a} and {pin.node_b} must coincide, "
                                 f"they are at {tuple(a)} and {tuple(b)}")
        check_redundant_joints(self)
        for k, out in enumerate(self.outputs):
            try:
                check_output(self, out)
            except ValueError as error:
                raise ValueError(f"outputs[{k}] ({type(out).__name__}): {error}") from None
        out_names = [o.name for o in self.outputs]
        if len(set(out_names)) != len(out_names):
            raise ValueError(f"output names must be unique, got {checks.shown(out_names)}")

    def _check_initial_motion(self) -> None:
        """ValueError unless the initial motion (rest, or ``initial_motion``) fits every joint: fixed positions stay,
        fixed slopes stay (a driven clamp's turn at its law's initial rate), sliders move along
        their guides (a driven one at its law's initial rate)."""
        moving = self.initial_motion is not None
        if not moving and not any(getattr(j, "driven", False) for j in self.joints):
            return   # at rest, and nothing is driven: nothing to check
        velocities = self.initial_velocities() if moving else {}
        scale = 1e-9 * max(1.0, max((np.abs(v).max() for v in velocities.values()), default=0.0))
        for k, joint in enumerate(self.joints):
            if isinstance(joint, Pin):
                continue
            v = velocities[self.node(joint.node)] if moving else np.zeros(4)
            if isinstance(joint, Slider):
                rate = float(evaluate(joint.position, 0.0, 1)) if joint.position is not None else None
                wrong = abs(v[:2] @ joint.normal) if rate is None else np.abs(v[:2] - rate * joint.tangent).max()
            else:
                wrong = np.abs(v[:2]).max()
                if isinstance(joint, Clamp):
                    slope = self.reference(joint.node)[2:]
                    rate = float(evaluate(joint.angle, 0.0, 1)) if joint.angle is not None else 0.0
                    wrong = max(wrong, np.abs(v[2:] - rate * np.array([-slope[1], slope[0]])).max())
            if wrong > scale:
                raise ValueError(f"the initial motion does not fit joints[{k}] ({type(joint).__name__} at "
                                 f"{joint.node}): a driven joint's law must start at the rate of the initial "
                                 f"motion (0 from rest), and a rotation's center lie on the fixed nodes")

    def beam(self, name: str) -> PlacedBeam:
        """The placed beam called ``name``."""
        for b in self.beams:
            if b.name == name:
                return b
        raise ValueError(f"unknown beam {name!r}; beams are {[b.name for b in self.beams]}")

    def node(self, ref: NodeRef) -> NodeRef:
        """``ref`` with a non-negative index, checked against the mesh."""
        n = self.beam(ref.beam).beam.elements
        index = ref.index + n + 1 if ref.index < 0 else ref.index
        if not 0 <= index <= n:
            raise ValueError(f"node index {checks.shown(ref.index)} out of range for beam {ref.beam!r} "
                             f"with {n} elements (allowed {-(n + 1)} .. {n})")
        return NodeRef(ref.beam, index)

    def reference(self, ref: NodeRef) -> np.ndarray:
        """Reference coordinates ``[x, y, x', y']`` of a node."""
        ref = self.node(ref)
        return self.beam(ref.beam).reference_nodes()[ref.index]

    def all_nodes(self) -> list:
        """Every node of every beam, in beam order, then node order."""
        return [NodeRef(b.name, i) for b in self.beams for i in range(b.beam.elements + 1)]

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
        """NodeRef -> initial ``[vx, vy, vx', vy']`` of every node (zero when at rest)."""
        refs = self.all_nodes()
        if self.initial_motion is None:
            return {ref: np.zeros(4) for ref in refs}
        reference = np.concatenate([b.reference_nodes() for b in self.beams])
        return dict(zip(refs, self.initial_motion.nodal_velocities(reference)))

