"""Rigid bodies and point masses in the reduced equations; the joints of rigid bodies as
constraint rows with Lagrange multipliers.

A rigid body has three independent coordinates (:attr:`~.constraints.CoordinateMap.body_columns`):
the displacement of its centre of mass and its rotation, so its mass matrix ``diag(m, m, J)`` is
constant and joins the constant mass matrix of the beams, as does a point mass (``m S^T S`` on its
element, eq. 2).  Gravity acts at the centre of mass; a moment on a body is a constant force on
its rotation, a force at a body point ``r = c + R(angle) p`` adds the torque
``(R p) x F``, which turns with the body (its stiffness ``-(R p) . F`` on the rotation).

The joints of a body are not linear in these coordinates, so they are not eliminated
(:mod:`.constraints`) but kept as rows ``g(z, t) = 0`` with multipliers, re-linearised at every
Newton iteration (:class:`BodyRows`): for places ``r_a`` (a beam node, linear in ``z``; a body
point, ``c + R p``)

- a pin: ``r_a - r_b = 0``, to ground ``r_a - r_0 = 0`` (two rows);
- a clamp of a body: its point fixed (two rows) and ``angle - angle_0 - law(t) = 0`` (one);
- a slider: ``n . (r_a - r_0) = 0``, driven ``r_a - r_0 - d law(t) = 0``;
- a beam node clamped to a body: its position on the body (two rows) and its slope ``s`` normal to
  the body's turned normal, ``n(phi) . s = 0`` with ``phi = alpha + (angle - angle_0)`` (one row).

Each row gives its value, its gradient ``G`` and the velocity term of ``g'' = G z'' + gamma``
(exact: ``-(R p) w^2`` for a body point, ``-2 (t . s') w - (n . s) w^2`` for the clamp, the laws'
second derivatives), which the consistent accelerations at each segment's start need.
"""
from __future__ import annotations

import math

import numpy as np

from .constraints import joins_a_body
from .description import BodyPoint, Clamp, ClampToBody, Moment, Pin, PinToGround, Slider, pieces_on
from .element import shape_matrix
from .failure import InvalidInput


