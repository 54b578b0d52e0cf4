"""Static equilibrium ``F(z) = 0`` of the reduced system, by Newton's method with load stepping.

Gravity and every load are scaled by the load factor ``lambda`` (1/N, 2/N,
... 1); each load step starts from the equilibrium of the one before.  The
tangent is the analytic ``K = -dF/dz`` (eq. 14's stiffness, the moments'
eq. 23 Jacobian, springs).  Only Constant load laws are accepted.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .assembly import System
from .description import LoadStepping
from .failure import InvalidInput, SolverFailure
from .integrators import ROUNDOFF_FACTOR

#: Options of a static solve, with defaults.
STATIC_OPTIONS = {"max_newton_iterations": 25}


@dataclass
class LoadPath:
    """Equilibria along the load path.

    load_factors (dimensionless), positions ``z`` at each (shape (k, n)), the
    number of load steps and Newton iterations, solve_time (s) and counters.
    """

    load_factors: np.ndarray
    positions: np.ndarray
    steps: int
    newton_iterations: int
    solve_time: float
    info: dict = field(default_factory=dict)


def solve_static(system: System, settings: LoadStepping) -> LoadPath:
    """Equilibria of ``system`` at ``settings.load_factors``.

    ``settings``: a :class:`~reference_solver.description.LoadStepping` (option
    ``max_newton_iterations``).  A Newton correction is accepted when its
    weighted norm (positions per length of the longest beam, slopes as they
    are) is below ``newton_tolerance`` times that of the load step's change,
    or below the round-off floor.  Raises SolverFailure (``time`` = the load
    factor) on a singular tangent or no convergence.
    """
    with np.errstate(all="ignore"):   # non-finite states are caught and reported
        return _solve(system, settings)


def _solve(system: System, settings: LoadStepping) -> LoadPath:
    unknown = set(settings.options) - set(STATIC_OPTIONS)
    if unknown:
        raise InvalidInput(f"options: unknown static option(s) {sorted(unknown)}; allowed {sorted(STATIC_OPTIONS)}")
    max_iterations = int({**STATIC_OPTIONS, **settings.options}["max_newton_iterations"])
    if max_iterations < 1:
        raise InvalidInput(f"options: max_newton_iterations must be >= 1, got {max_iterations}")
    if system.problem.bodies:
        raise InvalidInput("a static solve of a mechanism with rigid bodies is not supported by the reference "
                         "engine (their joints are rows with multipliers); solve it dynamically, or with the "
                         "exudyn engine")
    pieces = system.constant_pieces()
    n = system.n
    unit = np.where(system.slope_coordinates, 1.0, 1.0 / system.length_scale)
    weights = unit * unit
    floor = ROUNDOFF_FACTOR * math.sqrt(float(np.dot(system.coordinate_resolution() ** 2, weights)))
    factors = settings.load_factors
    out = np.zeros((len(factors), n))
    z, zero = np.zeros(n), np.zeros(n)
    iterations = 0
    start = time.perf_counter()
    for k, factor in enumerate(factors):
        load = system.loads_at(0.0, pieces, float(factor))
        z_start = z.copy()
        for _ in range(max_iterations):
            f, tangent = system.forces_and_tangent(z, zero, load)
            lu = system.band.factor(tangent)
            if lu is None:
                raise SolverFailure(float(factor), "singular tangent stiffness")
            delta = system.band.solve(lu, f)
            z += delta
            iterations += 1
            error = math.sqrt(float(np.dot(delta * delta, weights)))
            if not math.isfinite(error):
                raise SolverFailure(float(factor), "non-finite state in the Newton iteration")
            change = z - z_start
            if error <= settings.newton_tolerance * math.sqrt(float(np.dot(change * change, weights))) + floor:
                break
        else:
            raise SolverFailure(float(factor), f"Newton did not converge in {max_iterations} "
                                                         f"iterations (last correction {error:.3g})")
        out[k] = z
    solve_time = time.perf_counter() - start
    return LoadPath(factors, out, len(factors), iterations, solve_time,
                    {"jacobian_evaluations": iterations, "jacobian_factorizations": iterations})
