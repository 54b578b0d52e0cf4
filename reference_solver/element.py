"""The planar ANCF beam element of sections 2 and 3 of the paper, vectorised.

Element coordinates (eq. 3, the paper's ordering) are
``e = [e1 .. e8] = [r_O, r_O', r_A, r_A']``: position (m) and slope
(dimensionless) of the start node O, then of the end node A, each an
``(x, y)`` pair.  The element's length is ``l`` (m) and ``xi = x / l``.
Arrays of elements carry the element index in their leading axis.

Generalized forces are the virtual-work conjugates of ``e`` (N on positions,
N m on slopes); a stiffness is ``K = -dQ/de`` for an applied force ``Q`` and
``K = dQ/de`` for the elastic force ``Q = (dU/de)^T`` (the internal force).

Eq. 14 in the chord frame
-------------------------
With ``d = r_A - r_O``, ``L = |d|``, the chord's unit vector ``i = d / L`` and
``j = k x i`` (eq. 10), the strain energy of eq. 12 is, exactly,

    U = 1/2 eps_c^T A eps_c + 1/2 eps_b^T B eps_b,
    eps_c = [0, r_O'.i - 1, L - l, r_A'.i - 1],   eps_b = [0, r_O'.j, 0, r_A'.j],

with ``A`` and ``B`` the axial and bending matrices of eq. A2 (Hermite order
``[r_O, r_O', r_A, r_A']``).  ``eps_c`` and ``eps_b`` are the components in
the chord frame of ``c - c_rigid`` and ``b`` of the paper's appendix
(``c = i_x e_x + i_y e_y``, ``b = j_x e_x + j_y e_y``), because ``A`` and
``B`` annihilate translations and ``A c_rigid = Ea [-1, 0, 1, 0]`` (the
corrected ``A1``, ``A2`` of eq. A4) while ``B c_rigid = 0``.  Its gradient is
eq. 14 with the corrected ``A1``, ``A2`` and derivatives of ``i``, ``j``
(eq. 15): with ``w = [-1, 0, 1, 0]`` and
``s = (eps_b . A eps_c - eps_c . B eps_b) / L``, the force on Hermite
coordinate ``k`` is

    Q_k = (A eps_c)_k i + (B eps_b + s w)_k j.

Written this way the force is a product of small strains with the stiffness
matrices rather than of absolute coordinates, which keeps its round-off near
``eps_machine * E a`` instead of ``eps_machine * E a * |r| / l``.  An optional
strain-rate (Kelvin-Voigt) damping adds ``eta [A, B] d(eps)/dt`` to the local
stresses.  The code uses complex numbers for plane vectors:
``conj(i) * v = (v.i) + 1j (v.j)``, and for the 2x2 blocks of element
matrices (:func:`matrix_blocks`), which makes turning them with the chord a
multiplication.
"""
from __future__ import annotations

import numpy as np

from .failure import InvalidInput

#: Interleaved local slots of an element: (Hermite coordinate k, chord component c or b).
_C_SLOT = np.diag([1.0, 0.0])
_B_SLOT = np.diag([0.0, 1.0])


def hermite(xi, derivative: int = 0):
    """The four cubic Hermite functions ``(h1, h2, h3, h4)`` of eq. 2 at ``xi`` (``r = h1 r_O + l h2 r_O'
    + h3 r_A + l h4 r_A'``), or their first derivative in ``xi`` (``derivative`` 1)."""
    xi = np.asarray(xi, dtype=float)
    if derivative == 0:
        return (1.0 - 3.0 * xi**2 + 2.0 * xi**3, xi - 2.0 * xi**2 + xi**3, 3.0 * xi**2 - 2.0 * xi**3,
                xi**3 - xi**2)
    return (6.0 * xi**2 - 6.0 * xi, 1.0 - 4.0 * xi + 3.0 * xi**2, 6.0 * xi - 6.0 * xi**2,
            3.0 * xi**2 - 2.0 * xi)


def _spread(n1, n2, n3, n4, length):
    """The (..., 2, 8) matrix ``[n1 I, l n2 I, n3 I, l n4 I]``."""
    n = np.stack(np.broadcast_arrays(n1, length * n2, n3, length * n4), axis=-1)
    return np.einsum("...k,cd->...ckd", n, np.eye(2)).reshape(n.shape[:-1] + (2, 8))