def _turn(angle, local):
    """``R(angle) local``, shape (2,)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([c * local[0] - s * local[1], s * local[0] + c * local[1]])


def reference_point(body, local) -> tuple:
    """The reference position ``c + R p`` (m) of the point at ``local`` (m, in the frame of ``body``, a
    :class:`~.description.RigidBody`)."""
    c, s = math.cos(body.angle), math.sin(body.angle)
    return (body.position[0] + c * local[0] - s * local[1], body.position[1] + s * local[0] + c * local[1])


def add_point_masses(problem, element_of, lengths, mass, gravity) -> None:
    """Add every point mass of ``problem`` to the element mass matrices ``mass`` (elements, 8, 8) and
    gravity forces ``gravity`` (elements, 8), in place: ``m S^T S`` and ``m S^T g`` at its point of its
    element (``element_of(place)`` -> ``(element, xi)``)."""
    for point in problem.point_masses:
        k, xi = element_of(point.where)
        shape = shape_matrix(xi, lengths[k])
        mass[k] += point.mass * shape.T @ shape
        gravity[k] += point.mass * shape.T @ np.asarray(problem.gravity, dtype=float)


class Bodies:
    """The rigid bodies of a system: their columns in ``z``, masses, loads and reported frames."""

    def __init__(self, problem, cmap, n: int):
        self.problem, self.n = problem, n
        self.columns, self.reference = cmap.body_columns, cmap.body_reference
        self.angle_columns = self.columns[:, 2]
        self.masses = np.array([[b.mass, b.mass, b.inertia] for b in problem.bodies]).reshape(-1, 3)
        # forces at body points: (index among the constant-vector loads, body, local point, force vector)
        self.torques: list[tuple] = []

    def mass_diagonal(self) -> tuple:
        """``(columns, values)``: the bodies' masses (kg) and inertias (kg m^2) on their coordinates."""
        return self.columns.ravel(), self.masses.ravel()

    def gravity(self) -> np.ndarray:
        """Generalized gravity forces (N) on the bodies' coordinates, a vector of length n."""
        out = np.zeros(self.n)
        for k, body in enumerate(self.problem.bodies):
            out[self.columns[k, :2]] += body.mass * np.asarray(self.problem.gravity, dtype=float)
        return out

    def load_vector(self, position: int, load) -> np.ndarray:
        """The constant part of a load at a body point, per unit of its law (length n): a moment on the
        rotation, a force on the centre of mass (its torque, which turns, is :meth:`torque_terms`'s;
        ``position`` is the load's index among the loads whose law scales a vector)."""
        out = np.zeros(self.n)
        k = load.where.body
        if isinstance(load, Moment):
            out[self.angle_columns[k]] = 1.0
        else:
            out[self.columns[k, :2]] = load.vector
            self.torques.append((position, k, np.asarray(load.where.local), np.asarray(load.vector)))
        return out

    def torque_terms(self, z, values) -> tuple | None:
        """``(columns, torques, stiffness)`` of the forces at body points for law ``values`` (of the loads
        whose law scales a vector): ``(R p) x F`` (N m) on each body's rotation and its stiffness
        ``-d/d(angle)`` = ``(R p) . F``; None without such forces."""
        if not self.torques:
            return None
        columns, torque, stiffness = [], [], []
        for position, k, local, vector in self.torques:
            arm = _turn(self.reference[k, 2] + z[self.angle_columns[k]], local)
            value = values[position]
            columns.append(self.angle_columns[k])
            torque.append(value * (arm[0] * vector[1] - arm[1] * vector[0]))
            stiffness.append(value * float(arm @ vector))
        return np.array(columns), np.array(torque), np.array(stiffness)

    def frame(self, k: int, z, v=None) -> np.ndarray:
        """The frame ``[x, y, cos, sin]`` (m, dimensionless) of body number ``k`` for states ``z`` (samples, n),
        or with ``v`` its rate ``[vx, vy, -w sin, w cos]`` (m/s, rad/s), shape (samples, 4)."""
        x, y, angle = (self.reference[k] + np.asarray(z)[:, self.columns[k]]).T
        if v is None:
            return np.column_stack([x, y, np.cos(angle), np.sin(angle)])
        rate = np.asarray(v)[:, self.columns[k]]
        return np.column_stack([rate[:, :2], -rate[:, 2] * np.sin(angle), rate[:, 2] * np.cos(angle)])


def _numbers(cmap, rows) -> tuple:
    """``(columns, scale, reference)`` of the absolute coordinates ``rows`` of ``q``, as Python numbers."""
    return (tuple(int(c) for c in cmap.column[rows]), tuple(float(c) for c in cmap.scale[rows]),
            tuple(float(r) for r in cmap.reference[rows]))


