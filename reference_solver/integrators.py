"""Time integration of the reduced equations ``M z'' = F(z, z', t)``, from rest.

Two integrators share the same :class:`~reference_solver.assembly.System`:

- ``"generalized-alpha"`` (the default): fixed-step generalized-alpha of Chung
  & Hulbert (1993) with the parameters of its spectral radius at infinity,
  written in the form of Arnold & Bruls (2007), which satisfies the
  equations of motion at the end of every step.  Newton's method uses the
  analytic Jacobian ``M + beta' K + gamma' C``, kept factorised across
  steps as long as the iteration contracts fast enough (modified Newton).
- ``"Radau5"``: Radau IIA of three stages (order 5, L-stable) with error
  control (:mod:`.radau`, the design of Hairer & Wanner's RADAU5), on the
  second-order form with banded matrices ``lambda^2 M + lambda C + K``: its
  cost per step grows like the coordinates; its steps follow the motion's
  accuracy where the high modes are damped, but on an undamped mesh rung by a
  sudden load it must follow them too (docs/accuracy.md) (options ``rtol``,
  ``atol``, ``max_step``, ``first_step``; no driven joints or joints of rigid
  bodies);
- any :func:`scipy.integrate.solve_ivp` method on the first-order form, to
  check the former (the converged solutions' DOP853, error-controlled and of
  eighth order; SciPy's own ``"Radau"`` forms a dense Jacobian ``M^-1 K``).
  The explicit ones also run driven joints and joints of rigid bodies, their
  rows kept at their second derivative (index 1: they drift by the
  integrator's error alone; the largest violation at a segment's end is
  ``info["constraint_drift"]``), and mechanisms set moving; the implicit ones
  (their Jacobian has no rows with multipliers) do not.

Load laws that jump (eq. 46) are integrated piece by piece: each segment
between jumps is integrated with its own smooth law and starts with
accelerations consistent with it (the adaptive methods restart there).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .assembly import System
from .description import Integration
from .driven import StackedRows, bordered_correction
from .failure import InvalidInput, SolverFailure
from .lapack import routines
from .radau import Radau5
from .residual import Residual

#: The default method.
GENERALIZED_ALPHA = "generalized-alpha"
#: Radau IIA of order 5 on banded matrices (:mod:`.radau`).
RADAU5 = "Radau5"
#: solve_ivp methods that use the Jacobian.
IMPLICIT_METHODS = ("Radau", "LSODA")
#: solve_ivp methods accepted.
IVP_METHODS = IMPLICIT_METHODS + ("RK45", "RK23", "DOP853")
#: solve_ivp methods refused, with why: they report success on this system with a wrong answer.
REJECTED_METHODS = {"BDF": "solve_ivp's BDF reports success on the reference system with a wrong answer "
                           "(errors of 39-73 times the outputs' peaks, docs/performance.md); "
                           "use 'Radau' or 'LSODA'"}
#: Options of each kind of method, with defaults.
ALPHA_OPTIONS = {"max_newton_iterations": 25, "refresh_contraction": 0.25}
IVP_OPTIONS = ("rtol", "atol", "max_step", "first_step")
#: How a Newton iteration gets its iteration matrix: the stored one (turned with the
#: nodes), the stored element matrices turned to the current chords, or a fresh one.
STORED, TURNED, FRESH = 0, 1, 2
#: Newton corrections below this many times their round-off are accepted.
ROUNDOFF_FACTOR = 10.0


@dataclass
class Trajectory:
    """States at the sample times.

    times (s), positions ``z`` and velocities ``z'`` (independent coordinates),
    shape (len(times), n); steps taken, Newton iterations, solve_time (s, the
    integration alone) and further counters in ``info``.
    """

    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    steps: int
    newton_iterations: int
    solve_time: float
    info: dict = field(default_factory=dict)


@dataclass(frozen=True)
class AlphaParameters:
    """Generalized-alpha parameters (Chung & Hulbert 1993) of a spectral radius rho_inf in [0, 1]."""

    alpha_m: float
    alpha_f: float
    gamma: float
    beta: float

    @classmethod
    def from_spectral_radius(cls, rho: float) -> "AlphaParameters":
        if not 0.0 <= rho <= 1.0:
            raise InvalidInput(f"spectral_radius must lie in [0, 1], got {rho!r}")
        alpha_m = (2.0 * rho - 1.0) / (rho + 1.0)
        alpha_f = rho / (rho + 1.0)
        gamma = 0.5 - alpha_m + alpha_f
        return cls(alpha_m, alpha_f, gamma, 0.25 * (gamma + 0.5) ** 2)


def integrate(system: System, settings: Integration) -> Trajectory:
    """Integrate ``system`` from its initial state over ``[0, settings.t_end]`` (s).

    ``settings``: an :class:`~reference_solver.description.Integration`; its
    ``options["method"]`` selects ``"generalized-alpha"`` (default; options
    ``max_newton_iterations``, ``refresh_contraction``: the Newton contraction
    ratio above which the iteration matrix is refactorised), ``"Radau5"``
    (:mod:`reference_solver.radau`: error-controlled Radau IIA of order 5 on
    banded matrices; options ``rtol``, ``atol`` (defaults 1e-3, 1e-6, each
    component's tolerance ``atol + rtol |y|`` as solve_ivp's, transformed
    inside as RADAU5 does), ``max_step``, ``first_step`` (s); ``info`` counts
    ``steps``, ``rejected_steps``, ``newton_failures``, ``force_evaluations``,
    ``jacobian_evaluations``, ``jacobian_factorizations`` (each a real and a
    complex band LU) and ``newton_iterations``; it refuses driven joints and
    joints of rigid bodies) or a
    :func:`~scipy.integrate.solve_ivp` method (options ``rtol``, ``atol``,
    ``max_step``, ``first_step``).  Raises :class:`~reference_solver.failure.SolverFailure` on failure.
    """
    options = dict(settings.options)
    method = options.pop("method", GENERALIZED_ALPHA)
    if method == GENERALIZED_ALPHA:
        unknown = set(options) - set(ALPHA_OPTIONS)
        if unknown:
            raise InvalidInput(f"options: unknown generalized-alpha option(s) {sorted(unknown)}; "
                             f"allowed {sorted(ALPHA_OPTIONS)}")
        with np.errstate(all="ignore"):   # non-finite states are caught and reported
            return _GeneralizedAlpha(system, settings, {**ALPHA_OPTIONS, **options}).run()
    if method == RADAU5:
        if system.driven.count:
            raise InvalidInput(f"options: method {RADAU5!r} integrates mechanisms without driven joints or "
                             f"joints of rigid bodies (rows with multipliers); use an explicit solve_ivp "
                             f"method ({', '.join(m for m in IVP_METHODS if m not in IMPLICIT_METHODS)}) "
                             f"or {GENERALIZED_ALPHA!r}")
        solver = Radau5(system, options, settings.t_end)   # validates the options
        with np.errstate(all="ignore"):
            return _integrate_radau(system, settings, solver)
    if method in REJECTED_METHODS:
        raise InvalidInput(f"options: method {method!r} is not accepted: {REJECTED_METHODS[method]}")
    if method in IVP_METHODS:
        if method in IMPLICIT_METHODS and (system.driven.count or np.any(system.initial_velocities())):
            raise InvalidInput(f"options: method {method!r} integrates from rest without driven joints or "
                             f"joints of rigid bodies (its Jacobian has no rows with multipliers); use an "
                             f"explicit one ({', '.join(m for m in IVP_METHODS if m not in IMPLICIT_METHODS)}) "
                             f"or {GENERALIZED_ALPHA!r}")
        unknown = set(options) - set(IVP_OPTIONS)
        if unknown:
            raise InvalidInput(f"options: unknown solve_ivp option(s) {sorted(unknown)}; "
                             f"allowed {sorted(IVP_OPTIONS)}")
        with np.errstate(all="ignore"):
            return _integrate_ivp(system, settings, method, options)
    raise InvalidInput(f"options: method must be {GENERALIZED_ALPHA!r}, {RADAU5!r} or one of {IVP_METHODS}, "
                     f"got {method!r}")


def _segment_steps(system: System, settings) -> list:
    """``(first step, last step, t0, t1)`` of each segment between load jumps."""
    h = settings.step
    out = []
    for t0, t1 in system.problem.segments(settings.t_end):
        out.append((round(t0 / h), round(t1 / h), t0, t1))
    return out


def _sample_steps(settings) -> np.ndarray:
    return np.rint(settings.sample_times / settings.step).astype(int)


class _GeneralizedAlpha:
    """One fixed-step generalized-alpha run (see :func:`integrate`).

    Per step, with the accelerations ``x = z''_{n+1}`` as unknowns,
    ``z_{n+1} = z_base + beta' x`` and ``v_{n+1} = v_base + gamma' x``; Newton
    solves ``M x - F(z_{n+1}, v_{n+1}) = 0`` with ``J = M + beta' K + gamma' C``.
    A correction is accepted when it is below ``newton_tolerance`` times the
    accelerations it corrects (each measured by the change of the coordinates
    it makes over the step: positions in units of the longest beam, slopes as
    they are), or below the round-off floor of the forces.  Relative to the
    unknowns themselves, the criterion means the same at every stiffness; one
    relative to the step's change of the coordinates let modified Newton's
    slow contraction on very stiff beams pass for convergence (docs/limits.md).

    The state ``[z, v, a, z'']`` and the unknowns x live in the storage of a
    :class:`~reference_solver.residual.Residual`, which evaluates ``M x - F`` in
    place.
    """

    def __init__(self, system: System, settings, options):
        self.system, self.settings = system, settings
        self.max_iterations = int(options["max_newton_iterations"])
        if self.max_iterations < 1:
            raise InvalidInput(f"options: max_newton_iterations must be >= 1, got {self.max_iterations}")
        self.refresh = float(options["refresh_contraction"])
        if not 0.0 < self.refresh < 1.0:
            raise InvalidInput(f"options: refresh_contraction must lie in (0, 1), got {self.refresh}")
        p = self.p = AlphaParameters.from_spectral_radius(settings.spectral_radius)
        h = settings.step
        c_a = 1.0 / (1.0 - p.alpha_m)
        beta_x = h * h * p.beta * (1.0 - p.alpha_f) * c_a
        gamma_x = h * p.gamma * (1.0 - p.alpha_f) * c_a
        self.beta_x, self.gamma_x = beta_x, gamma_x
        # Before a step, the state [z, v, a] and x = z''_n (the predictor) give z_base,
        # v_base and a_base, the parts of z, v, a at the step's end that x does not change
        # (a_{n+1} = a_base + c_x x).
        shift = np.array([0.0, 0.0, -p.alpha_m * c_a, p.alpha_f * c_a])
        z_base = np.array([1.0, h, h * h * (0.5 - p.beta), 0.0]) + h * h * p.beta * shift
        v_base = np.array([0.0, 1.0, h * (1.0 - p.gamma), 0.0]) + h * p.gamma * shift
        self.before = np.array([z_base, v_base, shift])
        # After it, [z, v, a] = bases + coefficients x.
        self.coefficients = np.array([beta_x, gamma_x, (1.0 - p.alpha_f) * c_a])[:, None]
        # Weights of the Newton error: position corrections per length scale, slopes as they are.
        self.unit = np.where(system.slope_coordinates, 1.0, 1.0 / system.length_scale)
        self.error_unit = self.unit * beta_x
        self.tolerance = settings.newton_tolerance
        # Round-off floor: the elastic forces' round-off, |K_ii| times the coordinates'
        # resolution, moves the coordinates by beta' |K_ii| / J_ii times that resolution.
        stiff = beta_x * np.abs(system.stiffness_diagonal())
        moved = system.coordinate_resolution() * stiff / (system.mass_band[2 * system.band.bandwidth] + stiff)
        self.floor = ROUNDOFF_FACTOR * math.sqrt(float(np.dot(moved * moved, self.unit * self.unit)))
        n = system.n
        self.bases = np.zeros((3, n))
        self.residual = Residual(system, beta_x, gamma_x, rows_before=3, bases=self.bases[:2])
        self.residual_complex = self.residual.out.view(np.complex128)
        self.scratch = np.zeros(n)
        self.lu = self.pivots = self.cache = None
        self.frame = np.zeros(n // 2, dtype=complex)
        self.turn = np.ones(n // 2, dtype=complex)
        self.turn_back = np.ones(n // 2, dtype=complex)
        self.turning = False
        # rows with multipliers (driven joints, joints of bodies) at the step's time, multipliers, J^-1 G^T
        # (None when stale)
        self.rows: StackedRows | None = None
        self.multipliers, self.w = np.zeros(system.driven.count), None
        self.counters = {"jacobian_evaluations": 0, "jacobian_turns": 0, "jacobian_factorizations": 0,
                         "force_evaluations": 0, "newton_iterations": 0}

    def _refresh(self, level, t):
        """Refresh the iteration matrix at the unknowns to ``level`` (TURNED or FRESH)."""
        s, r = self.system, self.residual
        u = r.u
        if level == FRESH:
            band, self.cache = r.tangent()
            self.counters["jacobian_evaluations"] += 1
        else:
            band = s.turned_tangent(self.cache, u)
            self.counters["jacobian_turns"] += 1
        self.counters["jacobian_factorizations"] += 1
        band += s.mass_band
        factors = s.band.factor(band)
        if factors is None:
            raise SolverFailure(t, "singular iteration matrix")
        self.lu, self.pivots = factors
        self.w = None
        np.conjugate(u[s.pair_elements], out=self.frame)
        self.frame[s.pair_still] = 0.0
        self.turning = False

    def _turn(self, u):
        """Turn the stored factorisation with the chords ``u``: J ~ R J_0 R^T."""
        s = self.system
        np.multiply(u[s.pair_elements], self.frame, out=self.turn)
        self.turn += s.pair_still
        np.conjugate(self.turn, out=self.turn_back)
        self.turning = True
        self.w = None

    def _solve(self, vector):
        """``J^-1 vector`` with the stored, turned factorisation (a new array)."""
        rhs = np.array(vector, dtype=float)
        n, bandwidth = self.system.n, self.system.band.bandwidth
        if self.turning:
            rhs.view(np.complex128).__imul__(self.turn_back)
        out, info = routines()[1](self.lu, bandwidth, bandwidth, rhs, self.pivots, 0, n, self.lu.shape[0], n, 0)
        if self.turning:
            out.view(np.complex128).__imul__(self.turn)
        return out

    def _constrain(self, delta):
        """Turn Newton's correction ``delta = J^-1 r`` into that of the system bordered with the
        driven clamps' rows (in place), and correct their multipliers."""
        rows, r = self.rows, self.residual
        g = rows.violation(r.positions()) / self.beta_x
        corrected, d_lambda, self.w = bordered_correction(self._solve, rows, delta, g, self.w)
        delta[:] = corrected
        self.multipliers -= d_lambda

    def run(self) -> Trajectory:
        s, st, r = self.system, self.settings, self.residual
        n, h = s.n, st.step
        sample_steps = _sample_steps(st)
        zs = np.zeros((len(sample_steps), n))
        vs = np.zeros((len(sample_steps), n))
        state, x, bases, scratch = r.before, r.x, self.bases, self.scratch
        z, v, a = state
        before, coefficients, error_unit = self.before, self.coefficients, self.error_unit
        old = r.work[:4 * n].reshape(4, n)   # [z, v, a, x]
        start = time.perf_counter()
        samples = iter(enumerate(sample_steps[1:].tolist(), start=1))
        next_index, next_sample = next(samples, (0, -1))
        self.pending = FRESH
        v[:] = s.initial_velocities()
        vs[0] = v
        for first, last, t0, t1 in _segment_steps(s, st):
            pieces = s.pieces(t0, t1)
            if s.driven.count:
                driven = s.driven.pieces(t0, t1)
                x[:], self.multipliers = s.constrained_accelerations(z, v, s.loads_at(t0, pieces),
                                                                     s.driven.at(t0, driven, n))
            else:
                x[:] = s.accelerations(z, v, s.loads_at(t0, pieces))
            a[:] = x
            steps = range(first + 1, last + 1)
            for step, load in zip(steps, s.loads_over(np.array(steps) * h, pieces)):
                if s.driven.count:
                    self.rows, self.w = s.driven.at(step * h, driven, n), None
                np.dot(before, old, out=bases)
                r.start(load)
                np.multiply(x, error_unit, out=scratch)   # the predictor's accelerations
                self._newton(step * h, self.tolerance * math.sqrt(np.dot(scratch, scratch)) + self.floor)
                np.multiply(coefficients, x, out=state)
                state += bases[:3]
                if step == next_sample:
                    zs[next_index], vs[next_index] = z, v
                    next_index, next_sample = next(samples, (0, -1))
        solve_time = time.perf_counter() - start
        info = dict(self.counters, method=GENERALIZED_ALPHA, spectral_radius=st.spectral_radius)
        return Trajectory(sample_steps * h, zs, vs, st.steps, self.counters["newton_iterations"],
                          solve_time, info)

    def _newton(self, t, threshold):
        """Newton on the accelerations ``x`` (in place) for one step.

        The iteration matrix is reused across steps, turned with the nodes
        (J ~ R J_0 R^T, R the rotation of each node since J_0 was formed).  When
        a step needs more than two iterations, the next step starts by turning
        the element matrices to their current chords, and if that was not
        enough, by evaluating them afresh; within a step, a contraction ratio
        above ``refresh_contraction`` evaluates them afresh at once (so that far
        from the solution this is Newton's method proper).
        """
        r = self.residual
        x, evaluate, rhs_complex, scratch, error_unit = r.x, r.evaluate, self.residual_complex, self.scratch, \
            self.error_unit
        turn, turn_back, multiply, dot, sqrt = self.turn, self.turn_back, np.multiply, np.dot, math.sqrt
        n, bandwidth, dgbtrs = self.system.n, self.system.band.bandwidth, routines()[1]
        level, self.pending = self.pending, STORED
        refreshed, refreshes, previous = level, 0, math.inf
        for iteration in range(1, self.max_iterations + 1):
            rhs = evaluate()
            if self.rows is not None:
                if not self.rows.linear:   # re-linearised at the current coordinates (J^-1 G^T of the
                    self.rows.update(r.positions())   # step's first iteration kept: modified Newton)
                rhs += self.rows.matrix.T @ self.multipliers
            if level != STORED:
                self._refresh(level, t)
                refreshed, refreshes = max(refreshed, level), refreshes + 1
            elif iteration == 1:
                self._turn(r.u)
            lu = self.lu
            if self.turning:
                multiply(rhs_complex, turn_back, out=rhs_complex)
                delta, info = dgbtrs(lu, bandwidth, bandwidth, rhs, self.pivots, 0, n, lu.shape[0], n, 1)
                if delta is rhs:
                    multiply(rhs_complex, turn, out=rhs_complex)
                else:
                    delta.view(np.complex128).__imul__(turn)
            else:
                delta, info = dgbtrs(lu, bandwidth, bandwidth, rhs, self.pivots, 0, n, lu.shape[0], n, 1)
            if info != 0:
                raise SolverFailure(t, f"dgbtrs rejected argument {-info}")
            if self.rows is not None:
                self._constrain(delta)
            x -= delta
            multiply(delta, error_unit, out=scratch)
            error = sqrt(dot(scratch, scratch))
            if error <= threshold:
                if iteration > 2:
                    self.pending = (TURNED, FRESH, STORED)[refreshed]
                self.counters["newton_iterations"] += iteration
                self.counters["force_evaluations"] += iteration - refreshes
                return
            if not math.isfinite(error):
                raise SolverFailure(t, "non-finite state in the Newton iteration")
            ratio, previous = error / previous, error
            level = STORED
            if ratio > self.refresh:
                level, previous = FRESH, math.inf
        raise SolverFailure(t, f"Newton did not converge in {self.max_iterations} iterations "
                                         f"(last correction {error:.3g}, accepted {threshold:.3g})")


