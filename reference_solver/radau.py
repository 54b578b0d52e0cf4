"""Radau IIA of three stages (order 5, stiffly accurate, L-stable) with error control, on the
second-order form of ``M z'' = F(z, z', t)`` and banded linear algebra.

The design is Hairer & Wanner's RADAU5 (Solving Ordinary Differential Equations II, 2nd ed.,
sect. IV.8, and their Fortran code of 1996): simplified Newton on the collocation system,
transformed with ``T`` so that ``T^-1 A^-1 T`` is the real eigenvalue ``gamma`` and the
complex pair ``alpha +- i beta`` of the inverse Runge-Kutta matrix; the embedded error
estimate ``(gamma/h I - J)^-1 (f(y0) + sum e_k Z_k / h)`` (re-estimated once after a
rejection); the step-size control with Gustafsson's predictive controller; the Jacobian
kept while Newton contracts fast (rate <= 1e-3) and the factorisations and the step kept
while the proposed step is within [1, 1.2] times the current one; the tolerances
transformed as RADAU5 does (``rtol' = 0.1 rtol^(2/3)``, ``atol' = atol rtol' / rtol``), for
its third-order estimate makes the error of its fifth-order solution scale with the tolerance.

The state is ``y = (z, v)`` with ``f(y) = (v, M^-1 F)`` and
``J = [[0, I], [-M^-1 K, -M^-1 C]]`` (``K = -dF/dz``, ``C = -dF/dv``,
:meth:`~reference_solver.assembly.System.forces_and_tangent`).  Each Newton solve
``(lambda I - J) (a, b) = (r1, r2)`` (``lambda = gamma / h`` real, ``(alpha + i beta) / h``
complex) is, with its second block row multiplied by ``M``,

    (lambda^2 M + lambda C + K) a = M r2 + (lambda M + C) r1,     b = lambda a - r1,

one banded ``n x n`` matrix of the mass matrix's band (LAPACK ``dgbtrf``/``zgbtrf``), and
``M r2`` is formed from the forces themselves: nowhere is ``M^-1`` applied in the
iteration, so a step costs a number of operations proportional to the coordinates.
The steps follow the motion's accuracy, not the mesh's highest frequency, which
L-stability damps.

Dense output: the collocation polynomial of each step (degree 3).
"""
from __future__ import annotations

import math

import numpy as np

from .assembly import System
from .banded import Band
from .failure import InvalidInput, SolverFailure
from .lapack import complex_routines, routines

S6 = math.sqrt(6.0)
#: The nodes of Radau IIA (3 stages).
NODES = np.array([(4.0 - S6) / 10.0, (4.0 + S6) / 10.0, 1.0])
#: The error estimate's weights of the stage increments (times 1/h).
ERROR_WEIGHTS = np.array([-13.0 - 7.0 * S6, -13.0 + 7.0 * S6, -1.0]) / 3.0
#: The real eigenvalue gamma and the complex one alpha - i beta of the inverse of the Runge-Kutta matrix.
MU_REAL = 3.0 + 3.0 ** (2.0 / 3.0) - 3.0 ** (1.0 / 3.0)
MU_COMPLEX = 3.0 + 0.5 * (3.0 ** (1.0 / 3.0) - 3.0 ** (2.0 / 3.0)) - 0.5j * (3.0 ** (5.0 / 6.0) + 3.0 ** (7.0 / 6.0))
#: The transformation (Hairer & Wanner's T and T^-1): stage increments Z = T W.
T = np.array([[0.09443876248897524, -0.14125529502095421, 0.03002919410514742],
              [0.25021312296533332, 0.20412935229379994, -0.38294211275726192],
              [1.0, 1.0, 0.0]])
TI = np.array([[4.17871859155190428, 0.32768282076106237, 0.52337644549944951],
               [-4.17871859155190428, -0.32768282076106237, 0.47662355450055044],
               [0.50287263494578682, -2.57192694985560522, 0.59603920482822492]])
TI_REAL, TI_COMPLEX = TI[0], TI[1] + 1j * TI[2]
#: The collocation polynomial: y(t0 + x h) = y0 + sum_j (P^T Z)_j x^(j+1).
P = np.array([[13.0 / 3.0 + 7.0 * S6 / 3.0, -23.0 / 3.0 - 22.0 * S6 / 3.0, 10.0 / 3.0 + 5.0 * S6],
              [13.0 / 3.0 - 7.0 * S6 / 3.0, -23.0 / 3.0 + 22.0 * S6 / 3.0, 10.0 / 3.0 - 5.0 * S6],
              [1.0 / 3.0, -8.0 / 3.0, 10.0 / 3.0]])

