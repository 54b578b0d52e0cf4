"""Work-precision benchmark: run time against error for every engine and setting.

``python -m ancf_models bench [--model NAME ...] [--engine NAME ...] [--quick] [--out DIR] [--write-table]
[--from BENCH.JSON]``

For each benchmark of :data:`ancf_models.validation.BENCHMARKS` (pendulum over
0-1 s, slider-crank with eq. 45 over 0-1.2 s, with eq. 46 over 0-2 s):

- A converged reference per engine: the engine's generalized-alpha at a step
  ``reference_divisor`` (16) times smaller than the smallest step measured,
  checked by Richardson extrapolation from the same run at 2x and 4x that
  step: with ``d1 = max|ref(h) - ref(2h)|``, ``d2 = max|ref(2h) - ref(4h)|``,
  the observed order is ``p = log2(d2 / d1)`` and the reference's own error is
  estimated as ``d1 / (2^p - 1)`` (``p`` taken as at least 0.5, so that a
  reference outside its asymptotic range is not declared exact).  Errors of
  a configuration are measured against its own engine's reference (the
  engines differ in their strain measure, so their difference is a model
  difference, not a discretization error).
- Per configuration: the median solve time (the engine's ``solve_time``,
  the solver alone) and the median wall time of the whole ``simulate`` call
  over ``repeats`` runs (one run only when a run takes longer than
  :data:`LONG_RUN` s, at most three when longer than :data:`SHORT_RUN` s),
  the whole-process time of one run (not of runs longer than LONG_RUN) in a fresh Python
  (``python -m ancf_models.benchmark --one ...``: start-up, imports, build,
  solve, CSV written), steps, Newton iterations and, for each output, the
  largest error over time on the sample grid.
- The hand-written baseline (``benchmarks/handwritten_baseline.py``) over a
  range of steps, run as a script in a fresh process each time, interleaved
  with the package's default at the same step.
- The package's overhead: the whole ``simulate`` call against the bare
  ``SolveDynamic`` calls of the same run with no outputs (no sensors),
  interleaved; likewise the reference engine against Exudyn at the default step.
- Scaling: time per simulated second against the pendulum's element count.
- The defaults' rule (:func:`recommend_defaults`) and the four targets of the
  issue (:func:`targets`), each a ratio from this run.

Configurations (:func:`configurations`): Exudyn generalized-alpha over a
range of steps at the default Newton tolerance and at others, and with each
other value of :data:`EXUDYN_VARIANTS` (full Newton, dense solver, reduced
integration);
Exudyn RK44 with penalty joints over steps around its stability limit; the
reference engine's generalized-alpha over the same steps; ``solve_ivp``
(Radau, BDF, LSODA) on the reference system at a few tolerances.

Timing on a small machine: the reference runs (long and untimed) go through
``executor`` in parallel (a local process pool by default, or any
``concurrent.futures.Executor``, e.g. a ``dask.distributed`` client's
``get_executor()``).  Every timed run goes afterwards, alone, through
``timing_executor`` (default: a local pool of ONE worker process), so no
two timings ever share the machine, and the timed worker warms each engine
up once before its first timing.

Outputs in ``--out`` (default ``bench/``): ``bench.json`` (everything),
``work_precision.csv`` (one row per benchmark and configuration, the format
of the shipped table), ``baseline.csv``, ``scaling.csv``,
``work_precision_<benchmark>.png`` (log error against log solve time, one
line per configuration family, one panel per output) and ``scaling.png``.

The shipped table ``ancf_models/work_precision.csv`` is what
``simulate(spec, accuracy=...)`` chooses from (:func:`settings_for_accuracy`);
regenerate it with ``python -m ancf_models bench --write-table`` (the full
benchmark, all models and engines, about 15-20 minutes on 2 cores).
"""
from __future__ import annotations

import csv
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import Executor, ProcessPoolExecutor
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

from ...model import checks
from ...reports.files import atomic_path
from ...errors import SimulationError
from ...settings import DEFAULT_NEWTON_TOLERANCE, DEFAULT_SAMPLE, DEFAULT_STEP
from ..sweeps import Case, run_cases
from ...problems.cases import CASES as BENCHMARKS

#: The shipped table that ``accuracy=`` chooses from.
TABLE = Path(__file__).with_name("work_precision.csv")
#: A run longer than this (s) is timed once instead of ``repeats`` times (and gets no
#: whole-process run, which would only add the start-up time to it) ...
LONG_RUN = 5.0
#: ... and one longer than this (s) at most three times.
SHORT_RUN = 0.5
#: Names of the benchmarks, in order.
BENCHMARK_NAMES = tuple(b.name for b in BENCHMARKS)
#: The package's default configuration family (Exudyn, generalized-alpha, default settings).
DEFAULT_FAMILY = "exudyn GA"
BASELINE_FAMILY = "hand-written baseline"


@dataclass(frozen=True)
class Plan:
    """What a benchmark run measures.

    steps: generalized-alpha steps (s) of the Exudyn families; reference_steps:
    those of the reference engine; explicit_steps: RK44 steps; tolerances:
    Newton tolerances measured besides the default; ivp: ``(method, rtol)`` of
    the ``solve_ivp`` runs; reference_divisor: reference step = smallest step /
    divisor; repeats: timed runs per configuration; sample: sample interval
    (s) on which errors are measured; t_end: per-benchmark end times replacing
    the benchmarks' own (quick mode); baseline_steps: steps of the
    hand-written baseline; scaling_elements, scaling_t_end: the scaling study;
    process_runs: "all" configurations get a whole-process run, or only "default".
    """

    steps: tuple = (2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5)
    reference_steps: tuple = (2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4)
    explicit_steps: tuple = (1e-5, 2e-5, 2.5e-5, 3.125e-5, 4e-5)
    tolerances: tuple = (1e-4, 1e-5, 1e-8)
    ivp: tuple = (("Radau", 1e-3), ("Radau", 1e-4), ("BDF", 1e-3), ("LSODA", 1e-3))
    reference_divisor: int = 16
    repeats: int = 5
    sample: float = 2e-3
    t_end: tuple = ()
    baseline_steps: tuple = (2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4)
    scaling_elements: tuple = (5, 10, 20, 40, 80, 160)
    scaling_t_end: float = 0.5
    process_runs: str = "all"

    def end_time(self, bench) -> float:
        return dict(self.t_end).get(bench.name, bench.t_end)


