"""The residual of the reduced equations for an implicit integrator, evaluated in place.

For Newton iterations whose unknowns are the accelerations ``x``:
``r(x) = M x - F(z, v)`` with ``z = z_base + beta x`` and ``v = v_base + gamma x``
(:class:`Residual`), one product of a constant matrix with preallocated storage.
"""
from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .assembly import LoadState, System
from .operators import dense as _dense
from .operators import operator as _operator
from .operators import product as _product


class Residual:
    """The residual ``r(x) = M x - F(z, v)`` with ``z = z_base + beta x`` and
    ``v = v_base + gamma x``, evaluated in preallocated storage.

    For the Newton iterations of an implicit integrator whose unknowns are the
    accelerations ``x``: the caller writes a step's ``z_base`` and ``v_base`` into
    :attr:`bases` (shape (2, n); the array ``bases`` if given) and calls
    :meth:`start` with its loads, then :meth:`evaluate` gives the residual at the
    current :attr:`x`.  ``work`` is one float array holding ``rows_before`` rows
    of length n for the caller (:attr:`before`), then ``x``, then per-element and
    per-moment terms, so that the residual is one product of a constant matrix
    with the end of ``work``; the parts of the gathered element coordinates and
    of the springs that stay fixed during a step are formed by :meth:`start`.
    :meth:`evaluate` leaves the residual in :attr:`out` and the elements' chord
    directions in :attr:`u`; both are overwritten by the next call.  With
    strain-rate damping it falls back on :meth:`System.forces_and_frames`.
    """

    def __init__(self, system: System, beta: float, gamma: float, rows_before: int = 0, bases=None):
        self.system = s = system
        self.beta, self.gamma = beta, gamma
        n, count, moments = system.n, system.elastic.count, len(system._moments)
        lead = rows_before * n
        # work: [rows_before | x | forces of the elements (count, 4) | their turning terms c
        # (count) | moment terms (moments)], the last three complex.
        self.work = work = np.zeros(lead + n + 10 * count + 2 * moments)
        self.before = work[:lead].reshape(rows_before, n)
        self.x = x = work[lead:lead + n]
        self.bases = np.zeros((2, n)) if bases is None else bases
        self.out = out = np.zeros(n)
        self.u = u = np.zeros(count, dtype=complex)
        self.load: LoadState | None = None
        self.damped = s.elastic.damped
        if self.damped:
            self.evaluate, self.tangent = self._evaluate_damped, self._tangent_damped
            return
        tail = work[lead + n:].view(np.complex128)
        forces, turning, moment_terms = tail[:4 * count].reshape(count, 4), tail[4 * count:5 * count], tail[5 * count:]
        # Gathered: the relative element coordinates (count, 4), then conj(r') at the moments,
        # G z + offset = beta G x + (G z_base + offset).
        conj = np.tile([1.0, -1.0], moments)
        gather = np.vstack([s.gather_matrix(), conj[:, None] * s._moment_op])
        self._gather = _operator(gather)
        self._offset = np.concatenate([s._e0_relative.ravel(), conj * s._moment_s0])
        self._gathered_base = gathered_base = np.zeros(len(self._offset))
        # r = [M + beta K_s + gamma C_s, T^T, T^T W, -(moment forces)] @ [x, Q, c, moment terms]
        # - (constant - K_s z_base - C_s v_base), where the turning term of eq. 14 (element
        # module) adds the forces 1j s w_k u = 1j c w_k, c = s u, w = [-1, 0, 1, 0], on the
        # Hermite coordinates k.
        scatter = s.scatter_matrix().reshape(n, count, 4, 2)
        w = np.array([-1.0, 0.0, 1.0, 0.0])
        turning_forces = np.stack([scatter[..., 1] @ w, -(scatter[..., 0] @ w)], axis=-1).reshape(n, -1)
        on_x = s.band.to_dense(s.mass_band)
        self._springs = [m for m in (s._spring_k, s._spring_c) if m is not None]
        for factor, matrix in zip((beta, gamma), self._springs):
            on_x = on_x + factor * _dense(matrix)
        self._constant = constant = np.zeros(n)
        self._moments = moment_values = np.zeros(moments)
        # The iteration matrix's parts that do not depend on the state: ghosts, springs.
        fixed = beta * s._ghost_band
        if s._spring_k is not None:
            fixed = fixed + beta * s._spring_bands[0] + gamma * s._spring_bands[1]
        gather_operator = _operator(beta * gather)
        sparse = not isinstance(gather_operator, np.ndarray)   # the gather, the tallest, is CSR: so may the others be
        evaluate, tangent = _elastic_residual(
            s, beta, x, out, u, gather_operator, gathered_base,
            _operator(_block_diagonal(s.elastic._local), sparse),
            _operator(_block_diagonal(_crossed(s.elastic._local)), sparse), forces, turning, moment_terms,
            moment_values, _operator(np.hstack([on_x, scatter.reshape(n, -1), turning_forces,
                                                -_dense(s._moment_force_op)]), sparse),
            work[lead:], constant, fixed)
        self.evaluate, self.tangent = (evaluate, tangent) if not s.bodies.torques else self._with_torques(evaluate,
                                                                                                          tangent)

    def _with_torques(self, evaluate, tangent) -> tuple:
        """``evaluate`` and ``tangent`` with the torques of the forces at body points (which turn with
        their bodies) and their stiffness added."""
        s, band = self.system, self.system.band

        def with_torques():
            out = evaluate()
            columns, torques, _ = s.bodies.torque_terms(self.positions(), self.load.point_values)
            np.subtract.at(out, columns, torques)
            return out

        def tangent_with_torques():
            full, (fixed, q) = tangent()
            columns, _, stiffness = s.bodies.torque_terms(self.positions(), self.load.point_values)
            extra = band.assemble(band.flat_index(columns, columns), self.beta * stiffness)
            return full + extra, (fixed + extra, q)

        return with_torques, tangent_with_torques

    def start(self, load: LoadState):
        """Start a step under ``load``, once :attr:`bases` holds its ``z_base`` and ``v_base``."""
        self.load = load
        if self.damped:
            return
        z_base, v_base = self.bases
        _product(self._gather, z_base, self._gathered_base)
        self._gathered_base += self._offset
        self._moments[:] = load.moments
        if self._springs:
            np.subtract(load.constant, self._springs[0] @ z_base, out=self._constant)
            if len(self._springs) > 1:
                self._constant -= self._springs[1] @ v_base
        else:
            self._constant[:] = load.constant

    def positions(self):
        """``z`` at the current x (a new array)."""
        return self.bases[0] + self.beta * self.x

    def velocities(self):
        """``v`` at the current x (a new array)."""
        return self.bases[1] + self.gamma * self.x

    #: ``evaluate()``: ``M x - F(z, v)`` into :attr:`out` (returned), the chords into :attr:`u`;
    #: set when made, for the undamped or the damped element.
    evaluate: Callable[[], np.ndarray]
    #: ``tangent()``: ``(J - M, cache)`` at the x of the last :meth:`evaluate`, as
    #: :meth:`System.tangent_cache` gives them with ``stiffness = beta`` and ``damping = gamma``.
    tangent: Callable[[], tuple]

    def _tangent_damped(self):
        return self.system.tangent_cache(self.positions(), self.velocities(), self.load, self.beta,
                                         self.gamma)[1:3]

    def _evaluate_damped(self):
        f, u = self.system.forces_and_frames(self.positions(), self.velocities(), self.load)
        _product(self.system.mass, self.x, self.out)
        self.out -= f
        self.u[:] = u
        return self.out


