"""Output definitions, written once and used by every engine.

An engine reports the absolute nodal coordinates ``[x, y, x', y']`` of the
nodes an output asks for (each output's ``nodes``), and the frames
``[x, y, cos, sin]`` of the rigid bodies it asks for (their :class:`~.refs.BodyRef`),
at the sample times; the output turns them into one number per sample (its
``evaluate``).  So every engine reports every output the same way.  An output whose
``uses_velocities`` is True (:class:`AngularVelocity`) also reads their rates:
``evaluate(mech, q, v)`` (see :func:`evaluate_outputs`).
"""
from __future__ import annotations

from dataclasses import fields
from typing import TYPE_CHECKING, Mapping

import numpy as np

from ..errors import BadInput
from . import checks
from .bodies import angular_rate, frame_point
from .input_limits import MAX_NAME
from .kinematics import point_position
from .places import one_place
from .refs import BeamPoint, BodyPoint, BodyRef, NodeRef
from .values import Value

if TYPE_CHECKING:
    from .mechanism import Mechanism


class Output(Value):
    """The base of every output: a ``name`` and a ``unit`` (fields of each output), ``nodes(mech)``
    (the states it reads) and ``evaluate(mech, q)``; :attr:`uses_velocities` says whether it
    reads rates too (then ``evaluate(mech, q, v)``)."""

    #: Whether the output reads the rates of its states (:class:`AngularVelocity`).
    uses_velocities = False


def _as_node(mech: Mechanism, where):
    """``where`` as a NodeRef when it is a node or a beam point on a node, else unchanged."""
    if isinstance(where, NodeRef):
        return mech.node(where)
    if isinstance(where, BodyPoint):
        return where
    start, end, xi, _ = mech.element_of(where)
    return start if xi == 0.0 else end if xi == 1.0 else where


def point_history(mech: Mechanism, where, q: Mapping) -> np.ndarray:
    """Position history (nt, 2) of a node, a beam point (shape functions of eq. 2) or a body point,
    from the reported coordinates and frames ``q``; from their rates, its velocity (all three are
    linear in them)."""
    where = _as_node(mech, where)
    if isinstance(where, NodeRef):
        return q[where][:, :2]
    if isinstance(where, BodyPoint):
        return frame_point(q[BodyRef(mech.body(where.body).name)], where.local)
    start, end, xi, length = mech.element_of(where)
    return point_position(q[start], q[end], xi, length)


def place_states(mech: Mechanism, where) -> list:
    """The nodes (NodeRef) or the body (BodyRef) whose states :func:`point_history` of ``where`` reads."""
    where = _as_node(mech, where)
    if isinstance(where, NodeRef):
        return [where]
    if isinstance(where, BodyPoint):
        return [BodyRef(mech.body(where.body).name)]
    start, end, _, _ = mech.element_of(where)
    return [start, end]


class ChordAngle(Output):
    """Direction (rad) of the chord from ``start`` to ``end``: ``atan2`` of the chord,
    unwrapped continuously in time (counter-clockwise positive, so a pendulum
    released along +x falls to negative angles)."""

    name: str
    start: object
    end: object
    unit: str = "rad"

    def nodes(self, mech: Mechanism) -> list:
        return place_states(mech, self.start) + place_states(mech, self.end)

    def evaluate(self, mech: Mechanism, q: Mapping) -> np.ndarray:
        d = point_history(mech, self.end, q) - point_history(mech, self.start, q)
        return np.unwrap(np.arctan2(d[:, 1], d[:, 0]))


class TransverseDeflection(Output):
    """Transverse deformation (m) of ``tip`` in a frame attached at node ``base``:
    ``(r_tip - r_base) · n0`` with ``n0 = k x t0`` and ``t0`` the unit slope at
    ``base``; positive to the left of the slope direction.  This is the
    paper's floating-frame measure for the pendulum (frame rigidly attached
    at the pin)."""

    name: str
    base: NodeRef
    tip: object
    unit: str = "m"

    def nodes(self, mech: Mechanism) -> list:
        return [mech.node(self.base)] + place_states(mech, self.tip)

    def evaluate(self, mech: Mechanism, q: Mapping) -> np.ndarray:
        t0, d = _base_frame(mech, self.base, self.tip, q)
        return -d[:, 0] * t0[:, 1] + d[:, 1] * t0[:, 0]