def shape_matrix(xi, length):
    """The shape function matrix S (eq. 2), shape ``(..., 2, 8)``; ``r = S e`` (m)."""
    return _spread(*hermite(xi), np.asarray(length, dtype=float))


def slope_matrix(xi, length):
    """``dS/dx`` at ``xi``, shape ``(..., 2, 8)``; ``r' = (dS/dx) e`` (dimensionless)."""
    length = np.asarray(length, dtype=float)
    h = hermite(xi, 1)
    return _spread(h[0] / length, h[1] / length, h[2] / length, h[3] / length, length)


def hermite_mass(length):
    """The (..., 4, 4) consistent mass matrix of the Hermite functions per unit mass."""
    l = np.asarray(length, dtype=float)[..., None, None]
    return np.array([[13 / 35, 0, 9 / 70, 0], [0, 0, 0, 0], [9 / 70, 0, 13 / 35, 0], [0, 0, 0, 0]]) + l * np.array(
        [[0, 11 / 210, 0, -13 / 420], [11 / 210, 0, 13 / 420, 0],
         [0, 13 / 420, 0, -11 / 210], [-13 / 420, 0, -11 / 210, 0]]) + l**2 * np.array(
        [[0, 0, 0, 0], [0, 1 / 105, 0, -1 / 140], [0, 0, 0, 0], [0, -1 / 140, 0, 1 / 105]])


def _on_both_components(matrix4):
    """(..., 8, 8) from a (..., 4, 4) Hermite matrix: the same matrix for x and for y."""
    return np.einsum("...km,cd->...kcmd", matrix4, np.eye(2)).reshape(matrix4.shape[:-2] + (8, 8))


def mass_matrix(mass_per_length, length):
    """The constant element mass matrix of eq. 8 (kg, kg m, kg m^2), shape ``(..., 8, 8)``.

    ``mass_per_length`` rho a (kg/m), ``length`` l (m); ``m = rho a l``.
    """
    m = np.asarray(mass_per_length, dtype=float) * np.asarray(length, dtype=float)
    return m[..., None, None] * _on_both_components(hermite_mass(length))


def axial_matrix(axial_stiffness, length):
    """The axial stiffness matrix A of eq. A2 (Hermite order), shape ``(..., 4, 4)``.

    ``axial_stiffness`` E a (N), ``length`` l (m).
    """
    ea = np.asarray(axial_stiffness, dtype=float)[..., None, None]
    l = np.asarray(length, dtype=float)[..., None, None]
    return ea * (np.array([[1, 0, -1, 0], [0, 0, 0, 0], [-1, 0, 1, 0], [0, 0, 0, 0]]) * 6 / (5 * l)
                 + np.array([[0, 1, 0, 1], [1, 0, -1, 0], [0, -1, 0, -1], [1, 0, -1, 0]]) / 10
                 + np.array([[0, 0, 0, 0], [0, 4, 0, -1], [0, 0, 0, 0], [0, -1, 0, 4]]) * l / 30)


def bending_matrix(bending_stiffness, length):
    """The bending stiffness matrix B of eq. A2 (Hermite order), shape ``(..., 4, 4)``.

    ``bending_stiffness`` E I (N m^2), ``length`` l (m).
    """
    ei = np.asarray(bending_stiffness, dtype=float)[..., None, None]
    l = np.asarray(length, dtype=float)[..., None, None]
    return ei * (np.array([[12, 0, -12, 0], [0, 0, 0, 0], [-12, 0, 12, 0], [0, 0, 0, 0]]) / l**3
                 + np.array([[0, 6, 0, 6], [6, 0, -6, 0], [0, -6, 0, -6], [6, 0, -6, 0]]) / l**2
                 + np.array([[0, 0, 0, 0], [0, 4, 0, 2], [0, 0, 0, 0], [0, 2, 0, 4]]) / l)


def gravity_forces(mass_per_length, length, gravity):
    """Generalized distributed gravity forces (eq. 19, any direction), shape ``(..., 8)``.

    ``Q = integral of rho a S^T g dx = m [g/2, l g/12, g/2, -l g/12]`` with the
    gravity vector ``g`` (m/s^2), ``mass_per_length`` (kg/m), ``length`` (m).
    """
    l = np.asarray(length, dtype=float)[..., None]
    m = np.asarray(mass_per_length, dtype=float)[..., None] * l
    weights = np.concatenate([np.full_like(l, 0.5), l / 12, np.full_like(l, 0.5), -l / 12], axis=-1)
    q = (m * weights)[..., :, None] * np.asarray(gravity, dtype=float)
    return q.reshape(q.shape[:-2] + (8,))


