"""Driven joints: rheonomic constraints kept with Lagrange multipliers (and every set of rows with
multipliers stacked, :class:`JointRows`: these and the rigid bodies' joints, :mod:`~reference_solver.bodies`).

- A driven clamp: the slope's direction at a node follows ``phi(t) = alpha + angle(t)``:
  one row ``g = n(t) . s = 0`` (``s`` the node's slope, ``n = (-sin phi, cos phi)``
  its prescribed normal), linear in the coordinates with coefficients that turn
  with time; the slope's length stays free.  Its time derivatives are exact (the
  law's): ``g'' = n'' . s + 2 n' . s' + n . s''``, ``n' = -phi' t``,
  ``n'' = -phi'' t - phi'^2 n`` with ``t = (cos phi, sin phi)``.
- A driven slider: the node's displacement is ``d position(t)`` (``d`` the guide's
  direction): two rows ``g = u - d position(t)``, ``g'' = u'' - d position''(t)``.

They are kept with multipliers rather than eliminated: eliminating them would
need a time-dependent basis (the clamp) or offset (the slider) in the map of
:mod:`.constraints`, which makes the reduced mass matrix time-dependent or adds
inertia terms, while one multiplier per row keeps the constant mass matrix and
its factorisation; Newton's bordered system costs one back-substitution per
row and step.
"""
from __future__ import annotations

import numpy as np

from .description import Clamp, Node, Slider, pieces_on


class DrivenJoints:
    """The driven clamps and sliders of a system: their columns in ``z`` and their laws.

    ``count`` constraint rows (one per clamp, then two per slider); :meth:`at` gives
    them at a time.
    """

    def __init__(self, problem, cmap):
        # of beam nodes; a driven body's rows are the rigid bodies' (.bodies)
        on_nodes = [j for j in problem.joints
                    if isinstance(j, (Clamp, Slider)) and j.driven and isinstance(j.place, Node)]
        self.clamps = [j for j in on_nodes if isinstance(j, Clamp)]
        self.sliders = [j for j in on_nodes if isinstance(j, Slider)]
        self.count = len(self.clamps) + 2 * len(self.sliders)

        def pair(joint, first):
            rows = [4 * joint.place.index + first, 4 * joint.place.index + first + 1]
            return cmap.column[rows], cmap.reference[rows]

        slopes = [pair(j, 2) for j in self.clamps]
        self.slope_columns = np.array([c for c, _ in slopes], dtype=int).reshape(-1, 2)
        self.slope_reference = np.array([r for _, r in slopes]).reshape(-1, 2)
        self.angles = np.arctan2(self.slope_reference[:, 1], self.slope_reference[:, 0])
        self.position_columns = np.array([pair(j, 0)[0] for j in self.sliders], dtype=int).reshape(-1)
        self.tangents = np.array([j.tangent for j in self.sliders]).reshape(-1)

    def laws(self) -> tuple:
        """The laws of the driven clamps, then of the driven sliders."""
        return tuple(j.angle for j in self.clamps) + tuple(j.position for j in self.sliders)

    def pieces(self, t0: float, t1: float) -> tuple:
        """The smooth pieces of the laws on the segment ``(t0, t1)`` (s)."""
        return pieces_on(self.laws(), t0, t1)

    def at(self, t: float, pieces: tuple, n: int) -> "DrivenRows":
        """The constraint rows at time ``t`` (s) for ``n`` independent coordinates."""
        values = np.array([[p(t, k) for k in range(3)] for p in pieces]).reshape(-1, 3)
        return DrivenRows(self, n, values[:len(self.clamps)], np.repeat(values[len(self.clamps):], 2, axis=0))


