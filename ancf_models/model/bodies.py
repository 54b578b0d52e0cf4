"""Rigid parts of a mechanism: planar rigid bodies and point masses.

Conventions as in :mod:`.mechanism`: SI units, angles in rad, counter-clockwise positive.
A rigid body's state is its centre of mass ``(x, y)`` (m) and its angle (rad); its places
are :class:`~.refs.BodyPoint`\\ s, by coordinates in its own frame (from the centre of
mass, along axes that turn with it).  Engines report a body as its frame
``[x, y, cos(angle), sin(angle)]`` under its :class:`~.refs.BodyRef`.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import BadInput
from . import checks
from .input_limits import MAX_NAME
from .refs import BeamPoint, NodeRef
from .values import Value


class RigidBody(Value):
    """A planar rigid body called ``name``: ``mass`` (kg, > 0), ``inertia`` (kg m^2, > 0, about
    its centre of mass), its centre of mass initially at ``position`` (m) and its frame turned
    by ``angle`` (rad) from the global axes.  Gravity acts at the centre of mass; its initial
    velocity is the mechanism's initial motion (at rest by default)."""

    name: str
    mass: float
    inertia: float
    position: tuple = (0.0, 0.0)
    angle: float = 0.0

    def __post_init__(self):
        if not isinstance(self.name, str) or not 0 < len(self.name) <= MAX_NAME:
            raise BadInput(f"body name must be a string of 1 to {MAX_NAME} characters, got {checks.shown(self.name)}")
        object.__setattr__(self, "mass", checks.positive(f"{self.name}.mass", self.mass))
        object.__setattr__(self, "inertia", checks.positive(f"{self.name}.inertia", self.inertia))
        object.__setattr__(self, "position", checks.vector2(f"{self.name}.position", self.position))
        object.__setattr__(self, "angle", checks.real(f"{self.name}.angle", self.angle))

    def frame(self) -> np.ndarray:
        """The reference frame ``[x, y, cos(angle), sin(angle)]``."""
        return np.array([*self.position, math.cos(self.angle), math.sin(self.angle)])

    @property
    def radius(self) -> float:
        """Its radius of gyration (m), ``sqrt(inertia / mass)``: the size a picture draws it at."""
        return math.sqrt(self.inertia / self.mass)


class PointMass(Value):
    """A point mass of ``mass`` (kg, > 0) at a beam node or a point along a beam (``where``, a
    :class:`~.refs.NodeRef` or :class:`~.refs.BeamPoint`): a payload that moves with the beam
    there, under gravity, without rotary inertia."""

    where: object
    mass: float

    def __post_init__(self):
        if not isinstance(self.where, (NodeRef, BeamPoint)):
            raise BadInput(f"PointMass.where must be a NodeRef or a BeamPoint, got {checks.shown(self.where)}")
        object.__setattr__(self, "mass", checks.positive("PointMass.mass", self.mass))


def frame_point(frame: np.ndarray, local) -> np.ndarray:
    """Position (m) of the point at ``local`` (m, body coordinates) of frames ``frame``
    ``[x, y, cos, sin]`` (shape (..., 4)); shape (..., 2).  Linear in the frame, so applied to
    the frames' rates it gives the point's velocity (m/s)."""
    frame = np.asarray(frame, dtype=float)
    lx, ly = local
    c, s = frame[..., 2], frame[..., 3]
    return np.stack([frame[..., 0] + c * lx - s * ly, frame[..., 1] + s * lx + c * ly], axis=-1)


def angular_rate(frame: np.ndarray, rate: np.ndarray) -> np.ndarray:
    """Angular velocity (rad/s) of a direction ``frame[..., 2:]`` turning at ``rate[..., 2:]``:
    ``(d x d') / |d|^2`` (a body's frame, or a beam node's slope)."""
    d, dd = np.asarray(frame, dtype=float)[..., 2:], np.asarray(rate, dtype=float)[..., 2:]
    return (d[..., 0] * dd[..., 1] - d[..., 1] * dd[..., 0]) / np.sum(d * d, axis=-1)
