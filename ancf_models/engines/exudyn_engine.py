"""The Exudyn engine: a mechanism as ``ObjectANCFCable2D`` elements in a ``MainSystem``.

Each beam node is a ``NodePoint2DSlope1``; coincident nodes of two beams stay
separate nodes joined by two coordinate constraints (positions equal, slopes
free).  Pins, clamps and sliders are linear ``CoordinateConstraint``s (an
``ObjectConnectorCoordinate`` for an inclined guide), solved as Lagrange
multipliers.  Moments are ``LoadTorqueVector``s and forces
``LoadForceVector``s whose time law runs in C++ as a symbolic user function;
gravity is ``LoadMassProportional``.  Only the nodes whose coordinates are
asked for get a sensor, stored in memory; no graphics, no solution file.

Engine options (``RunSettings.options`` / ``StaticSettings.options``):
``reduced_integration`` (0, 1 or 2, default 0: Exudyn's
``useReducedOrderIntegration``), ``linear_solver`` ("sparse" or "dense",
default "sparse"), ``modified_newton`` (bool, default True: measured 2.4x
faster than full Newton on both benchmarks, outputs equal to 4e-8 rad on
the pendulum), ``solver`` ("generalized-alpha", default, or one of Exudyn's
fixed-step explicit methods :data:`EXPLICIT_SOLVERS`, dynamic runs only) and
``penalty_stiffness`` (N/m, used by explicit solvers only, default None: the
largest element axial stiffness ``E a / l`` of the mechanism).  Exudyn's
explicit solvers cannot keep constraints (they zero constrained coordinates
after each step and converge to a wrong answer), so under an explicit solver
every joint coordinate is a stiff linear spring instead (a penalty joint,
``ObjectConnectorCoordinateSpringDamper``); the penalty adds a model error
of order (joint force / stiffness) and the explicit step is limited by the
stiffest mode (RK44 on the pendulum: about 2.5e-5 s; see ``bench``).
``newton_residual`` ("force", default, or "increment"; dynamic runs) and
``newton_absolute_tolerance`` (default None): with "force" Newton converges
when the residual of the equations of motion has dropped by the relative
Newton tolerance or its norm is below the absolute tolerance (N, default
:func:`round_off_tolerance`, ``1e-13`` times the largest ``E a``, at least
Exudyn's own 1e-10).  With Exudyn's 1e-10 alone Newton stalls at the
round-off of the elastic forces (about 1e-16 ``E a`` times the mesh's
extent over its element length) for very stiff beams: the paper's pendulum
with E = 1e13 then fails at t = 0.6 s; with the scaled tolerance it runs and
follows the rigid pendulum to 5e-6 rad (h = 2.5e-4 s), but with 160 elements
it fails again from E = 1e12.  With "increment" (Exudyn's
``newton.residualMode`` 1) Newton converges when the norm of its increment
(accelerations, m/s^2 and 1/s^2) is below the absolute tolerance (default
1e-10): it ran every stiffness up to E = 1e14 with 160 elements (rigid
error 1.3e-6 rad at h = 1e-4 s), at 20 % more Newton iterations on the
paper's cases (see ``stress``).

Dynamic runs can also report nodal velocities (``velocities=True``, sensors
on ``Coordinates_t``), which energy checks need.  While Exudyn solves, its
console output is switched off, so that a failure surfaces only as one
:class:`~ancf_models.errors.SimulationError` line.
"""
from __future__ import annotations

import contextlib
import re
import time
from dataclasses import dataclass, field

import numpy as np

import exudyn as exu
from exudyn.advancedUtilities import CreateSymbolicUserFunction
from exudyn.itemInterface import (CoordinateConstraint, LoadForceVector, LoadMassProportional,
                                  LoadTorqueVector, MarkerBodyMass, MarkerBodyPosition, MarkerBodyRigid,
                                  MarkerNodeCoordinate, MarkerNodePosition,
                                  NodePoint2DSlope1, NodePointGround, ObjectANCFCable2D,
                                  ObjectConnectorCartesianSpringDamper,
                                  ObjectConnectorCoordinate, ObjectConnectorCoordinateSpringDamper,
                                  SensorNode)

from .. import checks, laws
from ..errors import SimulationError
from ..mechanism import Clamp, Mechanism, Moment, NodeRef, Pin, PinToGround, PointForce, Slider, SpringDamper
from .base import EngineRun

NAME = "exudyn"
_OPTIONS = {"reduced_integration": 0, "linear_solver": "sparse", "modified_newton": True,
            "solver": "generalized-alpha", "penalty_stiffness": None, "newton_absolute_tolerance": None,
            "newton_residual": "force"}
