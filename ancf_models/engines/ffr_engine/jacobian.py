"""The analytic Jacobian of the floating-frame residual (:meth:`.system.FFRSystem.residual`).

Newton's iteration matrix for the unknowns ``[x, lambda]`` of a step, with
``z = z_base + beta' x`` and ``v = v_base + gamma' x``:

    [[dr/dx + beta' dr/dz + gamma' dr/dv,  dr/dlambda],
     [G,                                    0        ]].

:func:`mass_and_joints` gives the part that turns with the bodies and is
cheap: ``dr/dx`` (the mass matrix of eq. 33 with the shortened first moment),
``dr/dlambda = G^T`` and the joints' Jacobian ``G`` (of the points' shortened
positions); :func:`geometric` the geometric stiffness of :mod:`.stiffening`;
:func:`stiffness_and_damping` the rest of ``dr/dz`` (modal stiffness, the
quadratic velocity and gravity terms' dependence on the frame angles and
modes, the joints' and loads' forces turning with the bodies, the loads' own
stiffness, the centrifugal magnitude's rates) and ``dr/dv`` (gyroscopic and
damping terms).  A static solve uses ``dr/dz`` alone (``inertia=False``,
``beta' = 1``, ``gamma' = 0``).  Every term is exact:
``tests/test_ffr_engine.py`` checks the matrix against finite differences of
the residual.

Both read the quantities the residual leaves in ``system.last``, so each is
called right after :meth:`~.system.FFRSystem.residual` at the same state.
"""
from __future__ import annotations

import numpy as np


def iteration_matrix(system, state, lam, values, factor: float, beta: float, gamma: float,
                     inertia: bool = True) -> np.ndarray:
    """The (n + rows) iteration matrix of the module documentation at ``state = [z; v; x]``."""
    system.residual(state, lam, values, factor)
    dz, dv = stiffness_and_damping(system, state, values)
    return assemble(system, beta * dz + gamma * dv, beta, inertia)


def assemble(system, stiffness: np.ndarray, beta: float, inertia: bool = True) -> np.ndarray:
    """The iteration matrix from :func:`mass_and_joints` and :func:`geometric` at the last
    residual's state and a given ``beta' dr/dz + gamma' dr/dv`` without the geometric
    stiffness (``stiffness``, (n, n); ``beta`` = beta')."""
    n, m0 = system.n, 3 * system.nb
    mass, dl, g_jac = mass_and_joints(system)
    out = np.zeros((n + len(g_jac), n + len(g_jac)))
    out[:n, :n] = stiffness
    if system.stiffening.active:
        out[m0:n, m0:n] += beta * geometric(system)
    if inertia:
        out[:n, :n] += mass
    out[:n, n:] = dl
    out[n:, :n] = g_jac
    return out


def _shortening(system, y, row: int = 0):
    """``(D_c z, D_w z)`` (nf each, block diagonal over the bodies) at the last residual, z the
    state's row ``row`` (0: q, 1: q', 2: q''); zeros without stiffening."""
    return y[row, system.cols.centrifugal], y[row, system.cols.axial]


def mass_and_joints(system) -> tuple:
    """``(dr/dx, dr/dlambda, G)`` at the state of the last residual."""
    pts, layout = system.points, system.layout
    turns, ws, inertias, _, _, y, _, _, turned, at, short = system.last
    turn, w = np.array(turns), np.array(ws)
    _, axial = _shortening(system, y)
    mass = layout.mass.copy()
    rotated = 1j * turn * w
    mass[layout.r_x, layout.theta] = mass[layout.theta, layout.r_x] = rotated.real
    mass[layout.r_y, layout.theta] = mass[layout.theta, layout.r_y] = rotated.imag
    # d w / dq = S_bar - D_w q, turned with the frame
    modal = turn[system.owner] * (layout.own_moment - axial)
    mass[layout.mode_x, layout.modes] = mass[layout.modes, layout.mode_x] = modal.real
    mass[layout.mode_y, layout.modes] = mass[layout.modes, layout.mode_y] = modal.imag
    mass[layout.theta, layout.theta] = inertias
    m_tf = system.turn_modes + y[0, system.cols.coupling]
    mass[layout.mode_theta, layout.modes] = mass[layout.modes, layout.mode_theta] = m_tf
    g_jac = pts.gradient(pts.jacobian_at(turned, at, short))
    return mass, g_jac.T.copy(), g_jac


