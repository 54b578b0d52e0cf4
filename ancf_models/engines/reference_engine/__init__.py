"""The reference engine: the independent NumPy/SciPy solver of :mod:`reference_solver`.

The solver knows nothing of this package: :mod:`.describe` turns the mechanism and the
settings into its plain description (:mod:`reference_solver.description`) and reads its
states back by NodeRef and BodyRef.
The joints are eliminated once (``q = q_ref + T z``), so the reduced mass
matrix is constant and factorised once; dynamics by fixed-step
generalized-alpha with the analytic Jacobian (or, with
``options["method"]``, ``"Radau5"``, error-controlled Radau IIA on banded matrices,
or a :func:`scipy.integrate.solve_ivp` method), statics by
Newton with load stepping.  Engine options: see
:func:`reference_solver.integrators.integrate` and
:func:`reference_solver.static.solve_static`.  It does not import Exudyn.

``newton_tolerance`` is relative to the unknowns: a Newton correction of the
accelerations is accepted when its norm (measured by the coordinates it moves
over the step: positions in units of the longest beam, slopes as they are) is
below the tolerance times that of the accelerations themselves (static: of the
load step's change of the coordinates), or below the round-off floor of the
elastic forces.  ``info`` counts ``jacobian_evaluations`` (fresh
analytic iteration matrices), ``jacobian_turns`` (stored element matrices
turned to the current chords), ``jacobian_factorizations`` and
``force_evaluations``.
"""
from __future__ import annotations

import numpy as np

from reference_solver import InvalidInput, SolverFailure
from reference_solver.assembly import System
from reference_solver.element import ElasticElements
from reference_solver.integrators import integrate
from reference_solver.linear import natural_modes
from reference_solver.spinning import spinning_modes, steady_state
from reference_solver.static import solve_static

from ...errors import BadInput, SimulationError
from ...model.kinematics import element_histories
from ...model.modes import bending_frequencies
from ...settings import StaticSettings
from ..base import Engine, EngineModes, EngineRun
from . import arithmetic
from .describe import describe, integration, load_stepping
from .profile import PROFILE
from .stretch import chord_stretch

#: The engine's name.
NAME = "reference"


class ReferenceEngine(Engine):
    """The reference engine (``name = "reference"``), see the module documentation."""

    name = NAME
    reports_velocities = True
    profile = PROFILE

    def arithmetic(self, result) -> dict:
        """See :meth:`ancf_models.engines.base.Engine.arithmetic`; the count:
        :mod:`ancf_models.engines.reference_engine.arithmetic`."""
        return arithmetic.arithmetic(result)

    def dynamic(self, mechanism, settings, nodes, velocities: bool = False) -> EngineRun:
        """Integrate from rest, 0 to ``settings.t_end``; report ``nodes`` at the sample times
        (and their velocities when ``velocities``), and in ``info["chord_stretch"]`` the stretch the
        element's chord-frame strains leave (:mod:`.stretch`)."""
        problem, numbers = describe(mechanism)
        with _failures(self.name):
            system = System(problem)
            run = integrate(system, integration(settings, mechanism))
        out = self._run(numbers.coordinates(system, run.positions, nodes), run.times, run)
        stretch = chord_stretch(mechanism, numbers.beam_nodes(system, run.positions), out.times)
        if stretch is not None:
            out.info["chord_stretch"] = stretch
        if velocities:
            out.velocities = numbers.velocities(system, run.positions, run.velocities, nodes)
        return out

    def static(self, mechanism, settings, nodes) -> EngineRun:
        """Equilibria at ``settings.load_factors()``; report ``nodes`` at each."""
        problem, numbers = describe(mechanism)
        with _failures(self.name):
            system = System(problem)
            path = solve_static(system, load_stepping(settings))
        return self._run(numbers.coordinates(system, path.positions, nodes), path.load_factors, path)

    def strain_energy(self, mechanism, coordinates: dict, options=None) -> np.ndarray:
        """Strain energy (J) per sample of the paper's element, eq. 12 (linear strains in
        each element's chord frame), from :class:`reference_solver.element.ElasticElements`."""
        total: np.ndarray | float = 0.0
        for placed in mechanism.beams:
            beam = placed.beam
            elastic = ElasticElements(axial_stiffness=beam.axial_stiffness, bending_stiffness=beam.bending_stiffness,
                                      length=beam.element_length, count=beam.elements)
            e = element_histories(coordinates, placed)
            total = total + np.array([elastic.energy(np.ascontiguousarray(sample)).sum() for sample in e])
        return np.asarray(total)

    def frequencies(self, mechanism, count: int = 3, options=None) -> np.ndarray:
        """See :meth:`ancf_models.engines.base.Engine.frequencies` (:func:`reference_solver.linear.natural_modes`)."""
        found = self.modes(mechanism, "reference", StaticSettings(options=dict(options or {})))
        return bending_frequencies(found.configuration, found.omega, found.shapes, count)

    def modes(self, mechanism, about: str, settings, spin: float = 0.0) -> EngineModes:
        """See :meth:`ancf_models.engines.base.Engine.modes`: the reduced mass matrix and the tangent
        stiffness (about a static equilibrium: at the end of :meth:`static`'s load path, under its
        loads) on the joints' eliminated coordinates (:func:`reference_solver.linear.natural_modes`);
        spinning: the steady state and the gyroscopic modes of :mod:`reference_solver.spinning`."""
        with _failures(self.name):
            system = System(describe(mechanism)[0])
            z, load, info = None, None, {}
            if about == "spin":
                z, iterations = steady_state(system, spin, load_stepping(settings))
                omega, shapes = spinning_modes(system, spin, z)
                return EngineModes(omega, shapes, system.coordinates(z), {"newton_iterations": iterations})
            if about == "static":
                path = solve_static(system, load_stepping(settings))
                z, load = path.positions[-1], system.loads_at(0.0, system.constant_pieces())
                info = {"load_steps": path.steps, "newton_iterations": path.newton_iterations}
            omega, shapes = natural_modes(system, z, load)
        configuration = system.coordinates(np.zeros(system.n) if z is None else z)
        return EngineModes(omega, shapes, configuration, info)

    def _run(self, coordinates, times, run) -> EngineRun:
        # non-finite values are caught by the integrator and, for every engine, by the api
        return EngineRun(times=np.asarray(times, dtype=float), coordinates=coordinates, steps=run.steps,
                         newton_iterations=run.newton_iterations, solve_time=run.solve_time,
                         info=dict(run.info))


class _failures:
    """Turn the solver's :class:`~reference_solver.SolverFailure` into a SimulationError of the engine
    ``name``, and its :class:`~reference_solver.InvalidInput` into the package's BadInput."""

    def __init__(self, name: str):
        self.name = name

    def __enter__(self):
        return self

    def __exit__(self, kind, error, traceback):
        if isinstance(error, SolverFailure):
            raise SimulationError(self.name, error.time, error.cause) from None
        if isinstance(error, InvalidInput):
            raise BadInput(str(error)) from None
        return False
