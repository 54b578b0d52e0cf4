"""The points of the bodies where joints and concentrated loads act, their joints and loads.

A point is a node, or a place inside an element (a load at a
:class:`~ancf_models.model.refs.BeamPoint`).  Each has a position and a slope,
complex numbers stacked as ``[positions; slopes]`` (2P entries for P points):
in the body frame ``local = local0 + modes @ q`` and globally
``e = R_owner + A local`` for positions, ``A local`` for slopes.

Joints are rows of ``Re(conj(C) e) + D z = c`` (complex coefficients ``C``: ``x + i y``
weights of a point's position or slope; ``D`` real coefficients of the frames' angles, for
a beam clamped to a rigid body: its frame is clamped at that node, so that the node's slope
turns with the body when the frames' angles keep their difference); a row's multiplier acts
on the points with the nodal forces ``C^T lambda`` and on the frames with ``D^T lambda``.
The points of rigid bodies (:mod:`~ancf_models.engines.ffr_engine.rigid`) have no modes and the body's x axis as slope.
Loads: point forces (eq. 17), moments on
a point's slope (eq. 23: ``i M / conj(t)``), spring-dampers between two points'
positions (eq. 24).
"""
from __future__ import annotations

import math

import numpy as np
import scipy.linalg

from ...errors import BadInput
from ...model.joints import joined
from ...model.laws import pieces_on
from ...model.mechanism import Clamp, ClampToBody, Moment, Pin, PinToGround, PointForce, Slider, SpringDamper, loaded
from ...model.refs import BodyPoint, NodeRef


def evenly(indices: np.ndarray):
    """``indices`` (ascending, distinct) as a slice when they are evenly spaced (so that writing
    through them is a view's, cheaper than fancy indexing), else as they are."""
    spacing = set(np.diff(indices).tolist()) or {1}
    if len(indices) and len(spacing) == 1:
        return slice(int(indices[0]), int(indices[-1]) + 1, spacing.pop())
    return indices


