"""One flexible body of the floating frame of reference formulation (section 5 of the paper).

The body is a beam's own mesh (:mod:`.beam`) expressed in a body frame (origin
``R``, angle ``theta``, eq. 31 and 34).  Its nodal coordinates in the frame are
the reference shape plus a modal basis times the modal coordinates,
``e_bar = e_bar0 + Phi q``, and the global nodal coordinates follow by eq. 43:
position ``R + A u``, slope ``A u'`` (``A`` the rotation by ``theta``), so that
eq. 44 holds, ``S e = R + A S_l q_f``.

Reference conditions fix the frame to the body by three conditions on the
body-frame nodal coordinates, which remove the three rigid-body modes:

- ``"clamped"`` at node k: the node is the frame's origin (the beam's
  nodes lie at ``(s - s_k, 0)`` in the frame) and its slope points along the
  frame's x axis (the slope's length, the axial strain there, stays free);
- ``"supported"``: node 0 at the origin and the last node on the x axis (the
  frame's x axis is the chord, as in eq. 39-41 of the paper).

The modes are the lowest eigenmodes of the linear beam under these conditions,
mass-normalised (``Phi^T M_a Phi = I``).

**Invariants** (computed once; planar vectors as complex numbers ``x + i y``, so
that ``i w`` is ``w`` turned by +90 degrees, and ``M_a`` the mass matrix of eq. 8):
``mass`` m; ``first_moment`` S0 and ``first_moment_modes`` S_bar (eq. 35's
``integral rho u0`` and ``integral rho S_l``: the first moment is
``w = S0 + S_bar q``); ``inertia`` I00 = ``integral rho u0 . u0`` and
``inertia_modes`` I0f = ``Phi^T M_a e_bar0`` (so that
``m_thetatheta = I00 + 2 I0f . q + q . q``); ``turn_modes`` a0 = ``Phi^T M_a J e_bar0``
and ``coupling`` S~ = ``Phi^T M_a J Phi`` (skew; ``m_thetaf = a0 + S~ q``), ``J``
the quarter turn of every node's position and slope.  With them the mass matrix,
the quadratic velocity vector and their derivatives are small dense products
in q (:mod:`.system`).

**Geometric stiffness for unit loads** (Wallrapp and Schwertassek): the modal
matrices ``Phi^T (integral N(x) v'^T v' dx) Phi`` of the axial force ``N`` that
each unit load produces, with the part of the beam beyond each cross-section
(away from the frame's origin) in equilibrium under the loads on it:
``centrifugal`` (a unit rotation rate about the origin), ``axial_load`` (a unit
axial acceleration load ``g_x - a_x`` on the whole beam) and
:meth:`FlexibleBody.point_geometric` (a unit axial force at a point).

Coordinates of a body: ``p = [R_x, R_y, theta, q_1 .. q_m]`` (m, m, rad, and
modal coordinates in kg^(1/2) m).  Nodal coordinates are stored node by node,
``[x, y, x', y']``.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.linalg import eigh

from ...errors import BadInput
from ...model.kinematics import quadrature
from . import beam as elements


def rotation(theta: float) -> np.ndarray:
    """The planar rotation matrix A of eq. 34."""
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def pairs(vector: np.ndarray) -> np.ndarray:
    """Nodal coordinates (..., 4N) as complex pairs (..., 2N): positions and slopes as ``x + i y``."""
    return np.ascontiguousarray(vector, dtype=float).view(np.complex128)


def _eigenmodes(placed, frame: tuple, masses: tuple) -> tuple:
    """The linear modes of the beam ``placed`` under the reference conditions ``frame``, with the point
    ``masses`` (as :class:`FlexibleBody` takes them): ``(mass matrix, nodes' arc lengths (m), the frame
    origin's arc length (m), eigenvalues (rad^2/s^2), mode shapes (4N, k), indices of the bending modes)``."""
    beam = placed.beam
    nodes, l = beam.elements + 1, beam.element_length
    mass_matrix = elements.assembled([elements.mass_matrix(beam.mass_per_length, l)] * beam.elements)
    for element, x, mass in masses:
        position = elements.point_rows(beam.elements, l, element, x)[:2]
        mass_matrix += mass * position.T @ position
    linear = elements.assembled([elements.stiffness_matrix(beam.axial_stiffness, beam.bending_stiffness, l)]
                                * beam.elements)
    arc = np.linspace(0.0, beam.length, nodes)
    kind, node = frame
    if kind == "clamped":
        fixed, origin_arc = [4 * node, 4 * node + 1, 4 * node + 3], float(arc[node])
    elif kind == "supported":
        fixed, origin_arc = [0, 1, 4 * (nodes - 1) + 1], 0.0
    else:
        raise BadInput(f"frame must be ('clamped', node) or ('supported', None), got {frame!r}")
    free = np.setdiff1d(np.arange(4 * nodes), fixed)
    values, vectors = eigh(linear[np.ix_(free, free)], mass_matrix[np.ix_(free, free)])
    shapes = np.zeros((4 * nodes, len(values)))
    shapes[free] = vectors
    # bending modes: their transverse nodal displacements outweigh the axial ones
    bending = np.flatnonzero((shapes[1::4] ** 2).sum(axis=0) > (shapes[0::4] ** 2).sum(axis=0))
    return mass_matrix, arc, origin_arc, values, shapes, bending


def bending_modes(placed, frame: tuple, masses: tuple = ()) -> int:
    """How many bending modes the mesh of the beam ``placed`` has under the reference conditions
    ``frame`` with the point ``masses``: the most elastic modes the engine can keep of it."""
    return len(_eigenmodes(placed, frame, masses)[5])


class FlexibleBody:
    """The floating-frame model of one placed beam.

    placed: the :class:`~ancf_models.model.mechanism.PlacedBeam`; frame: ``("clamped", k)``
    or ``("supported", None)`` (see the module documentation); modes: how many
    elastic modes to keep; masses: ``(element, local x (m), mass (kg))`` of the point masses on
    the beam, whose ``m S^T S`` (eq. 2 at the point) joins the mass matrix of eq. 8, so that the
    modes, the invariants and gravity carry them, and whose axial inertial forces (centrifugal,
    axial acceleration) join the geometric stiffness of unit loads as point forces.

    Attributes: ``size`` (3 + modes), ``nodes`` (N), ``arc`` (nodes' arc lengths, m),
    ``origin_arc`` (the frame origin's, m), ``reference_shape`` (e_bar0, (4N,)),
    ``basis`` (Phi, (4N, modes)), ``omega`` (rad/s), ``stiffness`` (``diag(omega^2)``),
    ``damping`` (the beam's strain-rate damping eta, s: modal damping ``eta K_ff``),
    ``mass_matrix`` (eq. 8 assembled), the invariants and unit geometric stiffness of the
    module documentation, ``unit`` (scale of each coordinate for Newton's error norm).
    """

    def __init__(self, placed, frame: tuple, modes: int | None, shortening: bool = False, default: int = 8,
                 masses: tuple = ()):
        self.placed, self.frame, self.name = placed, frame, placed.name
        beam = placed.beam
        self.nodes, self.element_length = beam.elements + 1, beam.element_length
        l = beam.element_length
        self.mass_matrix, self.arc, self.origin_arc, values, shapes, bending = _eigenmodes(placed, frame, masses)
        # in the frame, whose origin is the clamped node (the first node when supported)
        shape = np.zeros((self.nodes, 4))
        shape[:, 0], shape[:, 2] = self.arc - self.origin_arc, 1.0
        self.reference_shape = shape.ravel()
        modes = min(default, len(bending)) if modes is None else modes
        if not 1 <= modes <= len(bending):
            raise BadInput(f"modes: beam {placed.name!r} has {len(bending)} bending modes under its "
                             f"reference conditions; modes must lie in 1 .. {len(bending)}, got {modes}")
        values, self.basis = values[bending[:modes]], shapes[:, bending[:modes]]
        self.omega = np.sqrt(np.clip(values, 0.0, None))
        self.stiffness = np.diag(values)
        self.modes, self.size = modes, 3 + modes
        self.damping = beam.stiffness_damping
        self._invariants()
        self.centrifugal = self._modal_geometric(self._centrifugal_force, ())
        self.axial_load = self._modal_geometric(self._acceleration_force, ())
        for element, x, mass in masses:   # a point mass's axial inertia: a point force on the beam
            arc = element * l + x
            self.centrifugal = self.centrifugal + mass * (arc - self.origin_arc) * self.point_geometric(arc)
            self.axial_load = self.axial_load + mass * self.point_geometric(arc)
        #: D(s) of every node (N, modes, modes) when the kinematics keep the shortening, else None
        self.node_shortening = self._node_shortening() if shortening else None
        # Newton's error norm: R per length, theta as it is, q by its mode's largest nodal
        # displacement per length
        self.unit = np.concatenate([[1.0 / beam.length] * 2, [1.0], np.abs(self.basis).max(axis=0) / beam.length])

    # ------------------------------------------------------------ invariants
    def _invariants(self) -> None:
        m, phi, e0 = self.mass_matrix, self.basis, self.reference_shape
        translation = np.zeros((4 * self.nodes, 2))
        translation[0::4, 0] = translation[1::4, 1] = 1.0

        def turned(e):          # J applied to nodal columns
            return (pairs(e.T) * 1j).view(float).T

        moments = translation.T @ m
        self.mass = float(moments[0] @ translation[:, 0])
        self.first_moment = complex(*(moments @ e0))
        self.first_moment_modes = np.array([1.0, 1j]) @ (moments @ phi)
        self.inertia = float(e0 @ m @ e0)
        self.inertia_modes = phi.T @ m @ e0
        self.turn_modes = phi.T @ m @ turned(e0)
        self.coupling = phi.T @ m @ turned(phi)

    # ------------------------------------------------------------ geometric stiffness for unit loads
    def _far_side(self, s: np.ndarray) -> np.ndarray:
        """+1 where the arc length ``s`` lies beyond the frame's origin, -1 before it."""
        return np.where(s >= self.origin_arc, 1.0, -1.0)

    def _centrifugal_force(self, s: np.ndarray) -> np.ndarray:
        """Axial force (N) of a unit rotation rate about the origin: ``1/2 rho a (l_end^2 - d^2)``."""
        rho_a, x0 = self.placed.beam.mass_per_length, self.origin_arc
        end = np.where(s >= x0, self.placed.beam.length - x0, x0)
        return 0.5 * rho_a * (end**2 - (s - x0) ** 2)

    def _acceleration_force(self, s: np.ndarray) -> np.ndarray:
        """Axial force (N) of a unit axial load per unit mass (1 m/s^2 along the frame's x axis)."""
        rho_a = self.placed.beam.mass_per_length
        return rho_a * np.where(s >= self.origin_arc, self.placed.beam.length - s, -s)

    def point_geometric(self, arc: float) -> np.ndarray:
        """The modal geometric stiffness (1/m... per N) of a unit force along the frame's x axis at
        arc length ``arc`` (m): tension 1 N between the origin and the point when the point lies
        beyond the origin, compression on the near side; zero at the origin itself."""
        if abs(arc - self.origin_arc) <= 1e-12 * self.placed.beam.length:
            return np.zeros((self.modes, self.modes))
        x0 = self.origin_arc
        low, high = min(arc, x0), max(arc, x0)
        sign = 1.0 if arc > x0 else -1.0
        return self._modal_geometric(lambda s: np.where((s > low) & (s < high), sign, 0.0), (arc,))

    def _modal_geometric(self, force, breaks) -> np.ndarray:
        """``Phi^T (integral N v'^T v' ds) Phi`` for the axial force ``N = force(s)`` (s the arc
        length), smooth between the element ends, the frame's origin and ``breaks``."""
        l = self.element_length
        cuts = np.concatenate([[self.origin_arc], breaks])
        blocks = []
        for k in range(self.nodes - 1):
            start = k * l
            ends = np.concatenate([[0.0], np.sort(cuts[(cuts > start) & (cuts < start + l)] - start), [l]])
            blocks.append(sum(elements.geometric_matrix(l, lambda x: force(start + x), a, b)
                              for a, b in zip(ends[:-1], ends[1:])))
        return self.basis.T @ elements.assembled(blocks) @ self.basis

    # ------------------------------------------------------------ points of the beam
    def point(self, element: int, x: float) -> tuple:
        """A point at local ``x`` (m) of ``element``: ``(arc, position0, slope0, position_modes,
        slope_modes)``, the body-frame position and slope of the undeformed beam and their
        modal rows (complex; ``position = position0 + position_modes @ q``)."""
        rows = elements.point_rows(self.nodes - 1, self.element_length, element, x)
        local = rows @ self.reference_shape
        modal = rows @ self.basis
        return (element * self.element_length + x, complex(local[0], local[1]), complex(local[2], local[3]),
                modal[0] + 1j * modal[1], modal[2] + 1j * modal[3])

    # ------------------------------------------------------------ kinematics (eq. 43)
    def reference_coordinates(self) -> np.ndarray:
        """``p`` of the undeformed beam where it is placed: the frame at its reference pose, q = 0."""
        placed = self.placed
        c, s = math.cos(placed.angle), math.sin(placed.angle)
        origin = np.asarray(placed.start) + self.origin_arc * np.array([c, s])
        return np.concatenate([origin, [placed.angle], np.zeros(self.modes)])

    def _node_shortening(self) -> np.ndarray:
        """``D(s_k)`` (:meth:`point_geometric`) at every node, summed element by element from the
        origin's node."""
        l, m = self.element_length, self.modes
        rows = self.basis.reshape(self.nodes, 4, m)
        ends = np.concatenate([rows[:-1], rows[1:]], axis=1)                      # (elements, 8, m)
        unit = elements.geometric_matrix(l, np.ones_like)
        per_element = np.einsum("eim,ij,ejn->emn", ends, unit, ends)
        origin = int(round(self.origin_arc / l))
        out = np.zeros((self.nodes, m, m))
        out[origin + 1:] = np.cumsum(per_element[origin:], axis=0)
        out[:origin] = -np.cumsum(per_element[:origin][::-1], axis=0)[::-1]
        return out

    def local(self, p: np.ndarray, shortening: bool = True) -> np.ndarray:
        """Body-frame nodal coordinates ``e_bar0 + Phi q``, with the shortening when kept (and
        ``shortening``: each node's position moved towards the origin by ``1/2 q^T D(s) q``, its
        slope's x component shortened by ``1/2 v'^2``), shape (..., 4N) for p of shape (..., size)."""
        q = p[..., 3:]
        out = self.reference_shape + q @ self.basis.T
        if shortening and self.node_shortening is not None:
            out[..., 0::4] -= 0.5 * np.einsum("...m,kmn,...n->...k", q, self.node_shortening, q)
            out[..., 2::4] -= 0.5 * out[..., 3::4] ** 2
        return out

    def coordinates(self, p: np.ndarray) -> np.ndarray:
        """Global nodal coordinates (eq. 43), shape (..., 4N): positions R + A u, slopes A u'."""
        turn = np.exp(1j * p[..., 2:3])
        out = (pairs(self.local(p)) * turn).view(float)
        out[..., 0::4] += p[..., 0:1]
        out[..., 1::4] += p[..., 1:2]
        return out

    def velocities(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Global nodal velocities (the time derivative of :meth:`coordinates`), shape (..., 4N)."""
        q, qd = p[..., 3:], v[..., 3:]
        rates = qd @ self.basis.T
        if self.node_shortening is not None:
            rates[..., 0::4] -= np.einsum("...m,kmn,...n->...k", q, self.node_shortening, qd)
            rates[..., 2::4] -= (q @ self.basis.T)[..., 3::4] * rates[..., 3::4]
        turn = np.exp(1j * p[..., 2:3])
        local = pairs(self.local(p)) * (1j * v[..., 2:3]) + pairs(rates)
        out = (local * turn).view(float)
        out[..., 0::4] += v[..., 0:1]
        out[..., 1::4] += v[..., 1:2]
        return out

    def elastic_rotation(self, q: np.ndarray) -> np.ndarray:
        """The largest rotation (rad) of the body's cross-sections relative to its frame, at its
        nodes, for modal coordinates ``q`` (samples, modes): ``max |atan2(v', 1 + u')|``."""
        slopes = q @ self.basis.T
        return np.abs(np.arctan2(slopes[:, 3::4], 1.0 + slopes[:, 2::4])).max(axis=1)

    def jacobian(self, p: np.ndarray) -> np.ndarray:
        """``B = de/dp`` (4N, size) of the linear kinematics (eq. 43): translation, rotation and
        modal columns."""
        turn = complex(math.cos(p[2]), math.sin(p[2]))
        out = np.zeros((self.size, 4 * self.nodes))
        out[0, 0::4] = out[1, 1::4] = 1.0
        out[2] = (pairs(self.local(p, False)) * (1j * turn)).view(float)
        out[3:] = (pairs(self.basis.T) * turn).view(float)
        return out.T

    def mass_by_eq43(self, p: np.ndarray) -> np.ndarray:
        """The FFR mass matrix ``B^T M_a B`` (eq. 33) of the linear kinematics, from the constant
        mass matrix of eq. 8."""
        b = self.jacobian(p)
        return b.T @ self.mass_matrix @ b

    def frame_of(self, e: np.ndarray) -> tuple:
        """``(R, theta)`` of the frame that global nodal coordinates ``e`` (4N,) imply
        through the reference conditions."""
        nodes = e.reshape(self.nodes, 4)
        kind, k = self.frame
        if kind == "clamped":
            theta = math.atan2(nodes[k, 3], nodes[k, 2])
            origin = nodes[k, :2]
        else:
            chord = nodes[-1, :2] - nodes[0, :2]
            theta, origin = math.atan2(chord[1], chord[0]), nodes[0, :2]
        return origin, theta

    def modal_coordinates(self, e: np.ndarray) -> np.ndarray:
        """The modal coordinates q of global nodal coordinates ``e`` (the M-orthogonal
        projection of their body-frame deformation on the modes)."""
        origin, theta = self.frame_of(e)
        relative = e.copy()
        relative[0::4] -= origin[0]
        relative[1::4] -= origin[1]
        local = (pairs(relative) * complex(math.cos(theta), -math.sin(theta))).view(float)
        return self.basis.T @ (self.mass_matrix @ (local - self.reference_shape))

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
            for xi, w in zip(xs, ws):
                shape = elements.point_rows(beam.elements, l, k, xi * l)[:2]
                u0 = shape @ self.reference_shape
                s_l = shape @ self.basis
                u = u0 + s_l @ q
                weight = rho_a * w * l
                s0 += weight * u0
                s_bar += weight * s_l
                u_u += weight * u @ u
                u_tilde_s += weight * u @ tilde @ s_l
                m_ff += weight * s_l.T @ s_l
        a = rotation(p[2])
        quarter = np.array([[0.0, -1.0], [1.0, 0.0]])
        out = np.zeros((self.size, self.size))
        out[:2, :2] = rho_a * beam.length * np.eye(2)
        out[:2, 2] = a @ quarter @ (s0 + s_bar @ q)
        out[:2, 3:] = a @ s_bar
        out[2, 2] = u_u
        out[2, 3:] = u_tilde_s
        out[3:, 3:] = m_ff
        out[2:, :2] = out[:2, 2:].T
        out[3:, 2] = out[2, 3:]
        return out

    def mass_by_invariants(self, p: np.ndarray) -> np.ndarray:
        """The FFR mass matrix from the invariants (the form the system evaluates)."""
        q, turn = p[3:], complex(math.cos(p[2]), math.sin(p[2]))
        w = self.first_moment + self.first_moment_modes @ q
        out = np.zeros((self.size, self.size))
        out[:2, :2] = self.mass * np.eye(2)
        rotated = 1j * turn * w
        out[:2, 2] = rotated.real, rotated.imag
        modal = turn * self.first_moment_modes
        out[0, 3:], out[1, 3:] = modal.real, modal.imag
        out[2, 2] = self.inertia + 2.0 * self.inertia_modes @ q + q @ q
        out[2, 3:] = self.turn_modes + self.coupling @ q
        out[3:, 3:] = np.eye(self.modes)
        out[2:, :2] = out[:2, 2:].T
        out[3:, 2] = out[2, 3:]
        return out