def _elastic_residual(system, beta, x, out, u, gather, gathered_base, local, crossed, forces, turning, moment_terms,
                      moment_values, matrix, operand, constant, fixed):
    """:meth:`Residual.evaluate` and :meth:`Residual.tangent` without damping, their arrays
    bound (see there)."""
    elastic, count = system.elastic, len(u)
    rigid = elastic._rigid
    gathered = np.zeros(len(gathered_base))
    coordinates = gathered[:8 * count].view(np.complex128).reshape(count, 4)
    chord_vector, slopes_conj = coordinates[:, 2], gathered[8 * count:].view(np.complex128)
    chord, u_conj, u_by_chord, dot = np.zeros(count), np.zeros(count, complex), np.zeros(count, complex), \
        np.zeros(count, complex)
    strain, stress = np.zeros((count, 4), complex), np.zeros((count, 4), complex)
    strain_flat, stress_flat = strain.view(float).reshape(-1), stress.view(float).reshape(-1)
    u_column, u_conj_column, dot_imag = u[:, None], u_conj[:, None], dot.imag
    with_moments = len(moment_terms) > 0
    dense = all(isinstance(m, np.ndarray) for m in (gather, local, crossed, matrix))
    product = np.dot if dense else _product
    absolute, divide, multiply, conjugate, add, subtract, vecdot = (
        np.absolute, np.divide, np.multiply, np.conjugate, np.add, np.subtract, np.vecdot)

    def evaluate():
        product(gather, x, gathered)
        add(gathered, gathered_base, out=gathered)
        absolute(chord_vector, out=chord)
        divide(chord_vector, chord, out=u)
        conjugate(u, out=u_conj)
        multiply(coordinates, u_conj_column, out=strain)
        subtract(strain, rigid, out=strain)
        product(local, strain_flat, stress_flat)
        multiply(stress, u_column, out=forces)
        # s = Im(stress^H strain) / L of the element module, times u.
        vecdot(stress, strain, out=dot)
        divide(u, chord, out=u_by_chord)
        multiply(dot_imag, u_by_chord, out=turning)
        if with_moments:
            divide(moment_values, slopes_conj, out=moment_terms)
        product(matrix, operand, out)
        subtract(out, constant, out=out)
        return out

    # The tangent: element.ElasticElements.tangent_blocks_relative with stiffness beta and
    # no damping, from the strains and stresses evaluate() left.
    half_difference = beta * elastic._half_difference
    shape = system.band.shape
    # the band of beta K_lin's p blocks, (A + B) / 2, with the parts that do not depend on the state
    fixed_flat = fixed.ravel() + np.bincount(
        system._turning_index, ((beta * elastic._half_sum).view(float).reshape(-1, 1) * system._fixed_weight).ravel(),
        shape[0] * shape[1])
    strain_rows, stress_rows, rigid_rows = strain.view(float), stress.view(float), rigid.view(float)
    cross, difference = np.zeros((count, 4), complex), np.zeros((count, 4), complex)
    cross_flat, difference_rows = cross.view(float).reshape(-1), difference.view(float)
    inv, inv_squared, projected, projected_rigid = (np.zeros(count) for _ in range(4))
    inv_column = inv[:, None]
    # per element [(F - D) / L as 8 floats, (E . eps + F . c_rigid) / L^2, L s / L^2] (tangent(), below)
    terms = np.zeros((count, 10))
    scaled_difference, sigma_real, sigma_imag = terms[:, :8], terms[:, 8], terms[:, 9]
    blocks, weighted = np.zeros((count, 64)), np.zeros((count, 32, 2))
    fixed_weight, weighted_flat = system._fixed_weight.reshape(count, 32, 2), weighted.reshape(-1)
    spread = _block_spread()
    # terms @ spread_terms = h_floats @ spread, with h = -beta / 2 terms[:8] + sigma (slot 0) - sigma (slot 2)
    spread_terms = np.vstack([-0.5 * beta * spread, -0.25 * beta * (spread[0] - spread[4]),
                              0.5 * beta * (spread[1] - spread[5])])
    moment_bands = system._moment_bands.reshape(-1, shape[0] * shape[1])

    def tangent():
        # In the terms of element.ElasticElements.tangent_blocks_relative, h = 0.5j y is
        # -beta / (2 L) (F - D) with D = B eps_c + 1j A eps_b (so that conj(cross) = -1j D), plus
        # sigma on slot 0 and -sigma on slot 2, sigma = beta / L^2 (0.5j L s - 0.25 (E . eps + F . c_rigid))
        # (real dot products of the plane vectors, E = F - D; eq. 14's s w drops out of kappa, as
        # Im c_0 = Im c_2 = 0).  The blocks of Y W^T + W Y^T are linear in h, so in the terms:
        # blocks = terms @ spread_terms.
        divide(1.0, chord, out=inv)
        multiply(inv, inv, out=inv_squared)
        product(crossed, strain_flat, cross_flat)
        subtract(stress, cross, out=difference)
        multiply(difference_rows, inv_column, out=scaled_difference)
        vecdot(difference_rows, strain_rows, out=projected)
        vecdot(stress_rows, rigid_rows, out=projected_rigid)
        add(projected, projected_rigid, out=projected)
        multiply(projected, inv_squared, out=sigma_real)
        multiply(dot_imag, inv_squared, out=sigma_imag)
        np.matmul(terms, spread_terms, out=blocks)
        np.multiply(blocks[:, :32, None], fixed_weight, out=weighted)
        band = np.bincount(system._turning_index, weighted_flat, shape[0] * shape[1])
        band += fixed_flat
        if with_moments:
            band += np.dot((beta * moment_values / slopes_conj ** 2).view(float), moment_bands)
        band = band.reshape(shape)
        q = blocks[:, 32:].view(np.complex128).reshape(count, 4, 4) + half_difference
        return band + system._assemble_turning(q * (u * u)[:, None, None]), (band, q)

    return evaluate, tangent