def geometric(system) -> np.ndarray:
    """The geometric stiffness ``K_G`` (nf, nf) at the last residual's loads (:mod:`.stiffening`):
    ``omega_bar^2 D_c - Re(a_loc) D_w`` of every body and ``-Re(f) K_s`` of every shortening point."""
    turns, _, _, locals_, means, _, _, force, turned, _, short = system.last
    out = np.tensordot([m * m for m in means] + [-a.real for a in locals_], system.stiffening.units, axes=1)
    if short is not None:
        pts = system.points
        entries = pts.short_entries
        out -= np.tensordot((turned[entries].conjugate() * force[entries]).real, pts.short_units, axes=1)
    return out


def stiffness_and_damping(system, state, values) -> tuple:
    """``(dr/dz, dr/dv)`` at the state of the last residual (``values`` the load laws' values),
    without :func:`geometric`."""
    nb, n = system.nb, system.n
    pts = system.points
    turns, ws, inertias, locals_, means, y, e, force, turned, at, short = system.last
    turn, w, local = np.array(turns), np.array(ws), np.array(locals_)
    centrifugal, axial = _shortening(system, y)
    rates_a, accelerations_a = _shortening(system, y, 1)[1], _shortening(system, y, 2)[1]
    omega, alpha = state[1, 2 * nb:3 * nb], state[2, 2 * nb:3 * nb]
    q, qd, qdd = state[0, 3 * nb:], state[1, 3 * nb:], state[2, 3 * nb:]
    sb = system.first_moment_modes
    sums = system.sums
    wd = sb @ qd - sums @ (axial * qd)
    wdd = sb @ qdd - sums @ (axial * qdd) - sums @ (rates_a * qd)
    m_tf = system.turn_modes + y[0, system.cols.coupling]
    local_force = turned.conjugate() * force
    jac = pts.jacobian_at(turned, at, short)     # de/dz of the points, complex (2P, n)
    d_force_z, d_force_v = _load_stiffness(system, jac, e, turned, at, short, state[1], values)

    dz, dv = np.zeros((n, n)), np.zeros((n, n))
    # the points' forces turning with the bodies, and the loads' stiffness
    dz += (jac.conj().T @ d_force_z).real
    dv += (jac.conj().T @ d_force_v).real
    twist = (pts.effective_modes(short).conj().T @ local_force).imag           # per mode
    modal = np.arange(3 * nb, n)
    theta_of = 2 * nb + system.owner
    dz[2 * nb + np.arange(nb), 2 * nb + np.arange(nb)] -= (pts.sum_all @ (at.conjugate() * local_force)).real
    dz[theta_of, modal] += twist
    dz[modal, theta_of] += twist
    # the bodies' own terms, every body at once (a mode's body is its owner)
    lay, owner = system.layout, system.owner
    moment = lay.own_moment - axial                                          # d w / dq, per mode
    spin = 1j * alpha - omega ** 2
    rate = spin * w + wdd + 2j * omega * wd
    by_mode = turn[owner] * (spin[owner] * moment - accelerations_a - 2j * omega[owner] * rates_a)
    dz[lay.r_x, lay.theta] += (1j * turn * rate).real
    dz[lay.r_y, lay.theta] += (1j * turn * rate).imag
    dz[lay.mode_x, lay.modes] += by_mode.real
    dz[lay.mode_y, lay.modes] += by_mode.imag
    turned_rate = turn * (-2.0 * omega * w + 2j * wd)
    dv[lay.r_x, lay.theta] += turned_rate.real
    dv[lay.r_y, lay.theta] += turned_rate.imag
    by_mode = turn[owner] * (-2.0 * rates_a + 2j * omega[owner] * moment)
    dv[lay.mode_x, lay.modes] += by_mode.real
    dv[lay.mode_y, lay.modes] += by_mode.imag
    spin_rows = system.inertia_modes + q                                       # (1/2) d m_thetatheta / dq
    dz[lay.theta, lay.theta] -= (w.conjugate() * local).real
    dz[lay.mode_theta, lay.modes] += ((moment.conjugate() * local[owner]).imag + 2.0 * spin_rows * alpha[owner]
                                      + system.coupling.T @ qdd + 2.0 * omega[owner] * qd)
    dv[lay.theta, lay.theta] += 2.0 * system.sums @ (spin_rows * qd)
    dv[lay.mode_theta, lay.modes] += 2.0 * omega[owner] * spin_rows
    dz[lay.modes, lay.mode_theta] += (lay.own_moment.conjugate() * local[owner]).imag - axial * local[owner].imag
    block = np.ix_(lay.modes, lay.modes)
    dz[block] += system.coupling * alpha[owner][:, None] + np.diag(system.stiffness - omega[owner] ** 2)
    dv[lay.modes, lay.mode_theta] += -2.0 * omega[owner] * spin_rows + 2.0 * system.coupling @ qd
    dv[block] += 2.0 * omega[owner][:, None] * system.coupling + np.diag(system.damping)
    if system.stiffening.active:
        # the centrifugal magnitude omega_bar^2, omega_bar = omega + m_thetaf . q' / m_thetatheta
        m_tt, mean = np.array(inertias), np.array(means)
        numerator = (mean - omega) * m_tt
        same = owner[:, None] == owner[None, :]
        weight = 2.0 * mean[owner] * centrifugal                                  # 2 omega_bar D_c q
        dv[lay.modes, lay.mode_theta] += weight
        dv[block] += same * np.outer(weight, m_tf / m_tt[owner])
        d_q = (system.coupling.T @ qd / m_tt[owner]
               - (numerator / m_tt ** 2)[owner] * 2.0 * (system.inertia_modes + q))
        dz[block] += same * np.outer(weight, d_q)
    return dz, dv


