"""One flexible body of the floating frame of reference formulation (section 5 of the paper).

The body is a beam's own ANCF mesh expressed in a body frame (origin ``R``,
angle ``theta``, eq. 31 and 34).  Its nodal coordinates in the frame are the
reference shape plus a modal basis times the modal coordinates,
``e_bar = e_bar0 + Phi q``, and the global nodal coordinates follow by eq. 43:
position ``R + A u``, slope ``A u'`` (``A`` the rotation by ``theta``), so
that eq. 44 holds, ``S e = R + A S_l q_f``.  The FFR mass matrix, its inertia
shape integrals and the quadratic velocity terms all follow from the constant
mass matrix of eq. 8 (:meth:`FlexibleBody.mass`).

Reference conditions fix the frame to the body by three conditions on the
body-frame nodal coordinates, which remove the three rigid-body modes:

- ``"clamped"`` at node k: the node's position is the frame's point
  ``(s_k, 0)`` and its slope points along the frame's x axis (the slope's
  length, the axial strain there, stays free);
- ``"supported"``: node 0 at the origin and the last node on the x axis (the
  frame's x axis is the chord, as in eq. 39-41 of the paper).

The modes are the lowest eigenmodes of the linear beam (the stiffness of the
undeformed ANCF mesh, eq. A2) under these conditions, mass-normalised.

Coordinates of a body: ``p = [R_x, R_y, theta, q_1 .. q_m]`` (m, m, rad, and
modal coordinates in kg^(1/2) m, mass-normalised).  Body-frame and global
nodal coordinates are stored node by node, ``[x, y, x', y']``.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.linalg import eigh

from reference_solver import element

from ...model.kinematics import hermite, quadrature

#: A quarter turn: J v is v turned by +90 degrees (d A / d theta = A J).
J = np.array([[0.0, -1.0], [1.0, 0.0]])
#: Gauss points per element of the geometric stiffness integrals (exact for their degree 6).
GEOMETRIC_POINTS = 4


def rotation(theta: float) -> np.ndarray:
    """The planar rotation matrix A of eq. 34."""
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def _assembled(element_matrices: np.ndarray) -> np.ndarray:
    """The beam's matrix (4N x 4N) assembled from its (n, 8, 8) element matrices (nodes shared)."""
    n = len(element_matrices)
    out = np.zeros((4 * (n + 1), 4 * (n + 1)))
    for k, matrix in enumerate(element_matrices):
        out[4 * k:4 * k + 8, 4 * k:4 * k + 8] += matrix
    return out


