"""Joints that repeat each other's constraints (a doubled pin, a pin and a clamp on one node):
refused as input, since an engine that keeps joints as Lagrange multipliers (Exudyn) then has
a singular system while one that eliminates coordinates (the reference engine) does not, so
the engines would not treat the same mechanism the same way.

Every joint fixes node positions (directions in the plane) or makes two nodes' positions
equal; slopes are fixed only by clamps, which fix their node's position too.  Nodes joined by
pins share one position; the joints acting on such a group are redundant when the directions
they fix are linearly dependent (more than two, or two parallel ones), and a pin is redundant
when its nodes already share a position.

The joints of rigid bodies (on a :class:`~.refs.BodyPoint`, :class:`~.joints.ClampToBody`) are not
linear in the coordinates: the joints of every group of nodes and bodies that they join (with the
pins between them) are linearised about the reference configuration, each a few rows of the
constraints' gradient in the group's coordinates (a node's ``[x, y, x', y']``, a body's ``[x, y,
angle]``), and a joint whose rows depend on those of the joints before it is redundant (a body
clamped and also pinned to ground, a node clamped to a body twice, two bodies pinned to each other
and each to ground).  Rows that depend only at the reference configuration (a chain of rigid bodies
at a dead centre) are refused the same way: every engine's first step there is singular too.  Point
masses add no coordinates and no constraints, so they cannot make joints redundant.
"""
from __future__ import annotations

import numpy as np

from ..errors import BadInput
from .joints import Clamp, ClampToBody, Pin, PinToGround, Slider, joined
from .refs import BodyPoint, BodyRef, NodeRef

_AXES = (np.array([1.0, 0.0]), np.array([0.0, 1.0]))
#: A row of the linearised constraints whose part outside the span of the rows before it is at most
#: this fraction of its length depends on them.
_DEPENDENT = 1e-9


def _place_text(place) -> str:
    if isinstance(place, BodyPoint):
        return f"{place.body} point ({place.local[0]:g}, {place.local[1]:g})"
    return f"{place.beam}[{place.index}]"


def _describe(joints, k: int) -> str:
    joint = joints[k]
    return f"joints[{k}] ({type(joint).__name__} at {' and '.join(_place_text(p) for p in joined(joint))})"


def _is_pin(joint) -> bool:
    """Whether ``joint`` joins two nodes (a Pin); the others act on one node."""
    return isinstance(joint, Pin)


def check_redundant_joints(mechanism) -> None:
    """ValueError naming the first joint of ``mechanism`` (a Mechanism) whose constraints repeat
    those of earlier joints, and those joints."""
    # None: a joint of a rigid body (left out)
    joints = [j if all(isinstance(p, NodeRef) for p in joined(j)) else None for j in mechanism.joints]
    parent: dict = {}

    def root(node):
        while parent.get(node, node) != node:
            node = parent[node]
        return node

    members: dict = {}   # group root -> joint indices that made the group
    for k, joint in enumerate(joints):
        if joint is None or not _is_pin(joint):
            continue
        a, b = mechanism.node(joint.node_a), mechanism.node(joint.node_b)
        if a == b:
            raise BadInput(f"{_describe(joints, k)} pins a node to itself: remove it")
        ra, rb = root(a), root(b)
        if ra == rb:
            raise BadInput(f"redundant joints: {_describe(joints, k)} joins nodes already joined by "
                             f"{', '.join(_describe(joints, i) for i in members[ra])}: remove one")
        parent[rb] = ra
        members[ra] = members.pop(ra, []) + members.pop(rb, []) + [k]

    fixed: dict = {}     # group root -> [(joint index, direction)] of the independent fixed directions
    for k, joint in enumerate(joints):
        if joint is None or _is_pin(joint):
            continue
        group = root(mechanism.node(joint.node))
        directions: tuple
        if isinstance(joint, Slider) and not joint.driven:    # the normal to its guide
            directions = (joint.normal,)
        else:   # PinToGround, Clamp (driven or not), a driven Slider: the position is fixed
            directions = _AXES
        rows = fixed.setdefault(group, [])
        for direction in directions:
            if len(rows) == 2 or (rows and abs(rows[0][1][0] * direction[1] - rows[0][1][1] * direction[0]) < 1e-9):
                others = sorted({i for i, _ in rows} | set(members.get(group, [])))
                raise BadInput(f"redundant joints: {_describe(joints, k)} fixes a direction of a position already "
                                 f"fixed by {', '.join(_describe(joints, i) for i in others)}: remove one")
            rows.append((k, direction))


