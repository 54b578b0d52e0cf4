"""The analytic Jacobian of the floating-frame residual (:meth:`.system.FFRSystem.residual`).

Newton's iteration matrix for the unknowns ``[x, lambda]`` of a step, with
``z = z_base + beta' x`` and ``v = v_base + gamma' x``:

    [[dr/dx + beta' dr/dz + gamma' dr/dv,  dr/dlambda],
     [G,                                    0        ]].

:func:`mass_entries` and :func:`assemble` give the part that turns with the
bodies and is cheap: ``dr/dx`` (the mass matrix of eq. 33 with the shortened
first moment), ``dr/dlambda = G^T`` and the joints' Jacobian ``G`` (of the
points' shortened positions; its constant columns in :func:`kept_part`, which also
holds what :func:`assemble` keeps between refreshes); :func:`geometric` the geometric stiffness of
:mod:`.stiffening`; :func:`stiffness_and_damping` the rest of ``dr/dz`` (modal stiffness, the
quadratic velocity and gravity terms' dependence on the frame angles and
modes, the joints' and loads' forces turning with the bodies, the loads' own
stiffness, the centrifugal magnitude's rates) and ``dr/dv`` (gyroscopic and
damping terms).  A static solve uses ``dr/dz`` alone (``inertia=False``,
``beta' = 1``, ``gamma' = 0``).  Every term is exact:
``tests/test_ffr_engine.py`` checks the matrix against finite differences of
the residual.

All read the quantities the residual leaves in ``system.last``, so each is
called right after :meth:`~.system.FFRSystem.residual` at the same state.
"""
from __future__ import annotations

import numpy as np


def iteration_matrix(system, state, lam, values, factor: float, beta: float, gamma: float,
                     inertia: bool = True) -> np.ndarray:
    """The (n + rows) iteration matrix of the module documentation at ``state = [z; v; x]``."""
    system.residual(state, lam, values, factor)
    dz, dv = stiffness_and_damping(system, state, values)
    return assemble(system, kept_part(system, beta * dz + gamma * dv, inertia), beta, inertia)


def kept_part(system, stiffness: np.ndarray, inertia: bool = True) -> np.ndarray:
    """The part of the iteration matrix that stays while ``stiffness`` (``beta' dr/dz + gamma'
    dr/dv`` without the geometric stiffness, (n, n)) is kept: that, the mass matrix's constant
    entries (``layout.mass``, with ``inertia``) and the joints' Jacobian's constant columns (the
    frame origins', and the frames' rows ``D``) below it; the rest of the square is zero."""
    n, layout = system.n, system.layout
    out = np.zeros((layout.size, layout.size))
    out[:n, :n] = stiffness + layout.mass if inertia else stiffness
    out[n:, :n] = system.points.fixed_gradient()
    return out


def assemble(system, kept: np.ndarray, beta: float, inertia: bool = True) -> np.ndarray:
    """The iteration matrix at the last residual's state from its :func:`kept_part` ``kept``
    (``beta`` = beta'): the mass matrix's moving entries (:func:`mass_entries`, in one scatter),
    :func:`geometric` and the joints' Jacobian's moving columns, of the frames' angles and of the
    modes, and its transpose."""
    n, m0, layout, pts, last = system.n, 3 * system.nb, system.layout, system.points, system.last
    out = kept.copy()
    if inertia:
        out.reshape(-1)[layout.mass_at] += mass_entries(system)
    if system.stiffening.active:
        out[m0:n, m0:n] += beta * geometric(system)
    # G = Re(conj(C) de/dz): de/dtheta = i A local per entry's frame (Re(i u) = -Im u), de/dq = A
    # (effective modes), Re(conj(C) A) of those as the real product of C conj(A)'s re, -im with their re, im
    weighted = pts.constraints_conj * last.turned
    out[n:, 2 * system.nb:m0] -= np.dot((weighted * last.at).imag, pts.entry_owners)
    out[n:, m0:n] = np.dot(weighted.conjugate().view(np.float64), system.equations.modes_pairs)
    out[:n, n:] = out[n:, :n].T
    return out


def _shortening(system, y, row: int = 0):
    """``(D_c z, D_w z)`` (nf each, block diagonal over the bodies) at the last residual, z the
    state's row ``row`` (0: q, 1: q', 2: q''); zeros without stiffening."""
    return y[row, system.cols.centrifugal], y[row, system.cols.axial]


def mass_entries(system) -> np.ndarray:
    """The entries of ``dr/dx`` (the mass matrix of eq. 33 with the shortened first moment) that
    move with the state, at the last residual, in the order of ``layout.mass_at``: ``i w`` turned
    with the frame (kg m, the frame angle against the origin), ``d w / dq = S_bar - D_w q`` turned
    with the frame (the modes against the origin), ``m_thetatheta`` (kg m^2) and
    ``m_thetaf = a0 + S~ q``."""
    last, layout, cols = system.last, system.layout, system.cols
    turns = np.array(last.turns)
    turned = np.concatenate([[turn * 1j * w for turn, w in zip(last.turns, last.ws)],
                             turns[system.owner] * (layout.own_moment - last.y[0, cols.axial])])
    m_tf = system.turn_modes + last.y[0, cols.coupling]
    return np.concatenate([turned.view(np.float64), last.inertias, m_tf])[layout.mass_pick]


def geometric(system) -> np.ndarray:
    """The geometric stiffness ``K_G`` (nf, nf) at the last residual's loads (:mod:`.stiffening`):
    ``omega_bar^2 D_c - Re(a_loc) D_w`` of every body and ``-Re(f) K_s`` of every shortening point,
    one product with the stacked unit matrices."""
    last, nf, pts = system.last, system.nf, system.points
    coefficients = last.coefficients[system.layout.loads]
    if pts.shortens:   # the axial forces on the shortening points, in their frames (N)
        coefficients = np.concatenate([coefficients, last.local_force[pts.short_entries].real])
    return (coefficients @ system.stiffening.flat).reshape(nf, nf)