#: Exudyn's fixed-step explicit solvers accepted by the ``solver`` option.
EXPLICIT_SOLVERS = ("RK44", "RK67", "RK33", "ExplicitMidpoint", "ExplicitEuler")


def engine_options(options: dict) -> dict:
    """The Exudyn options with defaults filled in; unknown names raise ValueError."""
    for key in options:
        checks.one_of("Exudyn engine option", key, tuple(_OPTIONS))
    merged = {**_OPTIONS, **options}
    checks.one_of("reduced_integration", merged["reduced_integration"], (0, 1, 2))
    checks.one_of("linear_solver", merged["linear_solver"], ("sparse", "dense"))
    checks.one_of("modified_newton", merged["modified_newton"], (False, True))
    checks.one_of("solver", merged["solver"], ("generalized-alpha",) + EXPLICIT_SOLVERS)
    checks.one_of("newton_residual", merged["newton_residual"], ("force", "increment"))
    for name in ("penalty_stiffness", "newton_absolute_tolerance"):
        if merged[name] is not None:
            merged[name] = checks.positive(name, merged[name])
    return merged


#: Exudyn's default absolute Newton tolerance (residual norm, N).
EXUDYN_ABSOLUTE_TOLERANCE = 1e-10


def round_off_tolerance(mechanism: Mechanism) -> float:
    """1e-13 times the largest axial stiffness E a (N) of ``mechanism``.

    The elastic forces carry a round-off of about 1e-16 E a; a Newton
    residual a thousand times larger is as converged as it can get.
    """
    return 1e-13 * max(b.beam.axial_stiffness for b in mechanism.beams)


def default_penalty_stiffness(mechanism: Mechanism) -> float:
    """The largest element axial stiffness ``E a / l`` (N/m) of ``mechanism``."""
    return max(b.beam.axial_stiffness / b.beam.element_length for b in mechanism.beams)


@dataclass
class ExudynModel:
    """A mechanism built into Exudyn.

    ``mbs`` is the MainSystem (kept alive by ``container``); ``nodes`` maps each
    NodeRef to its Exudyn node index; ``sensors`` maps the reported NodeRefs to
    their sensor, ``velocity_sensors`` to their velocity sensor; ``timed_loads``
    lists the ``(load index, mechanism load)`` pairs whose law is set per time
    segment; ``reference`` holds each sensed node's reference coordinates.
    """

    container: object
    mbs: object
    nodes: dict
    sensors: dict
    reference: dict
    timed_loads: list = field(default_factory=list)
    user_functions: list = field(default_factory=list)
    velocity_sensors: dict = field(default_factory=dict)


