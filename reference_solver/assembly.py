"""The reduced equations of motion of a mechanism of ANCF beams and rigid bodies.

With the joints between beams eliminated (``q = q_ref + T z``, :mod:`.constraints`) the
equations of motion are ``M z'' = F(z, z', t)`` with the constant reduced mass
matrix ``M = T^T M_a T`` (eq. 8 assembled, point masses included, and the rigid bodies'
``diag(m, m, J)``, :mod:`~reference_solver.bodies`) and the generalized forces

    F = T^T (gravity (eq. 19) + point forces (eq. 17) + moments (eq. 23)
             - elastic forces (eq. 14) + spring-dampers (eq. 24)) + the loads on bodies;

driven joints and the joints of rigid bodies add rows with multipliers
(:class:`~reference_solver.driven.JointRows`).

Matrices of the iteration (mass, stiffness ``K = -dF/dz``, damping
``C = -dF/dz'``) are banded; the independent coordinates are numbered to keep
the band narrow (reverse Cuthill-McKee when it beats the natural order).
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import element
from .banded import Band, PositiveBand
from .bodies import Bodies, BodyJoints, add_point_masses
from .constraints import NODE_COORDINATES, coordinate_map
from .description import BodyPoint, ElementPoint, Moment, Node, PointForce, Problem, SpringDamper, pieces_on
from .driven import DrivenJoints, JointRows, bordered_correction
from .failure import InvalidInput
from .operators import operator
from .ordering import bandwidth, narrow_band

#: Load states are evaluated this many time steps at a time.
LOAD_CHUNK = 1024


class LoadState(NamedTuple):
    """Loads at one instant: ``constant`` generalized forces independent of the state
    (gravity and point forces, reduced, N), the values of the moments on beams (N m) and of
    the laws of the loads that scale a vector (point forces, moments on bodies), which the
    torques of forces at body points need."""

    constant: np.ndarray
    moments: np.ndarray
    point_values: np.ndarray = np.zeros(0)


class System:
    """The reduced equations of a :class:`~reference_solver.description.Problem`.

    Attributes: ``n`` (independent coordinates), ``map`` (the
    :class:`~reference_solver.constraints.CoordinateMap`), ``band`` (the
    :class:`~reference_solver.banded.Band` of the iteration matrices),
    ``mass`` (M, for products) and ``mass_band``, ``gravity`` (reduced
    generalized gravity forces, N), ``elastic``
    (:class:`~reference_solver.element.ElasticElements`), ``length_scale``
    (m, the longest beam), ``slope_coordinates`` (bool mask of the
    independent coordinates that are slopes), ``pair_elements`` and
    ``pair_still``: for each coordinate pair, an element at its node whose
    chord it turns with, and whether it does not turn at all.

    Ghost coordinates (:mod:`.constraints`) get a unit mass and a unit
    stiffness and no force: they stay exactly zero.
    """

    def __init__(self, problem: Problem):
        if not isinstance(problem, Problem):
            raise InvalidInput(f"problem must be a Problem, got {type(problem).__name__}")
        for load in problem.loads:
            if not isinstance(load, (SpringDamper, Moment, PointForce)):
                raise InvalidInput(f"loads: unsupported load {load!r}")
        self.problem = problem
        first_nodes, first_elements = problem.first_nodes(), problem.first_elements()

        def per_element(attribute):
            return np.concatenate([np.full(b.elements, getattr(b, attribute)) for b in problem.beams])

        starts = np.concatenate([first + np.arange(b.elements) for first, b in zip(first_nodes, problem.beams)])
        dofs = NODE_COORDINATES * starts[:, None] + np.arange(8)
        self._lengths = lengths = per_element("element_length")
        rho_a = per_element("mass_per_length")
        self.elastic = element.ElasticElements(per_element("axial_stiffness"), per_element("bending_stiffness"),
                                               lengths, per_element("stiffness_damping"))
        self._springs = [ld for ld in problem.loads if isinstance(ld, SpringDamper)]
        spring_dofs = [self._position_dofs(s.node_a) + self._position_dofs(s.node_b) for s in self._springs]
        # each node's element and its xi there (a beam's last node: the end of its last element)
        self._node_element = np.concatenate([first + np.minimum(np.arange(b.elements + 1), b.elements - 1)
                                             for first, b in zip(first_elements, problem.beams)])
        self._node_xi = np.concatenate([np.arange(b.elements + 1) == b.elements for b in problem.beams]) * 1.0

        couplings = [dofs] + [np.array([d]) for d in spring_dofs]
        self.map = narrow_band(coordinate_map(problem), couplings)
        self.n = n = self.map.size
        self.bodies = Bodies(problem, self.map, n)
        self.driven = JointRows([DrivenJoints(problem, self.map), BodyJoints(problem, self.map, self.bodies)])
        # Pairs stay whole in the band: a pair's two coordinates are coupled.
        self.band = Band(n, max(1, bandwidth(self.map, couplings)))
        self.length_scale = max(b.length for b in problem.beams)
        free = self.map.scale != 0.0
        self.slope_coordinates = np.zeros(n, dtype=bool)
        self.slope_coordinates[self.map.column[free]] = (np.nonzero(free)[0] % NODE_COORDINATES) >= 2
        self.slope_coordinates[self.bodies.angle_columns] = True   # dimensionless too

        # Elements: gather relative coordinates (G z + e0), scatter forces (T^T q), band positions.
        self._col, self._scale = self.map.column[dofs], self.map.scale[dofs]
        self._e0 = self.map.reference[dofs]
        self._e0_relative = element.relative_coordinates(self._e0)
        # G's rows have two terms at most, the coordinate's and, for r_A - r_O, r_O's negated
        # (weight 0 where there is none): G z = sum of z[columns] * weights over the first axis.
        own, start = np.zeros_like(self._scale), np.zeros_like(self._scale)
        own[:, 2:], start[:, 4:6] = self._scale[:, 2:], -self._scale[:, 0:2]
        self._gather_columns = np.stack([self._col, np.roll(self._col, 4, axis=1)]).reshape(2, -1)
        self._gather_weights = np.stack([own, start]).reshape(2, -1)
        self._k_index, self._k_weight = self._matrix_scatter(self._col, self._scale)
        # Band positions and weights of the four entries (0,0), (1,1), (0,1), (1,0) of each 2x2
        # block of the element matrices, for matrices in complex block form (element.matrix_blocks).
        k, m = np.meshgrid(np.arange(4), np.arange(4), indexing="ij")
        rows = 2 * k[..., None] + np.array([0, 1, 0, 1])
        cols = 2 * m[..., None] + np.array([0, 1, 1, 0])
        flat = (8 * rows + cols).reshape(-1)
        self._block_index = self._k_index.reshape(-1, 64)[:, flat].ravel()
        self._block_weight = self._k_weight.reshape(-1, 64)[:, flat].reshape(-1, 4, 4, 4)
        # For blocks (0, q): the real and imaginary part of each q (as floats) go to the entries
        # (0,0), (1,1) with weights w, -w and to (0,1), (1,0) with w, w.
        index = self._block_index.reshape(-1, 4, 4, 2, 2)
        self._turning_index = index.ravel()
        self._turning_weight = (self._block_weight.reshape(-1, 4, 4, 2, 2)
                                * np.array([[1.0, -1.0], [1.0, 1.0]])).reshape(-1, 2)
        # For blocks (p, 0): the real part to (0,0), (1,1) with w, w; the imaginary part to
        # (0,1), (1,0) with -w, w.
        self._fixed_weight = (self._block_weight.reshape(-1, 4, 4, 2, 2)
                              * np.array([[1.0, 1.0], [-1.0, 1.0]])).reshape(-1, 2)

        mass, gravity = element.mass_matrix(rho_a, lengths), element.gravity_forces(rho_a, lengths, problem.gravity)
        add_point_masses(problem, self._element_at, lengths, mass, gravity)
        #: the element mass matrices (point masses in them), shape (n_elements, 8, 8), and the absolute
        #: coordinates each element's rows belong to, shape (n_elements, 8)
        self.element_mass, self.element_dofs = mass, dofs
        self.mass_band = self.band.assemble(self._k_index, (mass * self._k_weight).ravel())
        ghosts = np.nonzero(self.map.ghost)[0]
        self.mass_band.ravel()[self.band.flat_index(ghosts, ghosts)] += 1.0
        columns, values = self.bodies.mass_diagonal()
        self.mass_band.ravel()[self.band.flat_index(columns, columns)] += values
        dense_mass = self.band.to_dense(self.mass_band)
        self.mass = operator(dense_mass)
        mass_factors = PositiveBand.of(dense_mass)
        if mass_factors is None:
            raise InvalidInput("mechanism: the reduced mass matrix is singular")
        self._mass_factors: PositiveBand = mass_factors
        self.gravity = self._scatter(gravity) + self.bodies.gravity()
        self._gravity_only = LoadState(self.gravity, np.zeros(0))

        # loads whose law scales a vector: point forces, and moments on bodies (on their rotation)
        self._point_forces = [ld for ld in problem.loads if isinstance(ld, PointForce)
                              or (isinstance(ld, Moment) and isinstance(ld.where, BodyPoint))]
        self._point_vectors = np.array([self._point_vector(k, ld) for k, ld in enumerate(self._point_forces)]
                                       ).reshape(-1, n)

        # Moments: the slopes r' = G z + s0 at their cross-sections, and their elements.
        self._moments = [ld for ld in problem.loads if isinstance(ld, Moment) and not isinstance(ld.where, BodyPoint)]
        at = [self._element_at(ld.where) for ld in self._moments]
        self._moment_elements = np.array([k for k, _ in at], dtype=int)
        self._moment_xi = np.array([xi for _, xi in at], dtype=float)
        km = self._moment_elements
        self._moment_slope = sx = element.slope_matrix(self._moment_xi, lengths[km])
        self._moment_op = (sx @ self._t_rows(self._col[km], self._scale[km])).reshape(-1, n)
        self._moment_s0 = np.einsum("mck,mk->mc", sx, self._e0[km]).ravel()
        # Q = G^T (M / |r'|^2) k x r', with k x (a, b) = (-b, a); as complex numbers
        # (M / |r'|^2) r' = M / conj(r').
        turn = np.kron(np.eye(len(at)), np.array([[0.0, -1.0], [1.0, 0.0]]))
        self._moment_force_op = (self._moment_op.T @ turn).copy()
        self._moment_scatter = self._matrix_scatter(self._col[km], self._scale[km])
        # Their stiffness (element.moment_stiffness) is Re w S^T E_re S + Im w S^T E_im S with
        # w = M / conj(r')^2, S the slope operator: bands of the two, shape (moments, 2, band).
        pattern = np.array([[[0.0, 1.0], [1.0, 0.0]], [[-1.0, 0.0], [0.0, 1.0]]])
        parts = np.einsum("mck,pcd,mdl->mpkl", sx, pattern, sx)
        index, weight = self._moment_scatter
        self._moment_bands = np.zeros((len(at), 2, self.band.shape[0] * n))
        for im in range(len(at)):
            for j in range(2):
                self._moment_bands[im, j] = self.band.assemble(index[64 * im:64 * (im + 1)],
                                                               (parts[im, j] * weight[im]).ravel()).ravel()

        # Each coordinate pair turns with the chord of an element at its node (pair_elements),
        # except those that do not turn (pair_still).
        self.pair_still = self.map.pair_node < 0
        self.pair_elements = self._node_element[np.where(self.pair_still, 0, self.map.pair_node)]

        self._ghost_band = self.band.from_dense(np.diag(self.map.ghost.astype(float)))
        k_spring, c_spring = np.zeros((n, n)), np.zeros((n, n))
        for spring, sdofs in zip(self._springs, spring_dofs):
            t = self.map.rows(sdofs)
            k4, c4 = element.spring_damper_matrices(spring.stiffness, spring.damping)
            k_spring += t.T @ k4 @ t
            c_spring += t.T @ c4 @ t
        self._spring_bands = (self.band.from_dense(k_spring), self.band.from_dense(c_spring))
        self._spring_k = operator(k_spring) if np.any(k_spring) else None
        self._spring_c = operator(c_spring) if np.any(c_spring) else None

    @property
    def damped(self) -> bool:
        """Whether any force depends on the velocities."""
        return self.elastic.damped or self._spring_c is not None

    # ------------------------------------------------------------ geometry
    @staticmethod
    def _position_dofs(node: Node) -> list:
        return [NODE_COORDINATES * node.index, NODE_COORDINATES * node.index + 1]

    def _element_at(self, where) -> tuple:
        """``(element index, xi)`` of a :class:`~.description.Node` or an :class:`~.description.ElementPoint`."""
        if isinstance(where, Node):
            return int(self._node_element[where.index]), float(self._node_xi[where.index])
        if isinstance(where, ElementPoint):
            return where.element, where.xi
        raise InvalidInput(f"load location must be a Node or an ElementPoint, got {where!r}")

    def _t_rows(self, col, scale):
        """Dense rows of T for element coordinates, shape ``col.shape + (n,)``."""
        rows = np.zeros(col.shape + (self.n,))
        np.put_along_axis(rows, col[..., None], scale[..., None], axis=-1)
        return rows

    def _matrix_scatter(self, col, scale):
        """Band positions and weights for scattering (k, 8, 8) element matrices.

        Entries on a fixed coordinate get weight 0 and a position on the diagonal.
        """
        free = scale != 0.0
        rows = np.where(free[:, :, None], col[:, :, None], col[:, None, :])
        cols = np.where(free[:, None, :], col[:, None, :], col[:, :, None])
        return (self.band.flat_index(rows, cols).ravel(),
                (scale[:, :, None] * scale[:, None, :]))

    def _scatter(self, element_vectors):
        """Reduced vector ``T^T q`` of per-element generalized forces (n_elements, 8)."""
        return np.bincount(self._col.ravel(), (element_vectors * self._scale).ravel(), self.n)

    def scatter_matrix(self) -> np.ndarray:
        """``T^T``, the dense (n, 8 n_elements) matrix of :meth:`_scatter`."""
        return self._t_rows(self._col, self._scale).reshape(-1, self.n).T.copy()

    def gather_matrix(self) -> np.ndarray:
        """``G``, the dense (8 n_elements, n) matrix of :meth:`_gathered`."""
        out = np.zeros((self._gather_columns.shape[1], self.n))
        np.add.at(out, (np.arange(out.shape[0]), self._gather_columns), self._gather_weights)
        return out

    def _gathered(self, z):
        """``G z``, the element coordinates relative to their nodes O for displacements (or velocities) ``z``,
        shape (n_elements, 8)."""
        terms = z.take(self._gather_columns)
        terms *= self._gather_weights
        return np.add(terms[0], terms[1]).reshape(-1, 8)

    def _point_vector(self, position: int, load):
        if isinstance(load.where, BodyPoint):
            return self.bodies.load_vector(position, load)
        k, xi = self._element_at(load.where)
        q = element.point_force(xi, self._lengths[k], load.vector)
        return np.bincount(self._col[k], q * self._scale[k], self.n)

    def _relative(self, z):
        gathered = self._gathered(z)
        gathered += self._e0_relative
        return gathered

    def element_coordinates(self, z):
        """Element coordinates (eq. 3) for independent coordinates ``z``, shape (n_elements, 8)."""
        return self._e0 + z[self._col] * self._scale

    def coordinates(self, z):
        """Absolute coordinates of all nodes, shape ``z.shape[:-1] + (n_nodes, 4)``."""
        q = self.map.absolute(z)
        return q.reshape(q.shape[:-1] + (-1, NODE_COORDINATES))

    def node_coordinates(self, z, node: int) -> np.ndarray:
        """Absolute ``[x, y, x', y']`` (m, dimensionless) of global node ``node`` for states ``z`` (samples, n),
        shape (samples, 4)."""
        rows = self._node_rows(node)
        return self.map.reference[rows] + np.asarray(z) @ self.map.rows(rows).T

    def node_velocities(self, v, node: int) -> np.ndarray:
        """``[vx, vy, vx', vy']`` (m/s, 1/s) of global node ``node`` for velocities ``v`` (samples, n)."""
        return np.asarray(v) @ self.map.rows(self._node_rows(node)).T

    @staticmethod
    def _node_rows(node: int) -> np.ndarray:
        return np.arange(NODE_COORDINATES * node, NODE_COORDINATES * (node + 1))

    # ------------------------------------------------------------ loads
    def laws(self) -> tuple:
        """The time laws of the point forces, then of the moments."""
        return tuple(ld.law for ld in self._point_forces) + tuple(ld.law for ld in self._moments)

    def pieces(self, t0: float, t1: float) -> tuple:
        """The smooth pieces of :meth:`laws` on the segment ``(t0, t1)`` (s) between jumps."""
        return pieces_on(self.laws(), t0, t1)

    def constant_pieces(self) -> tuple:
        """The laws' pieces, for a static solve; ValueError if a law is not constant."""
        for law in self.laws():
            if not law.constant:
                raise InvalidInput(f"loads: a static solve needs Constant laws, got {law.label}")
        return tuple(law.pieces[0] for law in self.laws())

    def unloaded(self) -> LoadState:
        """The :class:`LoadState` of no load at all (no gravity either): every law zero, so that the
        torques of forces at body points vanish too."""
        return LoadState(np.zeros(self.n), np.zeros(len(self._moments)), np.zeros(len(self._point_forces)))

    def loads_at(self, t: float, pieces: tuple, factor: float = 1.0) -> LoadState:
        """The :class:`LoadState` at time ``t`` (s) with smooth ``pieces``, scaled by ``factor``."""
        if not pieces and factor == 1.0:
            return self._gravity_only
        values = np.array([factor * float(p(t)) for p in pieces])
        nf = len(self._point_forces)
        constant = self.gravity if factor == 1.0 else factor * self.gravity
        if nf:
            constant = constant + values[:nf] @ self._point_vectors
        return LoadState(constant, values[nf:], values[:nf])

    def loads_over(self, times, pieces: tuple):
        """The :class:`LoadState` at each of ``times`` (s), one after the other, as
        :meth:`loads_at` (without a factor) gives them, the laws evaluated for many
        times at once."""
        if not pieces:
            yield from (self._gravity_only for _ in times)
            return
        nf = len(self._point_forces)
        times = np.asarray(times, dtype=float)
        for begin in range(0, len(times), LOAD_CHUNK):
            chunk = times[begin:begin + LOAD_CHUNK]
            values = np.stack([np.broadcast_to(np.asarray(p(chunk), dtype=float), chunk.shape)
                               for p in pieces], axis=1)
            moments = np.ascontiguousarray(values[:, nf:])
            if nf:
                constants = self.gravity + values[:, :nf] @ self._point_vectors
                yield from (LoadState(c, m, p) for c, m, p in zip(constants, moments, values[:, :nf]))
            else:
                yield from (LoadState(self.gravity, m) for m in moments)

    # ------------------------------------------------------------ forces
    def _velocities(self, v):
        return self._gathered(v) if self.elastic.damped else None

    def forces(self, z, v, load: LoadState):
        """Generalized forces ``F(z, v)`` (reduced, N and N m) under ``load``."""
        return self.forces_and_frames(z, v, load)[0]

    def forces_and_frames(self, z, v, load: LoadState, out=None):
        """``(F, u)``: the forces of :meth:`forces` (into ``out`` if given) and the elements' chord
        directions ``u = i_x + 1j i_y`` (shape (n_elements,))."""
        q, u = self.elastic.forces_relative(self._relative(z), self._velocities(v))
        f = np.subtract(load.constant, self._scatter(q), out=out)
        if len(load.moments):
            slope = (self._moment_op @ z + self._moment_s0).view(np.complex128)
            f += self._moment_force_op @ (load.moments / slope.conj()).view(float)
        if self._spring_k is not None:
            f -= self._spring_k @ z
            if self._spring_c is not None:
                f -= self._spring_c @ v
        torques = self.bodies.torque_terms(z, load.point_values)
        if torques is not None:
            np.add.at(f, torques[0], torques[1])
        return f, u

    def forces_and_tangent(self, z, v, load: LoadState, stiffness=1.0, damping=0.0):
        """``(F, J)``: the forces of :meth:`forces` and the band storage of
        ``J = stiffness K + damping C`` with ``K = -dF/dz`` and ``C = -dF/dv``."""
        f, p, q, u, rest = self._tangent(z, v, load, stiffness, damping)
        return f, self._assemble_blocks(p, q * (u * u)[:, None, None]) + rest

    def tangent_cache(self, z, v, load: LoadState, stiffness=1.0, damping=0.0):
        """``(F, J, cache, u)``: :meth:`forces_and_tangent`, what :meth:`turned_tangent`
        needs to turn J's element matrices with their chords later, and the chords."""
        f, p, q, u, rest = self._tangent(z, v, load, stiffness, damping)
        fixed = self._assemble_blocks(p, np.zeros_like(p)) + rest
        return f, fixed + self._assemble_turning(q * (u * u)[:, None, None]), (fixed, q), u

    def turned_tangent(self, cache, u):
        """J of :meth:`tangent_cache` with each element matrix turned to chord directions ``u``.

        The element matrices keep their values in the chord frame; the other terms
        (moments, springs) keep theirs.
        """
        fixed, q = cache
        return fixed + self._assemble_turning(q * (u * u)[:, None, None])

    def _assemble_blocks(self, p, q):
        """Band storage of element matrices in complex block form (element.matrix_blocks)."""
        entries = np.stack((p.real + q.real, p.real - q.real, q.imag - p.imag, p.imag + q.imag), axis=-1)
        return self.band.assemble(self._block_index, (entries * self._block_weight).ravel())

    def _assemble_turning(self, q):
        """Band storage of the element matrices with block form (0, q)."""
        values = np.ascontiguousarray(q).view(float).reshape(-1, 1) * self._turning_weight
        return self.band.assemble(self._turning_index, values.ravel())

    def _tangent(self, z, v, load, stiffness, damping):
        """Forces, the element part of J in block form (p, chord-frame q), the chords and
        the rest of J (band)."""
        rel = self._relative(z)
        f_el, p, q, u = self.elastic.tangent_blocks_relative(rel, self._velocities(v), stiffness, damping)
        f = load.constant - self._scatter(f_el)
        rest = stiffness * self._ghost_band
        if len(load.moments):
            km = self._moment_elements
            q_m, k_m = element.moment_forces(rel[km], self._moment_slope, load.moments)
            f += np.bincount(self._col[km].ravel(), (q_m * self._scale[km]).ravel(), self.n)
            index, weight = self._moment_scatter
            rest = rest + self.band.assemble(index, (stiffness * k_m * weight).ravel())
        torques = self.bodies.torque_terms(z, load.point_values)
        if torques is not None:
            np.add.at(f, torques[0], torques[1])
            rest = rest + self.band.assemble(self.band.flat_index(torques[0], torques[0]), stiffness * torques[2])
        if self._spring_k is not None:
            f -= self._spring_k @ z
            rest = rest + stiffness * self._spring_bands[0]
            if self._spring_c is not None:
                f -= self._spring_c @ v
                rest = rest + damping * self._spring_bands[1]
        return f, p, q, u, rest

    def coordinate_resolution(self):
        """Round-off resolution of each coordinate (m, dimensionless for slopes).

        Absolute coordinates resolve positions to ``eps R`` (R: the mechanism's
        extent) and so the strains of an element of length l to ``eps R / l``,
        which is what a slope is resolved to as far as the elastic forces go.
        """
        extent = np.abs(self.map.reference.reshape(-1, NODE_COORDINATES)[:, :2]).max() + self.length_scale
        return np.finfo(float).eps * extent * np.where(self.slope_coordinates, 1.0 / self._lengths.min(), 1.0)

    def stiffness_diagonal(self):
        """The diagonal of the tangent stiffness K in the reference configuration, unloaded."""
        zero = np.zeros(self.n)
        return self.forces_and_tangent(zero, zero, self.unloaded())[1][2 * self.band.bandwidth].copy()

    def accelerations(self, z, v, load: LoadState, out=None):
        """``M^-1 F(z, v)`` (m/s^2 and 1/s^2), into ``out`` (contiguous) if given."""
        return self._mass_factors.solve(self.forces_and_frames(z, v, load, out)[0], overwrite=True)

    def solve_mass(self, rhs):
        """``M^-1 rhs`` with the mass matrix factorised once (:class:`~reference_solver.banded.PositiveBand`)."""
        return self._mass_factors.solve(rhs)

    def constrained_accelerations(self, z, v, load: LoadState, rows):
        """Accelerations and multipliers with the rows kept with multipliers ``rows``
        (:class:`~reference_solver.driven.StackedRows`): ``M z'' + G^T lambda = F`` and
        ``G z'' = -velocity term``, the constraints' second derivative (rows linearised at ``z``)."""
        rows.update(z)
        free = self.accelerations(z, v, load)
        dx, d_lambda, _ = bordered_correction(self.solve_mass, rows, free, -rows.velocity_term(z, v))
        return dx, d_lambda

    def initial_velocities(self):
        """The independent velocities of the problem's initial motion (zero at rest), which
        should fit the joints: each independent coordinate takes the least-squares fit of
        the absolute velocities it moves, each body its ``velocity``."""
        wanted = np.concatenate([b.initial_velocities() for b in self.problem.beams]).ravel()
        weights = np.bincount(self.map.column, self.map.scale ** 2, self.n)
        out = np.bincount(self.map.column, self.map.scale * wanted, self.n) / np.where(weights > 0, weights, 1.0)
        for body, columns in zip(self.problem.bodies, self.map.body_columns):
            out[columns] = body.velocity
        return out

    # ------------------------------------------------------------ energy
    def energies(self, z, v) -> dict:
        """Kinetic, strain (elastic + springs) and gravity potential energy (J) of a state.

        The gravity potential is ``-m g . r_centre``, zero in the reference configuration.
        """
        z, v = np.asarray(z, dtype=float), np.asarray(v, dtype=float)
        strain = float(self.elastic.energy(self.element_coordinates(z)).sum())
        if self._spring_k is not None:
            strain += 0.5 * float(z @ (self._spring_k @ z))
        return {"kinetic": 0.5 * float(v @ (self.mass @ v)), "strain": strain,
                "gravity": -float(self.gravity @ z)}