class BodyJoints:
    """The joints of a system's rigid bodies as constraint rows (``count`` of them); :meth:`at` gives
    them at a time.

    The rows are few and small, so they are held as plain Python numbers and evaluated with
    :mod:`math` (NumPy's overhead on arrays of two or three entries would cost more than the
    arithmetic): the *places* they join (``("body", columns, reference, local)`` of a body point,
    ``("node", columns, scale, reference)`` of a beam node), and the rows, ``("position", terms,
    offset, drive)`` (``sum w . r_place - offset - component law(t)``), ``("angle", column, law)``
    and ``("clamp", slope columns, scale, reference, rotation column, alpha)``.
    """

    def __init__(self, problem, cmap, bodies: Bodies):
        self.n = cmap.size
        self.places: list[tuple] = []
        self.rows: list[tuple] = []
        laws: list = []

        def place(where) -> int:
            if isinstance(where, BodyPoint):
                k = where.body
                self.places.append(("body", tuple(int(c) for c in cmap.body_columns[k]),
                                    tuple(float(r) for r in cmap.body_reference[k]), tuple(where.local)))
            else:
                rows = 4 * where.index + np.arange(2)
                self.places.append(("node", *_numbers(cmap, rows)))
            return len(self.places) - 1

        def position_rows(a, b=None, r0=(0.0, 0.0), direction=None, law=None, normal=None):
            pa, pb = place(a), place(b) if b is not None else None
            if law is not None:
                laws.append(law)
            for w in ([tuple(normal)] if normal is not None else [(1.0, 0.0), (0.0, 1.0)]):
                terms = [(pa, w)] + ([(pb, (-w[0], -w[1]))] if pb is not None else [])
                drive = None if law is None else (len(laws) - 1, w[0] * direction[0] + w[1] * direction[1])
                self.rows.append(("position", terms, w[0] * r0[0] + w[1] * r0[1], drive))

        for joint in problem.joints:
            if not joins_a_body(joint):
                continue
            if isinstance(joint, Pin):
                position_rows(joint.place_a, joint.place_b)
            elif isinstance(joint, ClampToBody):
                position_rows(joint.node, joint.point)
                columns, scale, slope = _numbers(cmap, 4 * joint.node.index + np.arange(2, 4))
                rotation = int(cmap.body_columns[joint.point.body, 2])
                self.rows.append(("clamp", columns, scale, slope, rotation, math.atan2(slope[1], slope[0])))
            elif isinstance(joint, (Slider, PinToGround, Clamp)) and isinstance(joint.place, BodyPoint):
                r0 = reference_point(problem.bodies[joint.place.body], joint.place.local)
                if isinstance(joint, Slider) and joint.driven:
                    position_rows(joint.place, r0=r0, direction=tuple(joint.tangent), law=joint.position)
                elif isinstance(joint, Slider):
                    position_rows(joint.place, r0=r0, normal=joint.normal)
                else:
                    position_rows(joint.place, r0=r0)
                if isinstance(joint, Clamp):
                    if joint.driven:
                        laws.append(joint.angle)
                    self.rows.append(("angle", int(cmap.body_columns[joint.place.body, 2]),
                                      len(laws) - 1 if joint.driven else None))
            else:
                raise InvalidInput(f"joints: unsupported joint of a rigid body {joint!r}")
        self._laws = tuple(laws)
        self.count = len(self.rows)

    def laws(self) -> tuple:
        """The laws of the driven rows, in order."""
        return self._laws

    def pieces(self, t0: float, t1: float) -> tuple:
        """The smooth pieces of the laws on the segment ``(t0, t1)`` (s)."""
        return pieces_on(self.laws(), t0, t1)

    def at(self, t: float, pieces: tuple, n: int) -> "BodyRows":
        """The rows at time ``t`` (s) for ``n`` independent coordinates (linearised by :meth:`BodyRows.update`)."""
        return BodyRows(self, n, [[float(p(t, k)) for k in range(3)] for p in pieces])