FULL = Plan()
#: Seconds, not minutes: short spans, two steps per family, references at 1/4 of the step.
QUICK = Plan(steps=(2e-3, 1e-3), reference_steps=(2e-3, 1e-3), explicit_steps=(2e-5,), tolerances=(1e-4,),
             ivp=(("Radau", 1e-3),), reference_divisor=4, repeats=2,
             t_end=(("pendulum", 0.1), ("slider-crank-eq45", 0.1), ("slider-crank-eq46", 0.75)),
             baseline_steps=(2e-3, 1e-3), scaling_elements=(5, 10, 20), scaling_t_end=0.05,
             process_runs="default")


@dataclass(frozen=True)
class Config:
    """One solver configuration: ``engine`` with a fixed ``step`` (None: the step is
    the sample interval, for ``solve_ivp`` whose own steps are adaptive), a Newton
    tolerance (None: the default) and engine ``options`` as sorted pairs."""

    family: str
    engine: str
    step: float | None = None
    newton_tolerance: float | None = None
    options: tuple = ()

    @property
    def label(self) -> str:
        opts = dict(self.options)
        if "rtol" in opts:
            return f"{self.family} rtol={opts['rtol']:.0e}"
        return f"{self.family} h={self.step:g}"

    def kwargs(self, t_end: float, sample: float) -> dict:
        """Keyword arguments of :func:`ancf_models.simulate`."""
        out = {"t_end": t_end, "sample": sample, "step": self.step if self.step is not None else sample}
        if self.newton_tolerance is not None:
            out["newton_tolerance"] = self.newton_tolerance
        if self.options:
            out["options"] = dict(self.options)
        return out


def _opts(**options) -> tuple:
    return tuple(sorted(options.items()))


#: Exudyn options varied one at a time from the engine's defaults (each other value is a family).
EXUDYN_VARIANTS = (("modified_newton", (True, False)), ("linear_solver", ("sparse", "dense")),
                   ("reduced_integration", (0, 1, 2)))


def configurations(plan: Plan, engines) -> list:
    """Every configuration of ``plan`` on ``engines``, grouped by family.

    Exudyn: the package's defaults (family "exudyn GA"), other Newton
    tolerances, each :data:`EXUDYN_VARIANTS` value other than the engine's
    default, each over ``plan.steps``; RK44 with penalty joints over
    ``plan.explicit_steps``.  Reference: generalized-alpha over
    ``plan.reference_steps``; ``solve_ivp`` at ``plan.ivp``.
    """
    out = []
    if "exudyn" in engines:
        from ...engines.exudyn_engine.options import engine_options

        defaults = engine_options({})
        families = [(DEFAULT_FAMILY, None, ())]
        families += [(f"exudyn GA tol {tol:.0e}", tol, ()) for tol in plan.tolerances]
        families += [(f"exudyn GA {key}={value}", None, _opts(**{key: value}))
                     for key, values in EXUDYN_VARIANTS for value in values if value != defaults[key]]
        out += [Config(name, "exudyn", h, tol, options) for name, tol, options in families for h in plan.steps]
        out += [Config("exudyn RK44 penalty", "exudyn", h, None, _opts(solver="RK44")) for h in plan.explicit_steps]
    if "reference" in engines:
        out += [Config("reference GA", "reference", h) for h in plan.reference_steps]
        out += [Config(f"reference {method}", "reference", None, None,
                       _opts(method=method, rtol=rtol, atol=rtol * 1e-3)) for method, rtol in plan.ivp]
    return out


def reference_step(plan: Plan, engine: str) -> float:
    """The step (s) of ``engine``'s converged reference."""
    steps = plan.steps if engine == "exudyn" else plan.reference_steps
    return min(steps) / plan.reference_divisor


def available_engines() -> tuple:
    """The engines that can run here (the reference engine may not be installed yet)."""
    from ...engines import get_engine

    names = []
    for name in ("exudyn", "reference"):
        try:
            get_engine(name)
        except ImportError:
            continue
        names.append(name)
    return tuple(names)


# ---------------------------------------------------------------- errors
def max_errors(outputs: dict, reference) -> dict:
    """Largest absolute difference over time of each output from ``reference`` (a Result)."""
    return {name: float(np.abs(np.asarray(values) - reference[name]).max()) for name, values in outputs.items()}


def peaks(reference) -> dict:
    """Largest magnitude of each output of ``reference``."""
    return {name: float(np.abs(values).max()) for name, values in reference.outputs.items()}


def richardson(fine, middle, coarse) -> dict:
    """Richardson check of a reference run ``fine`` (step h) against 2h and 4h.

    Per output: ``difference_2h``, ``difference_4h``, ``observed_order`` and
    ``estimated_error`` of ``fine`` (see the module docstring).
    """
    out = {}
    for name in fine.outputs:
        d1 = float(np.abs(fine[name] - middle[name]).max())
        d2 = float(np.abs(middle[name] - coarse[name]).max())
        order = math.log2(d2 / d1) if d1 > 0 and d2 > 0 else float("nan")
        used = max(order, 0.5) if math.isfinite(order) else 0.5
        out[name] = {"difference_2h": d1, "difference_4h": d2, "observed_order": order,
                     "estimated_error": d1 / (2.0 ** used - 1.0)}
    return out


# ---------------------------------------------------------------- timed tasks (run in the timing worker)
@dataclass(frozen=True)
class Task:
    """One timed measurement: ``kind`` is "config", "baseline", "overhead", "engines" or "scaling"."""

    kind: str
    benchmark: str
    engine: str = "exudyn"
    config: Config | None = None
    t_end: float = 1.0
    sample: float = DEFAULT_SAMPLE
    step: float = DEFAULT_STEP
    elements: int = 0
    repeats: int = 3
    process: bool = False


_WARM = set()


def _spec(benchmark: str, elements: int = 0):
    spec = next(b.spec for b in BENCHMARKS if b.name == benchmark)
    return replace(spec, elements=elements) if elements else spec


def _warm_up(engine: str) -> None:
    """One tiny run per engine and process, so that no timing pays first-use costs."""
    if engine not in _WARM:
        from ...api import simulate
        from ...problems.paper import Pendulum, SliderCrank

        for spec in (Pendulum(elements=2), SliderCrank(moment="eq46", moment_cutoff=0.004)):
            simulate(spec, engine, t_end=0.01, step=1e-3)
        _WARM.add(engine)


def run_task(task: Task) -> dict:
    """Run one timed task in this process (the timing worker); returns plain data."""
    _warm_up(task.engine)
    if task.kind == "config":
        return _time_config(task)
    if task.kind == "baseline":
        return _time_baseline(task)
    if task.kind == "overhead":
        return _time_overhead(task)
    if task.kind == "scaling":
        return _time_scaling(task)
    if task.kind == "engines":
        return _time_engines(task)
    raise ValueError(f"unknown task kind {task.kind!r}")