def _load_stiffness(system, jac, e, turned, at, short, v, values) -> tuple:
    """``(d force / dz, d force / dv)`` (complex, (2P, n)) of the points' forces in the residual's
    sign (minus the loads): moments (``i M / conj(t)``) and spring-dampers."""
    pts = system.points
    dz = np.zeros_like(jac)
    dv = np.zeros_like(jac)
    if len(pts.moment_entries):
        s = pts.moment_entries
        moment = values[pts.force_count:]
        dz[s] += (1j * moment / e[s].conj() ** 2)[:, None] * jac[s].conj()
    if len(pts.spring_a):
        a, b = pts.spring_a, pts.spring_b
        on_b = pts.spring_stiffness[:, None] * (jac[a] - jac[b])
        if np.any(pts.spring_damping):
            on_b = on_b + pts.spring_damping[:, None] * (_rate_jacobian(system, turned, at, short, v, a)
                                                         - _rate_jacobian(system, turned, at, short, v, b))
            dv -= pts.spring_scatter @ (pts.spring_damping[:, None] * (jac[a] - jac[b]))
        dz -= pts.spring_scatter @ on_b
    return dz, dv


def _rate_jacobian(system, turned, at, short, v, entries) -> np.ndarray:
    """``d e' / dz`` (complex) of the points' velocities at ``entries``."""
    nb, pts = system.nb, system.points
    omega = v[2 * nb:3 * nb][pts.owner2[entries]]
    modes = pts.effective_modes(short)
    out = np.zeros((len(entries), system.n), dtype=complex)
    moving = 1j * omega * at[entries] + modes[entries] @ v[3 * nb:]
    out[np.arange(len(entries)), 2 * nb + pts.owner2[entries]] = 1j * turned[entries] * moving
    out[:, 3 * nb:] = (1j * omega * turned[entries])[:, None] * modes[entries]
    if short is not None:   # the shortening's rate, -(K_s q') . dq
        rows = np.flatnonzero(np.isin(entries, pts.short_entries))
        for row in rows:
            k = int(np.flatnonzero(pts.short_entries == entries[row])[0])
            out[row, 3 * nb:] -= turned[entries[row]] * (pts.short_units[k] @ v[3 * nb:])
    return out
