"""The reference engine: the independent NumPy/SciPy solver of :mod:`reference_solver`.

The joints are eliminated once (``q = q_ref + T z``), so the reduced mass
matrix is constant and factorised once; dynamics by fixed-step
generalized-alpha with the analytic Jacobian (or, with
``options["method"]``, a :func:`scipy.integrate.solve_ivp` method), statics by
Newton with load stepping.  Engine options: see
:func:`reference_solver.integrators.integrate` and
:func:`reference_solver.static.solve_static`.  It does not import Exudyn.

``newton_tolerance`` is relative to the step: a Newton correction is
accepted when its norm (positions in units of the longest beam, slopes as
they are) is below the tolerance times that of the coordinates' change over
the time step (static: over the load step), or below the round-off floor of
the elastic forces.  ``info`` counts ``jacobian_evaluations`` (fresh
analytic iteration matrices), ``jacobian_turns`` (stored element matrices
turned to the current chords), ``jacobian_factorizations`` and
``force_evaluations``.
"""
from __future__ import annotations

import numpy as np

from reference_solver.assembly import System
from reference_solver.integrators import ENGINE, integrate
from reference_solver.static import solve_static

from .base import EngineRun


class ReferenceEngine:
    """The reference engine (``name = "reference"``), see the module documentation."""

    name = ENGINE
    reports_velocities = True

    def dynamic(self, mechanism, settings, nodes, velocities: bool = False) -> EngineRun:
        """Integrate from rest, 0 to ``settings.t_end``; report ``nodes`` at the sample times
        (and their velocities in ``info["velocities"]`` when ``velocities``)."""
        system = System(mechanism)
        run = integrate(system, settings)
        out = self._run(system, run.times, run.positions, nodes, run)
        if velocities:
            out.info["velocities"] = system.node_velocities(run.velocities, nodes)
        return out

    def static(self, mechanism, settings, nodes) -> EngineRun:
        """Equilibria at ``settings.load_factors()``; report ``nodes`` at each."""
        system = System(mechanism)
        path = solve_static(system, settings)
        return self._run(system, path.load_factors, path.positions, nodes, path)

    def _run(self, system, times, positions, nodes, run) -> EngineRun:
        # non-finite values are caught by the integrator and, for every engine, by the api
        coordinates = system.node_coordinates(positions, nodes)
        return EngineRun(times=np.asarray(times, dtype=float), coordinates=coordinates, steps=run.steps,
                         newton_iterations=run.newton_iterations, solve_time=run.solve_time,
                         info=dict(run.info))