def point_force(xi, length, force):
    """Generalized forces ``S^T F`` (eq. 17) of a force ``F`` (N) at ``xi`` of an element."""
    return np.einsum("...ck,...c->...k", shape_matrix(xi, length), np.asarray(force, dtype=float))


def _as_complex(slope):
    """Plane vectors (..., 2) as complex numbers (...)."""
    return np.ascontiguousarray(slope, dtype=float).view(np.complex128)[..., 0]


def moment_on_slope(slope, moment):
    """Generalized force (eq. 23) of a moment on the slope of its cross-section.

    A moment ``moment`` (N m, counter-clockwise positive) at a cross-section with
    slope ``slope = r' = (r_x', r_y')`` does the virtual work ``M d_alpha`` of
    eq. 22, so its generalized force on ``r'`` is ``M (-r_y', r_x') / |r'|^2``
    (as a complex number ``1j M / conj(r')``), shape ``(..., 2)``.
    """
    q = 1j * np.asarray(moment, dtype=float) / _as_complex(slope).conj()
    return q[..., None].view(float)


def moment_stiffness(slope, moment):
    """``K = -dQ/dr'`` of :func:`moment_on_slope` (N m), symmetric, shape ``(..., 2, 2)``.

    With ``w = M / conj(r')^2``: ``K = [[-Im w, Re w], [Re w, Im w]]``, i.e.
    ``M / |r'|^4 [[-2 x' y', x'^2 - y'^2], [x'^2 - y'^2, 2 x' y']]``.
    """
    w = np.asarray(moment, dtype=float) / _as_complex(slope).conj() ** 2
    k = np.empty(w.shape + (2, 2))
    k[..., 0, 0] = -w.imag
    k[..., 0, 1] = k[..., 1, 0] = w.real
    k[..., 1, 1] = w.imag
    return k


def moment_forces(e, slope_operator, moment):
    """A concentrated moment (N m, counter-clockwise) at a cross-section of an element.

    Eq. 23 generalised to any cross-section: with ``slope_operator`` the
    ``(..., 2, 8)`` matrix ``dS/dx`` there (:func:`slope_matrix`), ``r' = (dS/dx) e``
    and ``Q = (dS/dx)^T Q_slope`` with ``Q_slope`` from :func:`moment_on_slope`.
    Returns ``(Q, K)``: generalized forces ``(..., 8)`` and ``K = -dQ/de``
    ``(..., 8, 8)``.  At ``xi = 0`` this is eq. 23:
    ``[0, 0, -M e4/d, M e3/d, 0, 0, 0, 0]``.
    """
    sx = np.asarray(slope_operator, dtype=float)
    sxt = np.swapaxes(sx, -1, -2)
    slope = (sx @ np.asarray(e, dtype=float)[..., None])[..., 0]
    return ((sxt @ moment_on_slope(slope, moment)[..., None])[..., 0],
            sxt @ moment_stiffness(slope, moment) @ sx)


def spring_damper_forces(r_a, r_b, v_a, v_b, stiffness, damping, offset):
    """Forces (N) of a linear spring-damper between nodes a and b (eq. 24).

    The force on b is ``k (r_a - r_b - d0) + c (v_a - v_b)`` and on a its
    opposite; positions (m), velocities (m/s), ``stiffness`` k (N/m),
    ``damping`` c (N s/m), ``offset`` d0 (m, the stress-free ``r_a - r_b``).
    Returns ``(Q_a, Q_b)``.
    """
    q_b = (stiffness * (np.asarray(r_a) - r_b - offset) + damping * (np.asarray(v_a) - v_b))
    return -q_b, q_b


def spring_damper_matrices(stiffness, damping):
    """``(K, C)``, the (4, 4) stiffness and damping of a spring-damper on ``[r_a, r_b]``.

    ``-K [r_a - r_a0, r_b - r_b0] - C [v_a, v_b]`` are the forces of
    :func:`spring_damper_forces`; k in N/m, c in N s/m.
    """
    pattern = np.kron(np.array([[1.0, -1.0], [-1.0, 1.0]]), np.eye(2))
    return stiffness * pattern, damping * pattern