def build(mechanism: Mechanism, nodes=(), reduced_integration: int = 0, penalty=None,
          velocities: bool = False) -> ExudynModel:
    """Put ``mechanism`` into a new Exudyn ``MainSystem`` and assemble it.

    ``nodes``: NodeRefs to sense (absolute coordinates are reconstructed from
    the sensed displacements).  ``penalty``: None for joints as constraints,
    or a stiffness (N/m) for joints as coordinate springs (explicit solvers).
    ``velocities``: sense the velocities of ``nodes`` too.
    Returns the :class:`ExudynModel`.
    """
    container = exu.SystemContainer()
    mbs = container.AddSystem()
    node_index, element_index = {}, {}
    for placed in mechanism.beams:
        beam = placed.beam
        for i, ref in enumerate(placed.reference_nodes()):
            node_index[NodeRef(placed.name, i)] = mbs.AddNode(NodePoint2DSlope1(referenceCoordinates=list(ref)))
        for k in range(beam.elements):
            element_index[(placed.name, k)] = mbs.AddObject(ObjectANCFCable2D(
                nodeNumbers=[node_index[NodeRef(placed.name, k)], node_index[NodeRef(placed.name, k + 1)]],
                length=beam.element_length, massPerLength=beam.mass_per_length,
                axialStiffness=beam.axial_stiffness, bendingStiffness=beam.bending_stiffness,
                axialDamping=beam.stiffness_damping * beam.axial_stiffness,
                bendingDamping=beam.stiffness_damping * beam.bending_stiffness,
                useReducedOrderIntegration=reduced_integration))

    ground = []  # the ground coordinate marker, made when first needed

    def ground_marker():
        if not ground:
            node = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
            ground.append(mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=0)))
        return ground[0]

    def coordinate(ref, c):
        return mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node_index[mechanism.node(ref)], coordinate=c))

    def fix(markers):  # markers[1] - markers[0] = 0: a constraint, or its penalty spring
        if penalty is None:
            return mbs.AddObject(CoordinateConstraint(markerNumbers=markers))
        return mbs.AddObject(ObjectConnectorCoordinateSpringDamper(markerNumbers=markers, stiffness=penalty))

    for joint in mechanism.joints:
        if isinstance(joint, (PinToGround, Clamp)):
            for c in range(2 if isinstance(joint, PinToGround) else 4):
                fix([ground_marker(), coordinate(joint.node, c)])
        elif isinstance(joint, Pin):
            for c in range(2):
                fix([coordinate(joint.node_b, c), coordinate(joint.node_a, c)])
        elif isinstance(joint, Slider):
            normal = joint.normal
            axis = np.flatnonzero(np.abs(normal) > 1e-15)
            if len(axis) == 1:
                fix([ground_marker(), coordinate(joint.node, int(axis[0]))])
            elif penalty is not None:
                raise ValueError("an inclined Slider needs the generalized-alpha solver (no penalty form)")
            else:  # inclined guide: n_x u_x + n_y u_y = 0, i.e. u_x = (-n_y / n_x) u_y
                mbs.AddObject(ObjectConnectorCoordinate(markerNumbers=[coordinate(joint.node, 0), coordinate(joint.node, 1)],
                                                        factor1=-normal[1] / normal[0]))
        else:
            raise ValueError(f"the Exudyn engine does not know the joint {joint!r}")

    model = ExudynModel(container, mbs, node_index, {}, {})
    for load in mechanism.loads:
        if isinstance(load, (Moment, PointForce)):
            beam_name, k, x = mechanism.element_point(load.node)
            marker_type, load_type = ((MarkerBodyRigid, LoadTorqueVector) if isinstance(load, Moment)
                                      else (MarkerBodyPosition, LoadForceVector))
            marker = mbs.AddMarker(marker_type(bodyNumber=element_index[(beam_name, k)], localPosition=[x, 0.0, 0.0]))
            model.timed_loads.append((mbs.AddLoad(load_type(markerNumber=marker, loadVector=[0.0, 0.0, 0.0])), load))
        elif isinstance(load, SpringDamper):
            ra, rb = mechanism.reference(load.node_a)[:2], mechanism.reference(load.node_b)[:2]
            ma = mbs.AddMarker(MarkerNodePosition(nodeNumber=node_index[mechanism.node(load.node_a)]))
            mb = mbs.AddMarker(MarkerNodePosition(nodeNumber=node_index[mechanism.node(load.node_b)]))
            mbs.AddObject(ObjectConnectorCartesianSpringDamper(
                markerNumbers=[ma, mb], stiffness=[load.stiffness] * 2 + [0.0],
                damping=[load.damping] * 2 + [0.0], offset=[*(rb - ra), 0.0]))
        else:
            raise ValueError(f"the Exudyn engine does not know the load {load!r}")

    if any(mechanism.gravity):
        for element in element_index.values():
            mbs.AddLoad(LoadMassProportional(markerNumber=mbs.AddMarker(MarkerBodyMass(bodyNumber=element)),
                                             loadVector=[*mechanism.gravity, 0.0]))

    for ref in nodes:
        ref = mechanism.node(ref)
        model.sensors[ref] = mbs.AddSensor(SensorNode(nodeNumber=node_index[ref], storeInternal=True,
                                                      outputVariableType=exu.OutputVariableType.Coordinates))
        model.reference[ref] = mechanism.reference(ref)
        if velocities:
            model.velocity_sensors[ref] = mbs.AddSensor(SensorNode(
                nodeNumber=node_index[ref], storeInternal=True,
                outputVariableType=exu.OutputVariableType.Coordinates_t))
    mbs.Assemble()
    return model


def _load_vector(load, value):
    """Exudyn 3-vector of ``load`` with its law's value ``value``."""
    if isinstance(load, Moment):
        return [0.0, 0.0, value]
    return [load.vector[0] * value, load.vector[1] * value, 0.0]


def _user_function(load, piece):
    """A load-vector user function of ``load`` following the smooth ``piece``, for symbolic conversion."""
    def user_function(mbs, t, loadVector):
        return _load_vector(load, piece.expression(t, exu.symbolic))
    return user_function


def _set_piece(model: ExudynModel, t_mid: float) -> None:
    """Give each timed load the law piece that holds around ``t_mid`` (s), as C++ symbolic code."""
    model.user_functions.clear()
    for index, load in model.timed_loads:
        function = CreateSymbolicUserFunction(model.mbs, _user_function(load, laws.piece_at(load.law, t_mid)),
                                              "loadVectorUserFunction", index)
        model.mbs.SetLoadParameter(index, "loadVectorUserFunction", function)
        model.user_functions.append(function)


