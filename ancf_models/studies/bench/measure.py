"""The benchmark's measurements: the untimed references (through
:func:`~ancf_models.studies.sweeps.run_cases`) and the timed tasks, each run
alone in a timing worker (:func:`run_task`); everything returned is plain data."""
from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import Executor
from pathlib import Path
from typing import Any

import numpy as np

from ...api import simulate
from ...engines import DEFAULT_ENGINE, engine_profile
from ...errors import BadInput, SimulationError
from ...model.refs import NodeRef
from ...model.specification import Specification, mechanism_of
from ...model.values import Value
from ...problems.cases import case
from ...problems.catalog import MODELS
from ...problems.fields import with_fields
from ...problems.paper import Pendulum, SliderCrank
from ...settings import DEFAULT_SAMPLE, DEFAULT_STEP
from ..sweeps import Case, Journal, run_cases, sweep, values_or_raise
from .floor import attainable_rate, step_floor
from .plan import BASELINE_FAMILY, LONG_RUN, SHORT_RUN, Config, Plan, configurations, reference_step

#: The module that makes one whole-process run (see :mod:`.one`).
ONE_MODULE = "ancf_models.studies.bench.process_run"
#: The factors of the reference step run for the Richardson check.
REFERENCE_FACTORS = (1, 2, 4)


class Task(Value):
    """One timed measurement: ``kind`` is "config", "baseline", "overhead", "engines" or "scaling";
    ``benchmark`` a case name; ``t_end``, ``sample``, ``step`` in s; ``elements`` the mesh
    of a scaling run; ``process``: also time one whole-process run; ``others``: the engines an
    "engines" task times against its ``engine`` (their profiles' ``timing.same_step_as``)."""

    kind: str
    benchmark: str
    engine: str = DEFAULT_ENGINE
    config: Config | None = None
    t_end: float = 1.0
    sample: float = DEFAULT_SAMPLE
    step: float = DEFAULT_STEP
    elements: int = 0
    repeats: int = 3
    process: bool = False
    others: tuple = ()

    @property
    def label(self) -> str:
        """What the task times, as progress lines and failures name it."""
        return self.config.label if self.config else f"{self.kind} {self.engine} {self.elements or self.step:g}"


# ---------------------------------------------------------------- references (untimed, in parallel)
def measure_references(plan: Plan, benches, engines, executor: Executor | None = None, progress=None,
                       start: float | None = None, journal: Journal | None = None) -> dict:
    """Each engine's reference runs of each named case in ``benches``, at the reference step
    times each of :data:`REFERENCE_FACTORS`; returns ``{(case name, engine, factor): Result}``.

    executor: for :func:`~ancf_models.studies.sweeps.run_cases` (None: a local
    process pool); progress: called with one line of text as each run ends
    (``start``: the :func:`time.perf_counter` the elapsed seconds count from); journal:
    see :func:`~ancf_models.studies.sweeps.sweep`.
    """
    start = time.perf_counter() if start is None else start
    cases, keys = [], []
    for engine in engines:
        coarsest = reference_step(plan, engine) * max(REFERENCE_FACTORS)
        if coarsest > plan.sample * (1 + 1e-9):
            raise BadInput(f"Plan.sample must be at least {coarsest:g} s, {max(REFERENCE_FACTORS)} times the "
                             f"reference step of {engine}, got {plan.sample:g} s: give a larger reference_divisor "
                             f"or a longer sample interval")
    for bench in benches:
        for engine in engines:
            h = reference_step(plan, engine)
            for factor in REFERENCE_FACTORS:
                settings = dict(t_end=plan.end_time(bench), step=h * factor, sample=plan.sample)
                cases.append(Case(bench.spec, engine, settings, label=f"{bench.name} {engine} {factor}h"))
                keys.append((bench.name, engine, factor))

    def ref_progress(done, total, case):
        """Report reference run ``done`` of ``total``."""
        if progress is not None:
            progress(f"[reference {done}/{total}] {case.label} ({time.perf_counter() - start:.0f} s)")

    return dict(zip(keys, run_cases(cases, executor, ref_progress, journal)))


# ---------------------------------------------------------------- timed tasks
def _is_default(config: Config) -> bool:
    """Whether ``config`` is the package's default run: the default engine's reference family at the default step."""
    return (config.engine == DEFAULT_ENGINE and config.step == DEFAULT_STEP
            and config.family == engine_profile(DEFAULT_ENGINE).reference_family)


