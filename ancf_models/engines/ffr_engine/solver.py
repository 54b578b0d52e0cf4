"""Time integration and statics of the floating-frame equations (:mod:`.system`).

Dynamics: fixed-step generalized-alpha (Chung & Hulbert 1993, in the form of
Arnold & Bruls 2007) at index 3: per step, Newton on the accelerations ``x``
and the multipliers ``lambda`` of

    r(z, v, x, lambda) = 0,     g(z) / beta' = 0,

with ``z = z_base + beta' x``, ``v = v_base + gamma' x``.  The iteration
matrix is the analytic Jacobian (:mod:`.jacobian`), factorised and kept across
steps while Newton contracts fast: its mass and joint part (which turns with
the bodies) is refreshed at the first iteration of a step after one that needed
more than :data:`KEPT_ITERATIONS` iterations; the whole matrix when a
correction shrinks by less than :data:`REFRESH_CONTRACTION` (at once) or a step
needed more than :data:`STALE_ITERATIONS` (for the next).  An iterate is
accepted when its position correction (in the units of ``FFRSystem.unit``) is
below ``newton_tolerance`` times the step's change of the coordinates (plus the
round-off floor :data:`ROUNDOFF`), or when the error that the contraction of
the last two corrections leaves (Hairer & Wanner, section IV.8) is below
:data:`KAPPA` times that.  Load laws
that jump are integrated piece by piece, each piece starting from
accelerations consistent with its law and with the constraints.

Statics: Newton on ``r(z, 0, 0, lambda) = 0``, ``g(z) = 0`` with load stepping,
the analytic Jacobian refreshed every iteration.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import lapack

from ...errors import SimulationError
from ...model.laws import segments
from .jacobian import assemble, iteration_matrix, kept_part, stiffness_and_damping
from .options import NAME, SMALL_ROTATION

#: A Newton correction that shrinks by less than this refreshes the iteration matrix.
REFRESH_CONTRACTION = 0.25
#: A step that needed more iterations than this refreshes the iteration matrix for the next.
STALE_ITERATIONS = 3
#: A step that needed more iterations than this refreshes the mass and joint part for the next.
KEPT_ITERATIONS = 1
#: The fraction of the tolerance that the error left by a contracting iteration may be
#: (Hairer & Wanner's kappa, section IV.8: 0.01 to 0.1).
KAPPA = 0.03
#: Newton corrections below this (in the units of ``FFRSystem.unit``) count as round-off.
ROUNDOFF = 1e-13


@dataclass(frozen=True)
class AlphaParameters:
    """Generalized-alpha parameters (Chung & Hulbert 1993) of a spectral radius rho_inf in [0, 1]."""

    alpha_m: float
    alpha_f: float
    gamma: float
    beta: float

    @classmethod
    def from_spectral_radius(cls, rho: float) -> "AlphaParameters":
        alpha_m = (2.0 * rho - 1.0) / (rho + 1.0)
        alpha_f = rho / (rho + 1.0)
        gamma = 0.5 - alpha_m + alpha_f
        return cls(alpha_m, alpha_f, gamma, 0.25 * (gamma + 0.5) ** 2)


@dataclass(eq=False)
class Trajectory:
    """States at the sample times: times (s, or load factors), positions ``z`` and velocities
    ``z'`` (samples, n), steps taken, Newton iterations, solve_time (s, the solver alone) and
    further counters in ``info``."""

    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    steps: int
    newton_iterations: int
    solve_time: float
    info: dict = field(default_factory=dict)


class _Matrix:
    """The factorised iteration matrix (LAPACK getrf/getrs)."""

    def __init__(self, counters: dict):
        self.counters, self.lu, self.pivots = counters, None, None

    def factor(self, matrix: np.ndarray, t: float) -> None:
        if not math.isfinite(matrix.sum()):   # a NaN or an infinity in it makes its sum one
            raise SimulationError(NAME, t, "non-finite iteration matrix")
        self.lu, self.pivots, info = lapack.dgetrf(matrix)
        self.counters["jacobian_evaluations"] += 1
        if info != 0:
            self.lu = None
            raise SimulationError(NAME, t, "singular iteration matrix (no equilibrium, or the joints "
                                           "leave a rigid motion free)")

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        return lapack.dgetrs(self.lu, self.pivots, rhs)[0]


def integrate(system, settings, max_iterations: int) -> Trajectory:
    """Integrate ``system`` (an :class:`~.system.FFRSystem`) from its initial state over
    ``[0, settings.t_end]`` (a :class:`~ancf_models.settings.RunSettings`)."""
    with np.errstate(all="ignore"):   # non-finite states are caught and reported
        return _Integrator(system, settings, max_iterations).run()


class _Integrator:
    def __init__(self, system, settings, max_iterations: int):
        self.system, self.settings, self.max_iterations = system, settings, max_iterations
        p = AlphaParameters.from_spectral_radius(settings.spectral_radius)
        h = settings.step
        c_a = 1.0 / (1.0 - p.alpha_m)
        beta_x = self.beta_x = h * h * p.beta * (1.0 - p.alpha_f) * c_a
        gamma_x = self.gamma_x = h * p.gamma * (1.0 - p.alpha_f) * c_a
        # the step's bases from [z, v, a, x] (x the last step's accelerations):
        # z_base = z + h v + za a + zx x, v_base = v + va a + vx x, and the predictor's change of z
        za = h * h * ((0.5 - p.beta) - p.beta * p.alpha_m * c_a)
        zx = h * h * p.beta * p.alpha_f * c_a
        va = h * ((1.0 - p.gamma) - p.gamma * p.alpha_m * c_a)
        vx = h * p.gamma * p.alpha_f * c_a
        self.before = np.array([[1.0, h, za, zx], [0.0, 1.0, va, vx], [0.0, h, za, zx + beta_x]])
        # after it: [z, v, a, x] = after @ [z, v, a, x] + last * x_new
        self.after = np.array([[1.0, h, za, zx], [0.0, 1.0, va, vx], [0.0, 0.0, -p.alpha_m * c_a, p.alpha_f * c_a],
                               [0.0, 0.0, 0.0, 0.0]])
        self.last = np.array([beta_x, gamma_x, (1.0 - p.alpha_f) * c_a, 1.0])[:, None]
        self.coefficients = np.array([beta_x, gamma_x, 1.0])[:, None]
        self.counters = {"jacobian_evaluations": 0, "newton_iterations": 0}
        self.matrix = _Matrix(self.counters)
        # stale: the whole iteration matrix is refreshed at the next iteration; turned: its mass and
        # joint part (which turns with the bodies) at the next step's first iteration
        self.stale, self.turned = True, True
        self.kept: np.ndarray | None = None    # the iteration matrix's part kept (jacobian.kept_part)
        self.error_unit = beta_x * system.unit

    def run(self) -> Trajectory:
        system, settings, h, n = self.system, self.settings, self.settings.step, self.system.n
        sample_steps = np.rint(settings.sample_times() / h).astype(int)
        zs, vs = np.zeros((len(sample_steps), n)), np.zeros((len(sample_steps), n))
        old, new = np.zeros((4, n)), np.zeros((4, n))
        old[0], old[1] = system.reference(), system.initial_velocities()
        zs[0], vs[0] = old[0], old[1]
        start = time.perf_counter()
        try:
            self._steps(old, new, zs, vs, sample_steps)
        except SimulationError as error:
            raise self._beyond(error, old[0]) from None
        except (ArithmeticError, ValueError) as error:   # math on non-finite states (inf, overflow)
            raise self._beyond(SimulationError(NAME, self.t, f"non-finite state ({error})"), old[0]) from None
        solve_time = time.perf_counter() - start
        system.check_deformation(zs, sample_steps * h)
        return Trajectory(sample_steps * h, zs, vs, settings.steps, self.counters["newton_iterations"], solve_time,
                          dict(self.counters, method="generalized-alpha", spectral_radius=settings.spectral_radius))

    def _beyond(self, error: SimulationError, z: np.ndarray) -> SimulationError:
        """``error``, saying so when the last state was outside the small-deformation range."""
        system = self.system
        small = system.small_deformation(system.largest_rotations(z[None]), np.array([error.time]), SMALL_ROTATION)
        if small["within"]:
            return error
        return SimulationError(NAME, error.time, f"{error.cause}; the elastic rotation had reached "
                               f"{small['elastic_rotation']:.2g} rad in beam {small['beam']!r}, beyond the "
                               f"small-deformation range of the linear modes ({SMALL_ROTATION:g} rad)")

    def _steps(self, old, new, zs, vs, sample_steps) -> None:
        system, settings, h, n = self.system, self.settings, self.settings.step, self.system.n
        sample, unit, tolerance = 1, system.unit, settings.newton_tolerance
        before, after, last = self.before, self.after, self.last
        self.t = 0.0
        for t0, t1 in segments(0.0, settings.t_end, system.mechanism.jump_times()):
            pieces, driven = system.pieces(t0, t1), system.points.driven_pieces(t0, t1)
            system.points.set_time(t0, driven)
            y = consistent_accelerations(system, old[0], old[1], system.load_values(t0, pieces), t0)
            old[2] = old[3] = y[:n]
            self.stale = True
            for step in range(round(t0 / h) + 1, round(t1 / h) + 1):
                t = self.t = step * h
                values = system.load_values(t, pieces)
                if driven:
                    system.points.set_time(t, driven)
                base = np.dot(before, old)
                change = base[2] * unit
                base[2] = 0.0      # the state's accelerations are x alone
                y = self._newton(base, y, values, tolerance * math.sqrt(float(np.dot(change, change))) + ROUNDOFF, t)
                np.dot(after, old, out=new)
                np.add(new, last * y[:n], out=old)
                if step == sample_steps[sample]:
                    zs[sample], vs[sample] = old[0], old[1]
                    sample += 1

    def _factor(self, values, t) -> None:
        """Factorise the iteration matrix at the residual's state (after the residual there): the
        mass and the joints afresh, the stiffness and damping part afresh when stale, else kept."""
        if self.stale or self.kept is None:
            dz, dv = stiffness_and_damping(self.system, self.system.equations.state, values)
            self.kept = kept_part(self.system, self.beta_x * dz + self.gamma_x * dv)
            self.stale = False
        self.matrix.factor(assemble(self.system, self.kept, self.beta_x), t)

    def _newton(self, base, y, values, threshold, t) -> np.ndarray:
        """Newton on ``y = [x, lambda]`` for one step from the bases ``[z_base, v_base, 0]``.

        An iterate is accepted when its correction is below ``threshold``, or, from the second
        iteration on, when the error left that the contraction ``Theta`` of the corrections
        implies, ``Theta / (1 - Theta)`` times the last correction, is below ``KAPPA``
        times it (Hairer & Wanner, section IV.8)."""
        equations, n = self.system.equations, self.system.n
        state, buffer = equations.state, equations.out
        error_unit, matrix = self.error_unit, self.matrix
        scale, coefficients = 1.0 / self.beta_x, self.coefficients
        y = y.copy()
        x, lam = y[:n], y[n:]
        previous = 0.0
        for iteration in range(1, self.max_iterations + 1):
            np.multiply(coefficients, x, out=state)
            state += base
            equations.evaluate(lam, values, 1.0, scale)
            if (iteration == 1 and self.turned) or self.stale:
                self._factor(values, t)
                self.turned = False
            delta = matrix.solve(buffer)
            y -= delta
            scaled = delta[:n] * error_unit
            error = math.sqrt(float(np.dot(scaled, scaled)))
            contraction = error / previous if previous else math.inf    # no estimate at a first iteration
            left = contraction * error / (1.0 - contraction) if contraction < 1.0 else math.inf
            if error <= threshold or left <= KAPPA * threshold:
                self.counters["newton_iterations"] += iteration
                if iteration > STALE_ITERATIONS:
                    self.stale = True
                elif iteration > KEPT_ITERATIONS:
                    self.turned = True
                return y
            if not math.isfinite(error):
                raise SimulationError(NAME, t, "non-finite state in the Newton iteration")
            if previous and contraction > REFRESH_CONTRACTION:
                self.stale, previous = True, 0.0
            else:
                previous = error
        raise SimulationError(NAME, t, f"Newton did not converge in {self.max_iterations} iterations "
                                       f"(last correction {error:.3g}, accepted {threshold:.3g})")


def consistent_accelerations(system, z, v, values, t: float) -> np.ndarray:
    """``[x, lambda]`` that satisfy the equations of motion and the second time derivative of
    the joints at ``(z, v)``: ``G x = -C gamma`` (and the driven joints' terms), by Newton (the
    geometric stiffness depends on the frames' accelerations and the multipliers)."""
    n, pts = system.n, system.points
    y = np.zeros(n + pts.rows)
    nb = system.nb
    turned = pts.spread @ np.exp(1j * z[2 * nb:3 * nb])
    short = pts.shortened(z[3 * nb:])
    local = pts.local_at(z[3 * nb:], short)
    e = pts.place @ z[:2 * nb].view(np.complex128) + turned * local
    rates = pts.rates(turned, local, short, v)
    target = (-(pts.constraints_conj @ pts.convective(turned, local, short, v)).real
              - pts.driven_terms(e, rates))
    jac = pts.gradient(pts.jacobian_at(turned, local, short))
    with np.errstate(all="ignore"):
        for _ in range(10):
            r = system.residual(system.state(z, v, y[:n]), y[n:], values)
            r[n:] = jac @ y[:n] - target
            matrix = iteration_matrix(system, system.state(z, v, y[:n]), y[n:], values, 1.0, 0.0, 0.0)
            delta = np.linalg.lstsq(matrix, r, rcond=None)[0]
            y -= delta
            if not np.all(np.isfinite(y)):
                raise SimulationError(NAME, t, "non-finite consistent accelerations")
            if np.abs(delta).max() <= 1e-12 * max(1.0, np.abs(y).max()):
                break
    return y


def solve_static(system, settings, max_iterations: int) -> Trajectory:
    """Equilibria at ``settings.load_factors()`` (a :class:`~ancf_models.settings.StaticSettings`),
    each load step starting from the one before; ``times`` of the result are the load factors."""
    pieces = system.constant_pieces()
    system.points.set_time(0.0, system.points.driven_pieces(0.0, 0.0))
    factors = settings.load_factors()
    n, k = system.n, system.points.rows
    z, lam, zero = system.reference(), np.zeros(k), np.zeros(n)
    out = np.zeros((len(factors), n))
    counters = {"jacobian_evaluations": 0, "newton_iterations": 0}
    matrix = _Matrix(counters)
    start = time.perf_counter()
    with np.errstate(all="ignore"):
        for index, factor in enumerate(factors):
            values = system.load_values(0.0, pieces, float(factor))
            z_start = z.copy()
            for _ in range(max_iterations):
                r = system.residual(system.state(z, zero, zero), lam, values, float(factor))
                matrix.factor(iteration_matrix(system, system.state(z, zero, zero), lam, values, float(factor), 1.0,
                                               0.0, inertia=False), float(factor))
                delta = matrix.solve(r)
                z, lam = z - delta[:n], lam - delta[n:]
                counters["newton_iterations"] += 1
                error = math.sqrt(float(np.sum((delta[:n] * system.unit) ** 2)))
                if not math.isfinite(error):
                    raise SimulationError(NAME, float(factor), "non-finite state in the Newton iteration")
                change = (z - z_start) * system.unit
                if error <= settings.newton_tolerance * math.sqrt(float(change @ change)) + ROUNDOFF:
                    break
            else:
                raise SimulationError(NAME, float(factor), f"Newton did not converge in {max_iterations} "
                                                           f"iterations (last correction {error:.3g})")
            out[index] = z
    solve_time = time.perf_counter() - start
    return Trajectory(factors, out, np.zeros_like(out), len(factors), counters["newton_iterations"], solve_time,
                      dict(counters))
