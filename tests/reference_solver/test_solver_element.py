"""The reference solver's ANCF element against the definitions of sections 2-3 of the paper
(NumPy, pytest and reference_solver alone: this folder runs without ancf_models).

Each check compares reference_solver.element with an independent evaluation
of the paper's definitions: Gauss quadrature of eqs. 7 and 12, finite
differences of the strain energy and of the forces, eq. 14 as printed (with
the misprints of the appendix corrected), the virtual work of eq. 22.
"""
import math

import numpy as np
import pytest

from reference_solver import element

EA, EI, RHO_A, L = 1.8e6, 12.15, 9.972, 0.04        # the pendulum's element
GAUSS = np.polynomial.legendre.leggauss(8)
XI, W = (GAUSS[0] + 1.0) / 2.0, GAUSS[1] / 2.0


def curvature_matrix(xi, length):
    """d^2 S / dx^2 (2, 8) from the second derivatives of the Hermite functions."""
    d2 = np.array([12 * xi - 6, (6 * xi - 4) * length, 6 - 12 * xi, (6 * xi - 2) * length]) / length**2
    return np.kron(d2, np.eye(2))


def energy_by_quadrature(e, ea=EA, ei=EI, length=L):
    """Eq. 12 by Gauss quadrature: u_l = u.i - x, u_t = u.j, U = 1/2 int EA u_l'^2 + EI u_t''^2."""
    d = e[4:6] - e[0:2]
    i = d / np.linalg.norm(d)
    j = np.array([-i[1], i[0]])
    total = 0.0
    for xi, w in zip(XI, W):
        r_x = element.slope_matrix(xi, length) @ e
        r_xx = curvature_matrix(xi, length) @ e
        total += w * length * (ea * (r_x @ i - 1.0) ** 2 + ei * (r_xx @ j) ** 2)
    return 0.5 * total


def eq14_as_printed(e, ea=EA, ei=EI, length=L):
    """Eq. 14 term by term with A11 .. B21 of eq. A3, the corrected A1, A2 (on e1, e5 and
    e2, e6 in the original ordering) and di/de, dj/de of eq. 15 (errata)."""
    a, b = element.axial_matrix(ea, length), element.bending_matrix(ei, length)
    x_rows, y_rows = [0, 2, 4, 6], [1, 3, 5, 7]

    def block(m, rows, cols):
        out = np.zeros((8, 8))
        out[np.ix_(rows, cols)] = m
        return out

    a11, a22, a12, a21 = (block(a, x_rows, x_rows), block(a, y_rows, y_rows),
                          block(a, x_rows, y_rows), block(a, y_rows, x_rows))
    b11, b22, b12, b21 = (block(b, x_rows, x_rows), block(b, y_rows, y_rows),
                          block(b, x_rows, y_rows), block(b, y_rows, x_rows))
    a1 = ea * np.array([-1.0, 0, 0, 0, 1, 0, 0, 0])
    a2 = ea * np.array([0.0, -1, 0, 0, 0, 1, 0, 0])
    dx, dy = e[4] - e[0], e[5] - e[1]
    norm = math.hypot(dx, dy)
    ix, iy = dx / norm, dy / norm
    jx, jy = -iy, ix
    dd = 1.0 / norm**3
    dix = dd * np.array([-dy**2, dx * dy, 0, 0, dy**2, -dx * dy, 0, 0])
    diy = dd * np.array([dx * dy, -dx**2, 0, 0, -dx * dy, dx**2, 0, 0])
    djx, djy = -diy, dix
    return (a11 @ e * ix**2 + a22 @ e * iy**2 + (a12 + a21) @ e * ix * iy - a1 * ix - a2 * iy
            + b11 @ e * jx**2 + b22 @ e * jy**2 + (b12 + b21) @ e * jx * jy
            + (e @ a11 @ e * ix + 0.5 * e @ (a12 + a21) @ e * iy - a1 @ e) * dix
            + (e @ a22 @ e * iy + 0.5 * e @ (a12 + a21) @ e * ix - a2 @ e) * diy
            + (e @ b11 @ e * jx + 0.5 * e @ (b12 + b21) @ e * jy) * djx
            + (e @ b22 @ e * jy + 0.5 * e @ (b12 + b21) @ e * jx) * djy)


def rigid(angle, origin=(0.0, 0.0), length=L):
    c, s = math.cos(angle), math.sin(angle)
    x0, y0 = origin
    return np.array([x0, y0, c, s, x0 + length * c, y0 + length * s, c, s])


def deformed_states(count=6, seed=1, size=0.05):
    """Random large rotations with random deformations (positions by l, slopes by 1)."""
    rng = np.random.default_rng(seed)
    scale = np.array([L, L, 1, 1, L, L, 1, 1])
    return np.array([rigid(rng.uniform(-np.pi, np.pi), rng.uniform(-1, 1, 2)) + size * rng.normal(size=8) * scale
                     for _ in range(count)])


