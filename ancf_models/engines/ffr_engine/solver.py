"""Time integration and statics of the floating-frame equations (:mod:`.system`).

Dynamics: fixed-step generalized-alpha (Chung & Hulbert 1993, in the form of
Arnold & Bruls 2007) at index 3: per step, Newton on the accelerations ``x``
and the multipliers ``lambda`` of

    M(z) x - F(z, v, x) + G^T lambda = 0,     g(z) / beta' = 0,

with ``z = z_base + beta' x``, ``v = v_base + gamma' x``.  The iteration
matrix ``[[dr/dx, G^T], [G, 0]]`` has ``dr/dx`` by forward differences (a
few dozen coordinates) and is kept across steps while Newton contracts fast
(modified Newton); an iteration that contracts slowly refreshes it.  Load
laws that jump are integrated piece by piece, each piece starting from
accelerations consistent with its law and with the constraints.

Statics: Newton on ``F(z) = G^T lambda``, ``g(z) = 0`` with load stepping.
"""
from __future__ import annotations

import math
import time
import warnings
from collections.abc import Callable

import numpy as np
import scipy.linalg

from reference_solver.integrators import AlphaParameters, Trajectory

from ...errors import SimulationError
from ...model.laws import segments
from .options import NAME

#: A Newton iteration whose correction shrinks by less than this refreshes the iteration matrix.
REFRESH_CONTRACTION = 0.25
#: A step that needed more iterations than this refreshes the iteration matrix for the next.
STALE_ITERATIONS = 3
#: Newton corrections below this (in the units of ``FFRSystem.unit``) count as round-off.
ROUNDOFF = 1e-13


class _Newton:
    """Newton's method on ``y = [x, lambda]`` with a reused, refreshed iteration matrix.

    ``approximate(x)`` gives a cheap approximation of ``dr/dx``; when Newton
    contracts slowly with it, ``dr/dx`` is formed by forward differences instead.
    """

    def __init__(self, system, max_iterations: int, counters: dict):
        self.system, self.max_iterations, self.counters = system, max_iterations, counters
        self.lu, self.exact = None, False
        self.approximate: Callable[[np.ndarray], np.ndarray] | None = None

    def jacobian(self, residual, x, lam, g_jac, t):
        """The iteration matrix at ``x``: ``dr/dx`` (approximate, or by forward differences),
        ``G`` below (the constraint rows of ``residual`` are scaled so that their derivative is G)."""
        n, k = len(x), len(lam)
        out = np.zeros((n + k, n + k))
        if self.exact or self.approximate is None:
            r0 = residual(x, lam)[0]
            for j in range(n):
                step = 1e-7 * max(1.0, abs(x[j]))
                shifted = x.copy()
                shifted[j] += step
                out[:n, j] = (residual(shifted, lam)[0] - r0) / step
            self.counters["jacobian_evaluations"] += 1
        else:
            out[:n, :n] = self.approximate(x)
            self.counters["jacobian_approximations"] += 1
        out[:n, n:] = g_jac.T
        out[n:, :n] = g_jac
        with warnings.catch_warnings():
            warnings.simplefilter("error", scipy.linalg.LinAlgWarning)
            try:
                self.lu = scipy.linalg.lu_factor(out, check_finite=False)
            except scipy.linalg.LinAlgWarning:
                raise SimulationError(NAME, t, "singular iteration matrix (no equilibrium, or the joints "
                                               "leave a rigid motion free)") from None

    def solve(self, residual, x, lam, beta, scale, threshold, t):
        """Iterate until the position change ``beta dx`` (weighted by ``scale``) is below
        ``threshold``; returns ``(x, lam)``.  ``residual(x, lam) -> (r, g, G)``."""
        previous = math.inf
        for iteration in range(1, self.max_iterations + 1):
            r, g, g_jac = residual(x, lam)
            if not (np.all(np.isfinite(r)) and np.all(np.isfinite(g_jac))):
                raise SimulationError(NAME, t, "non-finite forces in the Newton iteration")
            if self.lu is None:
                self.jacobian(residual, x, lam, g_jac, t)
            delta = scipy.linalg.lu_solve(self.lu, np.concatenate([r, g]), check_finite=False)
            x = x - delta[:len(x)]
            lam = lam - delta[len(x):]
            error = math.sqrt(float(np.sum((beta * delta[:len(x)] * scale) ** 2)))
            self.counters["newton_iterations"] += 1
            if not math.isfinite(error):
                raise SimulationError(NAME, t, "non-finite state in the Newton iteration")
            if error <= threshold:
                if iteration > STALE_ITERATIONS:
                    self.lu = None
                else:
                    self.exact = False
                return x, lam
            if error > REFRESH_CONTRACTION * previous:
                self.lu, self.exact = None, self.exact or iteration > STALE_ITERATIONS
            previous = error
        raise SimulationError(NAME, t, f"Newton did not converge in {self.max_iterations} iterations "
                                       f"(last correction {error:.3g}, accepted {threshold:.3g})")


def integrate(system, settings, max_iterations: int) -> Trajectory:
    """Integrate ``system`` (an :class:`~.system.FFRSystem`) from rest over
    ``[0, settings.t_end]`` (a :class:`~ancf_models.settings.RunSettings`)."""
    with np.errstate(all="ignore"):   # non-finite states are caught and reported
        return _integrate(system, settings, max_iterations)


