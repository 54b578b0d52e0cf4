"""The problem the reference solver solves, as plain data: beams as meshes, rigid bodies, point masses,
joints, loads with their time laws, and the settings of a run.

Conventions: SI units; the plane is x-y; angles in rad, counter-clockwise positive.  Every beam is
straight and stress-free in its reference configuration, which is also the initial one.  Nodes are
numbered globally, beam after beam (beam ``b`` with ``n`` elements holds ``n + 1`` consecutive nodes),
and so are elements; each node carries ``[x, y, x', y']`` (position in m, dimensionless slope).
Rigid bodies are numbered in the order of :attr:`Problem.bodies`.

Places: a beam node (:class:`Node`), a point of an element (:class:`ElementPoint`, loads and point
masses only) and a point of a rigid body (:class:`BodyPoint`).  A time law (:class:`TimeLaw`) is a
sequence of smooth pieces switched at its breakpoints; each piece is a plain callable of time.
"""
from __future__ import annotations

import bisect
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Union

import numpy as np

#: A smooth piece of a law: ``piece(t, derivative)`` is the value (units of what the law scales) at
#: time(s) ``t`` (s), or its first or second time derivative (``derivative`` 1, 2); a float for a
#: float ``t``, an array of ``t``'s shape for an array.
Piece = Callable[..., object]


@dataclass(frozen=True)
class TimeLaw:
    """A time law: ``pieces[k]`` holds on ``(breakpoints[k-1], breakpoints[k]]`` (s, increasing; the
    value at a breakpoint belongs to the piece before it).  ``constant``: the law is a constant, the
    only kind a static solve accepts; ``label``: how messages name it."""

    pieces: tuple[Piece, ...]
    breakpoints: tuple[float, ...] = ()
    constant: bool = False
    label: str = "law"

    def piece_on(self, t0: float, t1: float) -> Piece:
        """The smooth piece that holds on the segment ``(t0, t1)`` (s) between breakpoints."""
        return self.pieces[bisect.bisect_left(self.breakpoints, 0.5 * (t0 + t1))]


def pieces_on(laws: Sequence[TimeLaw], t0: float, t1: float) -> tuple:
    """The smooth piece of each of ``laws`` on the segment ``(t0, t1)`` (s) between jumps."""
    return tuple(law.piece_on(t0, t1) for law in laws)


# ---------------------------------------------------------------- places
@dataclass(frozen=True)
class Node:
    """Beam node number ``index`` (global: beam after beam)."""

    index: int


@dataclass(frozen=True)
class ElementPoint:
    """The point at ``xi = x / l`` in [0, 1] of element number ``element`` (global)."""

    element: int
    xi: float


@dataclass(frozen=True)
class BodyPoint:
    """The point of rigid body number ``body`` at ``local`` (m) in its frame: from its centre of mass
    along its axes, which turn with it."""

    body: int
    local: tuple[float, float] = (0.0, 0.0)


# ---------------------------------------------------------------- parts
@dataclass(frozen=True, eq=False)
class Beam:
    """A straight beam of equal elements.

    ``nodes``: reference coordinates ``[x, y, x', y']`` of its nodes, shape (elements + 1, 4);
    ``length`` (m); ``axial_stiffness`` E a (N), ``bending_stiffness`` E I (N m^2),
    ``mass_per_length`` rho a (kg/m); ``stiffness_damping`` eta (s): a strain-rate (Kelvin-Voigt)
    damping, the local stresses get ``eta [E a, E I] d(strain)/dt``; ``velocities``: the nodes'
    initial ``[vx, vy, vx', vy']`` (m/s, 1/s), same shape as ``nodes`` (None: at rest).
    """

    nodes: np.ndarray
    length: float
    axial_stiffness: float
    bending_stiffness: float
    mass_per_length: float
    stiffness_damping: float = 0.0
    velocities: np.ndarray | None = None

    @property
    def elements(self) -> int:
        """The number of elements."""
        return len(self.nodes) - 1

    @property
    def element_length(self) -> float:
        """length / elements (m)."""
        return self.length / self.elements

    def initial_velocities(self) -> np.ndarray:
        """The nodes' initial velocities (zeros at rest), shape (elements + 1, 4)."""
        return np.zeros_like(self.nodes) if self.velocities is None else self.velocities


@dataclass(frozen=True)
class RigidBody:
    """A planar rigid body: ``mass`` (kg), ``inertia`` (kg m^2, about its centre of mass), its centre
    of mass initially at ``position`` (m), its frame turned by ``angle`` (rad), its initial
    ``velocity`` ``(vx, vy, omega)`` (m/s, rad/s)."""

    mass: float
    inertia: float
    position: tuple[float, float] = (0.0, 0.0)
    angle: float = 0.0
    velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class PointMass:
    """A point ``mass`` (kg) moving with a beam at ``where`` (a :class:`Node` or an
    :class:`ElementPoint`), under gravity, without rotary inertia."""

    where: Node | ElementPoint
    mass: float


# ---------------------------------------------------------------- joints
@dataclass(frozen=True)
class PinToGround:
    """The place's position is fixed (a node's slope, a body's angle turn freely)."""

    place: Node | BodyPoint


@dataclass(frozen=True)
class Clamp:
    """The place's position is fixed, and a node's slope (a body's angle) too; with ``angle`` (rad,
    0 at t = 0) driven: the slope's direction is the reference one turned by ``angle(t)``, its length
    free (a body turns about the fixed point by ``angle(t)``)."""

    place: Node | BodyPoint
    angle: TimeLaw | None = None

    @property
    def driven(self) -> bool:
        """Whether the direction (the angle) follows a law."""
        return self.angle is not None


