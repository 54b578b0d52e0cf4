"""The residual of the floating-frame equations, evaluated with a few dense products per call.

The equations of motion of :mod:`.system` at a state ``[z; v; x]`` (positions,
velocities, accelerations): each body's translation (complex), rotation and
modal rows, and the joints' violation.  Every modal quantity of every body
comes from one product of the state's modal rows with a constant matrix
(``L^T``, :meth:`Residual._layout`), and every per-body dot product of those
from one more (:meth:`Residual._products`); the per-body scalars (first moment
``w`` and its rates, ``m_thetatheta``, the mean rotation rate, the frame's
acceleration) are then a few Python numbers per body; the modal rows are one
product of the per-body coefficients with a feature matrix.  The arrays live in
buffers made once, so that a call allocates little; no Python loop runs over
modes, nodes or elements.
"""
from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from .points import evenly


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
    (``turns``), the first moments ``ws`` (kg m) and their first and second time derivatives
    ``rates`` (kg m/s) and ``accelerations`` (kg m/s^2), ``inertias`` ``m_thetatheta`` (kg m^2), the
    frame origins' accelerations less gravity in the frame ``locals`` (m/s^2) and the mean
    rotation rates ``means`` (rad/s); ``y`` (the modal products, :meth:`_layout`); the points'
    ``e``, ``force`` (N), the turn of each entry's frame ``turned`` and the body-frame ``at``,
    their shortening rows ``short`` (None without); ``coefficients`` of the modal rows'
    features (``layout.loads``: those of ``D_c`` and ``D_w``); where the points' forces turn the
    bodies (``points.turning``), those forces in their frames ``local_force`` (N) and their moments
    ``moments`` (complex per body, N m: the imaginary part the moment about the frame's origin).
    ``modes_pairs`` (4P, nf): the points' effective modes ``d local / dq`` at the last evaluation as
    real rows, the re then the im of each entry in turn.
    """

    def __init__(self, system):
        self.system = system
        nb, nf, n = system.nb, system.nf, system.n
        self.state = np.zeros((3, n))
        self.out = np.zeros(n + system.points.rows)
        self._layout()
        m0 = 3 * nb
        self._modes, self._head = self.state[:, m0:], self.state[:, :m0]
        self._origin = self.state[0, :2 * nb].view(np.complex128)
        self._q, self._qd, self._qdd = self.state[0, m0:], self.state[1, m0:], self.state[2, m0:]
        self._y = np.zeros((3, self._lt.shape[1]))
        y = self._y
        self._per_mode, self._coupling_rate = y[0, :4 * nf].reshape(4, nf), y[1, :nf]
        self._short = y[0, self.cols.shortening].reshape(-1, nf)
        self._points_modal = y[0, self.cols.points].view(np.complex128)
        self._stiffness_q = y[0, self.cols.stiffness]
        self._owner2 = system.points.owner2.tolist()
        self._products()
        # the modal rows' features, nine per body (:meth:`evaluate` names them)
        features = self._features = np.zeros((nb, 9, nf))
        features[:, :4] = self._constant_modes.T.reshape(nb, 4, nf)
        self._dynamic4, self._dynamic5 = features[:, 4:8], features[:, 8]
        self._by_mode4, self._by_mode5 = self._per_mode[None], self._coupling_rate[None]
        self._masks4, self._masks5 = self._sums_t.T[:, None], self._sums_t.T
        self._features_flat = features.reshape(9 * nb, nf)
        self._views(self.out)
        # the shortening entries' re rows of modes_pairs are less K_s q, written at every call
        pts = system.points
        self.modes_pairs = np.stack([pts.modes.real, pts.modes.imag], axis=1).reshape(-1, nf)
        self._short_rows = evenly(2 * pts.short_entries)     # the shortening entries' re rows
        self._short_base = self.modes_pairs[self._short_rows].copy()
        self._local_force_pairs = np.zeros(4 * pts.size)
        self._local_force = self._local_force_pairs.view(np.complex128)
        self.last = SimpleNamespace()

    def _layout(self) -> None:
        """The constant matrices.

        ``L^T`` maps the modal rows of the state ``[z; v; x]`` to ``[S~ z, z, D_c z, D_w z]`` (the
        coupling of eq. 36, the modal coordinates, the shortening's block-diagonal matrices of
        :mod:`.stiffening`), the body sums ``Re S_bar z, Im S_bar z, I0f . z, a0 . z``, the
        points' shortening ``K_s z`` and the modal stiffness ``K z`` (``cols`` names the parts);
        ``constant_modes`` maps each body's ``[Re a_loc, Im a_loc, theta'', -theta'^2]`` to the modal forces
        ``Re(conj(S_bar) a_loc) + a0 theta'' - theta'^2 I0f``; ``layout`` says where the mass
        matrix's entries go, ``layout.loads`` which of the modal rows' coefficients are those
        of ``D_c`` and ``D_w``, ``layout.stiffness_block`` and ``damping_block`` the diagonal modal
        matrices ``K`` and ``eta K`` (1/s^2 and 1/s: the modes are mass-normalised), ``layout.same``
        whether two modes are of one body."""
        system = self.system
        nb, nf, pts = system.nb, system.nf, system.points
        blocks = system.stiffening.units.reshape(2, nb, nf, nf).sum(axis=1)   # D_c and D_w of all bodies
        scalars = np.concatenate([system.first_moment_modes.real, system.first_moment_modes.imag,
                                  block_rows(system, lambda b: b.inertia_modes),
                                  block_rows(system, lambda b: b.turn_modes)])
        points = np.stack([pts.modes.real, pts.modes.imag], axis=1).reshape(-1, nf)   # re, im of each entry
        rows = [system.coupling, np.eye(nf), blocks[0], blocks[1], scalars, points, pts.short_units.reshape(-1, nf),
                np.diag(system.stiffness)]
        self._lt = np.ascontiguousarray(np.concatenate(rows).T)
        start, end = 4 * nf + 4 * nb, 4 * nf + 4 * nb + len(points)
        self.cols = SimpleNamespace(coupling=slice(0, nf), modes=slice(nf, 2 * nf), centrifugal=slice(2 * nf, 3 * nf),
                                    axial=slice(3 * nf, 4 * nf), scalars=slice(4 * nf, start),
                                    points=slice(start, end), shortening=slice(end, end + len(pts.short_units) * nf),
                                    stiffness=slice(end + len(pts.short_units) * nf, None))
        self._sums_t = np.ascontiguousarray(system.sums.T)                    # (nf, nb)
        own = system.first_moment_modes[system.owner, np.arange(nf)]
        self._constant_modes = np.zeros((nf, 4 * nb))
        for k, column in enumerate((own.real, own.imag, system.turn_modes, system.inertia_modes)):
            self._constant_modes[np.arange(nf), 4 * system.owner + k] = column
        # per body: its invariants, and where its numbers are in the state's head and in ``dots``
        # (:meth:`_products`): the body sums Re, Im S_bar z, I0f . z, a0 . z, then q . S~ z,
        # q . z, q . D_w z, q' . D_w z
        self._scalars = [(complex(body.first_moment), body.mass, body.inertia, 2 * nb + b, 2 * b,
                          4 * nb + b, 5 * nb + b, 6 * nb + b, 7 * nb + b, b, nb + b, 3 * nb + b, 8 * nb + b)
                         for b, body in enumerate(system.bodies)]
        bodies, modes = np.arange(nb), np.arange(nf)
        mass = np.zeros((system.n, system.n))
        mass[2 * bodies, 2 * bodies] = mass[2 * bodies + 1, 2 * bodies + 1] = system.mass
        mass[3 * nb + modes, 3 * nb + modes] = 1.0
        self.layout = SimpleNamespace(mass=mass, r_x=2 * bodies, r_y=2 * bodies + 1, theta=2 * nb + bodies,
                                      modes=3 * nb + modes, mode_x=2 * system.owner, mode_y=2 * system.owner + 1,
                                      mode_theta=2 * nb + system.owner, own_moment=own, size=system.n + pts.rows,
                                      loads=np.concatenate([9 * bodies + 6, 9 * bodies + 7]),
                                      stiffness_block=np.diag(system.stiffness), damping_block=np.diag(system.damping),
                                      same=system.owner[:, None] == system.owner[None, :])
        self._moving_mass(self.layout)
        self._stiffness_scatter(self.layout, system.n)

    def _products(self) -> None:
        """The per-body dot products of the modal products ``y`` as one product ``y @ W``.

        ``W`` (width of ``y``, 9 nb + S) holds, in its columns (``dots`` after :meth:`evaluate`):
        ``0:4 nb``, ``q`` in each body's modes of the blocks ``[S~ z, z, D_c z, D_w z]`` (so that
        row ``r`` of the product is ``q . block`` of ``z`` the state's row ``r``); ``4 nb:8 nb``,
        the body sums ``y[:, cols.scalars]`` as they stand (constant ones); ``8 nb:9 nb``, ``q'``
        on the ``D_w z`` block (row 1: ``q' . D_w q'``); then ``q`` on each shortening point's
        ``K_s z`` (row 0: twice its shortening, ``q . K_s q``, m).  :meth:`evaluate` copies ``q``
        and ``q'`` from the state into their places (``_to`` in W, flat, from ``_from`` in the
        state)."""
        system, cols = self.system, self.cols
        nb, nf, short = system.nb, system.nf, len(system.points.short_units)
        weights = self._weights = np.zeros((self._lt.shape[1], 9 * nb + short))
        weights[cols.scalars, 4 * nb:8 * nb] = np.eye(4 * nb)
        self._dots = np.zeros((3, weights.shape[1]))
        modes, owner, m0 = np.arange(nf), system.owner, 3 * nb
        rows = np.concatenate([block * nf + modes for block in range(4)] + [cols.axial.start + modes]
                              + [cols.shortening.start + point * nf + modes for point in range(short)])
        columns = np.concatenate([block * nb + owner for block in range(4)] + [8 * nb + owner]
                                 + [np.full(nf, 9 * nb + point) for point in range(short)])
        self._to, self._weights_flat = rows * weights.shape[1] + columns, weights.reshape(-1)
        self._from = np.concatenate([m0 + modes] * 4 + [system.n + m0 + modes] + [m0 + modes] * short)
        self._state_flat = self.state.reshape(-1)
        self._shortening = self._dots[0, 9 * nb:]

    @staticmethod
    def _moving_mass(layout) -> None:
        """Where the mass matrix's moving entries (:func:`~.jacobian.mass_entries`) go in the
        iteration matrix: ``mass_at`` (flat indices) and ``mass_pick`` (which of ``[Re, Im`` of the
        turned ``i w`` and ``d w / dq`` in turn, ``m_thetatheta, m_thetaf]`` each is); both halves
        of the symmetric pairs."""
        nb, nf = len(layout.theta), len(layout.modes)
        re_w, re_q = 2 * np.arange(nb), 2 * (nb + np.arange(nf))
        im_w, im_q = re_w + 1, re_q + 1
        inertias, m_tf = 2 * (nb + nf) + np.arange(nb), 3 * nb + 2 * nf + np.arange(nf)
        pairs = [(layout.r_x, layout.theta, re_w), (layout.r_y, layout.theta, im_w),
                 (layout.mode_x, layout.modes, re_q), (layout.mode_y, layout.modes, im_q),
                 (layout.mode_theta, layout.modes, m_tf)]
        rows = np.concatenate([r for r, _, _ in pairs] + [c for _, c, _ in pairs] + [layout.theta])
        cols = np.concatenate([c for _, c, _ in pairs] + [r for r, _, _ in pairs] + [layout.theta])
        layout.mass_at = rows * layout.size + cols
        layout.mass_pick = np.concatenate([k for _, _, k in pairs] * 2 + [inertias])

    @staticmethod
    def _stiffness_scatter(layout, n: int) -> None:
        """``layout.scatter``: where :func:`~.jacobian.stiffness_and_damping`'s entries outside the
        modal block go in ``[dr/dz, dr/dv]`` (flat indices), in its order: of ``dr/dz`` the origins'
        rows (x, y in turn) against the frames' angles and the modes, the angles' diagonal, the
        angles' rows against the modes and the modes' against the angles, the modes' diagonal; of
        ``dr/dv`` the same but the last two."""
        origins_theta = np.stack([layout.r_x * n + layout.theta, layout.r_y * n + layout.theta], axis=1).ravel()
        origins_modes = np.stack([layout.mode_x * n + layout.modes, layout.mode_y * n + layout.modes], axis=1).ravel()
        theta_theta = layout.theta * n + layout.theta
        theta_modes, modes_theta = layout.mode_theta * n + layout.modes, layout.modes * n + layout.mode_theta
        layout.scatter = np.concatenate([origins_theta, origins_modes, theta_theta, theta_modes, modes_theta,
                                         layout.modes * n + layout.modes, n * n + origins_theta,
                                         n * n + origins_modes, n * n + theta_theta, n * n + theta_modes,
                                         n * n + modes_theta])

    def _views(self, out) -> None:
        nb, n = self.system.nb, self.system.n
        self._out_views = (out, out[:3 * nb], out[3 * nb:n], out[n:])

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
        _, head_rows, modal, violation = self._out_views
        q = self._q
        np.dot(self._modes, self._lt, out=self._y)
        self._weights_flat[self._to] = self._state_flat[self._from]
        # per body (rows: z = q, q', q''): q . [S~ z, z, D_c z, D_w z], the body sums, q' . D_w z
        dots = np.dot(self._y, self._weights, out=self._dots).tolist()
        head = self._head.tolist()
        turns = [complex(math.cos(theta), math.sin(theta)) for theta in head[0][2 * nb:]]
        turned = np.array([turns[b] for b in self._owner2], dtype=complex)
        short = self._short if pts.shortens else None
        e, force, at = pts.state(self._origin, turned, q, short, self.state[1], lam, values, self._points_modal,
                                 self._shortening)
        if pts.turning:   # the forces in their frames, and per body their sum on its positions and their moment
            local_force = last.local_force = np.multiply(turned.conjugate(), force, out=self._local_force)
            np.multiply(at.conjugate(), local_force, out=pts.pair[1])
            sums = np.dot(pts.pair_sums, pts.pair_flat).tolist()
            forces, moments = sums[:nb], sums[nb:]
        else:   # the forces act on the frames' origins alone
            forces, moments = np.dot(pts.sum_positions, force).tolist(), [0j] * nb
        gravity = factor * system.gravity
        d0, d1, d2 = dots
        r_rows: list[float] = []      # re, im of each body's translation row in turn
        ws, locals_, rates, accelerations = [], [], [], []
        t_rows: list[float] = []
        coefficients: list[float] = []
        inertias: list[float] = []
        means: list[float] = []
        for (first, mass, inertia, theta, x, re, im, i0f, a0, skew, square, axial, spin), turn, pull, twist in zip(
                self._scalars, turns, forces, moments):
            omega, alpha = head[1][theta], head[2][theta]
            # the first moment and its rates, with the shortening -1/2 q^T D_w q
            w = first + complex(d0[re], d0[im]) - 0.5 * d0[axial]
            rate = complex(d1[re], d1[im]) - d1[axial]
            acceleration = complex(d2[re], d2[im]) - d2[axial] - d1[spin]
            m_tt = inertia + 2.0 * d0[i0f] + d0[square]
            # m_thetaf = a0 + S~ q, and S~ is skew: (S~ q) . u = -q . (S~ u)
            tf_rate, tf_acceleration = d1[a0] - d1[skew], d2[a0] - d2[skew]
            load = complex(head[2][x], head[2][x + 1]) - gravity
            local = turn.conjugate() * load
            row = mass * load + turn * ((1j * alpha - omega * omega) * w + acceleration + 2j * omega * rate) + pull
            r_rows += (row.real, row.imag)
            t_rows.append((w.conjugate() * local).imag + m_tt * alpha + tf_acceleration
                          + 2.0 * omega * (d1[i0f] + d1[square]) + twist.imag)
            # the mean rotation rate: the angular momentum about the frame's origin, in the frame's
            # translation, over the inertia about it (the frame's own rate carries the root's vibration)
            mean = omega + tf_rate / m_tt
            # the coefficients of the features [Re S_bar, Im S_bar, a0, I0f | S~ q, q, D_c q, D_w q | S~ q']
            coefficients += (local.real, local.imag, alpha, -omega * omega, alpha, -omega * omega, mean * mean,
                             -local.real, 2.0 * omega)
            ws.append(w)
            rates.append(rate)
            accelerations.append(acceleration)
            inertias.append(m_tt)
            locals_.append(local)
            means.append(mean)
        # modal rows: Re(conj(S_bar) a) + m_thetaf theta'' + q'' + (K - theta'^2) q - theta'^2 I0f
        #   + 2 theta' S~ q' + omega_bar^2 D_c q - Re(a_loc) D_w q (+ damping, the points' forces)
        np.multiply(self._by_mode4, self._masks4, out=self._dynamic4)
        np.multiply(self._by_mode5, self._masks5, out=self._dynamic5)
        factors = np.array(coefficients)
        np.dot(factors, self._features_flat, out=modal)
        modal += self._qdd
        modal += self._stiffness_q
        if system.damped:
            modal += system.damping * self._qd
        head_rows[:] = r_rows + t_rows
        if pts.turning:
            # Re(effective_modes^H f_local) as one real product: the modes' re, im rows less K_s q
            if short is not None:
                self.modes_pairs[self._short_rows] = self._short_base - short
            modal += np.dot(self._local_force_pairs, self.modes_pairs)
        # Re(conj(C) e) as the real product of e's re, im with C's
        np.dot(pts.e_pairs, pts.constraints_pairs, out=violation)
        violation -= pts.values
        if pts.framed:   # rows on the frames' angles, and their multipliers' moments on the frames
            violation += pts.frame_matrix @ self.state[0]
            out[:system.n] += pts.frame_matrix.T @ lam
        if scale != 1.0:
            violation *= scale
        last.turns, last.ws, last.inertias, last.locals, last.means = turns, ws, inertias, locals_, means
        last.rates, last.accelerations, last.moments = rates, accelerations, moments
        last.y, last.e, last.force, last.turned, last.at, last.short = self._y, e, force, turned, at, short
        last.coefficients = factors
        return out
