"""A mechanism of flexible bodies in floating frames: coordinates, joints, loads, residual.

Generalized coordinates ``z = [R_0, R_1, ... | theta_0, theta_1, ... | q_0, q_1, ...]``:
every body's frame origin (m, x then y), every frame's angle (rad), then every
body's modal coordinates (:mod:`.body`).  Joints and concentrated loads act at
*points* of the bodies (nodes, or points inside elements), each with a position
``r = R + A (rho0 + Phi_p q)`` and a slope ``t = A (tau0 + Psi_p q)`` (eq. 43 at the
point).  The joints of section 4 are linear in those, ``C e = c``, and so
nonlinear in ``z`` (as the paper says of the revolute joint); they stay
constraints with multipliers ``lambda``.  The equations of motion are

    M(z) z'' - Q_v(z, z') - Q_g(z) + (K + K_G) q + eta K q' + B_p^T (C^T lambda - f) = 0,

with ``M`` and the quadratic velocity vector ``Q_v`` from the body invariants
(eq. 33 and 35), gravity ``Q_g``, ``f`` the forces of the loads at the points
(eqs. 17, 23, 24) and ``B_p`` the points' Jacobian.  ``K_G`` is the geometric
stiffness of :mod:`.stiffening`.

Planar vectors are complex numbers ``x + i y`` throughout; a point force ``F``
does the virtual work ``Re(conj(F) dr)``, so its generalized forces are
``Re(B_p^H F)``.  Every quantity of a step is an array over all bodies, modes
and points: no Python loop over bodies, nodes or elements runs in
:meth:`FFRSystem.residual`.
"""
from __future__ import annotations

import math

import numpy as np

from ...errors import BadInput, SimulationError
from ...model.laws import constant_laws, pieces_on
from ...model.mechanism import Clamp, ClampToBody, PinToGround, Slider
from ...model.refs import BodyRef, NodeRef
from .body import FlexibleBody, bending_modes, pairs
from .options import DEFAULT_MODES, NAME, engine_options
from .points import Points
from .residual import Residual, block_rows
from .rigid import RigidPart
from .stiffening import Stiffening


def frame_of_beam(mechanism, placed) -> tuple:
    """The reference conditions of a beam's frame: ``("clamped", k)`` at the node clamped to a
    rigid body (ClampToBody: the frame then turns with the body), else at the first of its nodes
    that a joint fixes to ground or moves along a prescribed path (PinToGround, Clamp, a driven
    Slider), else ``("supported", None)`` (the chord frame).  ValueError for a beam clamped to
    bodies at two nodes, which one frame cannot follow."""
    on_bodies = sorted({mechanism.node(j.node).index for j in mechanism.joints
                        if isinstance(j, ClampToBody) and j.node.beam == placed.name})
    if len(on_bodies) > 1:
        raise BadInput(f"the FFR engine clamps a beam to rigid bodies at one node at most; beam "
                         f"{placed.name!r} is clamped to bodies at nodes {on_bodies}")
    grounded = on_bodies or sorted(mechanism.node(j.node).index for j in mechanism.joints
                                   if (isinstance(j, (PinToGround, Clamp)) or (isinstance(j, Slider) and j.driven))
                                   and isinstance(j.node, NodeRef) and j.node.beam == placed.name)
    return ("clamped", grounded[0]) if grounded else ("supported", None)


def _point_masses(mechanism, placed) -> tuple:
    """``(element, local x (m), mass (kg))`` of every point mass on the beam ``placed``."""
    out = []
    for point in mechanism.point_masses:
        beam, element, x = mechanism.element_point(point.where)
        if beam == placed.name:
            out.append((element, x, point.mass))
    return tuple(out)



def available_modes(mechanism) -> dict:
    """beam name -> the most elastic modes the engine can keep of the beam in ``mechanism``: the
    bending modes of its mesh under its frame's reference conditions, with its point masses."""
    return {p.name: bending_modes(p, frame_of_beam(mechanism, p), _point_masses(mechanism, p))
            for p in mechanism.beams}