def _timed_runs(spec, engine: str, kwargs: dict, repeats: int) -> dict:
    """``repeats`` runs (one if the first is long): medians, counters, first outputs, status."""
    from ...api import simulate

    solve, call, out = [], [], {"status": "ok", "outputs": None, "steps": 0, "newton_iterations": 0}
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
            out.update(outputs={n: np.asarray(v) for n, v in result.outputs.items()}, steps=result.steps,
                       newton_iterations=result.newton_iterations)
        if call[0] > LONG_RUN or (i >= 2 and call[0] > SHORT_RUN):
            break
    out.update(repeats=len(solve), solve_time=statistics.median(solve) if solve else float("nan"),
               call_time=statistics.median(call) if call else float("nan"),
               solve_times=solve, call_times=call)
    return out


def _time_config(task: Task) -> dict:
    kwargs = task.config.kwargs(task.t_end, task.sample)
    out = _timed_runs(_spec(task.benchmark), task.config.engine, kwargs, task.repeats)
    out["process_time"] = float("nan")
    if task.process and out["status"] == "ok" and out["call_time"] <= LONG_RUN:
        out["process_time"] = _process_time(task.benchmark, task.config.engine, kwargs)
    return out


def _process_time(benchmark: str, engine: str, kwargs: dict) -> float:
    """Wall time (s) of one run in a fresh Python process, CSV written."""
    job = json.dumps({"benchmark": benchmark, "engine": engine, "kwargs": kwargs})
    with tempfile.TemporaryDirectory() as folder:
        command = [sys.executable, "-m", "ancf_models.benchmark", "--one", job, os.path.join(folder, "out.csv")]
        start = time.perf_counter()
        proc = subprocess.run(command, capture_output=True, text=True)
        elapsed = time.perf_counter() - start
    return elapsed if proc.returncode == 0 else float("nan")


def cli_time(benchmark: str, t_end: float) -> float:
    """Wall time (s) of one ``python -m ancf_models run`` of the benchmark with the package's defaults."""
    bench = next(b for b in BENCHMARKS if b.name == benchmark)
    model = "pendulum" if benchmark == "pendulum" else "slider-crank"
    command = [sys.executable, "-m", "ancf_models", "run", model, "--t-end", repr(t_end)]
    if model == "slider-crank":
        command += ["--moment", bench.spec.moment]
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        proc = subprocess.run(command + ["--output", os.path.join(folder, "out.csv")], capture_output=True, text=True)
        elapsed = time.perf_counter() - start
    return elapsed if proc.returncode == 0 else float("nan")


def _time_overhead(task: Task) -> dict:
    """The package's default run, whole call, against its bare SolveDynamic calls with no outputs."""
    from ...api import simulate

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
            "cli_time": cli_time(task.benchmark, task.t_end)}


def _time_scaling(task: Task) -> dict:
    spec = _spec("pendulum", task.elements)
    out = _timed_runs(spec, task.engine, {"t_end": task.t_end}, task.repeats)
    out.pop("outputs")
    return out


def baseline_script() -> Path | None:
    """``benchmarks/handwritten_baseline.py`` of the source tree (or of the working folder), if present."""
    for root in (Path(__file__).resolve().parents[1], Path.cwd()):
        path = root / "benchmarks" / "handwritten_baseline.py"
        if path.is_file():
            return path
    return None


def _time_baseline(task: Task) -> dict:
    """The hand-written baseline at ``task.step``, each repeat a fresh process in an empty folder,
    interleaved with the package's default at the same step (in this process and as a whole process),
    so that drifts of the machine's load hit both alike."""
    from ...api import simulate

    script = baseline_script()
    spec = _spec(task.benchmark)
    kwargs = {"t_end": task.t_end, "step": task.step, "sample": task.sample}
    solve, process, out = [], [], {"status": "ok", "outputs": None}
    package = {"solve": [], "call": [], "process": []}
    for _ in range(task.repeats):
        start = time.perf_counter()
        result = simulate(spec, "exudyn", **kwargs)
        package["call"].append(time.perf_counter() - start)
        package["solve"].append(result.solve_time)
        package["process"].append(_process_time(task.benchmark, "exudyn", kwargs))
        with tempfile.TemporaryDirectory() as folder:
            start = time.perf_counter()
            proc = subprocess.run([sys.executable, str(script), task.benchmark, repr(task.t_end), repr(task.step)],
                                  capture_output=True, text=True, cwd=folder)
            elapsed = time.perf_counter() - start
            lines = [line for line in proc.stdout.splitlines() if line.startswith("BASELINE ")]
            if proc.returncode != 0 or not lines:
                out["status"] = f"failed: {(proc.stderr.strip().splitlines() or ['no output'])[-1]}"
                break
            report = json.loads(lines[-1][len("BASELINE "):])
            solve.append(report["solve_time"])
            process.append(elapsed)
            if out["outputs"] is None:
                out["outputs"] = _baseline_outputs(task, folder, report)
                out.update(steps=report["steps"], newton_iterations=report["newton_iterations"])
    out.update(repeats=len(solve), solve_time=statistics.median(solve) if solve else float("nan"),
               process_time=statistics.median(process) if process else float("nan"),
               package_solve_time=statistics.median(package["solve"]),
               package_call_time=statistics.median(package["call"]),
               package_process_time=statistics.median(package["process"]),
               package_outputs={n: np.asarray(v) for n, v in result.outputs.items()})
    return out


def _time_engines(task: Task) -> dict:
    """The reference engine against Exudyn, both with the package's defaults, runs interleaved."""
    from ...api import simulate

    spec = _spec(task.benchmark)
    times = {"reference": [], "exudyn": []}
    for _ in range(task.repeats):
        for engine in times:
            times[engine].append(simulate(spec, engine, t_end=task.t_end).solve_time)
    return {f"{engine}_solve_time": statistics.median(values) for engine, values in times.items()}


def _baseline_outputs(task: Task, folder: str, report: dict) -> dict:
    """The package's outputs evaluated from the baseline's sensor files, on the sample grid."""
    from ...model.refs import NodeRef

    mech = _spec(task.benchmark).mechanism()
    times = np.arange(0, round(task.t_end / task.sample) + 1) * task.sample
    coordinates = {}
    for name, path in report["sensor_files"].items():
        beam, index = name.split(":")
        ref = NodeRef(beam, int(index))
        data = np.loadtxt(os.path.join(folder, path), comments="#", delimiter=",", ndmin=2)
        columns = [np.interp(times, data[:, 0], data[:, 1 + c]) for c in range(4)]
        coordinates[ref] = np.column_stack(columns) + mech.reference(ref)
    return {o.name: o.evaluate(mech, coordinates) for o in mech.outputs}