def _first_order_start(system: System, settings) -> tuple:
    """``(step, sample steps, samples, y0)`` of a run on the first-order form ``y = [z, z']``: the
    samples' storage (one row ``y`` per sample, the first the initial state ``y0``)."""
    sample_steps = _sample_steps(settings)
    out = np.zeros((len(sample_steps), 2 * system.n))
    y = np.concatenate([np.zeros(system.n), system.initial_velocities()])
    out[0] = y
    return settings.step, sample_steps, out, y


def _integrate_ivp(system: System, settings, method, options) -> Trajectory:
    """Integrate the first-order form ``y = [z, z']`` with a :func:`scipy.integrate.solve_ivp` method."""
    s, n = system, system.n
    h, sample_steps, out, y = _first_order_start(system, settings)
    counters = {"force_evaluations": 0, "jacobian_evaluations": 0, "lu_decompositions": 0}
    steps, drift = 0, 0.0
    start = time.perf_counter()
    for first, last, t0, t1 in _segment_steps(s, settings):
        pieces = s.pieces(t0, t1)
        driven = s.driven.pieces(t0, t1) if s.driven.count else None

        def rhs(t, y):
            load = s.loads_at(t, pieces)
            out = np.empty(2 * n)   # a new array: the integrator keeps some of them
            out[:n] = y[n:]
            if driven is None:
                s.accelerations(y[:n], y[n:], load, out[n:])
            else:   # the rows with multipliers at their second derivative (index 1): they drift by the
                # integrator's error alone, which its tolerance bounds (the violation is checked at the end)
                out[n:] = s.constrained_accelerations(y[:n], y[n:], load, s.driven.at(t, driven, n))[0]
            return out

        def jacobian(t, y):
            load = s.loads_at(t, pieces)
            jac = np.zeros((2 * n, 2 * n))
            jac[:n, n:] = np.eye(n)
            jac[n:, :n] = -s.solve_mass(s.band.to_dense(s.forces_and_tangent(y[:n], y[n:], load)[1]))
            if s.damped:
                c = s.forces_and_tangent(y[:n], y[n:], load, stiffness=0.0, damping=1.0)[1]
                jac[n:, n:] = -s.solve_mass(s.band.to_dense(c))
            return jac

        kwargs = {"jac": jacobian} if method in IMPLICIT_METHODS else {}
        import scipy.integrate  # only here: importing it is slow

        solver = getattr(scipy.integrate, method)(rhs, t0, y, t1, **kwargs, **options)
        # stepped here, each step's interpolant used for the samples it covers and dropped:
        # memory in proportion to the samples, not to the steps (millions on a fine mesh)
        wanted = np.flatnonzero((sample_steps > first) & (sample_steps <= last))
        at = 0
        while solver.status == "running":
            message = solver.step()
            if solver.status == "failed" or not np.all(np.isfinite(solver.y)):
                raise SolverFailure(float(solver.t), f"solve_ivp ({method}): {message or 'not finite'}")
            steps += 1
            done = at + int(np.searchsorted(sample_steps[wanted[at:]] * h, solver.t, side="right"))
            if done > at:
                times = np.clip(sample_steps[wanted[at:done]] * h, t0, t1)
                out[wanted[at:done]] = solver.dense_output()(times).T
                at = done
        out[wanted[at:]] = solver.y
        y = solver.y
        if driven is not None:
            violation = float(np.abs(s.driven.at(t1, driven, n).violation(y[:n])).max())
            drift = max(drift, violation)
        counters["force_evaluations"] += solver.nfev
        counters["jacobian_evaluations"] += solver.njev
        counters["lu_decompositions"] += solver.nlu
    solve_time = time.perf_counter() - start
    return Trajectory(sample_steps * h, out[:, :n], out[:, n:], steps, 0, solve_time,
                      dict(counters, method=method, jacobian_factorizations=counters["lu_decompositions"],
                           **({"constraint_drift": drift} if s.driven.count else {})))


def _integrate_radau(system: System, settings, solver: Radau5) -> Trajectory:
    """Integrate with :class:`~reference_solver.radau.Radau5`, segment by segment between the laws' jumps."""
    s, n = system, system.n
    h, sample_steps, out, y = _first_order_start(system, settings)
    start = time.perf_counter()
    for first, last, t0, t1 in _segment_steps(s, settings):
        wanted = np.flatnonzero((sample_steps > first) & (sample_steps <= last))
        times = np.clip(sample_steps[wanted] * h, t0, t1)
        rows = np.zeros((len(wanted), 2 * n))
        y = solver.segment(t0, t1, s.pieces(t0, t1), y, times, rows)
        out[wanted] = rows
    solve_time = time.perf_counter() - start
    counters = solver.counters
    return Trajectory(sample_steps * h, out[:, :n], out[:, n:], counters["steps"], counters["newton_iterations"],
                      solve_time, dict(counters, method=RADAU5, rtol=solver.rtol_requested,
                                       atol=solver.atol_requested))
