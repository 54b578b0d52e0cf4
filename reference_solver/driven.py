"""Driven clamps: the slope's direction at a node follows a law, ``phi(t) = alpha + angle(t)``.

The constraint ``g = n(t) . s = 0`` (``s`` the node's slope, ``n = (-sin phi, cos phi)``
its prescribed normal) is linear in the coordinates with coefficients that turn
with time, and leaves the slope's length free.  It is kept with a Lagrange
multiplier rather than eliminated: eliminating it would need a time-dependent
basis for the node's slope, which makes the reduced mass matrix time-dependent
and adds velocity terms, while one multiplier per driven clamp keeps the
constant mass matrix and its factorisation.  Its time derivatives are exact
(the law's): ``g'' = n'' . s + 2 n' . s' + n . s''``, ``n' = -phi' t``,
``n'' = -phi'' t - phi'^2 n`` with ``t = (cos phi, sin phi)``.
"""
from __future__ import annotations

import math

import numpy as np

from ancf_models.model.laws import pieces_on
from ancf_models.model.mechanism import Clamp


class DrivenSlopes:
    """The driven clamps of a system: their slope columns in ``z``, reference slopes and laws.

    ``count`` constraints; :meth:`at` gives their rows at a time.
    """

    def __init__(self, mechanism, cmap, node_of):
        self.joints = [j for j in mechanism.joints if isinstance(j, Clamp) and j.driven]
        self.count = len(self.joints)
        self.columns, self.reference, self.angles = [], [], []
        for joint in self.joints:
            node = node_of(joint.node)
            rows = [4 * node + 2, 4 * node + 3]
            self.columns.append(cmap.column[rows])
            self.reference.append(cmap.reference[rows])
            self.angles.append(math.atan2(cmap.reference[rows[1]], cmap.reference[rows[0]]))
        self.columns, self.reference = np.array(self.columns, dtype=int).reshape(-1, 2), \
            np.array(self.reference).reshape(-1, 2)

    def laws(self) -> tuple:
        """The angle laws of the driven clamps."""
        return tuple(j.angle for j in self.joints)

    def pieces(self, t0: float, t1: float) -> tuple:
        """The smooth pieces of the angle laws on the segment ``(t0, t1)`` (s)."""
        return pieces_on(self.laws(), t0, t1)

    def at(self, t: float, pieces: tuple, n: int) -> "DrivenRows":
        """The constraint rows at time ``t`` (s) for ``n`` independent coordinates."""
        phi = np.array([a + p.expression(t, math) for a, p in zip(self.angles, pieces)])
        rate = np.array([p.expression(t, math, 1) for p in pieces])
        acceleration = np.array([p.expression(t, math, 2) for p in pieces])
        return DrivenRows(self, n, phi, rate, acceleration)


class DrivenRows:
    """The driven-clamp constraints at one instant: ``G`` (count, n), ``g(z)`` and the
    velocity term of ``g''``."""

    def __init__(self, slopes: DrivenSlopes, n: int, phi, rate, acceleration):
        self.slopes = slopes
        self.normal = np.stack([-np.sin(phi), np.cos(phi)], axis=1)
        self.tangent = np.stack([np.cos(phi), np.sin(phi)], axis=1)
        self.rate, self.acceleration = rate, acceleration
        self.matrix = np.zeros((slopes.count, n))
        rows = np.arange(slopes.count)
        for c in range(2):
            self.matrix[rows, slopes.columns[:, c]] = self.normal[:, c]

    def slopes_of(self, z) -> np.ndarray:
        """The driven nodes' slopes ``s`` (count, 2) at independent coordinates ``z``."""
        return self.slopes.reference + z[self.slopes.columns]

    def violation(self, z) -> np.ndarray:
        """``g = n . s`` (dimensionless) at ``z``."""
        return np.einsum("kc,kc->k", self.normal, self.slopes_of(z))

    def velocity_term(self, z, v) -> np.ndarray:
        """``n'' . s + 2 n' . s'``: with it, ``g'' = G z'' + this`` (1/s^2)."""
        s, s_dot = self.slopes_of(z), v[self.slopes.columns]
        n_dot = -self.rate[:, None] * self.tangent
        n_ddot = -self.acceleration[:, None] * self.tangent - (self.rate ** 2)[:, None] * self.normal
        return np.einsum("kc,kc->k", n_ddot, s) + 2.0 * np.einsum("kc,kc->k", n_dot, s_dot)


def bordered_correction(solve, rows: DrivenRows, y, residual_g, w=None):
    """Newton's correction ``(dx, dlambda)`` of ``[[J, G^T], [G, 0]] [dx, dl] = [r, g]`` from
    ``y = J^-1 r`` and ``w = J^-1 G^T`` (formed with ``solve`` when not given)."""
    if w is None:
        w = np.column_stack([solve(row) for row in rows.matrix])
    schur = rows.matrix @ w
    d_lambda = np.linalg.solve(schur, rows.matrix @ y - residual_g)
    return y - w @ d_lambda, d_lambda, w
