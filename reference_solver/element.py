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
``eps_machine * E a`` instead of ``eps_machine * E a * |r| / l``.  The code
uses complex numbers for plane vectors: ``conj(i) * v = (v.i) + 1j (v.j)``.
"""
from __future__ import annotations

import numpy as np

from ancf_models.kinematics import hermite

#: Interleaved local slots of an element: (Hermite coordinate k, chord component c or b).
_C_SLOT = np.diag([1.0, 0.0])
_B_SLOT = np.diag([0.0, 1.0])
#: w = [-1, 0, 1, 0] on the chord-normal slots of the interleaved local vector.
_W_SLOTS = (1, 5)
#: Rows and columns of the 2x2 rotation blocks of the (8, 8) element rotation.
_ROT_ROWS = np.repeat(np.arange(8), 2)
_ROT_COLS = (np.arange(16) % 2) + 2 * (np.arange(16) // 4)
#: k x (a, b) = (-b, a), applied to the reversed pair (b, a).
_ROTATE_90 = np.array([-1.0, 1.0])


def _hermite_slope(xi):
    """dh/dxi of the four Hermite functions of eq. 2."""
    xi = np.asarray(xi, dtype=float)
    return (6.0 * xi**2 - 6.0 * xi, 1.0 - 4.0 * xi + 3.0 * xi**2,
            6.0 * xi - 6.0 * xi**2, 3.0 * xi**2 - 2.0 * xi)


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
    h = _hermite_slope(xi)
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


def moment_on_slope(slope, moment):
    """Generalized force (eq. 23) of a moment on the slope of its cross-section.

    A moment ``moment`` (N m, counter-clockwise positive) at a cross-section with
    slope ``slope = r' = (r_x', r_y')`` does the virtual work ``M d_alpha`` of
    eq. 22, so its generalized force on ``r'`` is ``M (-r_y', r_x') / |r'|^2``,
    shape ``(..., 2)``.
    """
    t = np.asarray(slope, dtype=float)
    m = np.asarray(moment, dtype=float)[..., None] / (t * t).sum(axis=-1, keepdims=True)
    return m * t[..., ::-1] * _ROTATE_90


def moment_stiffness(slope, moment):
    """``K = -dQ/dr'`` of :func:`moment_on_slope` (N m), symmetric, shape ``(..., 2, 2)``.

    ``K = M / |r'|^4 [[-2 x' y', x'^2 - y'^2], [x'^2 - y'^2, 2 x' y']]``.
    """
    t = np.asarray(slope, dtype=float)
    tx, ty = t[..., 0], t[..., 1]
    scale = np.asarray(moment, dtype=float) / (tx * tx + ty * ty) ** 2
    diagonal, off = 2.0 * tx * ty * scale, (tx * tx - ty * ty) * scale
    return np.stack([np.stack([-diagonal, off], axis=-1), np.stack([off, diagonal], axis=-1)], axis=-2)


def moment_forces(e, xi, length, moment):
    """A concentrated moment (N m, counter-clockwise) at ``xi`` of an element.

    Eq. 23 generalised to any cross-section: ``Q = (dS/dx)^T Q_slope`` with
    ``Q_slope`` from :func:`moment_on_slope` at ``r' = (dS/dx) e``.  Returns
    ``(Q, K)``: generalized forces ``(..., 8)`` and ``K = -dQ/de`` ``(..., 8, 8)``.
    At ``xi = 0`` this is eq. 23: ``[0, 0, -M e4/d, M e3/d, 0, 0, 0, 0]``.
    """
    sx = slope_matrix(xi, length)
    slope = np.einsum("...ck,...k->...c", sx, e)
    return (np.einsum("...ck,...c->...k", sx, moment_on_slope(slope, moment)),
            np.einsum("...ck,...cd,...dm->...km", sx, moment_stiffness(slope, moment), sx))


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


class ElasticElements:
    """Strain energy (eq. 12), elastic forces (eq. 14) and their tangent stiffness.

    For ``n`` elements with ``axial_stiffness`` E a (N), ``bending_stiffness``
    E I (N m^2) and ``length`` l (m), arrays of shape ``(n,)`` (or scalars,
    broadcast to ``n`` when ``count`` is given).  Element coordinates are an
    ``(n, 8)`` C-contiguous array in the order of eq. 3.  No loop over
    elements: every method is a fixed number of array operations.
    """

    def __init__(self, axial_stiffness, bending_stiffness, length, count=None):
        shape = () if count is None else (count,)
        ea, ei, l = (np.broadcast_to(np.asarray(v, dtype=float), shape or np.shape(length)).copy()
                     for v in (axial_stiffness, bending_stiffness, length))
        if ea.ndim != 1:
            raise ValueError(f"length must be a 1-d array of element lengths, got shape {l.shape}")
        for name, value in (("axial_stiffness", ea), ("bending_stiffness", ei), ("length", l)):
            if not (np.all(np.isfinite(value)) and np.all(value > 0)):
                raise ValueError(f"{name} must be finite and > 0 for every element")
        self.axial_stiffness, self.bending_stiffness, self.length = ea, ei, l
        a, b = axial_matrix(ea, l), bending_matrix(ei, l)
        # Local stiffness on the interleaved chord-frame vector (c0, b0, c1, b1, ...).
        self._local = np.kron(a, _C_SLOT) + np.kron(b, _B_SLOT)
        self._rigid = np.zeros((len(l), 4), dtype=complex)
        self._rigid[:, 1] = self._rigid[:, 3] = 1.0
        self._rigid[:, 2] = l

    @property
    def count(self) -> int:
        """Number of elements."""
        return len(self.length)

    def _strains(self, e):
        """Chord rotation ``conj(i)``, chord length L and complex strains eps_c + 1j eps_b."""
        ec = e.view(np.complex128)
        d = ec[:, 2] - ec[:, 0]
        chord = np.abs(d)
        rot = d.conj() / chord
        strain = ec * rot[:, None]
        strain[:, 0] = 0.0
        strain[:, 2] = chord
        strain -= self._rigid
        return rot, chord, strain

    def _local_forces(self, strain):
        """Complex local forces ``A eps_c + 1j B eps_b``."""
        return np.matmul(self._local, strain.view(float)[:, :, None]).reshape(-1, 8).view(np.complex128)

    def energy(self, e):
        """Strain energy U (J) of each element, eq. 12, shape ``(n,)``."""
        _, _, strain = self._strains(e)
        return 0.5 * np.einsum("ij,ij->i", self._local_forces(strain).conj(), strain).real

    def forces(self, e):
        """Elastic forces ``(dU/de)^T`` (eq. 14) of each element, shape ``(n, 8)``."""
        return self._forces(e)[0]

    def _forces(self, e):
        rot, chord, strain = self._strains(e)
        local = self._local_forces(strain)
        s = np.einsum("ij,ij->i", local.conj(), strain).imag / chord
        bending_part = local.imag
        bending_part[:, 0] -= s
        bending_part[:, 2] += s
        return (local * rot.conj()[:, None]).view(float), rot, chord, strain, local

    def forces_and_stiffness(self, e):
        """Elastic forces (eq. 14), shape ``(n, 8)``, and their exact tangent stiffness
        ``d^2 U / de^2``, shape ``(n, 8, 8)`` (symmetric)."""
        q, rot, chord, strain, local = self._forces(e)
        # [A eps_b, B eps_c] interleaved: the local product of eps_b + 1j eps_c.
        cross = np.matmul(self._local, (1j * strain.conj()).view(float)[:, :, None]).reshape(-1, 8)
        eps_c, eps_b = strain.real, strain.imag
        # In the chord frame K = K_lin + X W^T + W X^T + kappa W W^T, W = w on the normal
        # slots, X = (A eps_b - F_b) / L on the chord slots and (A eps_c - B eps_c) / L on
        # the normal slots; y = X + kappa W / 2.
        y = np.empty((len(chord), 8))
        y[:, 0::2] = (cross[:, 0::2] - local.imag) / chord[:, None]
        y[:, 1::2] = (local.real - cross[:, 1::2]) / chord[:, None]
        kappa = (self.axial_stiffness * (self.length - chord)
                 + np.einsum("ij,ij->i", eps_b, cross[:, 0::2] - local.imag)
                 - chord * np.einsum("ij,ij->i", eps_c, y[:, 1::2])) / chord**2
        y[:, _W_SLOTS[0]] -= 0.5 * kappa
        y[:, _W_SLOTS[1]] += 0.5 * kappa
        k = self._local.copy()
        for slot, sign in zip(_W_SLOTS, (-1.0, 1.0)):
            k[:, :, slot] += sign * y
            k[:, slot, :] += sign * y
        return q, self._rotate(k, rot)

    @staticmethod
    def _rotate(k_local, rot):
        """``R k_local R^T`` with R the block rotation of the chord frame."""
        n = len(rot)
        r = np.zeros((n, 8, 8))
        ix, iy = rot.real, -rot.imag
        r[:, _ROT_ROWS, _ROT_COLS] = np.tile(np.stack([ix, -iy, iy, ix], axis=1), (1, 4))
        return r @ k_local @ r.transpose(0, 2, 1)