# ---------------------------------------------------------------- the study
def _run_timed(executor, tasks, progress, start) -> list:
    """``run_task`` over ``tasks`` in order; ``executor`` None means a local pool of one worker process."""
    pool = executor if executor is not None else ProcessPoolExecutor(max_workers=1)
    results = []
    try:
        for done, (task, result) in enumerate(zip(tasks, pool.map(run_task, tasks)), start=1):
            results.append(result)
            if progress is not None:
                what = task.config.label if task.config else f"{task.kind} {task.engine} {task.elements or task.step:g}"
                progress(f"[time {done}/{len(tasks)}] {task.benchmark} {what} ({time.perf_counter() - start:.0f} s)")
    finally:
        if executor is None:
            pool.shutdown()
    return results


def run_bench(plan: Plan = FULL, models=BENCHMARK_NAMES, engines=None, executor: Executor | None = None,
              timing_executor: Executor | None = None, progress=None) -> dict:
    """Run the benchmark; returns the report (plain data, see :func:`write_report`).

    models: benchmark names; engines: engine names (default: every available
    one); executor: for the untimed reference runs (default: a local process
    pool); timing_executor: for the timed runs, which should run one at a
    time (default: a local pool of one worker process); progress: called
    with one line of text as work ends.
    """
    start = time.perf_counter()
    engines = tuple(engines) if engines is not None else available_engines()
    benches = [b for b in BENCHMARKS if b.name in models]
    if not benches or len(benches) != len(set(models)):
        raise ValueError(f"models must be among {BENCHMARK_NAMES}, got {list(models)}")
    configs = configurations(plan, engines)

    # 1. references (untimed, in parallel)
    cases, keys = [], []
    for bench in benches:
        for engine in engines:
            h = reference_step(plan, engine)
            for factor in (1, 2, 4):
                cases.append(Case(bench.spec, engine, dict(t_end=plan.end_time(bench), step=h * factor,
                                                           sample=plan.sample), label=f"{bench.name} {engine} {factor}h"))
                keys.append((bench.name, engine, factor))

    def ref_progress(done, total, case):
        if progress is not None:
            progress(f"[reference {done}/{total}] {case.label} ({time.perf_counter() - start:.0f} s)")

    ref_results = dict(zip(keys, run_cases(cases, executor, ref_progress)))

    # 2. timings, one at a time
    tasks = []
    for bench in benches:
        t_end = plan.end_time(bench)
        for config in configs:
            default = config.family == DEFAULT_FAMILY and config.step == DEFAULT_STEP
            tasks.append(Task("config", bench.name, config.engine, config, t_end, plan.sample,
                              repeats=plan.repeats, process=plan.process_runs == "all" or default))
        if {"exudyn", "reference"} <= set(engines):
            tasks.append(Task("engines", bench.name, "reference", t_end=t_end, repeats=max(plan.repeats, 3)))
        if "exudyn" in engines:
            tasks.append(Task("overhead", bench.name, "exudyn", t_end=t_end, repeats=max(plan.repeats, 3)))
            if baseline_script() is not None:
                tasks += [Task("baseline", bench.name, "exudyn", t_end=t_end, sample=plan.sample, step=h,
                               repeats=plan.repeats) for h in plan.baseline_steps]
    tasks += [Task("scaling", "pendulum", engine, t_end=plan.scaling_t_end, elements=n, repeats=plan.repeats)
              for engine in engines for n in plan.scaling_elements]
    timed = _run_timed(timing_executor, tasks, progress, start)
    report = analyse(plan, benches, engines, ref_results, tasks, timed)
    report["elapsed"] = time.perf_counter() - start
    return report


# ---------------------------------------------------------------- analysis
def _machine() -> dict:
    import exudyn
    import scipy

    return {"python": platform.python_version(), "platform": platform.platform(), "cpus": os.cpu_count(),
            "exudyn": exudyn.__version__, "numpy": np.__version__, "scipy": scipy.__version__}


def analyse(plan, benches, engines, ref_results, tasks, timed) -> dict:
    """Errors, references, baseline, overhead, scaling and targets from the raw measurements."""
    report = {"machine": _machine(), "plan": asdict(plan), "engines": list(engines), "benchmarks": {},
              "runs": [], "baseline": [], "overhead": [], "engines_same_step": [], "scaling": [], "notes": []}
    if baseline_script() is None:
        report["notes"].append("benchmarks/handwritten_baseline.py not found: no baseline measured")
    for bench in benches:
        entry = report["benchmarks"][bench.name] = {"t_end": plan.end_time(bench), "references": {}}
        for engine in engines:
            fine = ref_results[bench.name, engine, 1]
            check = richardson(fine, ref_results[bench.name, engine, 2], ref_results[bench.name, engine, 4])
            top = peaks(fine)
            for name in check:
                check[name]["peak"] = top[name]
                check[name]["estimated_relative_error"] = check[name]["estimated_error"] / top[name]
            entry["references"][engine] = {"step": reference_step(plan, engine), "outputs": check}
            entry["units"] = dict(fine.units)
    for task, data in zip(tasks, timed):
        if task.kind in ("config", "baseline"):
            engine = task.config.engine if task.config else "exudyn"
            reference = ref_results[task.benchmark, engine, 1]
            row = _run_row(task, data, reference, report["benchmarks"][task.benchmark]["references"][engine])
            report["runs" if task.kind == "config" else "baseline"].append(row)
        elif task.kind == "engines":
            report["engines_same_step"].append({"benchmark": task.benchmark, "step": DEFAULT_STEP, **data,
                                                "ratio": data["reference_solve_time"] / data["exudyn_solve_time"]})
        elif task.kind == "overhead":
            report["overhead"].append({"benchmark": task.benchmark, "t_end": task.t_end, **data,
                                       "ratio_call_to_bare": data["call_time"] / data["bare_solve_time"],
                                       "ratio_solve_to_bare": data["solve_time"] / data["bare_solve_time"]})
        else:
            report["scaling"].append({"engine": task.engine, "elements": task.elements, "t_end": task.t_end,
                                      "status": data["status"], "solve_time": data["solve_time"],
                                      "time_per_simulated_second": data["solve_time"] / task.t_end,
                                      "steps": data["steps"], "newton_iterations": data["newton_iterations"]})
    return reanalyse(report)


def reanalyse(report: dict) -> dict:
    """Recompute the derived parts of a report (comparisons, defaults, targets) from its measurements."""
    for row in report["runs"] + report["baseline"]:   # reports written before rows carried them
        refs = report["benchmarks"][row["benchmark"]]["references"][row["engine"]]["outputs"]
        row.setdefault("reference_errors", {n: v["estimated_error"] for n, v in refs.items()})
    report["scaling_fit"] = scaling_fit(report["scaling"])
    report["baseline_comparison"] = baseline_comparison(report)
    report["reference_vs_exudyn"] = reference_vs_exudyn(report)
    report["defaults"] = recommend_defaults(report)
    report["targets"] = targets(report)
    return report


