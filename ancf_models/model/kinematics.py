"""Kinematics of the planar ANCF beam element, shared by outputs, engines and metrics.

The element has the cubic Hermite shape functions of eq. 2: for element
coordinates ``e = [r_O, r_O', r_A, r_A']`` (each a 2-vector, positions in m,
slopes dimensionless) and ``xi = x / l`` in [0, 1],

    r(xi) = h1 r_O + l h2 r_O' + h3 r_A + l h4 r_A'.
"""
from __future__ import annotations

import numpy as np

from ..errors import BadInput
from .refs import NodeRef


def hermite(xi, derivative: int = 0):
    """The four cubic Hermite functions ``(h1, h2, h3, h4)`` of eq. 2 at ``xi``, or their
    first or second derivative in ``xi`` (``derivative`` 0, 1 or 2)."""
    xi = np.asarray(xi, dtype=float)
    if derivative == 0:
        return (1.0 - 3.0 * xi**2 + 2.0 * xi**3, xi - 2.0 * xi**2 + xi**3, 3.0 * xi**2 - 2.0 * xi**3,
                xi**3 - xi**2)
    if derivative == 1:
        return (6.0 * xi**2 - 6.0 * xi, 1.0 - 4.0 * xi + 3.0 * xi**2, 6.0 * xi - 6.0 * xi**2,
                3.0 * xi**2 - 2.0 * xi)
    if derivative == 2:
        return 12.0 * xi - 6.0, 6.0 * xi - 4.0, 6.0 - 12.0 * xi, 6.0 * xi - 2.0
    raise BadInput(f"derivative must be 0, 1 or 2, got {derivative!r}")


def point_position(q_start: np.ndarray, q_end: np.ndarray, xi: float | np.ndarray, length: float) -> np.ndarray:
    """Position (m) at ``xi`` of an element of ``length`` (m).

    ``q_start`` and ``q_end`` hold the nodal coordinates ``[x, y, x', y']`` in
    their last axis (any leading shape, e.g. time); the result has shape
    ``leading + (2,)``.
    """
    return along(np.concatenate([q_start, q_end], axis=-1), xi, length)


def along(e: np.ndarray, xi: float | np.ndarray, length: float, derivative: int = 0) -> np.ndarray:
    """r, r' or r'' (``derivative`` 0, 1, 2 in the arc length, 1/m^k) at ``xi`` of elements ``e``.

    ``e``: element coordinates ``[r_O, r_O', r_A, r_A']``, shape (..., 8); the
    result has shape (..., 2).  Applied to velocities it gives velocities.
    """
    h1, h2, h3, h4 = hermite(xi, derivative)
    r = h1 * e[..., 0:2] + length * h2 * e[..., 2:4] + h3 * e[..., 4:6] + length * h4 * e[..., 6:8]
    return r / length**derivative


def quadrature(rule: str, points: int) -> tuple:
    """Abscissae on [0, 1] and weights summing to 1: ``"gauss"`` with ``points`` points,
    or ``"lobatto"`` with 3."""
    if rule == "lobatto":
        return np.array([0.0, 0.5, 1.0]), np.array([1.0, 4.0, 1.0]) / 6.0
    x, w = np.polynomial.legendre.leggauss(points)
    return 0.5 * (x + 1.0), 0.5 * w


def element_histories(table: dict, placed) -> np.ndarray:
    """Element coordinates (samples, elements, 8) of the placed beam ``placed`` from
    per-node rows ``table`` (NodeRef -> (samples, 4)); positions or velocities alike."""
    nodes = np.stack([table[NodeRef(placed.name, i)] for i in range(placed.beam.elements + 1)], axis=1)
    return np.concatenate([nodes[:, :-1], nodes[:, 1:]], axis=2)


def integrate_beams(mechanism, table: dict, density, rule=("gauss", 4)) -> np.ndarray:
    """Per sample, the sum over beams and elements of ``l * sum_ip w_ip density(beam, e, xi, l)``:
    the integral over the mechanism's beams of a line density ``density(beam, e, xi, l)``
    evaluated at quadrature points ``xi`` (:func:`quadrature` of ``rule``) of the element
    coordinates ``e`` (samples, elements, 8) from ``table`` (see :func:`element_histories`)."""
    xs, ws = quadrature(*rule)
    total: np.ndarray | float = 0.0
    for placed in mechanism.beams:
        e, l = element_histories(table, placed), placed.beam.element_length
        total = total + l * sum(w * density(placed.beam, e, x, l) for x, w in zip(xs, ws)).sum(axis=1)
    return np.asarray(total)
