"""A mechanism of flexible bodies in floating frames: coordinates, joints, loads, residual.

The generalized coordinates ``z`` are those of every body in turn
(``[R_x, R_y, theta, q...]``, :mod:`.body`); the global nodal coordinates
``e`` (every node of every beam, ``[x, y, x', y']``) follow from them by
eq. 43.  The joints of section 4 are linear in ``e``, ``C e = c``, and so
nonlinear in ``z`` (as the paper says of the revolute joint); they stay
constraints with multipliers ``lambda``, with Jacobian ``G = C B``.  The
loads are formed on ``e`` as in the ANCF engines (eqs. 17, 19, 23, 24) and
projected with ``B^T``.  The equations of motion are

    M(z) z'' = B^T (Q(e, e') - M_a gamma(z, z')) - K_ff q - K_geo q - G^T lambda,

``M = B^T M_a B`` (eq. 33 from eq. 8), ``gamma`` the velocity-squared part of
the nodal accelerations (the quadratic velocity vector is ``-B^T M_a gamma``).
"""
from __future__ import annotations

import math

import numpy as np
import scipy.linalg

from reference_solver import element

from ...errors import SimulationError
from ...model.laws import constant_laws, pieces_on
from ...model.mechanism import Clamp, Moment, Pin, PinToGround, PointForce, Slider, SpringDamper
from .body import FlexibleBody, rotation
from .options import DEFAULT_MODES, NAME


def frame_of_beam(mechanism, placed) -> tuple:
    """The reference conditions of a beam's frame: ``("clamped", k)`` at the first of its
    nodes that a joint fixes to ground or moves along a prescribed path (PinToGround, Clamp,
    a driven Slider), else ``("supported", None)`` (the chord frame)."""
    grounded = sorted(mechanism.node(j.node).index for j in mechanism.joints
                      if (isinstance(j, (PinToGround, Clamp)) or (isinstance(j, Slider) and j.driven))
                      and j.node.beam == placed.name)
    return ("clamped", grounded[0]) if grounded else ("supported", None)