def _newton_tolerance(config: Config) -> float:
    """The Newton tolerance a configuration ran with (NaN for explicit and solve_ivp runs, no Newton)."""
    options = dict(config.options)
    if "method" in options or options.get("solver", "generalized-alpha") != "generalized-alpha":
        return float("nan")
    if config.family == BASELINE_FAMILY:
        return 1e-8  # Exudyn's default
    return config.newton_tolerance if config.newton_tolerance is not None else DEFAULT_NEWTON_TOLERANCE


def _run_row(task, data, reference, ref_info) -> dict:
    config = task.config or Config(BASELINE_FAMILY, "exudyn", task.step)
    row = {"benchmark": task.benchmark, "engine": config.engine, "family": config.family, "label": config.label,
           "step": config.step if config.step is not None else task.sample,
           "newton_tolerance": _newton_tolerance(config),
           "options": dict(config.options), "status": data["status"], "repeats": data["repeats"],
           "solve_time": data["solve_time"], "call_time": data.get("call_time", float("nan")),
           "process_time": data.get("process_time", float("nan")), "steps": data.get("steps", 0),
           "newton_iterations": data.get("newton_iterations", 0), "errors": {}, "relative_errors": {},
           "reference_errors": {n: v["estimated_error"] for n, v in ref_info["outputs"].items()}}
    if data["outputs"] is not None and data["status"] == "ok":
        top = peaks(reference)
        row["errors"] = max_errors(data["outputs"], reference)
        row["relative_errors"] = {n: e / top[n] for n, e in row["errors"].items()}
        row["peaks"] = top
        row["max_relative_error"] = max(row["relative_errors"].values())
        # the error is resolved only where it is well above the reference's own estimated error
        row["reference_limited"] = any(row["errors"][n] < 3.0 * ref_info["outputs"][n]["estimated_error"]
                                       for n in row["errors"])
    else:
        row["max_relative_error"] = float("nan")
        row["reference_limited"] = False
    if "package_outputs" in data:   # the package's default at the same step, timed interleaved with the baseline
        errors = max_errors(data["package_outputs"], reference)
        top = peaks(reference)
        row.update(package_solve_time=data["package_solve_time"], package_call_time=data["package_call_time"],
                   package_process_time=data["package_process_time"],
                   package_max_relative_error=max(errors[n] / top[n] for n in errors))
    return row


def scaling_fit(rows) -> dict:
    """Per engine: exponent of time per simulated second against element count (least squares in
    log-log), over all counts and over counts >= 20 (where per-step overheads no longer dominate)."""
    out = {}
    for engine in sorted({r["engine"] for r in rows}):
        ok = [r for r in rows if r["engine"] == engine and r["status"] == "ok"]
        fits = {}
        for label, subset in (("all", ok), ("from_20", [r for r in ok if r["elements"] >= 20])):
            if len(subset) >= 2:
                n = np.log([r["elements"] for r in subset])
                t = np.log([r["time_per_simulated_second"] for r in subset])
                fits[label] = float(np.polyfit(n, t, 1)[0])
        out[engine] = fits
    return out


def _default_run(report, benchmark, engine="exudyn"):
    for row in report["runs"]:
        if (row["benchmark"] == benchmark and row["engine"] == engine and row["status"] == "ok"
                and row["step"] == DEFAULT_STEP and row["family"] == (DEFAULT_FAMILY if engine == "exudyn"
                                                                      else "reference GA")):
            return row
    return None


def _time_at_error(rows, error: float, key: str):
    """Time (``key``) at which the curve of ``rows`` reaches ``error``: log-log interpolation between
    neighbouring points, extrapolated from the end points; returns ``(time, how)``."""
    points = sorted((r["max_relative_error"], r[key]) for r in rows
                    if r["status"] == "ok" and math.isfinite(r["max_relative_error"]) and math.isfinite(r[key]))
    if len(points) < 2:
        return float("nan"), "too few points"
    e = np.log([p[0] for p in points])
    t = np.log([p[1] for p in points])
    x = math.log(error)
    if e[0] <= x <= e[-1]:
        return float(np.exp(np.interp(x, e, t))), "interpolated"
    i = (0, 1) if x < e[0] else (-2, -1)
    slope = (t[i[1]] - t[i[0]]) / (e[i[1]] - e[i[0]]) if e[i[1]] != e[i[0]] else 0.0
    return float(np.exp(t[i[0]] + slope * (x - e[i[0]]))), "extrapolated"


def baseline_comparison(report) -> list:
    """Per benchmark: the baseline against the package's default at equal step and at equal error.

    Equal step: medians of the interleaved runs at the default step.  Equal
    error: the baseline's solve time interpolated (log-log, over its steps) to
    the package default's largest relative error, over the package's solve
    time at the default step.
    """
    out = []
    for name in report["benchmarks"]:
        rows = [r for r in report["baseline"] if r["benchmark"] == name and r["status"] == "ok"]
        same = next((r for r in rows if r["step"] == DEFAULT_STEP and "package_solve_time" in r), None)
        if same is None:
            continue
        at_error, how = _time_at_error(rows, same["package_max_relative_error"], "solve_time")
        out.append({"benchmark": name, "step": DEFAULT_STEP,
                    "default_solve_time": same["package_solve_time"],
                    "default_process_time": same["package_process_time"],
                    "default_max_relative_error": same["package_max_relative_error"],
                    "baseline_solve_time_equal_step": same["solve_time"],
                    "baseline_process_time_equal_step": same["process_time"],
                    "baseline_max_relative_error_equal_step": same["max_relative_error"],
                    "ratio_equal_step": same["solve_time"] / same["package_solve_time"],
                    "ratio_equal_step_process": same["process_time"] / same["package_process_time"],
                    "baseline_solve_time_equal_error": at_error, "equal_error_how": how,
                    "ratio_equal_error": at_error / same["package_solve_time"]})
    return out


def reference_vs_exudyn(report) -> list:
    """Per benchmark and step: reference GA solve time over Exudyn GA solve time (default settings),
    from the runs of the two families (measured at different moments; the target uses the interleaved
    ``engines_same_step`` measurement instead)."""
    out = []
    for name in report["benchmarks"]:
        exu = {r["step"]: r for r in report["runs"] if r["benchmark"] == name and r["family"] == DEFAULT_FAMILY
               and r["status"] == "ok"}
        for r in report["runs"]:
            if r["benchmark"] == name and r["family"] == "reference GA" and r["status"] == "ok" and r["step"] in exu:
                out.append({"benchmark": name, "step": r["step"], "reference_solve_time": r["solve_time"],
                            "exudyn_solve_time": exu[r["step"]]["solve_time"],
                            "ratio": r["solve_time"] / exu[r["step"]]["solve_time"]})
    return out


