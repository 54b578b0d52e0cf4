"""A rigid body in the floating frame of reference formulation: a body without modes.

Its frame is its own, the origin at the centre of mass and the angle the body's, so that of
the invariants of :mod:`.body` only the mass ``m`` and the inertia ``J`` about the origin
remain (the first moment about the centre of mass is zero), and its generalized coordinates
are ``p = [R_x, R_y, theta]``.  A point of it at ``local`` (a
:class:`~ancf_models.model.refs.BodyPoint`) is a point of :mod:`.points` with a constant
body-frame position ``local`` and the frame's x axis as its slope, so that the joints and
loads of :mod:`.points` act on it as on the points of a beam: a moment on its slope turns
the body, a clamp of its slope fixes (or drives) the body's angle.  It reports its frame
``[x, y, cos, sin]`` (the :class:`~ancf_models.model.refs.BodyRef` of the body).
"""
from __future__ import annotations

import numpy as np

_EMPTY = np.zeros(0)


class RigidPart:
    """The floating-frame model of one :class:`~ancf_models.model.bodies.RigidBody`.

    ``length``: the length (m) positions are measured in for Newton's error norm (the
    mechanism's longest beam).  It has the attributes and methods of
    :class:`~.body.FlexibleBody` that the system reads, with no modes.
    """

    modes = 0
    size = 3
    #: One "node": the frame it reports, ``[x, y, cos, sin]``.
    nodes = 1
    damping = 0.0
    first_moment = 0j
    node_shortening = None

    def __init__(self, body, length: float):
        self.body, self.name = body, body.name
        self.mass, self.inertia = body.mass, body.inertia
        self.first_moment_modes = np.zeros(0, dtype=complex)
        self.inertia_modes = self.turn_modes = _EMPTY
        self.coupling = self.stiffness = self.centrifugal = self.axial_load = np.zeros((0, 0))
        self.basis = np.zeros((4, 0))
        self.unit = np.array([1.0 / length, 1.0 / length, 1.0])

    def point(self, lx: float, ly: float) -> tuple:
        """The point at ``(lx, ly)`` (m, body frame): ``(arc, position0, slope0, position_modes,
        slope_modes)`` as :meth:`~.body.FlexibleBody.point` gives them; its slope is the frame's x axis."""
        return 0.0, complex(lx, ly), 1.0 + 0.0j, np.zeros(0, dtype=complex), np.zeros(0, dtype=complex)

    def point_geometric(self, arc: float) -> np.ndarray:
        """No modes: no geometric stiffness."""
        return np.zeros((0, 0))

    def reference_coordinates(self) -> np.ndarray:
        """``p`` where the body is placed: its centre of mass and angle."""
        return np.array([*self.body.position, self.body.angle])

    def coordinates(self, p: np.ndarray) -> np.ndarray:
        """Its frame ``[x, y, cos(theta), sin(theta)]``, shape (..., 4)."""
        return np.concatenate([p[..., :2], np.cos(p[..., 2:3]), np.sin(p[..., 2:3])], axis=-1)

    def velocities(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """The frame's rate ``[vx, vy, -w sin, w cos]``, shape (..., 4)."""
        return np.concatenate([v[..., :2], -v[..., 2:3] * np.sin(p[..., 2:3]), v[..., 2:3] * np.cos(p[..., 2:3])],
                              axis=-1)

    def elastic_rotation(self, q: np.ndarray) -> np.ndarray:
        """A rigid body does not deform: zero per sample."""
        return np.zeros(len(q))

    def jacobian(self, p: np.ndarray) -> np.ndarray:
        """``d frame / dp`` (4, 3)."""
        out = np.zeros((4, 3))
        out[0, 0] = out[1, 1] = 1.0
        out[2, 2], out[3, 2] = -np.sin(p[2]), np.cos(p[2])
        return out

    def mass_by_invariants(self, p: np.ndarray) -> np.ndarray:
        """``diag(m, m, J)``."""
        return np.diag([self.mass, self.mass, self.inertia])
