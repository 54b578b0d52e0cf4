"""Running a built mechanism: Exudyn's generalized-alpha (``SolveDynamic``) or an explicit
solver, and ``SolveStatic``, behind the engine contract.

Adaptive steps are off (a shrunken step would be silent: the run fails loudly
instead), the step count and finiteness are checked after every segment, and
load laws that jump are integrated piece by piece with a restart at each jump.
While Exudyn solves, its console output is switched off, so that a failure
surfaces only as one :class:`~ancf_models.errors.SimulationError` line.
"""
from __future__ import annotations

import contextlib
import re
import time

import exudyn as exu
import numpy as np
from exudyn.solver import ComputeODE2Eigenvalues

from ...errors import BadInput, SimulationError
from ...model import laws
from ...model.mechanism import Mechanism
from ...model.modes import bending_frequencies
from ...settings import StaticSettings
from ..base import Engine, EngineModes, EngineRun
from . import arithmetic
from .build import build, set_constant_loads, set_piece
from .energy import cable_strain_energy
from .options import (
    EXUDYN_ABSOLUTE_TOLERANCE,
    NAME,
    default_penalty_stiffness,
    engine_options,
    newton_criterion,
    round_off_tolerance,
)
from .profile import PROFILE


def _solver_settings(options: dict) -> "exu.SimulationSettings":
    """Simulation settings with nothing switched on that the run does not need."""
    ss = exu.SimulationSettings()
    ss.solution.file.write = False
    ss.solution.sensors.writeHeader = False
    ss.show.computationTime = False
    ss.show.globalTimers = False
    ss.show.statistics = False
    ss.parallel.numberOfThreads = 1
    ss.linearSolver.solverType = (exu.LinearSolverType.EigenSparse if options["linear_solver"] == "sparse"
                                    else exu.LinearSolverType.EXUdense)
    ss.timeIntegration.verboseMode = 0
    ss.staticSolver.verboseMode = 0
    return ss


def dynamic_settings(mechanism: Mechanism, settings, options: dict) -> "exu.SimulationSettings":
    """Exudyn's simulation settings for a dynamic run of ``mechanism`` as the engine makes them:
    nothing switched on that the run does not need, no adaptive step (a shrunken step would be
    silent), the spectral radius and Newton tolerances of ``settings`` (a RunSettings) and
    ``options`` (checked engine options; the Newton criterion :func:`.options.newton_criterion`), the
    absolute tolerance of the "force" criterion scaled to the round-off of the elastic forces.  Times
    and the number of steps are set per segment by the caller."""
    ss = _solver_settings(options)
    ti = ss.timeIntegration
    ti.adaptiveStep = False
    ti.generalizedAlpha.spectralRadius = settings.spectral_radius
    ti.newton.relativeTolerance = settings.newton_tolerance
    ti.newton.useModifiedNewton = options["modified_newton"]
    residual, update = newton_criterion(mechanism, settings.step, options)
    ti.newton.modifiedNewtonJacUpdatePerStep = update == "step"
    increment = residual == "increment"
    ti.newton.residualMode = 1 if increment else 0
    ti.newton.absoluteTolerance = options["newton_absolute_tolerance"] or (
        EXUDYN_ABSOLUTE_TOLERANCE if increment else max(EXUDYN_ABSOLUTE_TOLERANCE, round_off_tolerance(mechanism)))
    return ss


def _restart_from_current(mbs) -> None:
    """Make the current state the initial state of the next solve."""
    sd = mbs.systemData
    current, initial = exu.ConfigurationType.Current, exu.ConfigurationType.Initial
    sd.SetODE2Coordinates(sd.GetODE2Coordinates(configuration=current), configuration=initial)
    sd.SetODE2Coordinates_t(sd.GetODE2Coordinates_t(configuration=current), configuration=initial)
    sd.SetAECoordinates(sd.GetAECoordinates(configuration=current), configuration=initial)