#: A solver setting may become the default only if it raises no benchmark's largest
#: relative error by more than this fraction at any measured step ...
DEFAULT_ERROR_SLACK = 0.01
#: ... and saves more than this fraction of the solve time at the default step (timing noise).
DEFAULT_TIME_MARGIN = 0.03


def recommend_defaults(report) -> dict:
    """The rule the Exudyn defaults follow, applied to this run's measurements.

    Every generalized-alpha family of the Exudyn engine is compared with the
    package's defaults (family "exudyn GA") step by step: its worst ratio of
    largest relative errors over all benchmarks and steps, and its mean ratio
    of solve times at the default step.  A family qualifies when the former is
    at most ``1 + DEFAULT_ERROR_SLACK``; the recommendation is the qualifying
    family that is fastest by more than ``DEFAULT_TIME_MARGIN``, or the
    current defaults when none is.
    """
    runs = [r for r in report["runs"] if r["engine"] == "exudyn" and r["status"] == "ok"]
    base = {(r["benchmark"], r["step"]): r for r in runs if r["family"] == DEFAULT_FAMILY}
    families = []
    for family in dict.fromkeys(r["family"] for r in runs if r["family"].startswith("exudyn GA ")):
        pairs = [(r, base[r["benchmark"], r["step"]]) for r in runs
                 if r["family"] == family and (r["benchmark"], r["step"]) in base]
        failed = any(r["family"] == family and r["status"] != "ok" for r in report["runs"])
        if not pairs:
            continue
        error_ratio = max(r["max_relative_error"] / b["max_relative_error"] for r, b in pairs)
        at_default = [r["solve_time"] / b["solve_time"] for r, b in pairs if r["step"] == DEFAULT_STEP]
        time_ratio = float(np.exp(np.mean(np.log(at_default)))) if at_default else float("nan")
        families.append({"family": family, "worst_error_ratio": error_ratio, "time_ratio_at_default_step": time_ratio,
                         "qualifies": bool(error_ratio <= 1.0 + DEFAULT_ERROR_SLACK and not failed)})
    faster = [f for f in families if f["qualifies"] and f["time_ratio_at_default_step"] < 1.0 - DEFAULT_TIME_MARGIN]
    best = min(faster, key=lambda f: f["time_ratio_at_default_step"])["family"] if faster else DEFAULT_FAMILY
    return {"families": families, "recommended": best,
            "rule": f"error ratio <= {1 + DEFAULT_ERROR_SLACK:g} at every step and benchmark, "
                    f"time ratio < {1 - DEFAULT_TIME_MARGIN:g} at h = {DEFAULT_STEP:g} s"}


def targets(report) -> list:
    """The issue's four targets, each a ratio from this run, with its limit and verdict."""
    out = []

    def add(name, value, limit, passes, detail):
        out.append({"target": name, "value": value, "limit": limit,
                    "passed": bool(passes) if math.isfinite(value) else None, "detail": detail})

    if report["overhead"]:
        worst = max(report["overhead"], key=lambda r: r["ratio_call_to_bare"])
        add("package run / bare SolveDynamic", worst["ratio_call_to_bare"], 1.1, worst["ratio_call_to_bare"] <= 1.1,
            ", ".join(f"{r['benchmark']} {r['ratio_call_to_bare']:.3f}" for r in report["overhead"]))
    if report["baseline_comparison"]:
        worst = min(report["baseline_comparison"], key=lambda r: r["ratio_equal_error"])
        add("baseline / package default at equal error", worst["ratio_equal_error"], 1.5,
            worst["ratio_equal_error"] >= 1.5,
            ", ".join(f"{r['benchmark']} {r['ratio_equal_error']:.2f} ({r['equal_error_how']}; equal step "
                      f"{r['ratio_equal_step']:.2f})" for r in report["baseline_comparison"]))
    pairs = report.get("engines_same_step", [])
    if pairs:
        worst = max(pairs, key=lambda r: r["ratio"])
        add("reference GA / Exudyn GA at the same step", worst["ratio"], 2.0, worst["ratio"] <= 2.0,
            ", ".join(f"{r['benchmark']} {r['ratio']:.2f}" for r in pairs) + f" (h = {DEFAULT_STEP:g} s)")
    for engine, fits in report["scaling_fit"].items():
        value = fits.get("all", float("nan"))
        add(f"scaling exponent, {engine}", value, 1.0, value <= 1.0,
            f"all counts {value:.2f}, from 20 elements {fits.get('from_20', float('nan')):.2f}")
    return out


# ---------------------------------------------------------------- writing
OUTPUT_NAMES = ("angle", "tip_deflection", "crank_angle", "slider_x", "rod_midpoint_deflection")
TABLE_COLUMNS = (["benchmark", "engine", "family", "label", "step", "newton_tolerance", "options", "status",
                  "repeats", "solve_time", "call_time", "process_time", "steps", "newton_iterations",
                  "max_relative_error", "reference_limited"]
                 + [f"error:{n}" for n in OUTPUT_NAMES] + [f"peak:{n}" for n in OUTPUT_NAMES]
                 + [f"reference_error:{n}" for n in OUTPUT_NAMES])


def _cell(value) -> str:
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.6g}"
    if isinstance(value, dict):
        return json.dumps(value, sort_keys=True)
    return str(value)


def write_runs_csv(path, rows) -> None:
    """The runs as CSV in the shipped table's format (:data:`TABLE_COLUMNS`)."""
    table = []
    for r in rows:
        flat = {k: r.get(k, "") for k in TABLE_COLUMNS[:16]}
        flat.update({f"error:{n}": r["errors"].get(n, float("nan")) for n in OUTPUT_NAMES})
        flat.update({f"peak:{n}": r.get("peaks", {}).get(n, float("nan")) for n in OUTPUT_NAMES})
        flat.update({f"reference_error:{n}": r.get("reference_errors", {}).get(n, float("nan")) for n in OUTPUT_NAMES})
        table.append([_cell(flat[c]) for c in TABLE_COLUMNS])
    _write_csv(path, TABLE_COLUMNS, table)