class AxialDisplacement(TransverseDeflection):
    """Axial displacement (m) of ``tip`` in a frame attached at node ``base``:
    ``(r_tip - r_base) · t0`` minus its reference value, ``t0`` the unit slope at ``base``
    (e.g. the stretch and foreshortening of a spinning beam along its hub)."""

    def evaluate(self, mech: Mechanism, q: Mapping) -> np.ndarray:
        reference = {ref: mech.reference_state(ref)[None, :] for ref in self.nodes(mech)}
        return _along_base(mech, self.base, self.tip, q) - _along_base(mech, self.base, self.tip, reference)[0]


class SlopeAngle(Output):
    """Direction (rad) of the slope at ``node``: ``atan2`` of ``r'``, unwrapped continuously
    in time (counter-clockwise positive); e.g. the angle of a driven hub."""

    name: str
    node: NodeRef
    unit: str = "rad"

    def nodes(self, mech: Mechanism) -> list:
        return [mech.node(self.node)]

    def evaluate(self, mech: Mechanism, q: Mapping) -> np.ndarray:
        slope = q[mech.node(self.node)][:, 2:]
        return np.unwrap(np.arctan2(slope[:, 1], slope[:, 0]))


def _base_frame(mech, base, tip, q) -> tuple:
    """``(t0, d)`` per sample: the unit slope at node ``base`` and ``r_tip - r_base``."""
    qb = q[mech.node(base)]
    t0 = qb[:, 2:] / np.linalg.norm(qb[:, 2:], axis=1, keepdims=True)
    return t0, point_history(mech, tip, q) - qb[:, :2]


def _along_base(mech, base, tip, q) -> np.ndarray:
    """``(r_tip - r_base) . t0`` per sample, ``t0`` the unit slope at node ``base``."""
    t0, d = _base_frame(mech, base, tip, q)
    return d[:, 0] * t0[:, 0] + d[:, 1] * t0[:, 1]


class ChordDeflection(Output):
    """Signed distance (m) of ``point`` from the chord from ``start`` to ``end``,
    positive to the left of the chord direction (``start`` towards ``end``)."""

    name: str
    start: object
    end: object
    point: object
    unit: str = "m"

    def nodes(self, mech: Mechanism) -> list:
        return (place_states(mech, self.start) + place_states(mech, self.end)
                + place_states(mech, self.point))

    def evaluate(self, mech: Mechanism, q: Mapping) -> np.ndarray:
        a = point_history(mech, self.start, q)
        chord = point_history(mech, self.end, q) - a
        rel = point_history(mech, self.point, q) - a
        return (chord[:, 0] * rel[:, 1] - chord[:, 1] * rel[:, 0]) / np.linalg.norm(chord, axis=1)


class Coordinate(Output):
    """Absolute coordinate ``axis`` (0: x, 1: y) of a node, beam point or body point (m)."""

    name: str
    where: object
    axis: int = 0
    unit: str = "m"

    def __post_init__(self):
        if self.axis not in (0, 1):
            raise BadInput(f"axis must be 0 (x) or 1 (y), got {self.axis!r}")

    def nodes(self, mech: Mechanism) -> list:
        return place_states(mech, self.where)

    def evaluate(self, mech: Mechanism, q: Mapping) -> np.ndarray:
        return point_history(mech, self.where, q)[:, self.axis].copy()


class Displacement(Output):
    """Displacement (m) along ``axis`` (0: x, 1: y) of a node, beam point or body point from
    its reference position."""

    name: str
    where: object
    axis: int = 0
    unit: str = "m"

    def __post_init__(self):
        Coordinate.__post_init__(self)

    def nodes(self, mech: Mechanism) -> list:
        return place_states(mech, self.where)

    def evaluate(self, mech: Mechanism, q: Mapping) -> np.ndarray:
        reference = {ref: mech.reference_state(ref)[None, :] for ref in self.nodes(mech)}
        moved, rest = point_history(mech, self.where, q), point_history(mech, self.where, reference)
        return moved[:, self.axis] - rest[0, self.axis]


class BodyAngle(Output):
    """Angle (rad) of rigid body ``body``: the direction of its frame's x axis from +x,
    unwrapped continuously in time (counter-clockwise positive; it starts at the body's
    ``angle``)."""

    name: str
    body: str
    unit: str = "rad"

    def nodes(self, mech: Mechanism) -> list:
        return [BodyRef(mech.body(self.body).name)]

    def evaluate(self, mech: Mechanism, q: Mapping) -> np.ndarray:
        frame = q[BodyRef(self.body)]
        return np.unwrap(np.arctan2(frame[:, 3], frame[:, 2]))


