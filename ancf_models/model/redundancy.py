"""Joints that repeat each other's constraints (a doubled pin, a pin and a clamp on one node):
refused as input, since an engine that keeps joints as Lagrange multipliers (Exudyn) then has
a singular system while one that eliminates coordinates (the reference engine) does not, so
the engines would not treat the same mechanism the same way.

Every joint fixes node positions (directions in the plane) or makes two nodes' positions
equal; slopes are fixed only by clamps, which fix their node's position too.  Nodes joined by
pins share one position; the joints acting on such a group are redundant when the directions
they fix are linearly dependent (more than two, or two parallel ones), and a pin is redundant
when its nodes already share a position.  The joints of rigid bodies (on a
:class:`~.refs.BodyPoint`, :class:`~.joints.ClampToBody`) are not linear in the coordinates
and are left out here; an engine finds theirs repeated when it solves (a singular system).
"""
from __future__ import annotations

import numpy as np

from ..errors import BadInput
from .joints import Pin, Slider, joined
from .refs import NodeRef

_AXES = (np.array([1.0, 0.0]), np.array([0.0, 1.0]))


def _describe(joints, k: int) -> str:
    joint = joints[k]
    nodes = (joint.node_a, joint.node_b) if _is_pin(joint) else (joint.node,)
    return f"joints[{k}] ({type(joint).__name__} at {' and '.join(f'{n.beam}[{n.index}]' for n in nodes)})"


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