def relative_coordinates(e):
    """Element coordinates relative to node O: ``[0, r_O', r_A - r_O, r_A']``, shape (n, 8)."""
    rel = np.array(e, dtype=float)
    rel[:, 4:6] -= rel[:, 0:2]
    rel[:, 0:2] = 0.0
    return rel


class ElasticElements:
    """Strain energy (eq. 12), elastic forces (eq. 14), their tangent stiffness and
    an optional strain-rate (Kelvin-Voigt) damping, for a set of elements.

    ``axial_stiffness`` E a (N), ``bending_stiffness`` E I (N m^2), ``length``
    l (m) and ``damping`` eta (s) are arrays of shape ``(n,)`` or scalars
    (broadcast to ``count`` elements).  With damping, the axial force gets
    ``eta E a d(strain)/dt`` and the bending moment ``eta E I d(curvature)/dt``:
    the local stresses are ``[A, B] (eps + eta d(eps)/dt)``.

    The public methods take absolute element coordinates ``e`` (and
    velocities ``e_dot``), shape (n, 8); the ``*_relative`` methods take them
    relative to node O (:func:`relative_coordinates`), which a caller that
    forms differences itself gets with less round-off.  No loop over
    elements: each method is a fixed number of array operations (the local
    stresses one matrix product per run of alike elements, :data:`MAX_RUNS` at most).

    With ``Q = J^T F`` (``J = d eps / de`` in the chord frame, ``F`` the local
    stresses) the tangent is ``K = J^T [A, B] J + G(F)`` (material and
    geometric parts) and the damping matrix ``C = eta J^T [A, B] J``; the
    position derivative of the strain rates is included in K, which is then not
    symmetric.
    """

    def __init__(self, axial_stiffness, bending_stiffness, length, damping=0.0, count=None):
        shape = np.shape(length) if count is None else (count,)
        ea, ei, l, eta = (np.broadcast_to(np.asarray(v, dtype=float), shape).copy()
                          for v in (axial_stiffness, bending_stiffness, length, damping))
        if l.ndim != 1:
            raise InvalidInput(f"length must be a 1-d array of element lengths, got shape {l.shape}")
        for name, value in (("axial_stiffness", ea), ("bending_stiffness", ei), ("length", l)):
            if not (np.all(np.isfinite(value)) and np.all(value > 0)):
                raise InvalidInput(f"{name} must be finite and > 0 for every element")
        if not (np.all(np.isfinite(eta)) and np.all(eta >= 0)):
            raise InvalidInput("damping must be finite and >= 0 for every element")
        self.axial_stiffness, self.bending_stiffness, self.length, self.damping = ea, ei, l, eta
        self.damped = bool(np.any(eta > 0))
        a, b = axial_matrix(ea, l), bending_matrix(ei, l)
        # Local stiffness on the interleaved chord-frame vector (c0, b0, c1, b1, ...).
        self._local = np.kron(a, _C_SLOT) + np.kron(b, _B_SLOT)
        self._runs = _runs(self._local)
        # Its complex block form (matrix_blocks): p = (A + B) / 2, q = (A - B) / 2.
        self._half_sum, self._half_difference = (a + b).astype(complex) / 2, (a - b).astype(complex) / 2
        self._rigid = np.zeros((len(l), 4), dtype=complex)
        self._rigid[:, 1] = self._rigid[:, 3] = 1.0
        self._rigid[:, 2] = l
        self._eta = eta[:, None]

    @property
    def count(self) -> int:
        """Number of elements."""
        return len(self.length)

    def _frame(self, rel):
        """Chord direction ``u = i_x + 1j i_y``, chord length L, ``conj(u) e_rel`` and strains."""
        ec = rel.view(np.complex128)
        chord = np.abs(ec[:, 2])
        u = ec[:, 2] / chord
        local = ec * u.conj()[:, None]
        return u, chord, local, local - self._rigid

    def _rates(self, u, chord, local, rel_dot):
        """``conj(u) e_rel'`` and the strain rates ``conj(u) e_rel' - 1j theta' conj(u) e_rel``
        (theta' the chord's rotation rate), or None without damping."""
        if not self.damped or rel_dot is None:
            return None
        velocity = rel_dot.view(np.complex128) * u.conj()[:, None]
        return velocity, velocity - (1j * velocity[:, 2].imag / chord)[:, None] * local

    def _stresses(self, strain, rates):
        """Local stresses ``A eps_c + 1j B eps_b``, with the strain rates when damped."""
        if rates is not None:
            strain = strain + self._eta * rates[1]
        flat = strain.view(float)
        if self._runs is None:
            return np.matmul(self._local, flat[:, :, None]).reshape(-1, 8).view(np.complex128)
        stress = np.empty_like(flat)
        for begin, end, transposed in self._runs:
            np.matmul(flat[begin:end], transposed, out=stress[begin:end])
        return stress.view(np.complex128)

    def energy(self, e):
        """Strain energy U (J) of each element, eq. 12, shape ``(n,)``."""
        strain = self._frame(relative_coordinates(e))[3]
        return 0.5 * np.vecdot(self._stresses(strain, None), strain).real

    def forces(self, e, e_dot=None):
        """Elastic (and damping) forces ``(dU/de)^T`` (eq. 14) of each element, shape ``(n, 8)``."""
        return self.forces_relative(relative_coordinates(e), _relative_or_none(e_dot))[0]

    def forces_and_tangent(self, e, e_dot=None, stiffness=1.0, damping=0.0):
        """Forces of :meth:`forces` and ``stiffness K + damping C``, shape ``(n, 8, 8)``.

        ``K`` is the tangent stiffness ``dQ/de`` (exact; symmetric without damping)
        and ``C = dQ/de_dot`` the damping matrix.
        """
        q, p, q_local, u = self.tangent_blocks_relative(relative_coordinates(e), _relative_or_none(e_dot),
                                                        stiffness, damping)
        return q, block_matrices(p, q_local * (u * u)[:, None, None])

    def forces_relative(self, rel, rel_dot=None):
        """``(Q, u)``: :meth:`forces` from relative coordinates (and velocities), and the
        chord directions ``u = i_x + 1j i_y``, shape (n,)."""
        q, u = self._forces(rel, rel_dot)[:2]
        return q, u

    def _forces(self, rel, rel_dot):
        u, chord, local, strain = self._frame(rel)
        rates = self._rates(u, chord, local, rel_dot)
        stress = self._stresses(strain, rates)
        s = np.vecdot(stress, strain).imag / chord
        normal = stress.imag
        normal[:, 0] -= s
        normal[:, 2] += s
        return (stress * u[:, None]).view(float), u, chord, local, strain, stress, rates

    def tangent_blocks_relative(self, rel, rel_dot=None, stiffness=1.0, damping=0.0):
        """``(Q, p, q, u)``: the forces, ``stiffness K + damping C`` in the complex block form
        of :func:`matrix_blocks` with ``q`` in the chord frame (the global q is ``q u^2``),
        and the chord directions ``u``."""
        forces, u, chord, local, strain, stress, rates = self._forces(rel, rel_dot)
        # In the chord frame J^T [A, B] J = K_lin + Y W^T + W Y^T, W = w on the normal slots,
        # Y = conj(A eps_b + 1j B eps_c) / L + kappa W / 2 (material part), and the geometric
        # part adds Y = 1j F / L, kappa = -Re(conj(F) . conj(u) e_rel) / L^2.
        swapped = 1j * strain.conj()
        cross = np.matmul(self._local, swapped.view(float)[:, :, None]).reshape(-1, 8).view(np.complex128)
        inv = 1.0 / chord
        c_lin = (stiffness + damping * self.damping)[:, None] if self.damped else stiffness
        y = c_lin * cross.conj()
        y += (1j * stiffness) * stress
        y *= inv[:, None]
        half_kappa = (0.5j * inv * inv) * (np.ravel(c_lin) * np.vecdot(cross, swapped).real
                                           - stiffness * np.vecdot(stress, local).real)
        y[:, 0] -= half_kappa
        y[:, 2] += half_kappa
        # K_lin's blocks diag(A_km, B_km) have p = (A + B) / 2, q = (A - B) / 2; the blocks of
        # Y W^T + W Y^T have p = (Y_k conj(W_m) + W_k conj(Y_m)) / 2, q = (Y_k W_m + W_k Y_m) / 2,
        # with W = [-1j, 0, 1j, 0].
        c = c_lin[:, :, None] if self.damped else c_lin
        p, q = c * self._half_sum, c * self._half_difference
        half_y, half_y_conj = 0.5j * y, 0.5j * y.conj()
        p[:, :, 0] += half_y
        p[:, :, 2] -= half_y
        p[:, 0, :] -= half_y_conj
        p[:, 2, :] += half_y_conj
        q[:, :, 0] -= half_y
        q[:, :, 2] += half_y
        q[:, 0, :] -= half_y
        q[:, 2, :] += half_y
        if rates is not None and stiffness != 0.0:
            p_rate, q_rate = matrix_blocks(self._rate_stiffness(chord, local, rates))
            p += stiffness * p_rate
            q += stiffness * q_rate
        return forces, p, q, u

    def _rate_stiffness(self, chord, local, rates):
        """In the chord frame, ``J^T eta [A, B] d(strain rate)/de`` at fixed velocities.

        With theta' and L' the chord's rotation and stretch rates, a change du of
        the local coordinates changes the strain rates by
        ``-1j theta' du + d_theta (-1j v - theta' c + 1j (L'/L) c) + dL (1j theta' / L) c``
        (``v = conj(u) e_rel'``, ``c = conj(u) e_rel``, ``d_theta = w.du_b / L``,
        ``dL = w.du_c``); ``J^T`` adds ``w / L (eps_b . F_c - c . F_b)`` to the normal slots.
        """
        velocity, _ = rates
        inv = 1.0 / chord
        spin, stretch = velocity[:, 2].imag * inv, velocity[:, 2].real
        turn = (-1j * velocity - spin[:, None] * local + (1j * stretch * inv)[:, None] * local).view(float)
        lengthen = ((1j * spin * inv)[:, None] * local).view(float)
        d = np.zeros((len(chord), 8, 8))
        index = np.arange(4)
        d[:, 2 * index, 2 * index + 1] = spin[:, None]
        d[:, 2 * index + 1, 2 * index] = -spin[:, None]
        d[:, :, 1] -= turn * inv[:, None]
        d[:, :, 5] += turn * inv[:, None]
        d[:, :, 0] -= lengthen
        d[:, :, 4] += lengthen
        kd = self._eta[:, :, None] * (self._local @ d)
        r = np.empty((len(chord), 8))
        r[:, 0::2], r[:, 1::2] = local.imag, -local.real
        row = (r[:, None, :] @ kd)[:, 0, :] * inv[:, None]
        kd[:, 1, :] -= row
        kd[:, 5, :] += row
        return kd