@contextlib.contextmanager
def _quiet():
    """Switch Exudyn's console output off (its failure banner included) for a solve."""
    before = exu.config.printToConsole
    exu.config.printToConsole = False
    try:
        yield
    finally:
        exu.config.printToConsole = before


def _cause(error: Exception) -> str:
    """An Exudyn exception as one line, without its pointer into our source."""
    text = re.sub(r"\[Python file [^\]]*\]", "", str(error))
    return f"{type(error).__name__}: {' '.join(text.split())}"


def _first_non_finite(rows: dict, default: float) -> float:
    """Earliest sample time (s) of sensor ``rows`` holding a non-finite value, else ``default``."""
    first = default
    for chunks in rows.values():
        data = np.concatenate(chunks)
        bad = ~np.all(np.isfinite(data[:, 1:]), axis=1)
        if bad.any():
            first = min(first, float(data[np.argmax(bad), 0]))
    return first


class ExudynEngine(Engine):
    """Exudyn's ``ObjectANCFCable2D`` behind the engine contract (see the package documentation)."""

    name = NAME
    #: Dynamic runs report nodal velocities when asked (``velocities=True``).
    reports_velocities = True
    profile = PROFILE

    def arithmetic(self, result) -> dict:
        """See :meth:`ancf_models.engines.base.Engine.arithmetic`; the count:
        :mod:`ancf_models.engines.exudyn_engine.arithmetic`."""
        return arithmetic.arithmetic(result)

    def dynamic(self, mechanism: Mechanism, settings, nodes, velocities: bool = False) -> EngineRun:
        """See :meth:`ancf_models.engines.base.Engine.dynamic`.

        With ``velocities``, :attr:`~ancf_models.engines.base.EngineRun.velocities` maps each of ``nodes`` to its
        velocities ``[vx, vy, vx', vy']`` (m/s, 1/s) per sample, shape (len(times), 4) (a body to the rate of
        its frame).  :attr:`~ancf_models.engines.base.EngineRun.info` holds ``jacobians`` (Jacobian
        evaluations in total) and, under generalized-alpha, ``newton_criterion``
        (:func:`.options.newton_criterion`).
        """
        options = engine_options(settings.options)
        settings.check_jumps(mechanism.jump_times())
        explicit = options["solver"] != "generalized-alpha"
        penalty = None
        if explicit:
            penalty = options["penalty_stiffness"] or default_penalty_stiffness(mechanism)
        model = build(mechanism, nodes, options["reduced_integration"], penalty, velocities)
        mbs = model.mbs
        solve_args = {"solverType": getattr(exu.DynamicSolverType, options["solver"])} if explicit else {}
        ss = dynamic_settings(mechanism, settings, options)
        ti = ss.timeIntegration

        sample_times = settings.sample_times()
        pieces = laws.segments(0.0, settings.t_end, mechanism.jump_times())
        aligned = all(np.isclose(t0 / settings.sample, round(t0 / settings.sample)) for t0, _ in pieces)
        ss.solution.sensors.writePeriod = settings.sample if aligned else settings.step

        sensors = {**{("q", ref): s for ref, s in model.sensors.items()},
                   **{("v", ref): s for ref, s in model.velocity_sensors.items()}}
        rows: dict[tuple, list] = {key: [] for key in sensors}
        times, steps, newton, jacobians, solve_time = [], 0, 0, 0, 0.0
        for k, (t0, t1) in enumerate(pieces):
            if k:
                _restart_from_current(mbs)
            set_piece(model, 0.5 * (t0 + t1))
            n_steps = round((t1 - t0) / settings.step)
            ti.startTime, ti.endTime, ti.numberOfSteps = t0, t1, n_steps
            start = time.perf_counter()
            try:
                with _quiet():
                    ok = mbs.SolveDynamic(ss, **solve_args)
            except Exception as error:  # Exudyn raises its own SolverError, RuntimeError, ...
                raise SimulationError(NAME, _time_reached(mbs, t0), _cause(error)) from None
            solve_time += time.perf_counter() - start
            it = mbs.sys["dynamicSolver"].it
            if not ok:
                raise SimulationError(NAME, it.currentTime, "SolveDynamic returned failure (Newton did not converge)")
            taken = it.currentStepIndex - 1
            if taken != n_steps or not np.isclose(it.currentTime, t1):
                raise SimulationError(NAME, it.currentTime,
                                      f"run cut short or step changed: {taken} steps to t = {it.currentTime:g} "
                                      f"instead of {n_steps} to {t1:g}")
            steps += taken
            newton += it.newtonStepsCount
            jacobians += it.newtonJacobiCount
            for key, sensor in sensors.items():
                data = np.array(mbs.GetSensorStoredData(sensor))
                rows[key].append(data[1:] if k else data)
            if sensors:
                times.append(rows[next(iter(sensors))][-1][:, 0])
            final = mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Current)
            if not np.all(np.isfinite(final)):
                raise SimulationError(NAME, _first_non_finite(rows, t1),
                                      "non-finite coordinates although the solver reported success")

        coordinates = {}
        if model.sensors:
            all_times = np.concatenate(times)
            pick = _match(all_times, sample_times, settings.step)
            for ref in model.sensors:
                coordinates[ref] = model.absolute(ref, np.concatenate(rows["q", ref])[pick])
        info = {"segments": len(pieces), "solver": options["solver"], "jacobians": jacobians}
        if not explicit:
            info["newton_criterion"] = newton_criterion(mechanism, settings.step, options)
        rates = ({ref: model.rates(ref, coordinates[ref], np.concatenate(rows["v", ref])[pick])
                  for ref in model.sensors} if velocities else None)
        if explicit:
            info["penalty_stiffness"] = penalty
        return EngineRun(sample_times, coordinates, steps, newton, solve_time, info=info, velocities=rates)

    def static(self, mechanism: Mechanism, settings, nodes) -> EngineRun:
        """See :meth:`ancf_models.engines.base.Engine.static`."""
        options = engine_options(settings.options)
        model = build(mechanism, nodes, options["reduced_integration"])
        mbs = model.mbs
        solve_time, newton = _solve_static(model, mechanism, settings, options)
        factors = settings.load_factors()
        coordinates = {}
        for ref, sensor in model.sensors.items():
            data = np.array(mbs.GetSensorStoredData(sensor))
            pick = _match(data[:, 0], factors, 1.0 / settings.load_steps)
            coordinates[ref] = model.absolute(ref, data[pick])  # finiteness: checked by the api
        return EngineRun(factors, coordinates, settings.load_steps, newton, solve_time)

    def strain_energy(self, mechanism, coordinates: dict, options=None) -> np.ndarray:
        """See :meth:`ancf_models.engines.base.Engine.strain_energy` (:mod:`.energy`)."""
        return cable_strain_energy(mechanism, coordinates, engine_options(options or {}))

    def frequencies(self, mechanism, count: int = 3, options=None) -> np.ndarray:
        """See :meth:`ancf_models.engines.base.Engine.frequencies`: Exudyn's
        ``ComputeODE2Eigenvalues`` with the joints as constraints (:meth:`modes`)."""
        found = self.modes(mechanism, "reference", StaticSettings(options=dict(options or {})))
        return bending_frequencies(found.configuration, found.omega, found.shapes, count)

    def modes(self, mechanism, about: str, settings, spin: float = 0.0) -> EngineModes:
        """See :meth:`ancf_models.engines.base.Engine.modes`: Exudyn's ``ComputeODE2Eigenvalues``, the
        joints' constraints on the null space of their Jacobian (its SVD), about the reference
        configuration or, after ``SolveStatic`` (as :meth:`static`), about the equilibrium made the
        initial state.  Eigenvalues are taken with their signs (``useAbsoluteValues=False``): a negative
        one ``-w^2`` is reported as ``-w``, which :meth:`~ancf_models.engines.base.Engine.natural_modes`
        judges.  Not about a spinning steady state (BadInput)."""
        if about == "spin":
            raise BadInput(f"about: engine {NAME!r} does not linearise a spinning mechanism; use the reference engine")
        options = engine_options(settings.options)
        model = build(mechanism, (), options["reduced_integration"])
        mbs, info = model.mbs, {}
        if about == "static":
            info["solve_time"], info["newton_iterations"] = _solve_static(model, mechanism, settings, options)
            _restart_from_current(mbs)
        with _quiet():
            squared, vectors = ComputeODE2Eigenvalues(mbs, exu.SimulationSettings(), useAbsoluteValues=False)
        squared = np.asarray(squared, dtype=float)
        refs = mechanism.all_nodes()
        rows = np.array([mbs.GetNodeODE2Index(model.nodes[ref]) for ref in refs])
        shapes = np.asarray(vectors)[rows[:, None] + np.arange(4)]
        displacement = mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Initial)
        configuration = np.array([mechanism.reference(ref) for ref in refs]) + np.asarray(displacement)[
            rows[:, None] + np.arange(4)]
        return EngineModes(np.sign(squared) * np.sqrt(np.abs(squared)), shapes, configuration, info)


