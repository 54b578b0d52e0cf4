"""The joints of a planar mechanism, as data: between beam nodes, points of rigid bodies and
the ground.

A joint joins places that coincide in the reference configuration (the initial one):
beam nodes (:class:`~.refs.NodeRef`) and points of rigid bodies (:class:`~.refs.BodyPoint`).
What a joint holds:

- :class:`PinToGround`: the place's position is fixed (a revolute joint to ground);
- :class:`Clamp`: a node's position and slope are fixed, a body's position and angle; with a
  law, the slope's direction or the body's angle is driven;
- :class:`Pin`: two places keep equal positions, each turning freely (a revolute joint);
- :class:`Slider`: the place moves on a straight guide fixed in space (driven: along it by a law);
- :class:`ClampToBody`: a beam node keeps its position on a body and its slope's direction
  turns with the body (the beam is clamped to the body; its axial strain stays free).
"""
from __future__ import annotations

import math
from typing import Union

import numpy as np

from ..errors import BadInput
from . import checks
from .laws import LAWS, Law, evaluate
from .refs import JOINABLE, BodyPoint, NodeRef
from .values import Value


def _check_place(name: str, place, allowed=JOINABLE) -> None:
    """ValueError unless ``place`` is of the types ``allowed``."""
    if not isinstance(place, allowed):
        raise BadInput(f"{name} must be a {' or a '.join(t.__name__ for t in allowed)}, got {place!r}")


class PinToGround(Value):
    """The node's (or body point's) position is fixed where it is; its slope (the body) turns
    freely (eq. 27 with ground)."""

    node: NodeRef | BodyPoint

    def __post_init__(self):
        _check_place("PinToGround.node", self.node)


class Clamp(Value):
    """The node's position and slope are fixed where they are; on a :class:`~.refs.BodyPoint`,
    the body's point and its angle are (the body is welded to the ground).

    With ``angle`` (a law, rad, counter-clockwise, 0 at t = 0) the clamp is driven: the
    node's position stays fixed and the direction of its slope is the reference direction
    turned by ``angle(t)``, the slope's length (the axial strain at the node) staying free, as
    a real clamp allows; a body turns about its fixed point by ``angle(t)`` (a driven body).
    """

    node: NodeRef | BodyPoint
    angle: Law | None = None

    def __post_init__(self):
        _check_place("Clamp.node", self.node)
        _check_drive("Clamp.angle", self.angle, "rad")

    @property
    def driven(self) -> bool:
        """Whether the slope's direction (the body's angle) follows a law."""
        return self.angle is not None


class Pin(Value):
    """Two coincident places (nodes or body points) keep equal positions; their slopes and
    bodies turn independently (eq. 27)."""

    node_a: NodeRef | BodyPoint
    node_b: NodeRef | BodyPoint

    def __post_init__(self):
        _check_place("Pin.node_a", self.node_a)
        _check_place("Pin.node_b", self.node_b)


class Slider(Value):
    """The node (or body point) moves on a straight guide through its reference position.

    ``direction`` (rad) is the guide's angle from +x; the place's displacement normal to it
    is zero; a node's slope and a body's angle stay free.  The slider itself is massless (a
    slider of mass: a :class:`~.bodies.RigidBody` on the guide, pinned to the node).  With
    ``position`` (a law, m, 0 at t = 0) the slider is driven: the place's displacement along
    the guide is ``position(t)``, so its position is prescribed.
    """

    node: NodeRef | BodyPoint
    direction: float = 0.0
    position: Law | None = None

    def __post_init__(self):
        _check_place("Slider.node", self.node)
        object.__setattr__(self, "direction", checks.real("direction", self.direction))
        _check_drive("Slider.position", self.position, "m")

    @property
    def driven(self) -> bool:
        """Whether the place's position along the guide follows a law."""
        return self.position is not None

    @property
    def normal(self) -> np.ndarray:
        """Unit normal of the guide, k x t."""
        return np.array([-math.sin(self.direction), math.cos(self.direction)])

    @property
    def tangent(self) -> np.ndarray:
        """Unit direction of the guide."""
        return np.array([math.cos(self.direction), math.sin(self.direction)])


class ClampToBody(Value):
    """Beam node ``node`` clamped to a rigid body at its point ``point`` (coincident in the
    reference configuration): the node stays at that point of the body, and the direction of
    its slope turns with the body (the angle between them stays that of the reference
    configuration); the slope's length (the axial strain at the node) stays free, as in a
    :class:`Clamp`.  A beam on a hub, a beam welded to a rigid link."""

    node: NodeRef
    point: BodyPoint

    def __post_init__(self):
        _check_place("ClampToBody.node", self.node, (NodeRef,))
        _check_place("ClampToBody.point", self.point, (BodyPoint,))


def _check_drive(name: str, law, unit: str) -> None:
    """ValueError unless ``law`` is None or a law that is 0 at t = 0 (the reference
    configuration is the initial one)."""
    if law is None:
        return
    if not isinstance(law, LAWS):
        raise BadInput(f"{name} must be None or one of {', '.join(t.__name__ for t in LAWS)}, "
                         f"got {type(law).__name__}")
    start = float(evaluate(law, 0.0))
    if abs(start) > 1e-12:
        raise BadInput(f"{name} must be 0 at t = 0 (the reference configuration is the initial one), "
                         f"got {start!r} {unit}")


Joint = Union[PinToGround, Clamp, Pin, Slider, ClampToBody]
#: The joint types every engine implements.
JOINTS = (PinToGround, Clamp, Pin, Slider, ClampToBody)


def joined(joint) -> tuple:
    """The places a joint joins, in field order."""
    if isinstance(joint, Pin):
        return joint.node_a, joint.node_b
    if isinstance(joint, ClampToBody):
        return joint.node, joint.point
    return (joint.node,)