#: Newton iterations per step (RADAU5's NIT).
MAX_NEWTON = 7
#: Safety factor of the step-size control; bounds of the step's change h_new / h.
SAFETY, SHRINK_MOST, GROW_MOST = 0.9, 0.2, 8.0
#: A Jacobian is kept while Newton's contraction rate stays below this (RADAU5's THET).
KEEP_JACOBIAN = 1e-3
#: The step and its factorisations are kept while the proposed step is within these times the current one.
KEEP_STEP = (1.0, 1.2)
#: Consecutive singular iteration matrices before giving up.
MAX_SINGULAR = 5
#: A step below this many times the round-off of the time is a step-size underflow.
UNDERFLOW = 10.0
EPS = np.finfo(float).eps

#: Options, with defaults (solve_ivp's meanings and defaults of rtol and atol).
OPTIONS = {"rtol": 1e-3, "atol": 1e-6, "max_step": math.inf, "first_step": None}

CONVERGED, SLOW, FAILED = 0, 1, 2


def _positive(name, value, allow_infinite=False):
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise InvalidInput(f"options: {name} must be a positive number, got {value!r}") from None
    if not (value > 0.0 and (math.isfinite(value) or allow_infinite)):
        raise InvalidInput(f"options: {name} must be a positive number, got {value!r}")
    return value


def _rms(x) -> float:
    return math.sqrt(float(np.vdot(x, x).real) / x.size)