def _solve_static(model, mechanism: Mechanism, settings, options: dict) -> tuple:
    """``SolveStatic`` of the built ``model`` with its constant loads raised in ``settings.load_steps``
    (a StaticSettings) equal steps; ``(solve time in s, Newton iterations)``; SimulationError on failure."""
    if options["solver"] != "generalized-alpha":
        raise BadInput("solver: a static solve has no explicit solver; leave the option out")
    mbs = model.mbs
    set_constant_loads(model)
    ss = _solver_settings(options)
    st = ss.staticSolver
    st.numberOfLoadSteps = settings.load_steps
    st.adaptiveStep = False
    st.newton.relativeTolerance = settings.newton_tolerance
    # Round-off of the elastic forces is about 1e-16 EA; a relative tolerance
    # alone stalls there under small loads, so accept residuals below 1e-13 EA.
    st.newton.absoluteTolerance = options["newton_absolute_tolerance"] or round_off_tolerance(mechanism)
    st.newton.useModifiedNewton = options["modified_newton"]
    ss.solution.sensors.writePeriod = 0.5 / settings.load_steps
    start = time.perf_counter()
    try:
        with _quiet():
            ok = mbs.SolveStatic(ss)
    except Exception as error:
        raise SimulationError(NAME, _time_reached(mbs, 0.0, "staticSolver"), _cause(error)) from None
    solve_time = time.perf_counter() - start
    it = mbs.sys["staticSolver"].it
    if not ok:
        raise SimulationError(NAME, it.currentTime, "SolveStatic returned failure (Newton did not converge)")
    return solve_time, it.newtonStepsCount


def _match(times: np.ndarray, wanted: np.ndarray, unit: float) -> np.ndarray:
    """Row indices of ``times`` at each of the ``wanted`` times (to 1e-6 of ``unit``)."""
    index = np.searchsorted(times, wanted - 1e-6 * unit)
    index = np.minimum(index, len(times) - 1)
    if not np.allclose(times[index], wanted, rtol=0.0, atol=1e-6 * unit):
        missing = wanted[~np.isclose(times[index], wanted, rtol=0.0, atol=1e-6 * unit)]
        raise SimulationError(NAME, float(times[-1]) if len(times) else 0.0,
                              f"sensor data lack the sample times {missing[:3]}")
    return index


def _time_reached(mbs, default: float, solver: str = "dynamicSolver") -> float:
    try:
        return float(mbs.sys[solver].it.currentTime)
    except (KeyError, AttributeError):
        return default