def timing_tasks(plan: Plan, benches, engines) -> list:
    """The timed tasks of ``plan`` on the named cases ``benches`` and ``engines``, in the order they run:
    the configurations, then what each engine's profile times it against (``timing``: the engines
    at the same step as another, the overhead, the hand-written baseline), then the scaling runs."""
    configs = configurations(plan, engines)
    timing = {engine: engine_profile(engine).timing for engine in engines}
    partners = dict.fromkeys(t.same_step_as for t in timing.values() if t.same_step_as in engines)
    tasks = []
    for bench in benches:
        t_end = plan.end_time(bench)
        for config in configs:
            tasks.append(Task("config", bench.name, config.engine, config, t_end, plan.sample,
                              repeats=plan.repeats, process=plan.process_runs == "all" or _is_default(config)))
        for partner in filter(None, partners):
            others = tuple(e for e in engines if timing[e].same_step_as == partner)
            tasks.append(Task("engines", bench.name, partner, t_end=t_end, repeats=max(plan.repeats, 3),
                              others=others))
        for engine in engines:
            if timing[engine].overhead:
                tasks.append(Task("overhead", bench.name, engine, t_end=t_end, repeats=max(plan.repeats, 3)))
            if baseline_script(engine) is not None:
                tasks += [Task("baseline", bench.name, engine, t_end=t_end, sample=plan.sample, step=h,
                               repeats=plan.repeats) for h in plan.baseline_steps]
    tasks += [Task("scaling", "pendulum", engine, t_end=plan.scaling_t_end, elements=n, repeats=plan.repeats)
              for engine in engines for n in plan.scaling_elements]
    return tasks


def run_timed(tasks, executor: Executor | None = None, progress=None, start: float | None = None,
              journal: Journal | None = None) -> list:
    """:func:`run_task` over ``tasks`` in order, one at a time; returns their results.

    executor: None for a local pool of ONE worker process (so that no two
    timings share the machine), or any Executor; progress: called with one line
    of text as each task ends; journal: see :func:`~ancf_models.studies.sweeps.sweep`.
    """
    start = time.perf_counter() if start is None else start

    def timed_progress(done, total, task):
        """Report timed task ``done`` of ``total``."""
        if progress is not None:
            progress(f"[time {done}/{total}] {task.benchmark} {task.label} ({time.perf_counter() - start:.0f} s)")

    tasks = list(tasks)
    return values_or_raise(sweep(run_task, tasks, executor, timed_progress, journal, workers=1), tasks)


_WARM: set[str] = set()


def _spec(benchmark: str, elements: int = 0) -> Specification:
    """The specification of the named case ``benchmark``, with ``elements`` elements if given."""
    spec = case(benchmark).spec
    return with_fields(spec, {"elements": elements}) if elements else spec


def _warm_up(engine: str) -> None:
    """One tiny run per engine and process, so that no timing pays first-use costs."""
    if engine not in _WARM:
        tiny = Pendulum(elements=2)   # with the options its profile gives such a mesh (e.g. a modal engine's modes)
        for spec, options in ((tiny, engine_profile(engine).mesh_options(tiny, 2)),
                              (SliderCrank(moment="eq46", moment_cutoff=0.004), {})):
            simulate(spec, engine, t_end=0.01, step=1e-3, options=options)
        _WARM.add(engine)


def run_task(task: Task) -> dict:
    """Run one timed task in this process (the timing worker); returns plain data (times in s)."""
    _warm_up(task.engine)
    if task.kind not in _KINDS:
        raise BadInput(f"unknown task kind {task.kind!r}")
    return _KINDS[task.kind](task)


def _median(values) -> float:
    """The median of ``values``, NaN if there are none."""
    return statistics.median(values) if values else float("nan")


def discretisation_of(model, info) -> dict:
    """How ``model`` (a specification or mechanism) is discretised: ``elements`` per beam and, from a
    run's ``info``, the ``modes`` per beam of a modal engine, each as text in the order of its beams
    (``"3/8"``; "" for no modes)."""
    beams = mechanism_of(model).beams
    modes = info.get("modes") or {}
    return {"elements": "/".join(str(p.beam.elements) for p in beams),
            "modes": "/".join(str(modes[p.name]) for p in beams if p.name in modes)}