def _block_diagonal(blocks) -> np.ndarray:
    """The block-diagonal matrix of ``blocks`` (k, m, m)."""
    k, m, _ = blocks.shape
    out = np.zeros((k, m, k, m))
    out[np.arange(k), :, np.arange(k), :] = blocks
    return out.reshape(k * m, k * m)


def _crossed(local) -> np.ndarray:
    """The (k, 8, 8) element matrices ``B`` on the axial slots and ``A`` on the normal ones, from the
    local stiffness matrices (``A`` on the axial slots, ``B`` on the normal ones): ``D = B eps_c + 1j A eps_b``."""
    return local.reshape(-1, 4, 2, 4, 2)[:, :, ::-1, :, ::-1].reshape(-1, 8, 8).copy()


def _block_spread() -> np.ndarray:
    """The (8, 64) real matrix taking an element's h (4 complex, as floats) to the p and q blocks
    (4 x 4 complex each, as floats) of ``Y W^T + W Y^T``: ``p_km = -(h_k w_m + w_k conj(h_m))``,
    ``q_km = h_k w_m + w_k h_m`` with ``w = [-1, 0, 1, 0]`` (element module)."""
    w = np.array([-1.0, 0.0, 1.0, 0.0])
    out = np.zeros((8, 64))
    for j, h in enumerate(np.eye(8).view(np.complex128)):
        p = -(np.outer(h, w) + np.outer(w, h.conj()))
        q = np.outer(h, w) + np.outer(w, h)
        out[j] = np.concatenate([p.view(float).ravel(), q.view(float).ravel()])
    return out