def central_difference(function, x, h):
    columns = []
    for k in range(len(x)):
        step = np.zeros_like(x)
        step[k] = h
        columns.append((function(x + step) - function(x - step)) / (2 * h))
    return np.array(columns).T


# ------------------------------------------------------------------ mass
@pytest.mark.parametrize("mass_per_length, length", [(RHO_A, L), (0.2176, 0.152 / 3), (3.0, 1.7)])
def test_mass_matrix_is_the_quadrature_of_rho_S_T_S(mass_per_length, length):
    quadrature = sum(w * length * mass_per_length * element.shape_matrix(xi, length).T
                     @ element.shape_matrix(xi, length) for xi, w in zip(XI, W))
    matrix = element.mass_matrix(mass_per_length, length)
    assert np.allclose(matrix, quadrature, rtol=1e-13, atol=1e-15 * mass_per_length * length)
    assert matrix[0, 0] == pytest.approx(13 / 35 * mass_per_length * length)          # eq. 8 entries
    assert matrix[2, 6] == pytest.approx(-length**2 / 140 * mass_per_length * length)


# ------------------------------------------------------------------ strain energy, eq. 14
def test_strain_energy_is_eq12_by_quadrature_and_the_closed_form():
    states = deformed_states()
    elements = element.ElasticElements(EA, EI, L, count=len(states))
    assert np.allclose(elements.energy(states), [energy_by_quadrature(e) for e in states], rtol=1e-12)
    a, b = element.axial_matrix(EA, L), element.bending_matrix(EI, L)
    for e, u in zip(states, elements.energy(states)):   # errata 6
        d = e[4:6] - e[0:2]
        i = d / np.linalg.norm(d)
        ex, ey = e[0::2], e[1::2]
        c, bb = i[0] * ex + i[1] * ey, -i[1] * ex + i[0] * ey
        closed = 0.5 * c @ a @ c - EA * np.linalg.norm(d) + EA * L / 2 + 0.5 * bb @ b @ bb
        assert u == pytest.approx(closed, rel=1e-9)


def test_elastic_forces_are_the_gradient_of_the_quadrature_energy():
    states = deformed_states(seed=2)
    forces = element.ElasticElements(EA, EI, L, count=len(states)).forces(states)
    for e, q in zip(states, forces):
        gradient = central_difference(lambda x: np.array([energy_by_quadrature(x)]), e, 1e-7)[0]
        assert np.abs(gradient - q).max() <= 1e-6 * np.abs(q).max()


def test_elastic_forces_equal_eq14_as_printed_with_the_corrections():
    states = deformed_states(seed=3)
    forces = element.ElasticElements(EA, EI, L, count=len(states)).forces(states)
    for e, q in zip(states, forces):
        assert np.allclose(q, eq14_as_printed(e), rtol=0, atol=1e-9 * np.abs(q).max())


def test_elastic_forces_vanish_for_rigid_motions():
    rng = np.random.default_rng(4)
    states = np.array([rigid(rng.uniform(-np.pi, np.pi), rng.uniform(-10, 10, 2)) for _ in range(20)])
    forces = element.ElasticElements(EA, EI, L, count=len(states)).forces(states)
    assert np.abs(forces).max() < 1e-10 * EA


def test_tangent_stiffness_is_the_jacobian_of_eq14():
    states = deformed_states(seed=5)
    elements = element.ElasticElements(EA, EI, L, count=len(states))
    _, stiffness = elements.forces_and_tangent(states)
    for k, e in enumerate(states):
        numeric = central_difference(lambda x: element.ElasticElements(EA, EI, L, count=1).forces(x[None])[0],
                                     e, 1e-7)
        assert np.abs(numeric - stiffness[k]).max() <= 1e-6 * np.abs(stiffness[k]).max()
        assert np.allclose(stiffness[k], stiffness[k].T, rtol=0, atol=1e-12 * np.abs(stiffness[k]).max())


def test_undeformed_tangent_is_the_linear_beam_stiffness():
    elements = element.ElasticElements(EA, EI, L, count=1)
    _, k = elements.forces_and_tangent(rigid(0.0)[None])
    a, b = element.axial_matrix(EA, L), element.bending_matrix(EI, L)
    assert np.allclose(k[0][0::2, 0::2], a, atol=1e-9 * EA)
    assert np.allclose(k[0][1::2, 1::2], b, atol=1e-9 * EA)
    assert np.allclose(k[0][0::2, 1::2], 0.0, atol=1e-9 * EA)