class Radau5:
    """One run of Radau IIA (see the module documentation) on a :class:`System` without rows with
    multipliers; ``options`` as :data:`OPTIONS` (validated here), ``t_end`` (s) the run's end."""

    def __init__(self, system: System, options: dict, t_end: float):
        unknown = set(options) - set(OPTIONS)
        if unknown:
            raise InvalidInput(f"options: unknown Radau5 option(s) {sorted(unknown)}; allowed {sorted(OPTIONS)}")
        options = {**OPTIONS, **options}
        rtol, atol = _positive("rtol", options["rtol"]), _positive("atol", options["atol"])
        if not 100.0 * EPS <= rtol < 1.0:
            raise InvalidInput(f"options: rtol must lie in [{100.0 * EPS:.3g}, 1), got {rtol!r}")
        self.max_step = _positive("max_step", options["max_step"], allow_infinite=True)
        self.first_step = None if options["first_step"] is None else _positive("first_step", options["first_step"])
        self.rtol_requested, self.atol_requested = rtol, atol
        # RADAU5's transformation of the tolerances, and its Newton tolerance
        self.rtol = 0.1 * rtol ** (2.0 / 3.0)
        self.atol = self.rtol * atol / rtol
        self.newton_tolerance = max(10.0 * EPS / self.rtol, min(0.03, math.sqrt(self.rtol)))
        self.system, self.t_end = system, float(t_end)
        self.n = n = system.n
        band: Band = system.band
        self.bandwidth = band.bandwidth
        self.damped = system.damped
        self.mass, self.mass_band = system.mass, system.mass_band
        self.dgbtrf, self.dgbtrs = routines()
        self.zgbtrf, self.zgbtrs = complex_routines()
        self.stiffness: np.ndarray | None = None
        self.damping: np.ndarray | None = None
        self.lu_real: tuple | None = None
        self.lu_complex: tuple | None = None
        self.lam, self.lam_c = 0.0, 0j
        self.h_floor = UNDERFLOW * EPS
        self.faccon = 1.0
        self.counters = {"steps": 0, "rejected_steps": 0, "newton_failures": 0, "force_evaluations": 0,
                         "jacobian_evaluations": 0, "jacobian_factorizations": 0, "newton_iterations": 0}
        self._pieces: tuple = ()
        self.time = 0.0
        self._dW = np.zeros((3, 2 * n))

    # ------------------------------------------------------------ the pieces of a step
    def _forces(self, t, y):
        """``F(z, v)`` at time ``t`` (s) on the current segment."""
        self.counters["force_evaluations"] += 1
        s, n = self.system, self.n
        return s.forces(y[:n], y[n:], s.loads_at(t, self._pieces))

    def _jacobian(self, t, y):
        """Evaluate ``K`` (and ``C``, if damped) at ``(t, y)``."""
        s, n = self.system, self.n
        load = s.loads_at(t, self._pieces)
        self.stiffness = s.forces_and_tangent(y[:n], y[n:], load)[1]
        if self.damped:
            self.damping = s.forces_and_tangent(y[:n], y[n:], load, stiffness=0.0, damping=1.0)[1]
        self.counters["jacobian_evaluations"] += 1

    def _factor(self, h) -> bool:
        """Factorise ``lambda^2 M + lambda C + K`` for both eigenvalues at step ``h``; False if singular."""
        self.counters["jacobian_factorizations"] += 1
        b, mass, stiffness = self.bandwidth, self.mass_band, self.stiffness
        lam = MU_REAL / h
        matrix = lam * lam * mass + stiffness
        if self.damped:
            matrix += lam * self.damping
        lu, piv, info = self.dgbtrf(matrix, b, b, overwrite_ab=1)
        lam_c = MU_COMPLEX / h
        matrix_c = (lam_c * lam_c) * mass + stiffness
        if self.damped:
            matrix_c += lam_c * self.damping
        lu_c, piv_c, info_c = self.zgbtrf(matrix_c, b, b, overwrite_ab=1)
        if info != 0 or info_c != 0:
            self.lu_real = self.lu_complex = None
            return False
        self.lu_real, self.lu_complex = (lu, piv), (lu_c, piv_c)
        self.lam, self.lam_c = lam, lam_c
        return True

    def _band_product(self, ab, x):
        """``A x`` for the band storage ``ab`` of ``A``."""
        b, n = self.bandwidth, self.n
        out = np.zeros(n, dtype=np.result_type(ab, x))
        for k in range(-b, b + 1):   # the diagonal of A[j + k, j], stored at ab[2 b + k, j]
            row = ab[2 * b + k]
            if k >= 0:
                out[k:] += row[:n - k] * x[:n - k]
            else:
                out[:n + k] += row[-k:] * x[-k:]
        return out

    def _mass_product(self, x):
        """``M x``; a complex ``x`` as its real and imaginary parts (NumPy's products of a real matrix
        with a complex vector do not use BLAS)."""
        if x.dtype.kind != "c":
            return self.mass @ x
        parts = np.ascontiguousarray(self.mass @ x.view(float).reshape(self.n, 2))
        return parts.view(complex).reshape(self.n)

    def _solve(self, lam, forces, r1, r_velocity, complex_):
        """``(a, b)`` of ``(lambda I - J)(a, b) = (r1, r2)`` where ``M r2 = forces - lambda M r_velocity``
        (the velocity part given as the forces and a part to multiply by M, so that M^-1 is never
        needed): ``(lambda^2 M + lambda C + K) a = forces + M lambda (r1 - r_velocity) + C r1``."""
        rhs = forces + lam * self._mass_product(r1 - r_velocity)
        if self.damped:
            rhs = rhs + self._band_product(self.damping, r1)
        b = self.bandwidth
        if complex_:
            lu, piv = self.lu_complex
            a, info = self.zgbtrs(lu, b, b, np.asarray(rhs, dtype=complex), piv)
        else:
            lu, piv = self.lu_real
            a, info = self.dgbtrs(lu, b, b, rhs, piv)
        if info != 0:
            raise SolverFailure(self.time, f"Radau5: band solve rejected argument {-info}")
        return a, lam * a - r1

    def _newton(self, t, y, h, Z, scale):
        """Simplified Newton on the stage increments ``Z`` (3, 2n): ``(status, Z, iterations, theta, factor)``;
        status CONVERGED, SLOW (the step to retry times ``factor``) or FAILED (with a cause in ``factor``)."""
        n, tol = self.n, self.newton_tolerance
        W = TI @ Z
        faccon = max(self.faccon, EPS) ** 0.8
        theta, dynold, thqold = KEEP_JACOBIAN, 0.0, 0.0
        lam, lam_c = self.lam, self.lam_c
        dW = self._dW
        forces = np.empty((3, n))
        for newt in range(1, MAX_NEWTON + 1):
            stages = y + Z
            for k in range(3):
                forces[k] = self._forces(t + NODES[k] * h, stages[k])
            self.counters["newton_iterations"] += 1
            if not np.all(np.isfinite(forces)):
                return FAILED, Z, newt, theta, "non-finite forces in the Newton iteration"
            velocities = stages[:, n:]
            a, b = self._solve(lam, TI_REAL @ forces, TI_REAL @ velocities - lam * W[0, :n], W[0, n:], False)
            dW[0, :n], dW[0, n:] = a, b
            w_c = W[1] + 1j * W[2]
            a, b = self._solve(lam_c, TI_COMPLEX @ forces, TI_COMPLEX @ velocities - lam_c * w_c[:n], w_c[n:], True)
            dW[1, :n], dW[1, n:], dW[2, :n], dW[2, n:] = a.real, b.real, a.imag, b.imag
            dyno = _rms(dW / scale)
            if not math.isfinite(dyno):
                return FAILED, Z, newt, theta, "non-finite Newton correction"
            if 1 < newt < MAX_NEWTON:
                thq = dyno / dynold
                theta = thq if newt == 2 else math.sqrt(thq * thqold)
                thqold = thq
                if theta >= 0.99:
                    return FAILED, Z, newt, theta, f"Newton diverged (contraction {theta:.3g})"
                faccon = theta / (1.0 - theta)
                dyth = faccon * dyno * theta ** (MAX_NEWTON - 1 - newt) / tol
                if dyth >= 1.0:   # it would not converge in time: retry with a smaller step
                    qnewt = max(1e-4, min(20.0, dyth))
                    self.faccon = faccon
                    return SLOW, Z, newt, theta, 0.8 * qnewt ** (-1.0 / (4.0 + MAX_NEWTON - 1 - newt))
            dynold = max(dyno, EPS)
            W += dW
            Z = T @ W
            if faccon * dyno <= tol:
                self.faccon = faccon
                return CONVERGED, Z, newt, theta, None
        return FAILED, Z, MAX_NEWTON, theta, f"Newton did not converge in {MAX_NEWTON} iterations"

    def _error(self, t, y, h, Z, forces0, scale, refine):
        """The embedded error estimate (scaled norm), re-estimated with one more evaluation if
        ``refine`` and it exceeds 1."""
        n = self.n
        ze = ERROR_WEIGHTS @ Z / h
        # (lambda I - J) e = f(y0) + ze: r1 = v0 + ze_z and M r2 = F0 + M ze_v, i.e. r_velocity = -ze_v / lambda
        a, b = self._solve(self.lam, forces0, y[n:] + ze[:n], -ze[n:] / self.lam, False)
        error = np.concatenate([a, b])
        norm = max(_rms(error / scale), 1e-10)
        if norm >= 1.0 and refine:
            shifted = y + error
            forces1 = self._forces(t, shifted)
            a, b = self._solve(self.lam, forces1, shifted[n:] + ze[:n], -ze[n:] / self.lam, False)
            norm = max(_rms(np.concatenate([a, b]) / scale), 1e-10)
        return norm if math.isfinite(norm) else math.inf

    def _initial_step(self, t0, y, forces0, span):
        """Hairer, Norsett & Wanner's starting step (as solve_ivp's), for the estimate's order 3."""
        n = self.n
        f0 = np.concatenate([y[n:], self.system.solve_mass(forces0)])
        scale = self.atol + np.abs(y) * self.rtol
        d0, d1 = _rms(y / scale), _rms(f0 / scale)
        h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
        h0 = min(h0, span)
        y1 = y + h0 * f0
        f1 = np.concatenate([y1[n:], self.system.solve_mass(self._forces(t0 + h0, y1))])
        d2 = _rms((f1 - f0) / scale) / h0
        if not math.isfinite(d2):
            return h0
        h1 = max(1e-6, 1e-3 * h0) if max(d1, d2) <= 1e-15 else (0.01 / max(d1, d2)) ** 0.25
        return min(100.0 * h0, h1)

    # ------------------------------------------------------------ a segment
    def segment(self, t0, t1, pieces, y, times, out):
        """Integrate from ``y`` at ``t0`` to ``t1`` (s) with the laws' smooth ``pieces``; the states at
        ``times`` (increasing, within ``[t0, t1]``) into the rows of ``out``.  Returns the state at ``t1``."""
        self._pieces = pieces
        c = self.counters
        n = self.n
        y = np.array(y, dtype=float)
        t, span = t0, t1 - t0
        forces0 = self._forces(t, y)
        if not np.all(np.isfinite(forces0)):
            raise SolverFailure(t, "Radau5: non-finite forces")
        h = self.first_step or self._initial_step(t, y, forces0, span)
        h = min(h, self.max_step)
        last = False
        if t + 1.0001 * h >= t1:
            h, last = t1 - t, True
        first, reject, fresh_jacobian = True, False, False
        need_jacobian = need_factor = True
        h_accepted = error_accepted = None
        previous = None          # (P^T Z, h) of the last accepted step, for the predictor
        singular, cause, theta = 0, "", KEEP_JACOBIAN
        at = 0
        powers = np.arange(1, 4)
        while True:
            if need_jacobian:
                self._jacobian(t, y)
                fresh_jacobian, need_jacobian, need_factor = True, False, True
            if not h > self.h_floor * max(abs(t), self.t_end, 1e-300):
                after = f" after {cause}" if cause else ""
                raise SolverFailure(t, f"Radau5: step size underflow (h = {h:.3g} s){after}")
            if need_factor:
                need_factor = False
                if not self._factor(h):
                    singular += 1
                    if singular >= MAX_SINGULAR:
                        raise SolverFailure(t, f"Radau5: iteration matrix singular {singular} times in a row")
                    h, reject, last, cause = 0.5 * h, True, False, "a singular iteration matrix"
                    need_factor, need_jacobian = True, not fresh_jacobian
                    continue
                singular = 0
            t_new = t1 if last else t + h
            self.time = t
            scale = self.atol + self.rtol * np.abs(y)
            if first or previous is None:
                Z = np.zeros((3, 2 * n))
            else:
                coefficients, h_old = previous
                x = 1.0 + NODES * (h / h_old)
                Z = (x[:, None] ** powers - 1.0) @ coefficients
            status, Z, iterations, theta, detail = self._newton(t, y, h, Z, scale)
            if status != CONVERGED:
                c["newton_failures"] += 1
                factor = 0.5 if status == FAILED else detail
                cause = detail if status == FAILED else "slow Newton convergence"
                h, reject, last = factor * h, True, False
                need_factor, need_jacobian = True, not fresh_jacobian
                continue
            error = self._error(t, y, h, Z, forces0, scale, first or reject)
            fac = min(SAFETY, SAFETY * (1 + 2 * MAX_NEWTON) / (iterations + 2 * MAX_NEWTON))
            quot = max(1.0 / GROW_MOST, min(1.0 / SHRINK_MOST, error ** 0.25 / fac))
            h_new = h / quot
            if error < 1.0:
                if h_accepted is not None:   # Gustafsson's predictive controller
                    gus = (h_accepted / h) * (error * error / error_accepted) ** 0.25 / SAFETY
                    quot = max(quot, max(1.0 / GROW_MOST, min(1.0 / SHRINK_MOST, gus)))
                    h_new = h / quot
                h_accepted, error_accepted = h, max(1e-2, error)
                y_new = y + Z[2]
                if not np.all(np.isfinite(y_new)):
                    raise SolverFailure(t_new, "Radau5: non-finite state")
                coefficients = P.T @ Z
                done = at + int(np.searchsorted(times[at:], t_new, side="right"))
                if done > at:
                    x = (times[at:done] - t) / h
                    out[at:done] = y + (x[:, None] ** powers) @ coefficients
                    if last:
                        out[at:done][times[at:done] >= t1] = y_new
                    at = done
                previous = (coefficients, h)
                c["steps"] += 1
                t, y = t_new, y_new
                first, fresh_jacobian, cause = False, False, ""
                if last:
                    out[at:] = y
                    return y
                forces0 = self._forces(t, y)
                if not np.all(np.isfinite(forces0)):
                    raise SolverFailure(t, "Radau5: non-finite forces")
                h_new = min(h_new, self.max_step)
                if reject:
                    h_new = min(h_new, h)
                reject = False
                if t + h_new / KEEP_STEP[0] >= t1:
                    h, last = t1 - t, True
                else:
                    ratio = h_new / h
                    if theta <= KEEP_JACOBIAN and KEEP_STEP[0] <= ratio <= KEEP_STEP[1]:
                        continue   # the same step, Jacobian and factorisations
                    h = h_new
                need_factor = True
                need_jacobian = theta > KEEP_JACOBIAN
            else:
                c["rejected_steps"] += 1
                reject, last, cause = True, False, f"error estimate {error:.3g} of the tolerance"
                h = 0.1 * h if first else h_new
                need_factor, need_jacobian = True, not fresh_jacobian