def _write_csv(path, header, table) -> None:
    """CSV with quoting (the options column holds JSON, commas included), written atomically."""
    with atomic_path(path, "--out") as tmp, open(tmp, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(header)
        writer.writerows(table)


def _json_default(value):
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    raise TypeError(type(value).__name__)


def write_report(report: dict, out_dir) -> list:
    """Write ``bench.json``, the CSV tables and the figures to ``out_dir``; returns the paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [out_dir / "bench.json", out_dir / "work_precision.csv", out_dir / "baseline.csv",
             out_dir / "scaling.csv"]
    with atomic_path(paths[0], "--out") as tmp:
        Path(tmp).write_text(json.dumps(report, indent=1, default=_json_default, allow_nan=True))
    write_runs_csv(paths[1], report["runs"])
    write_runs_csv(paths[2], report["baseline"])
    scaling_cols = ["engine", "elements", "t_end", "status", "solve_time", "time_per_simulated_second",
                    "steps", "newton_iterations"]
    _write_csv(paths[3], scaling_cols, [[_cell(r[c]) for c in scaling_cols] for r in report["scaling"]])
    paths += plot_report(report, out_dir)
    return [str(p) for p in paths]


def plot_report(report: dict, out_dir: Path) -> list:
    """Work-precision figures (one per benchmark) and the scaling figure; returns their paths."""
    from ...reports.figures import plt, save_figure

    paths = []
    for name, entry in report["benchmarks"].items():
        rows = [r for r in report["runs"] + report["baseline"] if r["benchmark"] == name and r["status"] == "ok"]
        outputs = list(entry["units"])
        fig, axes = plt.subplots(1, len(outputs), figsize=(5.2 * len(outputs), 4.6), squeeze=False)
        families = list(dict.fromkeys(r["family"] for r in rows))
        cycle = [plt.cm.tab20(i) for i in range(20)]
        for ax, output in zip(axes[0], outputs):
            for k, family in enumerate(families):
                points = sorted((r["solve_time"], r["errors"][output]) for r in rows if r["family"] == family)
                style = "-" if family.startswith("exudyn") else "--" if family.startswith("reference") else ":"
                ax.loglog([p[0] for p in points], [p[1] for p in points], style, marker="o", ms=3,
                          color=cycle[k % len(cycle)], label=family)
            for engine, ref in entry["references"].items():
                ax.axhline(ref["outputs"][output]["estimated_error"], color="grey", lw=0.8,
                           ls="-" if engine == "exudyn" else "--")
            ax.set_xlabel("solve time (s)")
            ax.set_ylabel(f"max |error| of {output} ({entry['units'][output]})")
            ax.grid(True, which="both", alpha=0.3)
        axes[0, 0].legend(fontsize=7)
        fig.suptitle(f"{name}, 0-{entry['t_end']:g} s: work-precision (grey: estimated error of the reference)")
        fig.tight_layout()
        path = out_dir / f"work_precision_{name}.png"
        save_figure(fig, path)
        paths.append(path)
    if report["scaling"]:
        fig, ax = plt.subplots(figsize=(6, 4.5))
        for engine, fits in report["scaling_fit"].items():
            rows = [r for r in report["scaling"] if r["engine"] == engine and r["status"] == "ok"]
            ax.loglog([r["elements"] for r in rows], [r["time_per_simulated_second"] for r in rows], "o-",
                      label=f"{engine} (exponent {fits.get('all', float('nan')):.2f})")
        ax.set_xlabel("elements")
        ax.set_ylabel("solve time per simulated second (s)")
        ax.set_title(f"pendulum, h = {DEFAULT_STEP:g} s")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
        fig.tight_layout()
        path = out_dir / "scaling.png"
        save_figure(fig, path)
        paths.append(path)
    return paths


def format_summary(report: dict) -> str:
    """The targets, the baseline comparison and the references as text."""
    lines = [f"{'target':<46} {'value':>8} {'limit':>6}  result  detail"]
    for t in report["targets"]:
        verdict = {True: "pass", False: "FAIL", None: "n/a"}[t["passed"]]
        lines.append(f"{t['target']:<46} {t['value']:8.3f} {t['limit']:6.2f}  {verdict:<6}  {t['detail']}")
    lines.append("")
    defaults = report["defaults"]
    lines.append(f"Exudyn solver settings against the defaults ({defaults['rule']}):")
    for f in defaults["families"]:
        lines.append(f"  {f['family']:<40} time {f['time_ratio_at_default_step']:6.3f}  worst error "
                     f"{f['worst_error_ratio']:7.3f}  {'qualifies' if f['qualifies'] else ''}")
    lines.append(f"  recommended: {defaults['recommended']}")
    lines.append("")
    lines.append("references (Richardson from h, 2h, 4h): estimated relative error, observed order")
    for name, entry in report["benchmarks"].items():
        for engine, ref in entry["references"].items():
            parts = [f"{o} {v['estimated_relative_error']:.1e} (p={v['observed_order']:.2f})"
                     for o, v in ref["outputs"].items()]
            lines.append(f"  {name} {engine} h={ref['step']:.4g}: " + ", ".join(parts))
    lines += [f"note: {n}" for n in report["notes"]]
    return "\n".join(lines)


# ---------------------------------------------------------------- the shipped table and accuracy=
def read_table(path=TABLE) -> list:
    """Rows of a work-precision table as dicts (numbers as floats, options as dicts)."""
    if not os.path.isfile(path):
        raise ValueError(f"no work-precision table {os.fspath(path)!r}: make it with "
                         f"python -m ancf_models bench --write-table")
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    for row in rows:
        row["options"] = json.loads(row["options"]) if row["options"] else {}
        for key, value in list(row.items()):
            if key not in ("benchmark", "engine", "family", "label", "options", "status", "reference_limited"):
                row[key] = float(value) if value != "" else float("nan")
    return rows


def benchmark_of(spec) -> str:
    """The benchmark name of a model specification (raises ValueError for any other)."""
    for bench in BENCHMARKS:
        if type(spec) is type(bench.spec) and getattr(spec, "moment", None) == getattr(bench.spec, "moment", None):
            return bench.name
    raise ValueError(f"accuracy= chooses from measurements of the benchmarks {BENCHMARK_NAMES}; "
                     f"no table covers a {type(spec).__name__}: give step= instead")


def settings_for_accuracy(spec, accuracy, engine: str = "exudyn", t_end=None, sample=None, outputs=None,
                          table=None) -> tuple:
    """The cheapest measured settings of ``engine`` meeting ``accuracy`` on ``spec``'s benchmark.

    accuracy: a float, the largest acceptable error of every output (or of
        ``outputs``) as a fraction of its peak magnitude (e.g. 1e-3); or a dict
        ``{output: largest absolute error in its unit}``.
    t_end, sample: the run's (None: the defaults); settings whose step does not
        divide them are skipped.
    A setting meets the accuracy when its measured error plus the estimated
    error of the reference it was measured against is within it, for every
    output concerned.  Returns ``(simulate keyword arguments, info)``; ``info``
    names the chosen row and these error bounds.  Raises ValueError when no measured setting
    meets the accuracy.  The table was measured on the paper's parameters;
    for changed parameters it is a guide, not a guarantee.
    """
    from ...settings import RunSettings

    name = benchmark_of(spec)
    if isinstance(accuracy, dict):
        limits = {k: float(v) for k, v in accuracy.items()}
        if not limits or not all(math.isfinite(v) and v > 0 for v in limits.values()):
            raise ValueError(f"accuracy: every value must be a positive number, got {accuracy!r}")
        relative = False
    else:
        if isinstance(accuracy, bool) or not isinstance(accuracy, (int, float)) or not math.isfinite(accuracy) \
                or accuracy <= 0:
            raise ValueError(f"accuracy must be a positive number (fraction of each output's peak) or a dict "
                             f"{{output: absolute error}}, got {accuracy!r}")
        names = outputs if outputs is not None else [o.name for o in spec.mechanism().outputs]
        limits = {n: float(accuracy) for n in names}
        relative = True
    known = {o.name for o in spec.mechanism().outputs}
    unknown = set(limits) - known
    if unknown:
        raise ValueError(f"accuracy: unknown output(s) {sorted(unknown)}; outputs are {sorted(known)}")
    rows = read_table() if table is None else table
    t_end = spec.default_t_end if t_end is None else t_end
    sample = DEFAULT_SAMPLE if sample is None else sample
    jumps = spec.mechanism().jump_times()
    candidates = []
    for row in rows:
        if row["benchmark"] != name or row["engine"] != engine or row["status"] != "ok":
            continue
        # a bound on the error against the exact solution: measured error plus the reference's own (Richardson)
        errors = {n: (row[f"error:{n}"] + row[f"reference_error:{n}"]) / (row[f"peak:{n}"] if relative else 1.0)
                  for n in limits}
        if not all(errors[n] <= limits[n] for n in limits):
            continue
        is_ivp = "rtol" in row["options"]
        step = sample if is_ivp else row["step"]
        try:
            RunSettings(t_end=t_end, step=step, sample=sample).check_jumps(jumps)
        except ValueError:
            continue
        candidates.append((row["solve_time"], row, step, errors))
    if not candidates:
        best = min((r for r in rows if r["benchmark"] == name and r["engine"] == engine and r["status"] == "ok"),
                   key=lambda r: r["max_relative_error"], default=None)
        hint = (f"; the most accurate measured setting, {best['label']}, reaches {best['max_relative_error']:.2g} "
                f"of peak (measured against a reference good to about "
                f"{max(best[f'reference_error:{n}'] / best[f'peak:{n}'] for n in limits):.1g})") if best else ""
        raise ValueError(f"accuracy {accuracy!r}: no measured {engine} setting of {name} meets it "
                         f"(with t_end = {t_end:g} s, sample = {sample:g} s){hint}")
    _, row, step, errors = min(candidates, key=lambda c: c[0])
    kwargs = {"step": step}
    if not math.isnan(row["newton_tolerance"]):
        kwargs["newton_tolerance"] = row["newton_tolerance"]
    if row["options"]:
        kwargs["options"] = dict(row["options"])
    info = {"requested": accuracy, "benchmark": name, "chosen": row["label"], "error_bounds": errors,
            "relative": relative, "measured_solve_time": row["solve_time"]}
    return kwargs, info


# ---------------------------------------------------------------- command line
def register(commands) -> None:
    """Add the ``bench`` sub-command (see :mod:`ancf_models.cli`)."""
    bench = commands.add_parser("bench", help="work-precision benchmark: run time against error, every engine")
    bench.add_argument("--model", action="append", default=None, metavar="NAME",
                       help=f"benchmark to run (repeatable): {', '.join(BENCHMARK_NAMES)} (default all)")
    bench.add_argument("--engine", action="append", default=None, metavar="NAME",
                       help="engine to run (repeatable; default every available one)")
    bench.add_argument("--quick", action="store_true", help="a few seconds: short spans, few settings")
    bench.add_argument("--out", default="bench", help="folder for bench.json, CSV tables, figures (default bench/)")
    bench.add_argument("--write-table", action="store_true",
                       help=f"also replace the shipped table {TABLE.name} (full run of all models and engines only)")
    bench.add_argument("--from", dest="from_report", metavar="BENCH.JSON",
                       help="measure nothing: re-analyse a bench.json of an earlier run, write its tables and figures")
    bench.set_defaults(handler=_bench)


def _bench(args) -> int:
    from ...engines import ENGINES

    models = tuple(args.model) if args.model else BENCHMARK_NAMES
    for name in models:
        if name not in BENCHMARK_NAMES:
            raise ValueError(f"--model must be one of {', '.join(BENCHMARK_NAMES)}, got {name!r}")
    engines = tuple(args.engine) if args.engine else available_engines()
    for name in engines:
        if name not in ENGINES:
            raise ValueError(f"--engine must be one of {', '.join(ENGINES)}, got {name!r}")
    if args.write_table and (args.quick or set(models) != set(BENCHMARK_NAMES)):
        raise ValueError("--write-table needs the full benchmark of every model (no --quick, no --model)")
    checks.output_folder("--out", args.out)
    if args.from_report:
        if not os.path.isfile(args.from_report):
            raise ValueError(f"--from: no file {args.from_report!r}")
        report = reanalyse(json.loads(Path(args.from_report).read_text()))
    else:
        plan = QUICK if args.quick else FULL
        print(f"bench: {len(models)} benchmark(s) on {', '.join(engines)} ({'quick' if args.quick else 'full'})",
              file=sys.stderr)
        report = run_bench(plan, models, engines, progress=lambda line: print(line, file=sys.stderr))
    paths = write_report(report, args.out)
    if args.write_table:
        write_runs_csv(TABLE, report["runs"])
        paths.append(str(TABLE))
    print(format_summary(report))
    print(f"{len(paths)} files in {args.out}/ (measured in {report['elapsed']:.0f} s)")
    return 0


def _one(argv) -> int:
    """``python -m ancf_models.benchmark --one JOB OUT.csv``: one run in this process, CSV written."""
    from ...api import simulate

    job = json.loads(argv[1])
    result = simulate(_spec(job["benchmark"]), job["engine"], **job["kwargs"])
    result.write_csv(argv[2])
    return 0


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--one":
        sys.exit(_one(sys.argv[1:]))
    sys.exit("usage: python -m ancf_models.benchmark --one JOB OUT.csv (see python -m ancf_models bench)")