class FlexibleBody:
    """The floating-frame model of one placed beam.

    placed: the :class:`~ancf_models.model.mechanism.PlacedBeam`; frame: ``("clamped", k)``
    or ``("supported", None)`` (see the module documentation); modes: how many
    elastic modes to keep.

    Attributes: ``size`` (3 + modes), ``nodes`` (N), ``reference_shape`` (body-frame
    nodal coordinates e_bar0, shape (4N,)), ``basis`` (Phi, (4N, modes)),
    ``omega`` (the modes' angular frequencies, rad/s), ``damping`` (the beam's
    strain-rate damping eta, s: modal damping ``eta K_ff``), ``mass_matrix`` (eq. 8
    assembled, (4N, 4N)), ``stiffness`` (the modal stiffness ``diag(omega^2)``),
    ``centrifugal`` and ``axial_load`` (the modal geometric stiffness of a unit
    rotation rate and a unit axial acceleration, see :meth:`geometric_stiffness`).
    """

    def __init__(self, placed, frame: tuple, modes: int):
        self.placed, self.frame = placed, frame
        beam = placed.beam
        self.nodes = beam.elements + 1
        l = beam.element_length
        lengths = np.full(beam.elements, l)
        self.mass_matrix = _assembled(element.mass_matrix(beam.mass_per_length, lengths))
        local = np.zeros((beam.elements, 8, 8))
        local[:, 0::2, 0::2] = element.axial_matrix(beam.axial_stiffness, lengths)
        local[:, 1::2, 1::2] = element.bending_matrix(beam.bending_stiffness, lengths)
        linear = _assembled(local)
        s = np.linspace(0.0, beam.length, self.nodes)
        self.arc = s
        shape = np.zeros((self.nodes, 4))
        shape[:, 0], shape[:, 2] = s, 1.0
        self.reference_shape = shape.ravel()
        kind, node = frame
        if kind == "clamped":
            fixed = [4 * node, 4 * node + 1, 4 * node + 3]
            self.origin_arc = s[node]
        elif kind == "supported":
            fixed = [0, 1, 4 * (self.nodes - 1) + 1]
            self.origin_arc = 0.0
        else:
            raise ValueError(f"frame must be ('clamped', node) or ('supported', None), got {frame!r}")
        free = np.setdiff1d(np.arange(4 * self.nodes), fixed)
        available = len(free)
        if not 1 <= modes <= available:
            raise ValueError(f"modes: beam {placed.name!r} has {available} elastic coordinates under its "
                             f"reference conditions; modes must lie in 1 .. {available}, got {modes}")
        values, vectors = eigh(linear[np.ix_(free, free)], self.mass_matrix[np.ix_(free, free)],
                               subset_by_index=(0, modes - 1))
        self.basis = np.zeros((4 * self.nodes, modes))
        self.basis[free] = vectors
        self.omega = np.sqrt(np.clip(values, 0.0, None))
        self.stiffness = np.diag(values)
        self.modes, self.size = modes, 3 + modes
        #: Strain-rate (Kelvin-Voigt) damping eta (s): the modal damping eta K_ff.
        self.damping = beam.stiffness_damping
        self._position_mask = np.tile([1.0, 1.0, 0.0, 0.0], self.nodes)
        self._translation = np.array([np.tile([1.0, 0.0, 0.0, 0.0], self.nodes),
                                      np.tile([0.0, 1.0, 0.0, 0.0], self.nodes)])
        self._basis_pairs = np.ascontiguousarray(self.basis.T).view(np.complex128)
        self.centrifugal, self.axial_load = self._geometric_matrices()
        self.strain_rows, self.strain_products = self._strain_geometry()
        # units of the coordinates for Newton's error norm: R per length, theta as it is, q by
        # the largest nodal displacement of its mode per length
        self.unit = np.concatenate([[1.0 / beam.length] * 2, [1.0],
                                    np.abs(self.basis).max(axis=0) / beam.length])

    # ------------------------------------------------------------ kinematics (eq. 43)
    def reference_coordinates(self) -> np.ndarray:
        """``p`` of the undeformed beam where it is placed: the frame at its reference pose, q = 0."""
        placed = self.placed
        c, s = math.cos(placed.angle), math.sin(placed.angle)
        origin = np.asarray(placed.start) + self.origin_arc * np.array([c, s])
        return np.concatenate([origin, [placed.angle], np.zeros(self.modes)])

    def local(self, p: np.ndarray) -> np.ndarray:
        """Body-frame nodal coordinates ``e_bar0 + Phi q``, shape (4N,)."""
        return self.reference_shape + self.basis @ p[3:]

    def coordinates(self, p: np.ndarray) -> np.ndarray:
        """Global nodal coordinates (eq. 43), shape (4N,): positions R + A u, slopes A u'."""
        turned = (self.local(p).view(np.complex128) * complex(math.cos(p[2]), math.sin(p[2]))).view(float)
        turned[0::4] += p[0]
        turned[1::4] += p[1]
        return turned

    def jacobian(self, p: np.ndarray) -> np.ndarray:
        """``B = de/dp`` (4N, size): translation, rotation and modal columns."""
        u = complex(math.cos(p[2]), math.sin(p[2]))
        out = np.empty((self.size, 4 * self.nodes))
        out[:2] = self._translation
        out[2] = (self.local(p).view(np.complex128) * (1j * u)).view(float)
        out[3:] = (self._basis_pairs * u).view(float)
        return out.T

    def convective(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """The velocity-squared part of the nodal accelerations, ``e'' - B p''``:
        ``A (-theta'^2 e_bar + 2 theta' J Phi q')``, shape (4N,)."""
        w = v[2]
        u = complex(math.cos(p[2]), math.sin(p[2]))
        local = self.local(p).view(np.complex128)
        rate = (self.basis @ v[3:]).view(np.complex128)
        return ((-w * w) * u * local + (2j * w * u) * rate).view(float)

    def mass(self, p: np.ndarray, b: np.ndarray | None = None) -> np.ndarray:
        """The FFR mass matrix ``B^T M_a B`` (eq. 33) from the constant mass matrix of eq. 8."""
        b = self.jacobian(p) if b is None else b
        return b.T @ self.mass_matrix @ b

    def frame_of(self, e: np.ndarray) -> tuple:
        """``(R, theta)`` of the frame that global nodal coordinates ``e`` (4N,) imply
        through the reference conditions."""
        nodes = e.reshape(self.nodes, 4)
        kind, k = self.frame
        if kind == "clamped":
            theta = math.atan2(nodes[k, 3], nodes[k, 2])
            origin = nodes[k, :2] - rotation(theta) @ np.array([self.arc[k], 0.0])
        else:
            chord = nodes[-1, :2] - nodes[0, :2]
            theta, origin = math.atan2(chord[1], chord[0]), nodes[0, :2]
        return origin, theta

    def modal_coordinates(self, e: np.ndarray) -> np.ndarray:
        """The modal coordinates q of global nodal coordinates ``e`` (the M-orthogonal
        projection of their body-frame deformation on the modes)."""
        origin, theta = self.frame_of(e)
        relative = e - self._position_mask * np.resize(origin, 4 * self.nodes)
        local = (np.ascontiguousarray(relative).view(np.complex128)
                 * complex(math.cos(theta), -math.sin(theta))).view(float)
        return self.basis.T @ (self.mass_matrix @ (local - self.reference_shape))

    # ------------------------------------------------------------ geometric stiffness
    def _geometric_matrices(self) -> tuple:
        """Modal geometric stiffness ``Phi^T (integral N(x) S_y'^T S_y' dx) Phi`` of the axial
        force ``N`` of a unit rotation rate about the frame's origin (centrifugal,
        ``1/2 rho a (l_end^2 - d^2)`` at distance d from the origin, l_end the distance
        to the free end on that side) and of a unit axial acceleration of the frame
        (``rho a`` times the length beyond the point, tension on the far side of the
        origin, compression on the near side)."""
        beam = self.placed.beam
        rho_a, l, length, x0 = beam.mass_per_length, beam.element_length, beam.length, self.origin_arc
        xs, ws = quadrature("gauss", GEOMETRIC_POINTS)
        spin, axial = np.zeros((2, beam.elements, 8, 8))
        for k in range(beam.elements):
            for xi, w in zip(xs, ws):
                x = (k + xi) * l
                h = np.array(hermite(xi, 1)) * np.array([1.0, l, 1.0, l]) / l
                slope_y = np.zeros(8)
                slope_y[1::2] = h        # dv/dx of the body-frame transverse displacement
                outer = np.outer(slope_y, slope_y) * w * l
                far = length - x0 if x >= x0 else x0
                spin[k] += 0.5 * rho_a * (far**2 - (x - x0) ** 2) * outer
                axial[k] += rho_a * ((length - x) if x >= x0 else -x) * outer
        return tuple(self.basis.T @ _assembled(m) @ self.basis for m in (spin, axial))

    def _strain_geometry(self) -> tuple:
        """At every Gauss point g of every element: ``EA du/dx`` per unit of each modal
        coordinate (rows, shape (points, modes)) and ``w l (dv/dx)^T (dv/dx)`` of the modes
        (products, shape (points, modes, modes)), for :meth:`strain_stiffness`."""
        beam = self.placed.beam
        l = beam.element_length
        xs, ws = quadrature("gauss", GEOMETRIC_POINTS)
        rows, products = [], []
        for k in range(beam.elements):
            basis = self.basis[4 * k:4 * k + 8]
            for xi, w in zip(xs, ws):
                h = np.array(hermite(xi, 1)) * np.array([1.0, l, 1.0, l]) / l
                rows.append(beam.axial_stiffness * (h @ basis[0::2]))
                slope = h @ basis[1::2]
                products.append(w * l * np.outer(slope, slope))
        return np.array(rows), np.array(products)

    def strain_stiffness(self, q: np.ndarray) -> np.ndarray:
        """The modal geometric stiffness of the axial force ``N = EA du/dx`` of the body's own
        axial deformation (q): ``integral N (dv/dx)^T (dv/dx) dx`` on the modes."""
        return np.tensordot(self.strain_rows @ q, self.strain_products, axes=1)

    def geometric_stiffness(self, rate: float, axial_acceleration: float) -> np.ndarray:
        """``rate^2 K_omega + a_x K_a`` (modal, N/m per kg): the geometric stiffness of the
        axial force that a rotation rate (rad/s) and an axial acceleration ``a_x`` (m/s^2,
        gravity minus the frame's acceleration, along the frame's x axis) produce."""
        return rate * rate * self.centrifugal + axial_acceleration * self.axial_load

    # ------------------------------------------------------------ eq. 35 (an independent route)
    def shape_integral_mass(self, p: np.ndarray, points: int = 6) -> np.ndarray:
        """The FFR mass matrix from the inertia shape integrals of eq. 35, by Gauss quadrature
        of the local shape function ``u(x) = u0(x) + S_l(x) q`` (``u0`` the reference
        shape, ``S_l = S Phi``); independent of the assembled mass matrix of eq. 8.

        With ``A_theta = dA/dtheta`` and ``I~`` of eq. 36: ``m_RR = m I``,
        ``m_Rtheta = A_theta (S0 + S_bar q)``, ``m_Rf = A S_bar``,
        ``m_thetatheta = integral rho u^T u``, ``m_thetaf = integral rho u^T I~ S_l``,
        ``m_ff = integral rho S_l^T S_l``.
        """
        beam = self.placed.beam
        rho_a, l = beam.mass_per_length, beam.element_length
        xs, ws = quadrature("gauss", points)
        q = p[3:]
        tilde = np.array([[0.0, 1.0], [-1.0, 0.0]])
        m = self.modes
        s0, s_bar, u_u, u_tilde_s, m_ff = np.zeros(2), np.zeros((2, m)), 0.0, np.zeros(m), np.zeros((m, m))
        for k in range(beam.elements):
            rows = slice(4 * k, 4 * k + 8)
            for xi, w in zip(xs, ws):
                shape = element.shape_matrix(xi, l)
                u0 = shape @ self.reference_shape[rows]
                s_l = shape @ self.basis[rows]
                u = u0 + s_l @ q
                weight = rho_a * w * l
                s0 += weight * u0
                s_bar += weight * s_l
                u_u += weight * u @ u
                u_tilde_s += weight * u @ tilde @ s_l
                m_ff += weight * s_l.T @ s_l
        a = rotation(p[2])
        out = np.zeros((self.size, self.size))
        out[:2, :2] = rho_a * beam.length * np.eye(2)
        out[:2, 2] = a @ J @ (s0 + s_bar @ q)
        out[:2, 3:] = a @ s_bar
        out[2, 2] = u_u
        out[2, 3:] = u_tilde_s
        out[3:, 3:] = m_ff
        out[2:, :2] = out[:2, 2:].T
        out[3:, 2] = out[2, 3:]
        return out