def _timed_runs(spec, engine: str, kwargs: dict, repeats: int) -> dict:
    """``repeats`` runs (one if the first is long): medians, counters, first outputs, the
    discretisation (:func:`discretisation_of`), status."""
    solve: list[float] = []
    call: list[float] = []
    out: dict[str, Any] = {"status": "ok", "outputs": None, "steps": 0, "newton_iterations": 0,
                           **discretisation_of(spec, {})}
    for i in range(repeats):
        start = time.perf_counter()
        try:
            result = simulate(spec, engine, **kwargs)
        except SimulationError as error:
            out.update(status=f"failed: {error}", failed_after=time.perf_counter() - start)
            break
        call.append(time.perf_counter() - start)
        solve.append(result.solve_time)
        if out["outputs"] is None:
            out.update(outputs={n: np.asarray(v) for n, v in result.outputs.items()}, times=np.asarray(result.times),
                       steps=result.steps, newton_iterations=result.newton_iterations,
                       **discretisation_of(spec, result.info))
        if call[0] > LONG_RUN or (i >= 2 and call[0] > SHORT_RUN):
            break
    out.update(repeats=len(solve), solve_time=_median(solve), call_time=_median(call),
               solve_times=solve, call_times=call)
    return out


def _time_config(task: Task) -> dict:
    """A "config" task: :func:`_timed_runs` of its configuration, and its whole-process run if asked for."""
    assert task.config is not None
    model, kwargs = task.config.setup(_spec(task.benchmark), task.t_end, task.sample)
    out = _timed_runs(model, task.config.engine, kwargs, task.repeats)
    out["process_time"] = float("nan")
    if task.process and out["status"] == "ok" and out["call_time"] <= LONG_RUN:
        out["process_time"] = process_time(task.benchmark, task.config.engine,
                                           task.config.kwargs(task.t_end, task.sample), task.config.mesh)
    return out


def _wall_time(command, cwd=None) -> tuple:
    """Run ``command``; returns its wall time (s) and the completed process."""
    start = time.perf_counter()
    proc = subprocess.run(command, capture_output=True, text=True, cwd=cwd)
    return time.perf_counter() - start, proc


def process_time(benchmark: str, engine: str, kwargs: dict, mesh: int = 1) -> float:
    """Wall time (s) of one run in a fresh Python process (:mod:`.one`) of the named case ``benchmark``
    at the mesh factor ``mesh`` (:meth:`~.plan.Config.setup`), CSV written; NaN if it fails."""
    job = json.dumps({"benchmark": benchmark, "engine": engine, "mesh": mesh, "kwargs": kwargs})
    with tempfile.TemporaryDirectory() as folder:
        elapsed, proc = _wall_time([sys.executable, "-m", ONE_MODULE, job, os.path.join(folder, "out.csv")])
    return elapsed if proc.returncode == 0 else float("nan")


def cli_time(benchmark: str, t_end: float, engine: str = DEFAULT_ENGINE) -> float:
    """Wall time (s) of one ``python -m ancf_models run`` of the named case to ``t_end`` (s)
    on ``engine`` with the package's defaults, CSV written; NaN if it fails."""
    spec = case(benchmark).spec
    if MODELS.get(spec.kind) is not type(spec):
        raise BadInput(f"the named case {benchmark!r} is not a model of the command line ({', '.join(MODELS)})")
    command = [sys.executable, "-m", "ancf_models", "run", spec.kind, "--t-end", repr(t_end)]
    if engine != DEFAULT_ENGINE:
        command += ["--engine", engine]
    if isinstance(spec, SliderCrank):
        command += ["--moment", spec.moment]
    with tempfile.TemporaryDirectory() as folder:
        elapsed, proc = _wall_time(command + ["--output", os.path.join(folder, "out.csv")])
    return elapsed if proc.returncode == 0 else float("nan")


def _time_overhead(task: Task) -> dict:
    """The package's default run, whole call, against its bare SolveDynamic calls with no outputs."""
    spec = _spec(task.benchmark)
    call, solve, bare = [], [], []
    for _ in range(task.repeats):  # interleaved, so that drifts of the machine hit both alike
        start = time.perf_counter()
        result = simulate(spec, task.engine, t_end=task.t_end)
        call.append(time.perf_counter() - start)
        solve.append(result.solve_time)
        bare.append(simulate(spec, task.engine, t_end=task.t_end, outputs=[]).solve_time)
    return {"call_time": statistics.median(call), "solve_time": statistics.median(solve),
            "bare_solve_time": statistics.median(bare), "repeats": task.repeats,
            "cli_time": cli_time(task.benchmark, task.t_end, task.engine)}


def _time_scaling(task: Task) -> dict:
    """A "scaling" task: :func:`_timed_runs` of the pendulum with ``task.elements`` elements, outputs dropped."""
    out = _timed_runs(_spec(task.benchmark, task.elements), task.engine, {"t_end": task.t_end}, task.repeats)
    out.pop("outputs")
    out.pop("times", None)
    return out