class FFRSystem:
    """The floating-frame equations of a :class:`~ancf_models.model.mechanism.Mechanism`.

    modes: beam name -> elastic modes (None: :data:`~.options.DEFAULT_MODES`, fewer if
    the mesh has fewer); stiffening: ``"geometric"`` or ``"none"``.
    Attributes: ``bodies`` (a :class:`~.body.FlexibleBody` per beam, with its point masses in
    its mass matrix, then a :class:`~.rigid.RigidPart` per rigid body), ``n`` (generalized
    coordinates), ``nb`` (bodies), ``nf``
    (modal coordinates), ``points`` (:class:`~.points.Points`), ``unit`` (scale of each
    coordinate for error norms), ``redundant`` (joint rows dropped).
    """

    def __init__(self, mechanism, modes: dict, stiffening: str):
        self.mechanism = mechanism
        self.bodies: list = []
        for placed in mechanism.beams:
            self.bodies.append(FlexibleBody(placed, frame_of_beam(mechanism, placed), modes.get(placed.name),
                                            stiffening == "geometric", DEFAULT_MODES, _point_masses(mechanism, placed)))
        length = max(b.beam.length for b in mechanism.beams)
        self.bodies += [RigidPart(body, length) for body in mechanism.bodies]
        bodies = self.bodies
        nb = self.nb = len(bodies)
        self.mode_offsets = np.cumsum([0] + [b.modes for b in bodies])[:-1]
        nf = self.nf = int(sum(b.modes for b in bodies))
        self.n = 3 * nb + nf
        self.owner = np.repeat(np.arange(nb), [b.modes for b in bodies])     # body of each mode
        self.body_names = {b.name: i for i, b in enumerate(bodies)}
        self.unit = np.concatenate([np.concatenate([b.unit[:2] for b in bodies]), [b.unit[2] for b in bodies],
                                    np.concatenate([b.unit[3:] for b in bodies])])
        # the invariants, stacked
        self.mass = np.array([b.mass for b in bodies])
        self.first_moment = np.array([b.first_moment for b in bodies])
        self.first_moment_modes = block_rows(self, lambda b: b.first_moment_modes, complex)
        self.inertia = np.array([b.inertia for b in bodies])
        self.inertia_modes = np.concatenate([b.inertia_modes for b in bodies])
        self.turn_modes = np.concatenate([b.turn_modes for b in bodies])
        self.coupling = np.zeros((nf, nf))
        for body, start in zip(bodies, self.mode_offsets):
            self.coupling[start:start + body.modes, start:start + body.modes] = body.coupling
        self.sums = block_rows(self, lambda b: np.ones(b.modes))          # per-body sums
        self.stiffness = np.concatenate([np.diag(b.stiffness) for b in bodies])
        self.damping = self.stiffness * np.repeat([b.damping for b in bodies], [b.modes for b in bodies])
        self.damped = bool(np.any(self.damping))
        self.gravity = complex(*mechanism.gravity)
        self.points = Points(self, stiffening == "geometric")
        self.stiffening = Stiffening(self, stiffening)
        self.equations = Residual(self)
        self.cols, self.layout, self.last = self.equations.cols, self.equations.layout, self.equations.last

    # ------------------------------------------------------------ layout
    def body_coordinates(self, z: np.ndarray, b: int) -> np.ndarray:
        """Body ``b``'s ``p = [R, theta, q]`` from ``z`` (any leading shape)."""
        start = 3 * self.nb + self.mode_offsets[b]
        body = self.bodies[b]
        return np.concatenate([z[..., 2 * b:2 * b + 2], z[..., 2 * self.nb + b:2 * self.nb + b + 1],
                               z[..., start:start + body.modes]], axis=-1)

    def body_slices(self, b: int) -> np.ndarray:
        """Indices in ``z`` of body ``b``'s ``[R_x, R_y, theta, q...]``."""
        start = 3 * self.nb + self.mode_offsets[b]
        return np.concatenate([[2 * b, 2 * b + 1, 2 * self.nb + b],
                               np.arange(start, start + self.bodies[b].modes)]).astype(int)

    def dofs(self, ref) -> tuple:
        """``(body index, its four nodal coordinates)`` of a NodeRef, ``(body index, its frame)`` of a BodyRef."""
        if isinstance(ref, BodyRef):
            return self.body_names[ref.body], np.arange(4)
        ref = self.mechanism.node(ref)
        return self.body_names[ref.beam], np.arange(4 * ref.index, 4 * ref.index + 4)

    def reference(self) -> np.ndarray:
        """Generalized coordinates of the undeformed mechanism as placed."""
        z = np.zeros(self.n)
        for b, body in enumerate(self.bodies):
            z[self.body_slices(b)] = body.reference_coordinates()
        return z

    def initial_velocities(self) -> np.ndarray:
        """Generalized velocities of the mechanism's initial rigid motion (zero at rest): each
        frame turns at its angular velocity and its origin moves with the motion; q' = 0."""
        motion = self.mechanism.initial_motion
        v = np.zeros(self.n)
        if motion is None:
            return v
        for b, body in enumerate(self.bodies):
            origin = body.reference_coordinates()
            rate = motion.nodal_velocities(np.array([origin[0], origin[1], 1.0, 0.0]))
            v[[2 * b, 2 * b + 1, 2 * self.nb + b]] = rate[0], rate[1], motion.angular_velocity
        return v

    def nodal(self, zs: np.ndarray, vs: np.ndarray | None = None) -> tuple:
        """Per body, global nodal coordinates (samples, 4N) of samples ``zs`` (samples, n), and
        velocities when ``vs`` is given (else None)."""
        coordinates, rates = [], []
        for b, body in enumerate(self.bodies):
            p = self.body_coordinates(zs, b)
            coordinates.append(body.coordinates(p))
            rates.append(None if vs is None else body.velocities(p, self.body_coordinates(vs, b)))
        return coordinates, rates

    # ------------------------------------------------------------ loads
    def laws(self) -> tuple:
        """The time laws of the point forces, then of the moments."""
        return self.points.laws()

    def pieces(self, t0: float, t1: float) -> tuple:
        """The smooth pieces of :meth:`laws` on the segment ``(t0, t1)`` (s) between jumps."""
        return pieces_on(self.laws(), t0, t1)

    def constant_pieces(self) -> tuple:
        """The laws as constants, for a static solve; ValueError if one is not Constant."""
        return constant_laws(self.laws())

    def load_values(self, t: float, pieces: tuple, factor: float = 1.0) -> np.ndarray:
        """The laws' values at ``t`` (s), scaled by ``factor``."""
        return np.array([factor * float(p.expression(t, math)) for p in pieces])

    # ------------------------------------------------------------ the equations
    def state(self, z, v, x) -> np.ndarray:
        """The state ``[z; v; x]`` (3, n) that :meth:`residual` takes."""
        return np.array([z, v, x], dtype=float)

    def residual(self, state, lam, values, factor: float = 1.0, out=None, scale: float = 1.0) -> np.ndarray:
        """``[r, g * scale]`` (n + joint rows): ``r`` the equations of motion at ``state = [z; v; x]``
        (positions, velocities, accelerations, :meth:`state`) with multipliers ``lam`` (N, N m)
        and load-law ``values``, gravity scaled by ``factor``; ``g = C e(z) - c`` the joints'
        violation (m, dimensionless for slopes), by
        :class:`~ancf_models.engines.ffr_engine.residual.Residual` (a new array unless ``out`` is given;
        the quantities the Jacobian needs are left in ``last``)."""
        equations = self.equations
        if state is not equations.state:
            equations.state[:] = state
        return equations.evaluate(lam, values, factor, scale, np.empty(len(equations.out)) if out is None else out)

    def check_deformation(self, zs: np.ndarray, times: np.ndarray) -> None:
        """Raise SimulationError when a body's elastic displacement exceeds its beam's length
        at any of the samples ``zs``: linear modes cannot describe that, and it means the modal
        coordinates diverged."""
        for b, body in enumerate(self.bodies[:len(self.mechanism.beams)]):
            q = self.body_coordinates(zs, b)[:, 3:]
            moved = np.abs(pairs(q @ body.basis.T)[:, 0::2]).max(axis=1)
            bad = ~(moved <= body.placed.beam.length)
            if np.any(bad):
                k = int(np.argmax(bad))
                raise SimulationError(NAME, float(times[k]), f"the modal deformation of beam {body.name!r} "
                                      f"({moved[k]:.3g} m) exceeds its length: the linear modes diverged")

    def largest_rotations(self, zs: np.ndarray) -> list:
        """``(rotation (rad), sample index, body)`` of each beam: its largest elastic rotation of a
        cross-section over the samples ``zs`` and when (what :meth:`small_deformation` and
        :meth:`shortening` read)."""
        found = []
        for b, body in enumerate(self.bodies[:len(self.mechanism.beams)]):
            rotation = body.elastic_rotation(self.body_coordinates(zs, b)[:, 3:])
            k = int(np.argmax(rotation))
            found.append((float(rotation[k]), k, body))
        return found

    def small_deformation(self, rotations: list, times: np.ndarray, limit: float) -> dict:
        """How far the samples are from the small-deformation range of the linear modes, from their
        :meth:`largest_rotations` at ``times``: the largest elastic rotation of any cross-section
        (rad), where and when, against ``limit``."""
        rotation, k, body = max(rotations or [(0.0, 0, self.bodies[0])], key=lambda found: found[0])
        return {"measure": "largest elastic rotation of a cross-section in its body's frame (rad)",
                "elastic_rotation": rotation, "beam": body.name, "time": float(times[k]), "limit": limit,
                "within": rotation <= limit}

    def shortening(self, rotations: list, times: np.ndarray) -> dict | None:
        """The largest shortening ``theta^2 L / 6`` (m) of a beam, from the samples'
        :meth:`largest_rotations` at ``times``: that of a beam of length ``L`` whose slope in its
        body's frame grows linearly to its largest elastic rotation ``theta``, the displacement of
        second order in the rotation that linear modes represent only as far as their geometric
        stiffening goes (the FFR's model part in the indicator, :mod:`ancf_models.accuracy.indicator`).
        ``{"shortening": m, "beam", "time": s, "lever": the shortest beam's length (m)}``; None
        without beams."""
        if not rotations:
            return None
        lengths = {placed.name: placed.beam.length for placed in self.mechanism.beams}
        value, k, body = max(((rotation ** 2 * lengths[body.name] / 6.0, k, body) for rotation, k, body in rotations),
                             key=lambda found: found[0])
        return {"shortening": float(value), "beam": body.name, "time": float(times[k]),
                "lever": float(min(lengths.values()))}

    def strain_energy(self, e: list) -> np.ndarray:
        """``1/2 q^T K_ff q`` (J) of every body, from each body's global nodal coordinates
        (samples, 4N)."""
        total = np.zeros(len(e[0]))
        for body, coordinates in zip(self.bodies, e):
            q = np.array([body.modal_coordinates(sample) for sample in coordinates])
            total += 0.5 * np.einsum("si,i,si->s", q, np.diag(body.stiffness), q)
        return total


def build(mechanism, options: dict) -> FFRSystem:
    """The :class:`FFRSystem` of ``mechanism`` under the engine ``options`` (checked)."""
    merged = engine_options(options, mechanism)
    return FFRSystem(mechanism, merged["modes"], merged["stiffening"])