def _position_rows(mechanism, place, length: float) -> list:
    """The two rows ``{(state, coordinate): value}`` of the change of ``place``'s position (m) in the
    coordinates of its node or body, a body's angle as ``length`` times it (so that every entry is
    a number of order one)."""
    state = mechanism.state_of(place)
    if isinstance(place, NodeRef):
        return [{(state, 0): 1.0}, {(state, 1): 1.0}]
    arm = mechanism.position(place) - np.asarray(mechanism.body(place.body).position)  # A p (m)
    return [{(state, 0): 1.0, (state, 2): -arm[1] / length}, {(state, 1): 1.0, (state, 2): arm[0] / length}]


def _turn_row(mechanism, place, length: float) -> dict:
    """The row of the change of the angle (rad) of a node's slope or of a body."""
    state = mechanism.state_of(place)
    if isinstance(state, BodyRef):
        return {(state, 2): 1.0 / length}
    slope = mechanism.reference(state)[2:]
    square = float(slope @ slope)
    return {(state, 2): -slope[1] / square, (state, 3): slope[0] / square}


def _minus(a: dict, b: dict) -> dict:
    out = dict(a)
    for key, value in b.items():
        out[key] = out.get(key, 0.0) - value
    return out


def _joint_rows(mechanism, joint, length: float) -> list:
    """The rows of ``joint``'s constraints, linearised about the reference configuration."""
    places = joined(joint)
    position = _position_rows(mechanism, places[0], length)
    if isinstance(joint, (Pin, ClampToBody)):
        rows = [_minus(a, b) for a, b in zip(position, _position_rows(mechanism, places[1], length))]
        if isinstance(joint, ClampToBody):
            rows.append(_minus(_turn_row(mechanism, places[0], length), _turn_row(mechanism, places[1], length)))
        return rows
    if isinstance(joint, Slider) and not joint.driven:   # along the normal to its guide
        return [{key: joint.normal[0] * position[0].get(key, 0.0) + joint.normal[1] * position[1].get(key, 0.0)
                 for key in position[0].keys() | position[1].keys()}]
    if isinstance(joint, Clamp):
        state = mechanism.state_of(places[0])
        if isinstance(state, NodeRef) and not joint.driven:   # the whole slope
            return position + [{(state, 2): 1.0}, {(state, 3): 1.0}]
        return position + [_turn_row(mechanism, places[0], length)]
    if not isinstance(joint, (PinToGround, Slider)):
        raise BadInput(f"unknown joint {type(joint).__name__}")
    return position   # PinToGround, a driven Slider: the position


def _groups_with_bodies(mechanism) -> list:
    """The joint indices of every group of nodes and bodies joined to each other that holds a body."""
    parent: dict = {}

    def root(state):
        while parent.get(state, state) != state:
            state = parent[state]
        return state

    for joint in mechanism.joints:
        first, *rest = (root(mechanism.state_of(p)) for p in joined(joint))
        for other in rest:
            if other != first:
                parent[other] = first
    groups: dict = {}
    for k, joint in enumerate(mechanism.joints):
        groups.setdefault(root(mechanism.state_of(joined(joint)[0])), []).append(k)
    return [ks for ks in groups.values()
            if any(isinstance(mechanism.state_of(p), BodyRef) for k in ks for p in joined(mechanism.joints[k]))]


def check_redundant_body_joints(mechanism) -> None:
    """BadInput naming the first joint of ``mechanism`` in a group holding a rigid body whose
    constraints, linearised about the reference configuration, depend on those of the joints before
    it, and those joints (see the module)."""
    joints = mechanism.joints
    length = max(p.beam.length for p in mechanism.beams)
    for group in _groups_with_bodies(mechanism):
        rows = [(k, row) for k in group for row in _joint_rows(mechanism, joints[k], length)]
        columns = {key: i for i, key in enumerate(dict.fromkeys(key for _, row in rows for key in row))}
        matrix = np.zeros((len(rows), len(columns)))
        for i, (_, row) in enumerate(rows):
            for key, value in row.items():
                matrix[i, columns[key]] = value
        # column i of R: row i against the rows before it; |R[i, i]| is its part outside their span
        found = np.abs(np.diag(np.linalg.qr(matrix.T, mode="r")))
        dependent = np.flatnonzero(found <= _DEPENDENT * np.linalg.norm(matrix[:len(found)], axis=1))
        if len(dependent) == 0 and len(rows) <= len(found):
            continue
        i = int(dependent[0]) if len(dependent) else len(found)
        k = rows[i][0]
        weights = np.linalg.lstsq(matrix[:i].T, matrix[i], rcond=None)[0]
        others = sorted({rows[j][0] for j in np.flatnonzero(np.abs(weights) > 1e-6 * np.abs(weights).max())} - {k})
        raise BadInput(f"redundant joints: {_describe(joints, k)} fixes what "
                       f"{', '.join(_describe(joints, j) for j in others) or 'its own other rows'} already fix "
                       f"(in the reference configuration): remove one")