def baseline_script(engine) -> Path | None:
    """The hand-written baseline script of ``engine`` (its profile's ``timing.baseline``, run by
    its path, never imported), if it has one and the file is present."""
    given = engine_profile(engine).timing.baseline
    return Path(given) if given is not None and Path(given).is_file() else None


def _time_baseline(task: Task) -> dict:
    """The hand-written baseline at ``task.step``, each repeat a fresh process in an empty folder,
    interleaved with the package's default at the same step (in this process and as a whole process),
    so that drifts of the machine's load hit both alike."""
    script = baseline_script(task.engine)
    spec = _spec(task.benchmark)
    sample = Config(BASELINE_FAMILY, task.engine, task.step).run_sample(task.sample)   # a step above the grid's
    kwargs: dict[str, Any] = {"t_end": task.t_end, "step": task.step, "sample": sample}
    solve: list[float] = []
    process: list[float] = []
    out: dict[str, Any] = {"status": "ok", "outputs": None}
    package: dict[str, list[float]] = {"solve": [], "call": [], "process": []}
    for _ in range(task.repeats):
        start = time.perf_counter()
        result = simulate(spec, task.engine, **kwargs)
        package["call"].append(time.perf_counter() - start)
        package["solve"].append(result.solve_time)
        package["process"].append(process_time(task.benchmark, task.engine, kwargs))
        with tempfile.TemporaryDirectory() as folder:
            elapsed, proc = _wall_time([sys.executable, str(script), task.benchmark, repr(task.t_end),
                                        repr(task.step)], cwd=folder)
            lines = [line for line in proc.stdout.splitlines() if line.startswith("BASELINE ")]
            if proc.returncode != 0 or not lines:
                out["status"] = f"failed: {(proc.stderr.strip().splitlines() or ['no output'])[-1]}"
                break
            report = json.loads(lines[-1][len("BASELINE "):])
            solve.append(report["solve_time"])
            process.append(elapsed)
            if out["outputs"] is None:
                out["times"], out["outputs"] = _baseline_outputs(task, folder, report, sample)
                out.update(steps=report["steps"], newton_iterations=report["newton_iterations"])
    out.update(repeats=len(solve), solve_time=_median(solve), process_time=_median(process),
               package_solve_time=statistics.median(package["solve"]),
               package_call_time=statistics.median(package["call"]),
               package_process_time=statistics.median(package["process"]),
               package_outputs={n: np.asarray(v) for n, v in result.outputs.items()})
    return out


def _baseline_outputs(task: Task, folder: str, report: dict, sample: float) -> tuple:
    """``(times, outputs)``: the sample grid (every ``sample`` s) and the package's outputs on it,
    evaluated from the baseline's sensor files."""
    mech = _spec(task.benchmark).mechanism()
    times = np.arange(0, round(task.t_end / sample) + 1) * sample
    coordinates = {}
    for name, path in report["sensor_files"].items():
        beam, index = name.split(":")
        ref = NodeRef(beam, int(index))
        data = np.loadtxt(os.path.join(folder, path), comments="#", delimiter=",", ndmin=2)
        columns = [np.interp(times, data[:, 0], data[:, 1 + c]) for c in range(4)]
        coordinates[ref] = np.column_stack(columns) + mech.reference(ref)
    return times, {o.name: o.evaluate(mech, coordinates) for o in mech.outputs}


def _time_engines(task: Task) -> dict:
    """Each engine of ``task.others`` against ``task.engine``, all with the package's defaults (the same
    step), runs interleaved; the median solve times (s), the number of steps, the floor of each engine
    that counts one (``<engine>_floor``: :func:`~.floor.step_floor` of its last run) and this
    machine's dense rate beside them (``rate``, flops/s: :func:`~.floor.attainable_rate`)."""
    spec = _spec(task.benchmark)
    times: dict[str, list] = {engine: [] for engine in (*task.others, task.engine)}
    last = {}
    for engine in times:
        _warm_up(engine)
    for _ in range(task.repeats):
        for engine in times:
            result = last[engine] = simulate(spec, engine, t_end=task.t_end)
            times[engine].append(result.solve_time)
    out: dict[str, Any] = {f"{engine}_solve_time": statistics.median(values) for engine, values in times.items()}
    out["steps"] = result.steps
    floors = {engine: step_floor(run) for engine, run in last.items()}
    out.update({f"{engine}_floor": floor for engine, floor in floors.items() if floor is not None})
    out["rate"] = attainable_rate()
    return out


_KINDS = {"config": _time_config, "baseline": _time_baseline, "overhead": _time_overhead,
          "scaling": _time_scaling, "engines": _time_engines}