class FFRSystem:
    """The floating-frame equations of a :class:`~ancf_models.model.mechanism.Mechanism`.

    modes: beam name -> elastic modes (None: :data:`~.options.DEFAULT_MODES`, fewer if
    the mesh has fewer); stiffening: ``"geometric"``, ``"axial-strain"`` or ``"none"``.
    Attributes: ``bodies``, ``n`` (generalized coordinates), ``constraints`` (rows of C),
    ``unit`` (scale of each coordinate for error norms).
    """

    def __init__(self, mechanism, modes: dict, stiffening: str):
        self.mechanism, self.geometric = mechanism, stiffening == "geometric"
        self.strain = stiffening == "axial-strain"
        self.bodies, self._p_slices, self._e_slices = [], [], []
        p0 = e0 = 0
        self._node_offset = {}
        for placed in mechanism.beams:
            available = 4 * (placed.beam.elements + 1) - 3
            count = modes.get(placed.name) or min(DEFAULT_MODES, available)
            body = FlexibleBody(placed, frame_of_beam(mechanism, placed), count)
            self.bodies.append(body)
            self._node_offset[placed.name] = e0 // 4
            self._p_slices.append(slice(p0, p0 + body.size))
            self._e_slices.append(slice(e0, e0 + 4 * body.nodes))
            p0, e0 = p0 + body.size, e0 + 4 * body.nodes
        self.n, self.size_e = p0, e0
        self.unit = np.concatenate([b.unit for b in self.bodies])
        self.gravity = np.asarray(mechanism.gravity, dtype=float)
        self._drive: list = []   # the driven joints' rates at the time of set_time
        self._slide: list = []
        self._constraint_rows()
        self._drop_redundant_constraints()
        self._loads()

    # ------------------------------------------------------------ layout
    def dofs(self, ref) -> np.ndarray:
        """The four global nodal coordinates of a NodeRef."""
        ref = self.mechanism.node(ref)
        first = 4 * (self._node_offset[ref.beam] + ref.index)
        return np.arange(first, first + 4)

    def element_dofs(self, beam: str, k: int) -> np.ndarray:
        """The eight global nodal coordinates of element ``k`` of ``beam``."""
        first = 4 * (self._node_offset[beam] + k)
        return np.arange(first, first + 8)

    def reference(self) -> np.ndarray:
        """Generalized coordinates of the undeformed mechanism as placed."""
        return np.concatenate([b.reference_coordinates() for b in self.bodies])

    def state(self, z: np.ndarray) -> list:
        """Per body: its coordinates, nodal coordinates and Jacobian B, at ``z``."""
        out = []
        for body, sl in zip(self.bodies, self._p_slices):
            p = z[sl]
            out.append((p, body.coordinates(p), body.jacobian(p)))
        return out

    def nodal(self, z: np.ndarray, v: np.ndarray | None = None) -> tuple:
        """Global nodal coordinates ``e`` (and velocities ``B v`` when ``v`` is given)."""
        parts = self.state(z)
        e = np.concatenate([c for _, c, _ in parts])
        if v is None:
            return e, None
        return e, np.concatenate([b @ v[sl] for (_, _, b), sl in zip(parts, self._p_slices)])

    # ------------------------------------------------------------ joints
    def _constraint_rows(self) -> None:
        rows, values = [], []
        mech = self.mechanism

        def row(weights: dict, value: float):
            r = np.zeros(self.size_e)
            for index, w in weights.items():
                r[index] += w
            rows.append(r)
            values.append(value)

        self._driven: list[tuple] = []   # (row index, slope dofs, reference slope angle, angle law) of driven clamps
        self._sliding: list[tuple] = []  # (row index, reference value, factor, position law) of driven sliders' rows
        for joint in mech.joints:
            if isinstance(joint, Slider) and joint.driven:
                d, ref = self.dofs(joint.node), mech.reference(joint.node)
                for c in range(2):
                    self._sliding.append((len(rows), ref[c], float(joint.tangent[c]), joint.position))
                    row({d[c]: 1.0}, ref[c])
                continue
            if isinstance(joint, Clamp) and joint.driven:
                d, ref = self.dofs(joint.node), mech.reference(joint.node)
                for c in range(2):
                    row({d[c]: 1.0}, ref[c])
                angle = math.atan2(ref[3], ref[2])
                self._driven.append((len(rows), d[2:], angle, joint.angle))
                row({d[2]: -math.sin(angle), d[3]: math.cos(angle)}, 0.0)
            elif isinstance(joint, (PinToGround, Clamp)):
                d, ref = self.dofs(joint.node), mech.reference(joint.node)
                for c in range(2 if isinstance(joint, PinToGround) else 4):
                    row({d[c]: 1.0}, ref[c])
            elif isinstance(joint, Pin):
                a, b = self.dofs(joint.node_a), self.dofs(joint.node_b)
                for c in range(2):
                    row({a[c]: 1.0, b[c]: -1.0}, 0.0)
            elif isinstance(joint, Slider):
                d, ref, normal = self.dofs(joint.node), mech.reference(joint.node), joint.normal
                row({d[0]: normal[0], d[1]: normal[1]}, float(normal @ ref[:2]))
            else:
                raise ValueError(f"the FFR engine does not know the joint {joint!r}")
        self.constraints = np.array(rows).reshape(-1, self.size_e)
        self.constraint_values = np.array(values)

    def _drop_redundant_constraints(self) -> None:
        """Keep the joint rows whose Jacobian rows are independent at the reference configuration.

        A joint row that the retained modes cannot violate (a clamp's slope length when
        no axial mode is kept, say) has a zero row in G; it and any row dependent on
        others would make Newton's matrix singular.  ``redundant`` counts those dropped.
        """
        jac = self.constraint_jacobian(self.state(self.reference()))
        self.redundant = 0
        if not len(jac):
            return
        _, r, order = scipy.linalg.qr(jac.T, mode="economic", pivoting=True)
        diagonal = np.abs(np.diag(r))
        rank = int(np.sum(diagonal > 1e-10 * max(1.0, diagonal.max())))
        keep = np.sort(order[:rank])
        self.redundant = len(jac) - rank
        self.constraints, self.constraint_values = self.constraints[keep], self.constraint_values[keep]
        position = {int(old): new for new, old in enumerate(keep)}
        self._driven = [(position[i], *rest) for i, *rest in self._driven if i in position]
        self._sliding = [(position[i], *rest) for i, *rest in self._sliding if i in position]

    # ------------------------------------------------------------ driven clamps (rheonomic rows)
    def driven_pieces(self, t0: float, t1: float) -> tuple:
        """The smooth pieces of the driven joints' laws (clamps' angles, sliders' positions) on
        the segment ``(t0, t1)`` (s)."""
        return pieces_on([law for *_, law in self._driven] + [law for *_, law in self._sliding], t0, t1)

    def set_time(self, t: float, pieces: tuple) -> None:
        """Set the driven joints' rows to time ``t`` (s): a clamp's ``n(t) . s = 0`` with the
        prescribed normal ``n = (-sin phi, cos phi)``, ``phi`` the reference angle plus the law;
        a slider's coordinate ``e_c = reference + d_c position(t)``."""
        self._drive, self._slide = [], []
        for (i, dofs, angle, _), piece in zip(self._driven, pieces):
            phi = angle + piece.expression(t, math)
            self.constraints[i, dofs] = (-math.sin(phi), math.cos(phi))
            self._drive.append((i, dofs, phi, piece.expression(t, math, 1), piece.expression(t, math, 2)))
        for (i, reference, factor, _), piece in zip(self._sliding, pieces[len(self._driven):]):
            self.constraint_values[i] = reference + factor * piece.expression(t, math)
            self._slide.append((i, factor * piece.expression(t, math, 2)))

    def _driven_velocity_term(self, e, e_dot) -> np.ndarray:
        """Per constraint row, the part of its second time derivative that the driven joints'
        laws add: ``n'' . s + 2 n' . s'`` for a clamp, ``-d_c position''`` for a slider (zero for
        the other rows)."""
        out = np.zeros(len(self.constraints))
        for i, acceleration in self._slide:
            out[i] = -acceleration
        for i, dofs, phi, rate, acceleration in self._drive:
            normal, tangent = np.array([-math.sin(phi), math.cos(phi)]), np.array([math.cos(phi), math.sin(phi)])
            out[i] = ((-acceleration * tangent - rate * rate * normal) @ e[dofs]
                      - 2.0 * rate * tangent @ e_dot[dofs])
        return out

    def initial_velocities(self) -> np.ndarray:
        """Generalized velocities of the mechanism's initial rigid motion (zero at rest): each
        frame turns at its angular velocity and its origin moves with the motion; q' = 0."""
        motion = self.mechanism.initial_motion
        v = np.zeros(self.n)
        if motion is None:
            return v
        for body, ps in zip(self.bodies, self._p_slices):
            origin = body.reference_coordinates()
            rate = motion.nodal_velocities(np.array([origin[0], origin[1], 1.0, 0.0]))
            v[ps.start:ps.start + 3] = (rate[0], rate[1], motion.angular_velocity)
        return v

    def constraint_jacobian(self, parts) -> np.ndarray:
        """``G = C B`` (constraints x n) from :meth:`state`'s ``parts``."""
        g = np.zeros((len(self.constraints), self.n))
        for (_, _, b), ps, es in zip(parts, self._p_slices, self._e_slices):
            g[:, ps] = self.constraints[:, es] @ b
        return g

    # ------------------------------------------------------------ loads
    def _loads(self) -> None:
        mech = self.mechanism
        self._gravity = np.zeros(self.size_e)
        for placed in mech.beams:
            beam = placed.beam
            q = element.gravity_forces(beam.mass_per_length, np.full(beam.elements, beam.element_length),
                                       mech.gravity)
            for k in range(beam.elements):
                self._gravity[self.element_dofs(placed.name, k)] += q[k]
        self._forces, self._moments, self._springs = [], [], []
        for load in mech.loads:
            if isinstance(load, (PointForce, Moment)):
                beam, k, x = mech.element_point(load.node)
                l = mech.beam(beam).beam.element_length
                dofs = self.element_dofs(beam, k)
                if isinstance(load, PointForce):
                    self._forces.append((load, dofs, element.point_force(x / l, l, load.vector)))
                else:
                    self._moments.append((load, dofs, element.slope_matrix(x / l, l)))
            elif isinstance(load, SpringDamper):
                a, b = self.dofs(load.node_a)[:2], self.dofs(load.node_b)[:2]
                offset = mech.reference(load.node_a)[:2] - mech.reference(load.node_b)[:2]
                self._springs.append((load, a, b, offset))
            else:
                raise ValueError(f"the FFR engine does not know the load {load!r}")

    def laws(self) -> tuple:
        """The time laws of the point forces, then of the moments."""
        return tuple(f[0].law for f in self._forces) + tuple(m[0].law for m in self._moments)

    def pieces(self, t0: float, t1: float) -> tuple:
        """The smooth pieces of :meth:`laws` on the segment ``(t0, t1)`` (s) between jumps."""
        return pieces_on(self.laws(), t0, t1)

    def constant_pieces(self) -> tuple:
        """The laws as constants, for a static solve; ValueError if one is not Constant."""
        return constant_laws(self.laws())

    def load_values(self, t: float, pieces: tuple, factor: float = 1.0) -> np.ndarray:
        """The laws' values at ``t`` (s), scaled by ``factor``."""
        return np.array([factor * float(p.expression(t, math)) for p in pieces])

    def external(self, e: np.ndarray, e_dot: np.ndarray, values: np.ndarray, factor: float = 1.0) -> np.ndarray:
        """Generalized forces on the nodal coordinates (N, N m): gravity (eq. 19) times
        ``factor``, point forces (eq. 17) and moments (eq. 23) with the laws' ``values``,
        spring-dampers (eq. 24)."""
        q = factor * self._gravity
        for (_, dofs, vector), value in zip(self._forces, values):
            q[dofs] += value * vector
        for (_, dofs, slope), value in zip(self._moments, values[len(self._forces):]):
            q[dofs] += element.moment_forces(e[dofs], slope, value)[0]
        for spring, a, b, offset in self._springs:
            qa, qb = element.spring_damper_forces(e[a], e[b], e_dot[a], e_dot[b], spring.stiffness,
                                                  spring.damping, offset)
            q[a] += qa
            q[b] += qb
        return q

    # ------------------------------------------------------------ the equations
    def residual(self, z, v, x, lam, values, factor: float = 1.0):
        """``(r, g, G)``: ``r = M(z) x - F(z, v, x) + G^T lambda`` (the geometric stiffness
        depends on the frame's acceleration, part of ``x``), the constraint violation
        ``g = C e(z) - c`` (m, dimensionless for slopes) and its Jacobian ``G``."""
        parts = self.state(z)
        e = np.concatenate([c for _, c, _ in parts])
        e_dot = np.concatenate([b @ v[sl] for (_, _, b), sl in zip(parts, self._p_slices)])
        q_ext = self.external(e, e_dot, values, factor)
        r = np.empty(self.n)
        for body, (p, _, b), ps, es in zip(self.bodies, parts, self._p_slices, self._e_slices):
            vb, xb = v[ps], x[ps]
            mb = body.mass_matrix @ b
            mass = b.T @ mb
            force = b.T @ (q_ext[es] - body.mass_matrix @ body.convective(p, vb))
            q = p[3:]
            elastic = body.stiffness @ q
            if self.geometric:
                rate = float(mass[2] @ vb) / mass[2, 2]
                relative = rotation(p[2]).T @ (factor * self.gravity - xb[:2])
                elastic = elastic + body.geometric_stiffness(rate, float(relative[0])) @ q
            elif self.strain:
                elastic = elastic + body.strain_stiffness(q) @ q
            if body.damping:
                elastic = elastic + body.damping * (body.stiffness @ vb[3:])
            force[3:] -= elastic
            r[ps] = mass @ xb - force
        jac = self.constraint_jacobian(parts)
        if len(lam):
            r += jac.T @ lam
        return r, self.constraints @ e - self.constraint_values, jac

    def consistent_accelerations(self, z, v, values):
        """Accelerations and multipliers that satisfy the equations of motion and the
        second time derivative of the constraints at ``(z, v)``: ``G z'' = -C gamma`` (and the
        driven normals' rate terms)."""
        parts = self.state(z)
        gamma = np.concatenate([body.convective(p, v[ps]) for body, (p, _, _), ps
                                in zip(self.bodies, parts, self._p_slices)])
        e, e_dot = self.nodal(z, v)
        jac = self.constraint_jacobian(parts)
        zero_lam = np.zeros(len(self.constraints))
        x = np.zeros(self.n)
        mass = self.mass(parts)
        k = len(self.constraints)
        system = np.block([[mass, jac.T], [jac, np.zeros((k, k))]])
        for _ in range(2):   # the geometric stiffness depends on the frame's acceleration
            r, _, _ = self.residual(z, v, x, zero_lam, values)
            rhs = np.concatenate([mass @ x - r, -self.constraints @ gamma - self._driven_velocity_term(e, e_dot)])
            solution = np.linalg.lstsq(system, rhs, rcond=None)[0]
            x, lam = solution[:self.n], solution[self.n:]
        return x, lam

    def mass(self, parts) -> np.ndarray:
        """The block-diagonal mass matrix of every body, from :meth:`state`'s ``parts``."""
        m = np.zeros((self.n, self.n))
        for body, (p, _, b), ps in zip(self.bodies, parts, self._p_slices):
            m[ps, ps] = body.mass(p, b)
        return m

    def iteration_matrix(self, z, v, beta: float, factor: float = 1.0) -> np.ndarray:
        """An approximation of ``dr/dx`` for Newton: ``M(z) + beta (K_ff + K_geo)`` on the modal
        coordinates (``beta = dz/dx``); the derivatives of the inertia, load and constraint
        forces are left out (they are small beside these at the steps used)."""
        parts = self.state(z)
        out = self.mass(parts)
        for body, (p, _, b), ps in zip(self.bodies, parts, self._p_slices):
            k = body.stiffness
            if self.geometric:
                mass = out[ps, ps]
                rate = float(mass[2] @ v[ps]) / mass[2, 2]
                relative = rotation(p[2]).T @ (factor * self.gravity)
                k = k + body.geometric_stiffness(rate, float(relative[0]))
            modal = slice(ps.start + 3, ps.stop)
            out[modal, modal] += beta * k
        return out

    def check_deformation(self, z, t: float) -> None:
        """Raise SimulationError when a body's elastic displacement exceeds its beam's length:
        linear modes cannot describe that, and it means the modal coordinates diverged."""
        for body, ps in zip(self.bodies, self._p_slices):
            moved = (body.basis @ z[ps.start + 3:ps.stop]).reshape(-1, 4)[:, :2]
            size = float(np.abs(moved).max())
            if not size <= body.placed.beam.length:
                raise SimulationError(NAME, t, f"the modal deformation of beam {body.placed.name!r} "
                                               f"({size:.3g} m) exceeds its length: the linear modes diverged")

    def strain_energy(self, e: np.ndarray) -> float:
        """``1/2 q^T K_ff q`` (J) of every body, from global nodal coordinates ``e``."""
        total = 0.0
        for body, es in zip(self.bodies, self._e_slices):
            q = body.modal_coordinates(e[es])
            total += 0.5 * float(q @ body.stiffness @ q)
        return total