def _set_constant_loads(model: ExudynModel) -> None:
    """Give each load its constant law's value (static solve: Exudyn scales it by the load factor)."""
    for index, load in model.timed_loads:
        if not isinstance(load.law, laws.Constant):
            raise ValueError(f"a static solve needs Constant load laws, got {load.law!r}")
        model.mbs.SetLoadParameter(index, "loadVector", _load_vector(load, load.law.value))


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


def _restart_from_current(mbs) -> None:
    """Make the current state the initial state of the next solve."""
    sd = mbs.systemData
    current, initial = exu.ConfigurationType.Current, exu.ConfigurationType.Initial
    sd.SetODE2Coordinates(sd.GetODE2Coordinates(configuration=current), configuration=initial)
    sd.SetODE2Coordinates_t(sd.GetODE2Coordinates_t(configuration=current), configuration=initial)
    sd.SetAECoordinates(sd.GetAECoordinates(configuration=current), configuration=initial)


def _absolute(model: ExudynModel, data: np.ndarray, ref: NodeRef) -> np.ndarray:
    """Absolute coordinates from sensor rows ``[t, ux, uy, ux', uy']``."""
    return data[:, 1:5] + model.reference[ref]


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


class ExudynEngine:
    """Exudyn's generalized-alpha (``SolveDynamic``) and ``SolveStatic`` behind the engine contract."""

    name = NAME
    #: Dynamic runs report nodal velocities when asked (``velocities=True``).
    reports_velocities = True

    def dynamic(self, mechanism: Mechanism, settings, nodes, velocities: bool = False) -> EngineRun:
        """See :meth:`ancf_models.engines.base.Engine.dynamic`.

        With ``velocities``, ``info["velocities"]`` maps each of ``nodes`` to its
        velocities ``[vx, vy, vx', vy']`` (m/s, 1/s) per sample, shape (len(times), 4).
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
        ss = _solver_settings(options)
        ti = ss.timeIntegration
        ti.adaptiveStep = False  # a shrunken step would be silent; fail loudly instead
        ti.generalizedAlpha.spectralRadius = settings.spectral_radius
        ti.newton.relativeTolerance = settings.newton_tolerance
        ti.newton.useModifiedNewton = options["modified_newton"]
        increment = options["newton_residual"] == "increment"
        ti.newton.residualMode = 1 if increment else 0
        ti.newton.absoluteTolerance = options["newton_absolute_tolerance"] or (
            EXUDYN_ABSOLUTE_TOLERANCE if increment else max(EXUDYN_ABSOLUTE_TOLERANCE, round_off_tolerance(mechanism)))

        sample_times = settings.sample_times()
        pieces = laws.segments(0.0, settings.t_end, mechanism.jump_times())
        aligned = all(np.isclose(t0 / settings.sample, round(t0 / settings.sample)) for t0, _ in pieces)
        ss.solution.sensors.writePeriod = settings.sample if aligned else settings.step

        sensors = {**{("q", ref): s for ref, s in model.sensors.items()},
                   **{("v", ref): s for ref, s in model.velocity_sensors.items()}}
        rows = {key: [] for key in sensors}
        times, steps, newton, solve_time = [], 0, 0, 0.0
        for k, (t0, t1) in enumerate(pieces):
            if k:
                _restart_from_current(mbs)
            _set_piece(model, 0.5 * (t0 + t1))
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
                coordinates[ref] = _absolute(model, np.concatenate(rows["q", ref])[pick], ref)
        info = {"segments": len(pieces), "solver": options["solver"]}
        if velocities:
            info["velocities"] = {ref: np.concatenate(rows["v", ref])[pick][:, 1:5] for ref in model.sensors}
        if explicit:
            info["penalty_stiffness"] = penalty
        return EngineRun(sample_times, coordinates, steps, newton, solve_time, info=info)

    def static(self, mechanism: Mechanism, settings, nodes) -> EngineRun:
        """See :meth:`ancf_models.engines.base.Engine.static`."""
        options = engine_options(settings.options)
        if options["solver"] != "generalized-alpha":
            raise ValueError("solver: a static solve has no explicit solver; leave the option out")
        model = build(mechanism, nodes, options["reduced_integration"])
        mbs = model.mbs
        _set_constant_loads(model)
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
        factors = settings.load_factors()
        coordinates = {}
        for ref, sensor in model.sensors.items():
            data = np.array(mbs.GetSensorStoredData(sensor))
            pick = _match(data[:, 0], factors, 1.0 / settings.load_steps)
            coordinates[ref] = _absolute(model, data[pick], ref)  # finiteness: checked by the api
        return EngineRun(factors, coordinates, settings.load_steps, it.newtonStepsCount, solve_time)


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