class Points:
    """Points, joint rows and loads of an :class:`~.system.FFRSystem` (built from its mechanism).

    Attributes: ``size`` (P), ``rows`` (joint rows kept), ``arc`` and ``owner`` per point,
    ``owner2`` per entry of ``[positions; slopes]``, ``local0``, ``modes`` (2P, nf), ``place``
    (2P, bodies: 1 where a position entry belongs to the body), ``sum_positions`` and ``sum_all``
    (bodies, 2P), ``entry_owners`` (2P, bodies, real: 1 where an entry belongs to the body),
    :meth:`state`'s buffers ``e_pairs``, ``force_pairs``, ``pair`` (with ``pair_flat`` and
    ``pair_sums``),
    ``matrix`` (C, rows x 2P), ``constraints_conj`` and ``constraints_t``, ``values`` (c),
    ``redundant`` (rows dropped as dependent at the reference configuration).
    """

    def __init__(self, system, shortening: bool):
        self.system, mech = system, system.mechanism
        self._index: dict = {}
        found: list = []
        for where in [p for j in mech.joints for p in joined(j)] + [p for ld in mech.loads for p in loaded(ld)]:
            key = self._key(where)
            if key not in self._index:
                self._index[key] = len(found)
                b = system.body_names[key[0]]
                found.append((b, *system.bodies[b].point(*key[1:])))
        owners, arcs, local0, slope0, position, slope = zip(*found) if found else ((),) * 6
        size = self.size = len(arcs)
        nb, nf = system.nb, system.nf
        self.arc, self.owner = np.array(arcs), np.array(owners, dtype=int)
        self.owner2 = np.concatenate([self.owner, self.owner])
        self.local0 = np.array(local0 + slope0, dtype=complex)
        self.modes = np.zeros((2 * size, nf), dtype=complex)
        for k, b in enumerate(owners):
            cols = slice(system.mode_offsets[b], system.mode_offsets[b] + system.bodies[b].modes)
            self.modes[k, cols], self.modes[size + k, cols] = position[k], slope[k]
        self.place = np.zeros((2 * size, nb), dtype=complex)
        self.place[np.arange(size), self.owner] = 1.0
        self.sum_positions = self.place.real.T.copy().astype(complex)
        self.sum_all = np.zeros((nb, 2 * size), dtype=complex)
        self.sum_all[self.owner2, np.arange(2 * size)] = 1.0
        self.spread = self.sum_all.T.copy()
        self.entry_owners = self.spread.real.copy()
        # :meth:`state`'s buffers; the forces are the first row of ``pair``, whose second row the
        # residual fills with the points' moments (conj(local) times the forces in the frame), so
        # that one product with ``pair_sums`` (2 bodies, 4P) sums the forces on each body's positions
        # and the moments on each body
        self.e_pairs, self.pair = np.zeros(4 * size), np.zeros((2, 2 * size), dtype=complex)
        self._e, self._force = self.e_pairs.view(np.complex128), self.pair[0]
        self.force_pairs, self.pair_flat = self.pair[0].view(np.float64), self.pair.reshape(-1)
        self.pair_sums = scipy.linalg.block_diag(self.sum_positions, self.sum_all)
        self._entries = np.arange(2 * size)
        self._jacobian = np.zeros((2 * size, system.n), dtype=complex)
        self._jacobian[:, 0:2 * nb:2] = self.place
        self._jacobian[:, 1:2 * nb:2] = 1j * self.place
        self.shortens = False     # until _shortening (the joints' rows are checked at q = 0)
        self._joints(mech)
        self._loads(mech)
        forced = np.any(self.matrix != 0.0, axis=0) | np.any(self.force_matrix != 0.0, axis=1)
        forced[self.moment_entries] = forced[self.spring_a] = forced[self.spring_b] = True
        self._shortening(system, forced if shortening else np.zeros_like(forced))
        # whether a force acts on an entry that moves in the body frame (else the points' forces
        # act on the frame origins alone and give nothing to the frame angles and the modes)
        moving = (self.local0 != 0.0) | np.any(self.modes != 0.0, axis=1)
        self.turning = self.shortens or bool(np.any(forced & moving))

    def _shortening(self, system, forced) -> None:
        """The second-order axial displacement of the forced positions: a point at arc length s
        moves towards the frame's origin by ``1/2 q^T K_s q``, ``K_s = Phi^T (integral v'^T v'
        between the origin and s) Phi`` (:meth:`~.body.FlexibleBody.point_geometric`, signed)."""
        entries, units = [], []
        for k in range(self.size):
            if forced[k]:
                body = system.bodies[self.owner[k]]
                unit = body.point_geometric(self.arc[k])
                if np.any(unit):
                    start = system.mode_offsets[self.owner[k]]
                    block = np.zeros((system.nf, system.nf))
                    block[start:start + body.modes, start:start + body.modes] = unit
                    entries.append(k)
                    units.append(block)
        self.short_entries = np.array(entries, dtype=int)
        self.short_units = np.array(units).reshape(-1, system.nf, system.nf)
        self.shortens = bool(entries)
        self._short_at = evenly(self.short_entries)

    def _key(self, where):
        """``(beam, element, local x)`` of a NodeRef or BeamPoint, ``(body, local x, local y)`` of a
        BodyPoint."""
        if isinstance(where, BodyPoint):
            return (where.body, *where.local)
        mech = self.system.mechanism
        return mech.element_point(mech.node(where) if isinstance(where, NodeRef) else where)

    def _reference(self, where) -> np.ndarray:
        """The reference ``[x, y, x', y']`` of a node's or body point's entries (a body point's slope:
        the body's x axis)."""
        mech = self.system.mechanism
        if isinstance(where, BodyPoint):
            return np.concatenate([mech.position(where), mech.body(where.body).frame()[2:]])
        return mech.reference(where)

    def _entry(self, where, slope: bool = False) -> int:
        """The entry of a place's position (or slope) in ``[positions; slopes]``."""
        return self._index[self._key(where)] + (self.size if slope else 0)

    # ------------------------------------------------------------ joints
    def _joints(self, mech) -> None:
        rows, values, frames = [], [], []
        system = self.system

        def row(weights: dict, value: float, frame: dict | None = None):
            r = np.zeros(2 * self.size, dtype=complex)
            for entry, w in weights.items():
                r[entry] += w
            d = np.zeros(system.n)
            for column, w in (frame or {}).items():
                d[column] += w
            rows.append(r)
            values.append(value)
            frames.append(d)

        self._driven = []   # (row, slope entry, reference slope angle, angle law) of driven clamps
        self._sliding = []  # (row, reference value, factor, position law) of driven sliders' rows
        for joint in mech.joints:
            if isinstance(joint, (Pin, ClampToBody)):
                ends = (joint.node_a, joint.node_b) if isinstance(joint, Pin) else (joint.node, joint.point)
                a, b = (self._entry(end) for end in ends)
                for unit in (1.0, 1j):
                    row({a: unit, b: -unit}, 0.0)
                if isinstance(joint, ClampToBody):   # the beam's frame, clamped at the node, turns with the body
                    beam, body = system.body_names[joint.node.beam], system.body_names[joint.point.body]
                    slope = mech.reference(joint.node)
                    turn = math.atan2(slope[3], slope[2]) - mech.body(joint.point.body).angle
                    row({}, turn, {2 * system.nb + beam: 1.0, 2 * system.nb + body: -1.0})
                continue
            p, ref = self._entry(joint.node), self._reference(joint.node)
            if isinstance(joint, Slider) and joint.driven:
                for c, unit in enumerate((1.0, 1j)):
                    self._sliding.append((len(rows), ref[c], float(joint.tangent[c]), joint.position))
                    row({p: unit}, ref[c])
            elif isinstance(joint, Slider):
                normal = joint.normal
                row({p: complex(normal[0], normal[1])}, float(normal @ ref[:2]))
            elif isinstance(joint, (PinToGround, Clamp)):
                for c, unit in enumerate((1.0, 1j)):
                    row({p: unit}, ref[c])
                s = self._entry(joint.node, slope=True)
                if isinstance(joint, Clamp) and joint.driven:
                    angle = math.atan2(ref[3], ref[2])
                    self._driven.append((len(rows), s, angle, joint.angle))
                    row({s: 1j * complex(math.cos(angle), math.sin(angle))}, 0.0)
                elif isinstance(joint, Clamp):
                    for c, unit in enumerate((1.0, 1j)):
                        row({s: unit}, ref[2 + c])
            else:
                raise BadInput(f"the FFR engine does not know the joint {joint!r}")
        self.matrix = np.array(rows, dtype=complex).reshape(len(rows), 2 * self.size)
        self.values = np.array(values, dtype=float)
        self.frame_matrix = np.array(frames).reshape(len(rows), system.n)
        self._drop_redundant()
        self.framed = bool(np.any(self.frame_matrix))
        self.rows = len(self.values)
        self.constraints_conj = self.matrix.conj()
        self.constraints_t = self.matrix.T.copy()
        # C^T as real rows (re, im of each entry in turn): C^T lambda, viewed as complex
        self.constraints_pairs = np.stack([self.constraints_t.real, self.constraints_t.imag], axis=1).reshape(
            2 * len(self.constraints_t), len(self.values))
        self.drive: list = []   # the driven clamps' (row, slope entry, phi, rate, acceleration) at the time set
        self.slide: list = []   # the driven sliders' (row, acceleration term) at the time set

    def _drop_redundant(self) -> None:
        """Keep the joint rows whose Jacobian rows are independent at the reference configuration.

        A joint row that the retained modes cannot violate (a clamp's slope length when
        no axial mode is kept, say) has a zero row in G; it and any row dependent on
        others would make Newton's matrix singular.  ``redundant`` counts those dropped.
        """
        system = self.system
        jac = (self.matrix.conj() @ self.jacobian(system.reference())).real + self.frame_matrix
        self.redundant = 0
        if not len(jac):
            return
        _, r, order = scipy.linalg.qr(jac.T, mode="economic", pivoting=True)
        diagonal = np.abs(np.diag(r))
        rank = int(np.sum(diagonal > 1e-10 * max(1.0, diagonal.max())))
        keep = np.sort(order[:rank])
        self.redundant = len(jac) - rank
        self.matrix, self.values, self.frame_matrix = self.matrix[keep], self.values[keep], self.frame_matrix[keep]
        position = {int(old): new for new, old in enumerate(keep)}
        self._driven = [(position[row[0]], *row[1:]) for row in self._driven if row[0] in position]
        self._sliding = [(position[row[0]], *row[1:]) for row in self._sliding if row[0] in position]

    def driven_pieces(self, t0: float, t1: float) -> tuple:
        """The laws of the driven joints (clamps' angles, sliders' positions), each as its
        smooth piece on the segment ``(t0, t1)`` (s)."""
        return pieces_on([law for *_, law in self._driven] + [law for *_, law in self._sliding], t0, t1)

    def set_time(self, t: float, pieces: tuple) -> None:
        """Set the driven joints' rows to time ``t`` (s): a clamp's ``n(t) . t = 0`` with the
        prescribed normal ``n = (-sin phi, cos phi)``, ``phi`` the reference angle plus the law;
        a slider's coordinate ``e_c = reference + d_c position(t)``."""
        self.drive, self.slide = [], []
        for (i, entry, angle, _), piece in zip(self._driven, pieces):
            phi = angle + piece.expression(t, math)
            normal = 1j * complex(math.cos(phi), math.sin(phi))
            self.matrix[i, entry] = self.constraints_t[entry, i] = normal
            self.constraints_pairs[2 * entry:2 * entry + 2, i] = normal.real, normal.imag
            self.constraints_conj[i, entry] = normal.conjugate()
            self.drive.append((i, entry, phi, piece.expression(t, math, 1), piece.expression(t, math, 2)))
        for (i, reference, factor, _), piece in zip(self._sliding, pieces[len(self._driven):]):
            self.values[i] = reference + factor * piece.expression(t, math)
            self.slide.append((i, factor * piece.expression(t, math, 2)))

    def driven_terms(self, e: np.ndarray, rates: np.ndarray) -> np.ndarray:
        """Per joint row, the part of its second time derivative that the driven joints' laws
        add: ``n'' . t + 2 n' . t'`` for a clamp, ``-d_c position''`` for a slider (zero for the
        other rows); ``e`` and ``rates`` the points' coordinates and velocities."""
        out = np.zeros(self.rows)
        for i, acceleration in self.slide:
            out[i] = -acceleration
        for i, entry, phi, rate, acceleration in self.drive:
            normal = 1j * complex(math.cos(phi), math.sin(phi))
            second = (1j * acceleration - rate * rate) * normal      # n''
            out[i] = (second.conjugate() * e[entry]).real + 2.0 * ((1j * rate * normal).conjugate()
                                                                     * rates[entry]).real
        return out

    # ------------------------------------------------------------ loads
    def _loads(self, mech) -> None:
        forces, moments, springs = [], [], []
        for load in mech.loads:
            if isinstance(load, PointForce):
                forces.append((load, self._entry(load.node), complex(*load.vector)))
            elif isinstance(load, Moment):
                moments.append((load, self._entry(load.node, slope=True)))
            elif isinstance(load, SpringDamper):
                a, b = self._entry(load.node_a), self._entry(load.node_b)
                offset = mech.reference(load.node_a)[:2] - mech.reference(load.node_b)[:2]
                springs.append((load, a, b, complex(*offset)))
            else:
                raise BadInput(f"the FFR engine does not know the load {load!r}")
        self._laws = tuple(f[0].law for f in forces) + tuple(m[0].law for m in moments)
        size = 2 * self.size
        self.force_count = len(forces)
        self.force_matrix = np.zeros((size, len(forces)), dtype=complex)
        for k, (_, entry, vector) in enumerate(forces):
            self.force_matrix[entry, k] = vector
        self.moment_entries = np.array([entry for _, entry in moments], dtype=int)
        self._moment_list = self.moment_entries.tolist()
        self.spring_a = np.array([a for _, a, _, _ in springs], dtype=int)
        self.spring_b = np.array([b for _, _, b, _ in springs], dtype=int)
        self.spring_stiffness = np.array([s.stiffness for s, *_ in springs])
        self.spring_damping = np.array([s.damping for s, *_ in springs])
        self.spring_offset = np.array([o for *_, o in springs], dtype=complex)
        self.spring_scatter = np.zeros((size, len(springs)), dtype=complex)
        self.spring_scatter[self.spring_b, np.arange(len(springs))] += 1.0
        self.spring_scatter[self.spring_a, np.arange(len(springs))] -= 1.0
        self.loaded = bool(forces or moments or springs)

    def laws(self) -> tuple:
        """The time laws of the point forces, then of the moments."""
        return self._laws

    # ------------------------------------------------------------ kinematics and forces
    def shortened(self, q: np.ndarray):
        """``K_s q`` of every shortening entry, (S, nf), or None when none shortens."""
        return np.tensordot(self.short_units, q, axes=1) if self.shortens else None

    def local_at(self, q, short, modal=None, shortening=None) -> np.ndarray:
        """The body-frame positions and slopes ``local0 + modes q`` (less the shortening);
        ``modal``: ``modes q``, ``shortening``: ``q . K_s q`` (twice the shortening, m) of every
        shortening entry, when the caller has them."""
        local = self.local0 + (self.modes @ q if modal is None else modal)
        if short is not None:
            local[self._short_at] -= 0.5 * (short @ q if shortening is None else shortening)
        return local

    def effective_modes(self, short) -> np.ndarray:
        """``d local / dq`` (2P, nf): the modal rows, less ``K_s q`` on the shortening entries."""
        if short is None:
            return self.modes
        out = self.modes.copy()
        out[self.short_entries] -= short
        return out

    def state(self, position, turned, q, short, v, lam, values, modal=None, shortening=None) -> tuple:
        """``(e, force, local)`` at frame origins ``position`` (complex, per body), the turn
        ``exp(i theta)`` of each entry's frame ``turned``, modal coordinates ``q`` (and their
        :meth:`shortened` rows, and ``modes q`` and ``q . K_s q`` when given as ``modal`` and
        ``shortening``, :meth:`local_at`), velocities ``v`` (for the dampers), multipliers ``lam``
        and load-law ``values``: the points' global coordinates, the nodal forces in the
        residual's sign (``C^T lambda`` minus the loads) and the body-frame coordinates.  ``e`` and
        ``force`` are buffers that the next call overwrites, ``e_pairs`` and ``force_pairs`` their
        re, im in turn as real arrays."""
        local = self.local_at(q, short, modal, shortening)
        e, force = np.multiply(turned, local, out=self._e), self._force
        e[:self.size] += position[self.owner]
        np.dot(self.constraints_pairs, lam, out=self.force_pairs)
        if self.loaded:
            self.subtract_loads(force, e, turned, local, short, v, values)
        return e, force, local

    def rates(self, turned, local, short, v) -> np.ndarray:
        """The points' velocities (complex, [positions; slopes]) at generalized velocities ``v``."""
        nb = self.system.nb
        omega = v[2 * nb:3 * nb][self.owner2]
        return (self.place @ v[:2 * nb].view(np.complex128)
                + turned * (1j * omega * local + self.effective_modes(short) @ v[3 * nb:]))

    def convective(self, turned, local, short, v) -> np.ndarray:
        """The velocity-squared part of the points' accelerations, ``e'' - (de/dz) z''``."""
        nb = self.system.nb
        omega = v[2 * nb:3 * nb][self.owner2]
        qd = v[3 * nb:]
        out = turned * (-omega * omega * local + 2j * omega * (self.effective_modes(short) @ qd))
        if short is not None:
            out[self.short_entries] -= turned[self.short_entries] * (self.shortened(qd) @ qd)
        return out

    def subtract_loads(self, force, e, turned, local, short, v, values) -> None:
        """Subtract the loads' forces on the points (N, complex, [positions; slopes]) from
        ``force``: point forces with the laws' ``values``, moments on slopes, spring-dampers
        between positions."""
        if self.force_count:
            force -= self.force_matrix @ values[:self.force_count]
        # a few moments, one by one: cheaper than NumPy calls on such short vectors (and a NumPy
        # scalar's quotient is the array's to the bit)
        for entry, moment in zip(self._moment_list, values[self.force_count:].tolist()):
            force[entry] -= 1j * moment / e[entry].conjugate()
        if len(self.spring_a):
            rates = self.rates(turned, local, short, v)
            a, b = self.spring_a, self.spring_b
            force -= self.spring_scatter @ (self.spring_stiffness * (e[a] - e[b] - self.spring_offset)
                                            + self.spring_damping * (rates[a] - rates[b]))

    def fixed_gradient(self) -> np.ndarray:
        """The columns of ``G`` (rows, n) that do not move: the frame origins' (a driven clamp's
        row, which turns, is on a slope) and the frames' rows ``D``; zeros in the others."""
        return self.gradient(self._jacobian)

    def gradient(self, jacobian: np.ndarray) -> np.ndarray:
        """The joint rows' gradient ``G = Re(conj(C) de/dz) + D`` (rows, n) from the points' ``de/dz``."""
        return (self.constraints_conj @ jacobian).real + self.frame_matrix

    def jacobian(self, z: np.ndarray) -> np.ndarray:
        """``de/dz`` (2P, n, complex) of every point's position and slope at ``z``."""
        nb = self.system.nb
        turned = self.spread @ np.exp(1j * z[2 * nb:3 * nb])
        short = self.shortened(z[3 * nb:])
        return self.jacobian_at(turned, self.local_at(z[3 * nb:], short), short)

    def jacobian_at(self, turned, local, short) -> np.ndarray:
        """``de/dz`` (2P, n, complex) from the entries' turns, body-frame coordinates and
        :meth:`shortened` rows: translation, rotation and modal columns."""
        nb = self.system.nb
        out = self._jacobian.copy()
        out[self._entries, 2 * nb + self.owner2] = 1j * turned * local
        out[:, 3 * nb:] = turned[:, None] * self.effective_modes(short)
        return out
