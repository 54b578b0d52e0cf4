"""The residual of the floating-frame equations, evaluated with a few dense products per call.

The equations of motion of :mod:`.system` at a state ``[z; v; x]`` (positions,
velocities, accelerations): each body's translation (complex), rotation and
modal rows, and the joints' violation.  Every modal quantity of every body
comes from one product of the state's modal rows with a constant matrix
(``L^T``, :meth:`Residual._layout`); the per-body scalars (first moment ``w``
and its rates, ``m_thetatheta``, the mean rotation rate, the frame's
acceleration) are then a few Python numbers per body; the modal rows are one
product of the per-body coefficients with a feature matrix.  The arrays live in
buffers made once, so that a call allocates little; no Python loop runs over
modes, nodes or elements.
"""
from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np


def block_rows(system, per_body, dtype=float) -> np.ndarray:
    """(bodies, all modes): body b's row ``per_body(body)`` in its own modes' columns."""
    out = np.zeros((system.nb, system.nf), dtype=dtype)
    for b, (body, start) in enumerate(zip(system.bodies, system.mode_offsets)):
        out[b, start:start + body.modes] = per_body(body)
    return out


class Residual:
    """The residual of an :class:`~.system.FFRSystem` and its buffers.

    ``state`` (3, n): the state the integrator writes and :meth:`evaluate` reads; ``out``
    (n + rows): where :meth:`evaluate` writes.  ``last``: the quantities the Jacobian needs
    (:mod:`.jacobian`), of the last evaluation: per body the frame's turn ``exp(i theta)``
    (array), the first moments ``ws`` (kg m), ``inertias`` ``m_thetatheta`` (kg m^2), the
    frame origins' accelerations less gravity in the frame ``locals`` (m/s^2) and the mean
    rotation rates ``means`` (rad/s); ``y`` (the modal products, :meth:`_layout`); the points'
    ``e``, ``force`` (N), ``turned`` and body-frame ``at``, their shortening rows ``short``
    (None without); ``coefficients`` of the modal rows' features (``cols.loads``: those of
    ``D_c`` and ``D_w``) and ``pulls``, the axial forces on the shortening points in their
    frames (N).
    """

    def __init__(self, system):
        self.system = system
        nb, nf, n = system.nb, system.nf, system.n
        self.state = np.zeros((3, n))
        self.out = np.zeros(n + system.points.rows)
        self._layout()
        m0 = 3 * nb
        self._modes, self._head = self.state[:, m0:], self.state[:, 2 * nb:m0]
        self._origin = self.state[0, :2 * nb].view(np.complex128)
        self._q, self._qd, self._qdd = self.state[0, m0:], self.state[1, m0:], self.state[2, m0:]
        self._y = np.zeros((3, self._lt.shape[1]))
        y = self._y
        self._y_scalars, self._y_blocks = y[:, self.cols.scalars], y[:, :4 * nf]
        self._per_mode, self._coupling_rate = y[0, :4 * nf].reshape(4, nf), y[1, :nf]
        self._axial_rate = y[1, self.cols.axial]
        self._short = y[0, self.cols.shortening].reshape(-1, nf)
        self._points_modal = y[0, self.cols.points].view(np.complex128)
        self._gather, self._dots = np.zeros((4 * nf, 4 * nb)), np.zeros((3, 4 * nb))
        self._tile = np.tile(np.arange(nf), 4)
        self._features = np.zeros((9 * nb, nf))
        self._features[:4 * nb] = self._constant_modes.T
        self._dynamic4 = self._features[4 * nb:8 * nb].reshape(4, nb, nf)
        self._dynamic5 = self._features[8 * nb:]
        self._scratch = np.zeros(nf)
        self._views(self.out)
        self.last = SimpleNamespace(pulls=np.zeros(0))

    def _layout(self) -> None:
        """The constant matrices.

        ``L^T`` maps the modal rows of the state ``[z; v; x]`` to ``[S~ z, z, D_c z, D_w z]`` (the
        coupling of eq. 36, the modal coordinates, the shortening's block-diagonal matrices of
        :mod:`.stiffening`), the body sums ``Re S_bar z, Im S_bar z, I0f . z, a0 . z`` and the
        points' shortening ``K_s z`` (``cols`` names the parts); ``constant_modes`` maps each
        body's ``[Re a_loc, Im a_loc, theta'', -theta'^2]`` to the modal forces
        ``Re(conj(S_bar) a_loc) + a0 theta'' - theta'^2 I0f``; ``layout`` says where the mass
        matrix's entries go, and ``layout.loads`` which of the modal rows' coefficients are those
        of ``D_c`` and ``D_w``."""
        system = self.system
        nb, nf, pts = system.nb, system.nf, system.points
        blocks = system.stiffening.units.reshape(2, nb, nf, nf).sum(axis=1)   # D_c and D_w of all bodies
        scalars = np.concatenate([system.first_moment_modes.real, system.first_moment_modes.imag,
                                  block_rows(system, lambda b: b.inertia_modes),
                                  block_rows(system, lambda b: b.turn_modes)])
        points = np.stack([pts.modes.real, pts.modes.imag], axis=1).reshape(-1, nf)   # re, im of each entry
        rows = [system.coupling, np.eye(nf), blocks[0], blocks[1], scalars, points, pts.short_units.reshape(-1, nf)]
        self._lt = np.ascontiguousarray(np.concatenate(rows).T)
        start, end = 4 * nf + 4 * nb, 4 * nf + 4 * nb + len(points)
        self.cols = SimpleNamespace(coupling=slice(0, nf), modes=slice(nf, 2 * nf), centrifugal=slice(2 * nf, 3 * nf),
                                    axial=slice(3 * nf, 4 * nf), scalars=slice(4 * nf, start),
                                    points=slice(start, end), shortening=slice(end, end + len(pts.short_units) * nf))
        self._sums_t = np.ascontiguousarray(system.sums.T)                    # (nf, nb)
        self._mask4 = np.kron(np.eye(4), self._sums_t)                          # (4 nf, 4 nb)
        own = system.first_moment_modes[system.owner, np.arange(nf)]
        self._constant_modes = np.zeros((nf, 4 * nb))
        for k, column in enumerate((own.real, own.imag, system.turn_modes, system.inertia_modes)):
            self._constant_modes[np.arange(nf), 4 * system.owner + k] = column
        self._scalars = [(complex(body.first_moment), body.mass, body.inertia) for body in system.bodies]
        bodies, modes = np.arange(nb), np.arange(nf)
        mass = np.zeros((system.n, system.n))
        mass[2 * bodies, 2 * bodies] = mass[2 * bodies + 1, 2 * bodies + 1] = system.mass
        mass[3 * nb + modes, 3 * nb + modes] = 1.0
        self.layout = SimpleNamespace(mass=mass, r_x=2 * bodies, r_y=2 * bodies + 1, theta=2 * nb + bodies,
                                      modes=3 * nb + modes, mode_x=2 * system.owner, mode_y=2 * system.owner + 1,
                                      mode_theta=2 * nb + system.owner, own_moment=own, size=system.n + pts.rows,
                                      mass_turn=np.concatenate([bodies, system.owner]), loads=slice(6 * nb, 8 * nb))
        self._moving_mass(self.layout)

    @staticmethod
    def _moving_mass(layout) -> None:
        """Where the mass matrix's moving entries (:func:`~.jacobian.mass_entries`) go in the
        iteration matrix: ``mass_at`` (flat indices) and ``mass_pick`` (which of ``[Re, Im`` of the
        turned ``i w`` and ``d w / dq``, ``m_thetatheta, m_thetaf]`` each is); both halves of the
        symmetric pairs."""
        nb, nf = len(layout.theta), len(layout.modes)
        re_w, re_q = np.arange(nb), nb + np.arange(nf)
        im_w, im_q = re_w + nb + nf, re_q + nb + nf
        inertias, m_tf = 2 * (nb + nf) + np.arange(nb), 3 * nb + 2 * nf + np.arange(nf)
        pairs = [(layout.r_x, layout.theta, re_w), (layout.r_y, layout.theta, im_w),
                 (layout.mode_x, layout.modes, re_q), (layout.mode_y, layout.modes, im_q),
                 (layout.mode_theta, layout.modes, m_tf)]
        rows = np.concatenate([r for r, _, _ in pairs] + [c for _, c, _ in pairs] + [layout.theta])
        cols = np.concatenate([c for _, c, _ in pairs] + [r for r, _, _ in pairs] + [layout.theta])
        layout.mass_at = rows * layout.size + cols
        layout.mass_pick = np.concatenate([k for _, _, k in pairs] * 2 + [inertias])

    def _views(self, out) -> None:
        nb, n = self.system.nb, self.system.n
        self._out_views = (out, out[:2 * nb].view(np.complex128), out[2 * nb:3 * nb], out[3 * nb:n], out[n:])

    def evaluate(self, lam, values, factor: float = 1.0, scale: float = 1.0, out=None) -> np.ndarray:
        """``[r, g * scale]`` (n + joint rows) at :attr:`state`: ``r`` the equations of motion with
        multipliers ``lam`` (N, N m) and load-law ``values``, gravity scaled by ``factor``;
        ``g = C e(z) - c`` the joints' violation (m, dimensionless for slopes).  Written into
        ``out`` (default :attr:`out`)."""
        system, nb, last = self.system, self.system.nb, self.last
        pts = system.points
        if out is None:
            out = self.out
        if out is not self._out_views[0]:
            self._views(out)
        _, rows, thetas, modal, violation = self._out_views
        q = self._q
        np.matmul(self._modes, self._lt, out=self._y)
        sums = self._y_scalars.tolist()
        # per body: q . [S~ z, z, D_c z, D_w z] for z = q, q', q'' (rows 0..2, blocks of nb)
        np.multiply(self._mask4, q[self._tile][:, None], out=self._gather)
        dots = np.matmul(self._y_blocks, self._gather, out=self._dots).tolist()
        np.multiply(self._axial_rate, self._qd, out=self._scratch)
        spins = (self._scratch @ self._sums_t).tolist()                     # q' . D_w q'
        head = self._head.tolist()
        accelerations = self.state[2, :2 * nb].view(np.complex128).tolist()
        turns = [complex(math.cos(theta), math.sin(theta)) for theta in head[0]]
        rotations = np.array(turns)
        short = self._short if pts.shortens else None
        e, force, turned, at = pts.state(self._origin, rotations, q, short, self.state[1], lam, values,
                                         self._points_modal)
        forces = (pts.sum_positions @ force).tolist()                       # per body, on the positions
        gravity = factor * system.gravity
        r_rows, rates, ws, locals_ = [], [], [], []
        t_rows: list[float] = []
        scalars: list[float] = []
        inertias: list[float] = []
        means: list[float] = []
        for b, (first, mass, inertia) in enumerate(self._scalars):
            omega, alpha, turn = head[1][b], head[2][b], turns[b]
            # the first moment and its rates, with the shortening -1/2 q^T D_w q
            w = first + complex(sums[0][b], sums[0][nb + b]) - 0.5 * dots[0][3 * nb + b]
            rate = complex(sums[1][b], sums[1][nb + b]) - dots[1][3 * nb + b]
            acceleration = complex(sums[2][b], sums[2][nb + b]) - dots[2][3 * nb + b] - spins[b]
            m_tt = inertia + 2.0 * sums[0][2 * nb + b] + dots[0][nb + b]
            # m_thetaf = a0 + S~ q, and S~ is skew: (S~ q) . u = -q . (S~ u)
            tf_rate, tf_acceleration = sums[1][3 * nb + b] - dots[1][b], sums[2][3 * nb + b] - dots[2][b]
            load = accelerations[b] - gravity
            local = turn.conjugate() * load
            r_rows.append(mass * load + turn * ((1j * alpha - omega * omega) * w + acceleration + 2j * omega * rate)
                          + forces[b])
            t_rows.append((w.conjugate() * local).imag + m_tt * alpha + tf_acceleration
                          + 2.0 * omega * (sums[1][2 * nb + b] + dots[1][nb + b]))
            # the mean rotation rate: the angular momentum about the frame's origin, in the frame's
            # translation, over the inertia about it (the frame's own rate carries the root's vibration)
            mean = omega + tf_rate / m_tt
            scalars += (local.real, local.imag, alpha, -omega * omega)
            rates.append((alpha, -omega * omega, mean * mean, -local.real, 2.0 * omega))
            ws.append(w)
            inertias.append(m_tt)
            locals_.append(local)
            means.append(mean)
        # modal rows: Re(conj(S_bar) a) + m_thetaf theta'' + q'' + (K - theta'^2) q - theta'^2 I0f
        #   + 2 theta' S~ q' + omega_bar^2 D_c q - Re(a_loc) D_w q (+ damping, the points' forces)
        np.multiply(self._per_mode[:, None, :], self._sums_t.T[None], out=self._dynamic4)
        np.multiply(self._coupling_rate, self._sums_t.T, out=self._dynamic5)
        coefficients = np.array(scalars + [c for column in zip(*rates) for c in column])
        np.dot(coefficients, self._features, out=modal)
        modal += self._qdd
        modal += system.stiffness * q
        if system.damped:
            modal += system.damping * self._qd
        rows[:] = r_rows
        thetas[:] = t_rows
        if pts.turning:
            local_force = turned.conjugate() * force
            modal += (pts.modes_h @ local_force).real
            if short is not None:
                last.pulls = local_force[pts.short_entries].real
                modal -= last.pulls @ short
            thetas += (pts.sum_all @ (at.conjugate() * local_force)).imag
        np.subtract((pts.constraints_conj @ e).real, pts.values, out=violation)
        if pts.framed:   # rows on the frames' angles, and their multipliers' moments on the frames
            violation += pts.frame_matrix @ self.state[0]
            out[:system.n] += pts.frame_matrix.T @ lam
        if scale != 1.0:
            violation *= scale
        last.turn, last.ws, last.inertias, last.locals, last.means = rotations, ws, inertias, locals_, means
        last.y, last.e, last.force, last.turned, last.at, last.short = self._y, e, force, turned, at, short
        last.coefficients = coefficients
        return out
