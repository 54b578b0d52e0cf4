"""Kinematics of the planar ANCF beam element shared by outputs and engines.

The element has the cubic Hermite shape functions of eq. 2: for nodal
coordinates ``e = [r_O, r_O', r_A, r_A']`` (each a 2-vector, positions in m,
slopes dimensionless) and ``xi = x / l`` in [0, 1],

    r(xi) = h1 r_O + l h2 r_O' + h3 r_A + l h4 r_A'.
"""
from __future__ import annotations

import numpy as np


def hermite(xi):
    """The four cubic Hermite functions ``(h1, h2, h3, h4)`` of eq. 2 at ``xi``."""
    xi = np.asarray(xi, dtype=float)
    return (1.0 - 3.0 * xi**2 + 2.0 * xi**3,
            xi - 2.0 * xi**2 + xi**3,
            3.0 * xi**2 - 2.0 * xi**3,
            xi**3 - xi**2)


def point_position(q_start: np.ndarray, q_end: np.ndarray, xi: float, length: float) -> np.ndarray:
    """Position (m) at ``xi`` of an element of ``length`` (m).

    ``q_start`` and ``q_end`` hold the nodal coordinates ``[x, y, x', y']`` in
    their last axis (any leading shape, e.g. time); the result has shape
    ``leading + (2,)``.
    """
    h1, h2, h3, h4 = hermite(xi)
    return (h1 * q_start[..., :2] + length * h2 * q_start[..., 2:]
            + h3 * q_end[..., :2] + length * h4 * q_end[..., 2:])
