"""The FFR's own linear beam model: the matrices of a straight beam's mesh in its body frame.

The mesh is the beam's own: cubic Hermite elements (eq. 2) on the nodal
coordinates ``[x, y, x', y']`` of the body frame, x along the beam.  Every
matrix here is an integral of products of the Hermite functions
(:func:`ancf_models.model.kinematics.hermite`), evaluated by Gauss quadrature
that is exact for it, so that this module depends on no other engine:

- the consistent mass matrix ``integral rho a S^T S dx`` (eq. 8);
- the linear stiffness of the undeformed beam (eq. A2): axial
  ``integral EA u'^T u' dx`` on the x components, bending
  ``integral EI v''^T v'' dx`` on the y components;
- the geometric stiffness ``integral N(x) v'^T v' dx`` of an axial force
  ``N(x)`` (N, tension positive), exact for N of degree 2 or less;
- the rows of a point of the beam: its position ``S(x)`` and slope ``S'(x)``.

Element matrices are (8, 8) on ``[r_O, r_O', r_A, r_A']``; a beam's matrix is
(4N, 4N) on its N nodes in order, assembled once when a body is built.
"""
from __future__ import annotations

import numpy as np

from ...model.kinematics import hermite, quadrature

#: Gauss points of the element integrals: exact for the mass matrix (degree 6).
POINTS = 4


def _rows(xi, length: float, derivative: int) -> np.ndarray:
    """The Hermite row of one component, ``d^k/dx^k [h1, l h2, h3, l h4]`` at ``xi``, shape (..., 4)."""
    h = np.stack(np.broadcast_arrays(*hermite(xi, derivative)), axis=-1)
    return h * np.array([1.0, length, 1.0, length]) / length**derivative


def _component(rows: np.ndarray, component: int) -> np.ndarray:
    """The (..., 8) row of one component (0: x, 1: y) of the element coordinates from its Hermite row."""
    out = np.zeros(rows.shape[:-1] + (8,))
    out[..., component::2] = rows
    return out


def _integral(length: float, a: float, b: float, derivative: int, component: int, weight=None) -> np.ndarray:
    """``integral_a^b weight(x) r^T r dx`` over the element (local x in m) of the row ``r`` of one
    component (0: x, 1: y) of the ``derivative``-th derivative of the shape functions; ``weight``
    (default 1) a function of the local x."""
    xs, ws = quadrature("gauss", POINTS)
    x = a + (b - a) * xs
    ws = ws * (b - a) * (1.0 if weight is None else weight(x))
    rows = _component(_rows(x / length, length, derivative), component)
    return np.einsum("p,pi,pj->ij", ws, rows, rows)


def mass_matrix(mass_per_length: float, length: float) -> np.ndarray:
    """The consistent element mass matrix (kg, kg m, kg m^2) of eq. 8, (8, 8)."""
    return mass_per_length * (_integral(length, 0.0, length, 0, 0) + _integral(length, 0.0, length, 0, 1))


def stiffness_matrix(axial_stiffness: float, bending_stiffness: float, length: float) -> np.ndarray:
    """The linear element stiffness (eq. A2), (8, 8): axial ``EA`` (N) on the x components,
    bending ``EI`` (N m^2) on the y components."""
    return (axial_stiffness * _integral(length, 0.0, length, 1, 0)
            + bending_stiffness * _integral(length, 0.0, length, 2, 1))


def geometric_matrix(length: float, force, a: float = 0.0, b: float | None = None) -> np.ndarray:
    """``integral_a^b N(x) v'^T v' dx`` (N m^-1 ... N m), (8, 8): the element's geometric
    stiffness of the axial force ``N = force(x)`` (N, tension positive, a function of the
    local x in m, smooth on ``[a, b]``; the whole element by default)."""
    return _integral(length, a, length if b is None else b, 1, 1, force)


def assembled(element_matrices) -> np.ndarray:
    """The beam's (4N, 4N) matrix from its elements' (8, 8) matrices, in element order (nodes shared)."""
    n = len(element_matrices)
    out = np.zeros((4 * (n + 1), 4 * (n + 1)))
    for k, matrix in enumerate(element_matrices):
        out[4 * k:4 * k + 8, 4 * k:4 * k + 8] += matrix
    return out


def point_rows(elements: int, length: float, element: int, x: float) -> np.ndarray:
    """The rows of a point at local ``x`` (m) of ``element`` on the beam's nodal coordinates:
    ``[position x, position y, slope x, slope y]`` as linear maps, shape (4, 4N)."""
    out = np.zeros((4, 4 * (elements + 1)))
    cols = slice(4 * element, 4 * element + 8)
    xi = x / length
    for row, derivative, component in ((0, 0, 0), (1, 0, 1), (2, 1, 0), (3, 1, 1)):
        out[row, cols] = _component(_rows(xi, length, derivative), component)
    return out