def test_strain_rate_damping_matrix_and_rigid_motions():
    eta = 1e-3
    states = deformed_states(count=3, seed=6)
    rng = np.random.default_rng(7)
    rates = rng.normal(size=states.shape)
    damped = element.ElasticElements(EA, EI, L, damping=eta, count=len(states))
    _, c = damped.forces_and_tangent(states, rates, stiffness=0.0, damping=1.0)
    for k in range(len(states)):
        numeric = central_difference(
            lambda v: element.ElasticElements(EA, EI, L, damping=eta, count=1).forces(states[k][None], v[None])[0],
            rates[k], 1e-3)
        assert np.abs(numeric - c[k]).max() <= 1e-8 * np.abs(c[k]).max()
    # a rigid velocity field (translation + rotation) has no strain rate
    e = rigid(0.9, (0.2, 0.1))
    omega, v0 = 3.0, np.array([0.4, -1.2])
    r = e.reshape(4, 2)
    rate = np.concatenate([v0 + omega * np.array([-r[0, 1], r[0, 0]]), omega * np.array([-r[1, 1], r[1, 0]]),
                           v0 + omega * np.array([-r[2, 1], r[2, 0]]), omega * np.array([-r[3, 1], r[3, 0]])])
    single = element.ElasticElements(EA, EI, L, damping=eta, count=1)
    assert np.abs(single.forces(e[None], rate[None])).max() < 1e-10 * EA


def test_complex_block_form_turns_with_the_element():
    rng = np.random.default_rng(8)
    k = rng.normal(size=(3, 8, 8))
    u = np.exp(1j * rng.uniform(-3, 3, 3))
    rotation = np.zeros((3, 8, 8))
    for block in range(4):
        rotation[:, 2 * block:2 * block + 2, 2 * block:2 * block + 2] = np.stack(
            [np.stack([u.real, -u.imag], -1), np.stack([u.imag, u.real], -1)], -2)
    p, q = element.matrix_blocks(k)
    assert np.allclose(element.block_matrices(p, q), k, atol=1e-15)
    turned = element.block_matrices(p, q * (u * u)[:, None, None])
    assert np.allclose(turned, rotation @ k @ rotation.transpose(0, 2, 1), atol=1e-14)


# ------------------------------------------------------------------ applied forces
def test_gravity_forces_are_eq19_in_any_direction():
    assert np.allclose(element.gravity_forces(RHO_A, L, (0.0, -9.81)),
                       RHO_A * L * 9.81 * np.array([0, -0.5, 0, -L / 12, 0, -0.5, 0, L / 12]))
    g = np.array([1.3, -4.0])
    quadrature = sum(w * L * RHO_A * element.shape_matrix(xi, L).T @ g for xi, w in zip(XI, W))
    assert np.allclose(element.gravity_forces(RHO_A, L, g), quadrature, rtol=1e-13)


@pytest.mark.parametrize("xi", [0.0, 0.3, 1.0])
def test_point_force_is_the_virtual_work_of_eq17(xi):
    force = np.array([2.0, -5.0])
    rng = np.random.default_rng(9)
    de = rng.normal(size=8)
    q = element.point_force(xi, L, force)
    delta_r = element.shape_matrix(xi, L) @ de
    assert q @ de == pytest.approx(force @ delta_r, rel=1e-13)


@pytest.mark.parametrize("xi", [0.0, 0.45, 1.0])
def test_moment_is_the_virtual_work_M_dalpha_of_eq22(xi):
    moment = 0.7
    rng = np.random.default_rng(10)
    sx = element.slope_matrix(xi, L)
    for e in deformed_states(count=4, seed=11, size=0.1):
        q, k = element.moment_forces(e, sx, moment)

        def angle(x):
            slope = sx @ x
            return math.atan2(slope[1], slope[0])

        de = rng.normal(size=8)
        h = 1e-6
        work = moment * (angle(e + h * de) - angle(e - h * de)) / (2 * h)
        assert q @ de == pytest.approx(work, rel=1e-7)
        numeric = central_difference(lambda x: element.moment_forces(x, sx, moment)[0], e, 1e-7)
        assert np.allclose(-numeric, k, atol=1e-7 * np.abs(k).max())
    if xi == 0.0:   # eq. 23 at node O
        e = deformed_states(count=1, seed=12)[0]
        d = e[2] ** 2 + e[3] ** 2
        expected = np.array([0, 0, -moment * e[3] / d, moment * e[2] / d, 0, 0, 0, 0])
        assert np.allclose(element.moment_forces(e, sx, moment)[0], expected, rtol=1e-13)


def test_spring_damper_force_on_b_and_its_matrices():
    k, c = 40.0, 0.5
    r_a, r_b, v_a, v_b = np.array([1.0, 2.0]), np.array([0.2, 0.5]), np.array([0.3, 0.0]), np.array([0.0, -1.0])
    offset = np.array([0.9, 1.4])
    q_a, q_b = element.spring_damper_forces(r_a, r_b, v_a, v_b, k, c, offset)
    assert np.allclose(q_b, k * (r_a - r_b - offset) + c * (v_a - v_b))
    assert np.allclose(q_a, -q_b)
    stiffness, damping = element.spring_damper_matrices(k, c)
    reference = np.concatenate([r_b + offset, r_b])     # a stress-free reference with r_a - r_b = d0
    displacement = np.concatenate([r_a, r_b]) - reference
    assert np.allclose(-stiffness @ displacement - damping @ np.concatenate([v_a, v_b]), np.concatenate([q_a, q_b]))