class AngularVelocity(Output):
    """Angular velocity (rad/s, counter-clockwise positive) of rigid body ``body``; read from
    the rates an engine reports (``uses_velocities``)."""

    name: str
    body: str
    unit: str = "rad/s"

    #: It needs the rates of its body's frame, not only the frame.
    uses_velocities = True

    def nodes(self, mech: Mechanism) -> list:
        return [BodyRef(mech.body(self.body).name)]

    def evaluate(self, mech: Mechanism, q: Mapping, v: Mapping) -> np.ndarray:
        ref = BodyRef(self.body)
        return angular_rate(q[ref], v[ref])


def rate_outputs(outputs) -> list:
    """The names of the outputs among ``outputs`` that read rates (:attr:`Output.uses_velocities`),
    whose run must report them."""
    return [o.name for o in outputs if o.uses_velocities]


def evaluate_outputs(mech: Mechanism, outputs, q: Mapping, v: Mapping | None = None) -> dict:
    """``{name: values}`` of ``outputs`` from the reported coordinates and frames ``q`` and, for the
    outputs that read them, their rates ``v`` (ValueError if those are missing)."""
    values = {}
    for out in outputs:
        if out.uses_velocities:
            if v is None:
                raise BadInput(f"output {out.name!r} needs the rates of {out.nodes(mech)}; none were reported")
            values[out.name] = out.evaluate(mech, q, v)
        else:
            values[out.name] = out.evaluate(mech, q)
    return values


#: The fields of outputs that are places on the mechanism; those typed NodeRef must be nodes.
_PLACE_FIELDS = ("start", "end", "base", "tip", "point", "where", "node")


def check_output(mech: Mechanism, out) -> None:
    """ValueError unless the output ``out`` fits ``mech``: a name (1 to :data:`~.limits.MAX_NAME`
    characters), places that are nodes or points of its beams and bodies, a body that exists, a
    chord whose ends are apart."""
    if not isinstance(out.name, str) or not 0 < len(out.name) <= MAX_NAME:
        raise BadInput(f"name must be a string of 1 to {MAX_NAME} characters, got {checks.shown(out.name)}")
    if not isinstance(out.unit, str):
        raise BadInput(f"unit must be a string, got {checks.shown(out.unit)}")
    for f in fields(out):
        if f.name == "body":
            mech.body(out.body)
        if f.name not in _PLACE_FIELDS:
            continue
        place = getattr(out, f.name)
        allowed = (NodeRef,) if f.type == "NodeRef" else (NodeRef, BeamPoint, BodyPoint)
        if not isinstance(place, allowed):
            raise BadInput(f"{f.name} must be a {' or a '.join(t.__name__ for t in allowed)}, "
                             f"got {checks.shown(place)}")
        mech.place(place)
    if isinstance(out, (ChordAngle, ChordDeflection)):   # a chord from start to end: it needs a length
        ends = [_as_node(mech, out.start), _as_node(mech, out.end)]
        reference = {ref: mech.reference_state(ref)[None, :] for end in (out.start, out.end)
                     for ref in place_states(mech, end)}
        a, b = (point_history(mech, end, reference)[0] for end in (out.start, out.end))
        if ends[0] == ends[1] or one_place(mech, a, b):
            raise BadInput(f"start and end are at one place ({ends[0]}, {ends[1]}): the chord between them "
                             f"has no direction")


def required_nodes(mech: Mechanism, outputs) -> list:
    """The distinct nodes and bodies (NodeRef, BodyRef) that ``outputs`` need, in first-use order."""
    seen: dict[NodeRef, None] = {}
    for out in outputs:
        for ref in out.nodes(mech):
            seen.setdefault(ref, None)
    return list(seen)


def select(mech: Mechanism, names) -> tuple:
    """The mechanism's outputs called ``names`` (all when ``names`` is None)."""
    if names is None:
        return mech.outputs
    known = {o.name: o for o in mech.outputs}
    picked = []
    for name in names:
        if name not in known:
            raise BadInput(f"unknown output {name!r}; outputs are {sorted(known)}")
        picked.append(known[name])
    return tuple(picked)


#: The output types, for type checks.
OUTPUTS = (ChordAngle, TransverseDeflection, AxialDisplacement, SlopeAngle, ChordDeflection, Coordinate,
           Displacement, BodyAngle, AngularVelocity)