def stiffness_and_damping(system, state, values) -> tuple:
    """``(dr/dz, dr/dv)`` at the state of the last residual (``values`` the load laws' values),
    without :func:`geometric`.  The entries outside the modal block are summed into place by one
    ``bincount`` (``layout.scatter``, :meth:`~.residual.Residual._stiffness_scatter`)."""
    nb, n, m0 = system.nb, system.n, 3 * system.nb
    pts, last, lay, owner = system.points, system.last, system.layout, system.owner
    y = last.y
    turn, w, local, wd, wdd = np.array([last.turns, last.ws, last.locals, last.rates, last.accelerations])
    centrifugal, axial = _shortening(system, y)
    rates_a, accelerations_a = _shortening(system, y, 1)[1], _shortening(system, y, 2)[1]
    omega, alpha = state[1, 2 * nb:m0], state[2, 2 * nb:m0]
    q, qd, qdd = state[0, m0:], state[1, m0:], state[2, m0:]
    omega_m, alpha_m, local_m, turn_m = omega[owner], alpha[owner], local[owner], turn[owner]   # per mode
    # the bodies' own terms, every body at once (a mode's body is its owner)
    moment = lay.own_moment - axial                                          # d w / dq, per mode
    spin = 1j * alpha - omega ** 2
    spin_rows = system.inertia_modes + q                                       # (1/2) d m_thetatheta / dq
    theta_theta = -(w.conjugate() * local).real
    theta_modes = ((moment.conjugate() * local_m).imag + 2.0 * spin_rows * alpha_m + system.coupling.T @ qdd
                   + 2.0 * omega_m * qd)
    modes_theta = (lay.own_moment.conjugate() * local_m).imag - axial * local_m.imag
    rate_modes_theta = -2.0 * omega_m * spin_rows + 2.0 * system.coupling @ qd
    if pts.turning:   # the points' forces turning with the bodies
        twist = (pts.effective_modes(last.short).conj().T @ last.local_force).imag           # per mode
        theta_theta -= np.real(last.moments)
        theta_modes += twist
        modes_theta += twist
    if system.stiffening.active:
        # the centrifugal magnitude omega_bar^2, omega_bar = omega + m_thetaf . q' / m_thetatheta
        m_tt, mean = np.array([last.inertias, last.means])
        weight = 2.0 * mean[owner] * centrifugal                                  # 2 omega_bar D_c q
        rate_modes_theta += weight
    entries = [(1j * turn * (spin * w + wdd + 2j * omega * wd)).view(np.float64),
               (turn_m * (spin[owner] * moment - accelerations_a - 2j * omega_m * rates_a)).view(np.float64),
               theta_theta, theta_modes, modes_theta, -omega_m ** 2,
               (turn * (-2.0 * omega * w + 2j * wd)).view(np.float64),
               (turn_m * (-2.0 * rates_a + 2j * omega_m * moment)).view(np.float64),
               2.0 * system.sums @ (spin_rows * qd), 2.0 * omega_m * spin_rows, rate_modes_theta]
    dz, dv = np.bincount(lay.scatter, np.concatenate(entries), 2 * n * n).reshape(2, n, n)
    _load_stiffness(system, dz, dv, state[1], values)
    dz[m0:, m0:] += system.coupling * alpha_m[:, None] + lay.stiffness_block
    dv[m0:, m0:] += 2.0 * omega_m[:, None] * system.coupling + lay.damping_block
    if system.stiffening.active:
        m_tf = system.turn_modes + y[0, system.cols.coupling]
        dv[m0:, m0:] += lay.same * np.outer(weight, m_tf / m_tt[owner])
        d_q = (system.coupling.T @ qd / m_tt[owner]
               - (((mean - omega) * m_tt) / m_tt ** 2)[owner] * 2.0 * (system.inertia_modes + q))
        dz[m0:, m0:] += lay.same * np.outer(weight, d_q)
    return dz, dv


def _load_stiffness(system, dz, dv, v, values) -> None:
    """Add to ``dz`` and ``dv`` ((n, n)) ``Re(B_p^H d force)`` of the points' forces in the
    residual's sign (minus the loads) at the last residual: of the moments (``i M / conj(t)``) and
    spring-dampers (``v`` the velocities)."""
    pts, last = system.points, system.last
    if not (len(pts.moment_entries) or len(pts.spring_a)):
        return
    e, turned, at, short = last.e, last.turned, last.at, last.short
    jac = pts.jacobian_at(turned, at, short)     # de/dz of the points, complex (2P, n)
    d_force = np.zeros_like(jac)
    if len(pts.moment_entries):
        s = pts.moment_entries
        moment = values[pts.force_count:]
        d_force[s] += (1j * moment / e[s].conj() ** 2)[:, None] * jac[s].conj()
    if len(pts.spring_a):
        a, b = pts.spring_a, pts.spring_b
        on_b = pts.spring_stiffness[:, None] * (jac[a] - jac[b])
        if np.any(pts.spring_damping):
            on_b = on_b + pts.spring_damping[:, None] * (_rate_jacobian(system, turned, at, short, v, a)
                                                         - _rate_jacobian(system, turned, at, short, v, b))
            dv -= (jac.conj().T @ (pts.spring_scatter @ (pts.spring_damping[:, None] * (jac[a] - jac[b])))).real
        d_force -= pts.spring_scatter @ on_b
    dz += (jac.conj().T @ d_force).real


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