#: Elements whose local stiffness matrices form more runs of alike ones than this get them
#: applied one by one (a batched product) rather than one product per run.
MAX_RUNS = 8


def _runs(local):
    """``(begin, end, matrix^T)`` of each run of consecutive elements with the same (8, 8) local
    matrix, or None if there are more than :data:`MAX_RUNS` runs."""
    starts = np.flatnonzero(np.any(local[1:] != local[:-1], axis=(1, 2))) + 1
    if len(starts) >= MAX_RUNS:
        return None
    bounds = np.concatenate([[0], starts, [len(local)]]).tolist()
    return [(begin, end, local[begin].T.copy()) for begin, end in zip(bounds[:-1], bounds[1:]) if end > begin]


def matrix_blocks(k):
    """The complex block form ``(p, q)`` of (n, 8, 8) element matrices, each (n, 4, 4).

    A 2x2 block ``B`` acts on a plane vector ``v`` (as a complex number) as
    ``B v = p v + q conj(v)``; turning the element by the angle of the unit
    complex ``u`` (``R B R^T``) leaves ``p`` and multiplies ``q`` by ``u^2``.
    """
    blocks = k.reshape(-1, 4, 2, 4, 2)
    a, b, c, d = blocks[:, :, 0, :, 0], blocks[:, :, 0, :, 1], blocks[:, :, 1, :, 0], blocks[:, :, 1, :, 1]
    return 0.5 * ((a + d) + 1j * (c - b)), 0.5 * ((a - d) + 1j * (c + b))


def block_matrices(p, q):
    """The (n, 8, 8) real element matrices of the complex block form ``(p, q)``
    (:func:`matrix_blocks`): ``B = [[Re p + Re q, Im q - Im p], [Im p + Im q, Re p - Re q]]``."""
    k = np.empty(p.shape[:-2] + (4, 2, 4, 2))
    k[..., 0, :, 0] = p.real + q.real
    k[..., 0, :, 1] = q.imag - p.imag
    k[..., 1, :, 0] = p.imag + q.imag
    k[..., 1, :, 1] = p.real - q.real
    return k.reshape(p.shape[:-2] + (8, 8))


def _relative_or_none(e_dot):
    return None if e_dot is None else relative_coordinates(e_dot)