def _integrate(system, settings, max_iterations: int) -> Trajectory:
    p = AlphaParameters.from_spectral_radius(settings.spectral_radius)
    h, n = settings.step, system.n
    c_a = 1.0 / (1.0 - p.alpha_m)
    beta_x = h * h * p.beta * (1.0 - p.alpha_f) * c_a
    gamma_x = h * p.gamma * (1.0 - p.alpha_f) * c_a
    sample_steps = np.rint(settings.sample_times() / h).astype(int)
    zs, vs = np.zeros((len(sample_steps), n)), np.zeros((len(sample_steps), n))
    z, v = system.reference(), system.initial_velocities()
    zs[0], vs[0] = z, v
    counters = {"jacobian_evaluations": 0, "jacobian_approximations": 0, "newton_iterations": 0}
    newton = _Newton(system, max_iterations, counters)
    scale = system.unit
    sample = 1
    start = time.perf_counter()
    for t0, t1 in segments(0.0, settings.t_end, system.mechanism.jump_times()):
        pieces, driven = system.pieces(t0, t1), system.driven_pieces(t0, t1)
        system.set_time(t0, driven)
        x, lam = system.consistent_accelerations(z, v, system.load_values(t0, pieces))
        a = x.copy()
        newton.lu = None
        for step in range(round(t0 / h) + 1, round(t1 / h) + 1):
            t = step * h
            values = system.load_values(t, pieces)
            system.set_time(t, driven)
            shift = (p.alpha_f * x - p.alpha_m * a) * c_a
            z_base = z + h * v + h * h * ((0.5 - p.beta) * a + p.beta * shift)
            v_base = v + h * ((1.0 - p.gamma) * a + p.gamma * shift)

            def residual(xx, ll):
                r, g, g_jac = system.residual(z_base + beta_x * xx, v_base + gamma_x * xx, xx, ll, values)
                return r, g / beta_x, g_jac

            newton.approximate = lambda xx: system.iteration_matrix(z_base + beta_x * xx, v_base + gamma_x * xx,
                                                                   beta_x)
            change = (z_base + beta_x * x - z) * scale
            threshold = settings.newton_tolerance * math.sqrt(float(change @ change)) + ROUNDOFF
            x_new, lam = newton.solve(residual, x, lam, beta_x, scale, threshold, t)
            a = (p.alpha_f * x - p.alpha_m * a + (1.0 - p.alpha_f) * x_new) * c_a
            x = x_new
            z, v = z_base + beta_x * x, v_base + gamma_x * x
            system.check_deformation(z, t)
            if sample < len(sample_steps) and step == sample_steps[sample]:
                zs[sample], vs[sample] = z, v
                sample += 1
    solve_time = time.perf_counter() - start
    return Trajectory(sample_steps * h, zs, vs, settings.steps, counters["newton_iterations"], solve_time,
                      dict(counters, method="generalized-alpha", spectral_radius=settings.spectral_radius))


def solve_static(system, settings, max_iterations: int) -> Trajectory:
    """Equilibria at ``settings.load_factors()`` (a :class:`~ancf_models.settings.StaticSettings`),
    each load step starting from the one before; ``times`` of the result are the load factors."""
    pieces = system.constant_pieces()
    system.set_time(0.0, system.driven_pieces(0.0, 0.0))
    factors = settings.load_factors()
    n, k = system.n, len(system.constraints)
    z, lam, zero = system.reference(), np.zeros(k), np.zeros(n)
    out = np.zeros((len(factors), n))
    counters = {"jacobian_evaluations": 0, "jacobian_approximations": 0, "newton_iterations": 0}
    newton = _Newton(system, max_iterations, counters)
    start = time.perf_counter()
    with np.errstate(all="ignore"):
        for index, factor in enumerate(factors):
            values = system.load_values(0.0, pieces, float(factor))
            z_start = z.copy()

            def residual(zz, ll):
                r, g, g_jac = system.residual(zz, zero, zero, ll, values, float(factor))
                return r, g, g_jac

            newton.lu = None
            z, lam = _static_step(newton, residual, z, lam, system.unit, settings.newton_tolerance, z_start,
                                  float(factor))
            out[index] = z
    solve_time = time.perf_counter() - start
    return Trajectory(factors, out, np.zeros_like(out), len(factors), counters["newton_iterations"], solve_time,
                      dict(counters))


def _static_step(newton, residual, z, lam, scale, tolerance, z_start, factor):
    """Full Newton for one load step: the iteration matrix is refreshed every iteration."""
    for _ in range(newton.max_iterations):
        r, g, g_jac = residual(z, lam)
        if not (np.all(np.isfinite(r)) and np.all(np.isfinite(g_jac))):
            raise SimulationError(NAME, factor, "non-finite forces in the Newton iteration")
        newton.jacobian(residual, z, lam, g_jac, factor)
        delta = scipy.linalg.lu_solve(newton.lu, np.concatenate([r, g]), check_finite=False)
        z, lam = z - delta[:len(z)], lam - delta[len(z):]
        newton.counters["newton_iterations"] += 1
        error = math.sqrt(float(np.sum((delta[:len(z)] * scale) ** 2)))
        if not math.isfinite(error):
            raise SimulationError(NAME, factor, "non-finite state in the Newton iteration")
        change = (z - z_start) * scale
        if error <= tolerance * math.sqrt(float(change @ change)) + ROUNDOFF:
            return z, lam
    raise SimulationError(NAME, factor, f"Newton did not converge in {newton.max_iterations} iterations "
                                        f"(last correction {error:.3g})")