@dataclass(frozen=True)
class Pin:
    """Two coincident places keep equal positions; each turns freely."""

    place_a: Node | BodyPoint
    place_b: Node | BodyPoint


@dataclass(frozen=True)
class Slider:
    """The place moves on a straight guide through its reference position, at ``direction`` (rad)
    from +x; with ``position`` (m, 0 at t = 0) driven: its displacement along the guide is
    ``position(t)``."""

    place: Node | BodyPoint
    direction: float = 0.0
    position: TimeLaw | None = None

    @property
    def driven(self) -> bool:
        """Whether the position along the guide follows a law."""
        return self.position is not None

    @property
    def normal(self) -> np.ndarray:
        """Unit normal of the guide, k x t."""
        return np.array([-math.sin(self.direction), math.cos(self.direction)])

    @property
    def tangent(self) -> np.ndarray:
        """Unit direction of the guide."""
        return np.array([math.cos(self.direction), math.sin(self.direction)])


@dataclass(frozen=True)
class ClampToBody:
    """Beam node ``node`` stays at the body point ``point`` (coincident in the reference
    configuration) and its slope's direction turns with the body; the slope's length is free."""

    node: Node
    point: BodyPoint


Joint = Union[PinToGround, Clamp, Pin, Slider, ClampToBody]


# ---------------------------------------------------------------- loads
@dataclass(frozen=True)
class PointForce:
    """A dead force ``law(t) * vector`` (N) at ``where``, ``vector`` fixed in space (eq. 17)."""

    where: Node | ElementPoint | BodyPoint
    vector: tuple[float, float]
    law: TimeLaw


@dataclass(frozen=True)
class Moment:
    """A moment ``law(t)`` (N m, counter-clockwise) on a beam's cross-section at ``where`` (eq. 23), or
    on a rigid body (``where`` any of its points)."""

    where: Node | ElementPoint | BodyPoint
    law: TimeLaw


@dataclass(frozen=True)
class SpringDamper:
    """A linear Cartesian spring-damper between two nodes (eq. 24): the force on ``node_b`` is
    ``stiffness (r_a - r_b - d0) + damping (v_a - v_b)`` (N/m, N s/m), ``d0`` the reference offset."""

    node_a: Node
    node_b: Node
    stiffness: float
    damping: float = 0.0


Load = Union[PointForce, Moment, SpringDamper]


@dataclass(frozen=True, eq=False)
class Problem:
    """A planar mechanism: ``beams`` (at least one), ``joints``, ``loads``, ``gravity`` (m/s^2, a
    vector), rigid ``bodies`` and ``point_masses``."""

    beams: tuple[Beam, ...]
    joints: tuple[Joint, ...] = ()
    loads: tuple[Load, ...] = ()
    gravity: tuple[float, float] = (0.0, 0.0)
    bodies: tuple[RigidBody, ...] = ()
    point_masses: tuple[PointMass, ...] = ()

    def first_nodes(self) -> list[int]:
        """The global number of each beam's first node."""
        return np.cumsum([0] + [b.elements + 1 for b in self.beams[:-1]]).tolist()

    def first_elements(self) -> list[int]:
        """The global number of each beam's first element."""
        return np.cumsum([0] + [b.elements for b in self.beams[:-1]]).tolist()

    def laws(self) -> tuple:
        """Every time law: of the loads, then of the driven joints."""
        return (tuple(ld.law for ld in self.loads if isinstance(ld, (PointForce, Moment)))
                + tuple(j.angle for j in self.joints if isinstance(j, Clamp) and j.angle is not None)
                + tuple(j.position for j in self.joints if isinstance(j, Slider) and j.position is not None))

    def segments(self, t_end: float) -> list[tuple[float, float]]:
        """``[0, t_end]`` (s) split at the laws' breakpoints inside it: the segments on which every
        law is smooth."""
        cuts = sorted({t for law in self.laws() for t in law.breakpoints if 0.0 < t < t_end})
        edges = [0.0, *cuts, t_end]
        return list(zip(edges[:-1], edges[1:]))


# ---------------------------------------------------------------- runs
@dataclass(frozen=True, eq=False)
class Integration:
    """A dynamic run from the initial state, 0 to ``t_end`` (s) in ``steps`` fixed steps of ``step`` (s)
    (every law's breakpoint inside the run a multiple of it), reported at ``sample_times`` (s,
    multiples of ``step``, 0 and t_end included); generalized-alpha's ``spectral_radius`` at infinity
    in [0, 1]; ``newton_tolerance`` (relative, > 0); solver ``options``
    (:func:`reference_solver.integrators.integrate`)."""

    t_end: float
    step: float
    steps: int
    sample_times: np.ndarray
    spectral_radius: float = 0.9
    newton_tolerance: float = 1e-6
    options: Mapping = field(default_factory=dict)


@dataclass(frozen=True, eq=False)
class LoadStepping:
    """A static solve: equilibria at ``load_factors`` (increasing, the last 1) of gravity and every
    load; ``newton_tolerance`` (relative, > 0); solver ``options``
    (:func:`reference_solver.static.solve_static`)."""

    load_factors: np.ndarray
    newton_tolerance: float = 1e-9
    options: Mapping = field(default_factory=dict)