class BodyRows:
    """The rigid bodies' constraint rows at one instant, linearised at the ``z`` of the last
    :meth:`update`: ``matrix`` G (count, n), :meth:`violation` and :meth:`velocity_term` (the
    interface of :class:`~.driven.DrivenRows`).  ``drives``: each law's value, rate and acceleration."""

    #: They depend on the coordinates: a solver re-linearises them at every iteration.
    linear = False

    def __init__(self, joints: BodyJoints, n: int, drives: list):
        self.joints, self.n, self.drives = joints, n, drives
        self.matrix = np.zeros((joints.count, n))
        self._z: np.ndarray | None = None
        self._g = np.zeros(joints.count)

    def _evaluate(self, z, v=None, matrix=None) -> np.ndarray:
        """``g`` at ``z`` (with ``v``: the velocity term of ``g''`` instead); with ``matrix``, G written into it."""
        zl, vl = z.tolist(), None if v is None else v.tolist()
        positions: list[tuple] = []
        arms: list[tuple | None] = []
        for kind, columns, second, third in self.joints.places:
            if kind == "body":
                (cx, cy, ct), (x0, y0, t0), (lx, ly) = columns, second, third
                c, s = math.cos(t0 + zl[ct]), math.sin(t0 + zl[ct])
                ax, ay = c * lx - s * ly, s * lx + c * ly
                w2 = 0.0 if vl is None else vl[ct] ** 2
                arms.append((ax, ay))
                positions.append((-ax * w2, -ay * w2) if vl is not None else (x0 + zl[cx] + ax, y0 + zl[cy] + ay))
            else:
                (cx, cy), (sx, sy), (rx, ry) = columns, second, third
                arms.append(None)
                positions.append((0.0, 0.0) if vl is not None else (rx + sx * zl[cx], ry + sy * zl[cy]))
        if matrix is not None:
            matrix[:] = 0.0
        out = []
        for row, entry in enumerate(self.joints.rows):
            kind = entry[0]
            if kind == "position":
                _, terms, offset, drive = entry
                value = 0.0 if vl is not None else -offset
                if drive is not None:
                    value -= drive[1] * self.drives[drive[0]][2 if vl is not None else 0]
                for index, (wx, wy) in terms:
                    px, py = positions[index]
                    value += wx * px + wy * py
                    if matrix is not None:
                        kind_p, columns, second, _ = self.joints.places[index]
                        arm = arms[index]
                        if arm is not None:   # a body point
                            ax, ay = arm
                            matrix[row, columns[0]] += wx
                            matrix[row, columns[1]] += wy
                            matrix[row, columns[2]] += wy * ax - wx * ay
                        else:
                            matrix[row, columns[0]] += wx * second[0]
                            matrix[row, columns[1]] += wy * second[1]
            elif kind == "angle":
                _, column, law = entry
                drive = self.drives[law] if law is not None else (0.0, 0.0, 0.0)
                value = -drive[2] if vl is not None else zl[column] - drive[0]
                if matrix is not None:
                    matrix[row, column] = 1.0
            else:   # clamp: n(phi) . s, phi = alpha + rotation
                _, (c0, c1), (s0, s1), (r0, r1), column, alpha = entry
                c, s = math.cos(alpha + zl[column]), math.sin(alpha + zl[column])
                slope = (r0 + s0 * zl[c0], r1 + s1 * zl[c1])
                along, across = c * slope[0] + s * slope[1], -s * slope[0] + c * slope[1]
                if vl is None:
                    value = across
                else:   # -2 (t . s') w - (n . s) w^2
                    w = vl[column]
                    value = -2.0 * (c * s0 * vl[c0] + s * s1 * vl[c1]) * w - across * w * w
                if matrix is not None:
                    matrix[row, c0] += -s * s0
                    matrix[row, c1] += c * s1
                    matrix[row, column] -= along
            out.append(value)
        return np.array(out)

    def update(self, z) -> None:
        """Linearise the rows at ``z``: ``matrix`` becomes their gradient there."""
        self._z = np.array(z, dtype=float)
        self._g = self._evaluate(self._z, matrix=self.matrix)

    def violation(self, z) -> np.ndarray:
        """``g`` at ``z`` (m for positions, dimensionless for angles and the clamp)."""
        if self._z is not None and np.array_equal(z, self._z):
            return self._g
        return self._evaluate(np.asarray(z, dtype=float))

    def velocity_term(self, z, v) -> np.ndarray:
        """With it, ``g'' = G z'' + this`` at ``z`` with velocities ``v``: ``-(R p) w^2`` of the body points
        and the laws' accelerations, ``-2 (t . s') w - (n . s) w^2`` of the clamps."""
        return self._evaluate(np.asarray(z, dtype=float), np.asarray(v, dtype=float))