class DrivenRows:
    """The driven joints' constraints at one instant: ``G`` (count, n), ``g(z)`` and the
    velocity term of ``g''``.  ``angle`` and ``position``: each law's value, rate and
    acceleration (the sliders' repeated for their two rows)."""

    #: Linear in the coordinates: ``G`` holds for the whole step.
    linear = True

    def __init__(self, joints: DrivenJoints, n: int, angle, position):
        self.joints = joints
        phi = joints.angles + angle[:, 0]
        self.normal = np.stack([-np.sin(phi), np.cos(phi)], axis=1)
        self.tangent = np.stack([np.cos(phi), np.sin(phi)], axis=1)
        self.rate, self.acceleration = angle[:, 1], angle[:, 2]
        self.prescribed = joints.tangents * position[:, 0] if len(position) else np.zeros(0)
        self.prescribed_acceleration = joints.tangents * position[:, 2] if len(position) else np.zeros(0)
        self.matrix = np.zeros((joints.count, n))
        clamps = np.arange(len(joints.clamps))
        for c in range(2):
            self.matrix[clamps, joints.slope_columns[:, c]] = self.normal[:, c]
        self.matrix[len(clamps) + np.arange(len(joints.position_columns)), joints.position_columns] = 1.0

    def update(self, z) -> None:
        """Nothing to do: the rows are linear in ``z``."""

    def _slopes(self, z) -> np.ndarray:
        return self.joints.slope_reference + z[self.joints.slope_columns]

    def violation(self, z) -> np.ndarray:
        """``g`` at ``z``: the clamps' ``n . s`` (dimensionless), the sliders' ``u - d position`` (m)."""
        return np.concatenate([np.einsum("kc,kc->k", self.normal, self._slopes(z)),
                               z[self.joints.position_columns] - self.prescribed])

    def velocity_term(self, z, v) -> np.ndarray:
        """With it, ``g'' = G z'' + this``: ``n'' . s + 2 n' . s'`` (1/s^2) for the clamps,
        ``-d position''`` (m/s^2) for the sliders."""
        s, s_dot = self._slopes(z), v[self.joints.slope_columns]
        n_dot = -self.rate[:, None] * self.tangent
        n_ddot = -self.acceleration[:, None] * self.tangent - (self.rate ** 2)[:, None] * self.normal
        clamps = np.einsum("kc,kc->k", n_ddot, s) + 2.0 * np.einsum("kc,kc->k", n_dot, s_dot)
        return np.concatenate([clamps, -self.prescribed_acceleration])


class JointRows:
    """Every constraint kept with a multiplier: the driven joints' rows (:class:`DrivenJoints`), then
    those of the rigid bodies' joints (:class:`~.bodies.BodyJoints`), ``count`` in all; :meth:`at`
    gives them at a time, stacked."""

    def __init__(self, parts):
        self.parts = tuple(parts)
        self.count = sum(p.count for p in self.parts)
        self._timeless: StackedRows | None = None   # the rows when no law drives them: made once

    def laws(self) -> tuple:
        """The laws of every part, in order."""
        return tuple(law for p in self.parts for law in p.laws())

    def pieces(self, t0: float, t1: float) -> tuple:
        """The smooth pieces of the laws on the segment ``(t0, t1)`` (s)."""
        return pieces_on(self.laws(), t0, t1)

    def at(self, t: float, pieces: tuple, n: int) -> "StackedRows":
        """The rows at time ``t`` (s) for ``n`` independent coordinates, with the ``pieces`` of :meth:`laws`
        (the same object at every time when no law drives them)."""
        if not self.laws() and self._timeless is not None:
            return self._timeless
        rows, first = [], 0
        for part in self.parts:
            count = len(part.laws())
            if part.count:
                rows.append(part.at(t, pieces[first:first + count], n))
            first += count
        stacked = StackedRows(rows)
        if not self.laws():
            self._timeless = stacked
        return stacked


class StackedRows:
    """Rows of several parts as one: ``matrix``, :meth:`violation`, :meth:`velocity_term` and
    :meth:`update` (re-linearise the parts that are not ``linear`` at new coordinates)."""

    def __init__(self, parts):
        self.parts = [p for p in parts if p.matrix.shape[0]]
        self.linear = all(p.linear for p in self.parts)
        # one part: its own matrix (updated in place), else the parts' stacked
        self.matrix = self.parts[0].matrix if len(self.parts) == 1 else np.vstack([p.matrix for p in self.parts])

    def update(self, z) -> None:
        """Re-linearise the rows at ``z`` (their matrix then holds there)."""
        if not self.linear:
            for p in self.parts:
                p.update(z)
            if len(self.parts) > 1:
                self.matrix = np.vstack([p.matrix for p in self.parts])

    def violation(self, z) -> np.ndarray:
        """``g`` at ``z``."""
        return self.parts[0].violation(z) if len(self.parts) == 1 else np.concatenate([p.violation(z)
                                                                                       for p in self.parts])

    def velocity_term(self, z, v) -> np.ndarray:
        """With it, ``g'' = G z'' + this``."""
        return np.concatenate([p.velocity_term(z, v) for p in self.parts])


def bordered_correction(solve, rows, y, residual_g, w=None):
    """Newton's correction ``(dx, dlambda)`` of ``[[J, G^T], [G, 0]] [dx, dl] = [r, g]`` from
    ``y = J^-1 r`` and ``w = J^-1 G^T`` (formed with ``solve`` when not given)."""
    if w is None:
        w = np.column_stack([solve(row) for row in rows.matrix])
    schur = rows.matrix @ w
    d_lambda = np.linalg.solve(schur, rows.matrix @ y - residual_g)
    return y - w @ d_lambda, d_lambda, w
