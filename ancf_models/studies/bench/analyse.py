"""The benchmark's analysis: from the raw measurements of :mod:`.measure` to the
report (plain data): errors against the references, the baseline comparison,
the scaling fit, the defaults' rule and the targets."""
from __future__ import annotations

import importlib.metadata
import math
import os
import platform
from dataclasses import asdict

import numpy as np

from ... import metrics
from ...settings import DEFAULT_NEWTON_TOLERANCE, DEFAULT_STEP
from .measure import baseline_script
from .plan import (BASELINE_FAMILY, BASELINE_NEWTON_TOLERANCE, DEFAULT_FAMILY, ENGINE_FAMILIES, FFR_LINEAR_FAMILY,
                   REFERENCE_FAMILY, TARGET_ENGINES, Config, reference_step)

#: A solver setting may become the default only if it raises no benchmark's largest
#: relative error by more than this fraction at any measured step ...
DEFAULT_ERROR_SLACK = 0.01
#: ... and saves more than this fraction of the solve time at the default step (timing noise).
DEFAULT_TIME_MARGIN = 0.03
#: The verdict of every target in a quick run (``Plan.quick``).
QUICK_VERDICT = "not measured in --quick"
#: A row's error is resolved only where it is at least this many times the reference's estimated error.
REFERENCE_LIMIT = 3.0


def _version(package: str):
    """The installed version of ``package``, or None."""
    try:
        return importlib.metadata.version(package)
    except importlib.metadata.PackageNotFoundError:
        return None


def _machine() -> dict:
    """The machine and the versions of Python, Exudyn, NumPy and SciPy."""
    return {"python": platform.python_version(), "platform": platform.platform(), "cpus": os.cpu_count(),
            **{name: _version(name) for name in ("exudyn", "numpy", "scipy")}}


def analyse(plan, benches, engines, ref_results, tasks, timed) -> dict:
    """The report (plain data) from the raw measurements.

    plan: the :class:`~.plan.Plan`; benches: the named cases measured;
    ref_results: ``{(case name, engine, factor): Result}`` of
    :func:`~.measure.measure_references`; tasks, timed: the timed tasks and
    their results (:func:`~.measure.run_timed`).  Per case and engine the
    reference's Richardson check; per run its errors (output units) against its
    engine's reference; the baseline, overhead, engine and scaling timings (s);
    then the derived parts of :func:`reanalyse`.
    """
    report = {"machine": _machine(), "plan": asdict(plan), "engines": list(engines), "benchmarks": {},
              "runs": [], "baseline": [], "overhead": [], "engines_same_step": [], "scaling": [], "notes": []}
    if baseline_script() is None:
        report["notes"].append("ancf_models/studies/bench/baseline.py not found: no baseline measured")
    if "ffr" in engines:
        report["notes"] += _ffr_notes(plan)
    for bench in benches:
        entry = report["benchmarks"][bench.name] = {"t_end": plan.end_time(bench), "references": {}}
        for engine in engines:
            fine = ref_results[bench.name, engine, 1]
            check = metrics.richardson(fine, ref_results[bench.name, engine, 2], ref_results[bench.name, engine, 4])
            top = metrics.peaks(fine)
            for name in check:
                check[name]["peak"] = top[name]
                check[name]["estimated_relative_error"] = check[name]["estimated_error"] / top[name]
            entry["references"][engine] = {"step": reference_step(plan, engine), "outputs": check}
            entry["units"] = dict(fine.units)
    for task, data in zip(tasks, timed):
        if task.kind in ("config", "baseline"):
            engine = task.config.engine if task.config else "exudyn"
            reference = ref_results[task.benchmark, engine, 1]
            row = run_row(task, data, reference, report["benchmarks"][task.benchmark]["references"][engine])
            report["runs" if task.kind == "config" else "baseline"].append(row)
        elif task.kind == "engines":
            report["engines_same_step"].append(same_step_row(task, data))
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


def _ffr_notes(plan) -> list:
    """What the report's FFR numbers are measured against and how (the notes of a run with the FFR)."""
    coarse = sorted({h for h in plan.ffr_steps + plan.ffr_linear_steps if h > plan.sample}, reverse=True)
    notes = [f"{FFR_LINEAR_FAMILY} (the paper's linear FFR) is measured against the FFR reference of the "
             "default options (geometric stiffening), as Exudyn's option variants against Exudyn's: its error "
             "includes the model difference between the two, which does not shrink with the step",
             "ffr in engines_same_step (ffr_ratio: FFR / Exudyn solve time at the same step, hence per step) and "
             "in scaling (the pendulum's 10 modes at every element count) is reported without a target"]
    if coarse:
        notes.append("FFR steps above the sample interval (" + ", ".join(f"{h:g}" for h in coarse) + " s) are "
                     "sampled on the coarsest common grid (a row's sample): their errors are the largest over "
                     "those samples only")
    return notes


def same_step_row(task, data: dict) -> dict:
    """One row of ``engines_same_step`` from an "engines" task: the median solve times (s) of each
    engine, ``ratio`` reference / Exudyn (the target's) and ``ffr_ratio`` FFR / Exudyn (no target),
    where measured, and each engine's time per step (s)."""
    row = {"benchmark": task.benchmark, "step": DEFAULT_STEP, **data}
    for engine, key in (("reference", "ratio"), ("ffr", "ffr_ratio")):
        if f"{engine}_solve_time" in data:
            row[key] = data[f"{engine}_solve_time"] / data["exudyn_solve_time"]
    if data.get("steps"):
        for engine in (*task.others, "exudyn"):
            row[f"{engine}_time_per_step"] = data[f"{engine}_solve_time"] / data["steps"]
    return row


def reanalyse(report: dict) -> dict:
    """Recompute the derived parts of a report (comparisons, defaults, targets) from its measurements;
    returns the report, changed in place."""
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
        return BASELINE_NEWTON_TOLERANCE
    return config.newton_tolerance if config.newton_tolerance is not None else DEFAULT_NEWTON_TOLERANCE


def run_row(task, data: dict, reference, ref_info: dict) -> dict:
    """One row of the report's ``runs`` (a "config" task) or ``baseline`` (a "baseline" task).

    data: the task's measurement; reference: its engine's reference Result;
    ref_info: that reference's entry of the report (its Richardson check).
    Errors are the largest differences over time from the reference (output
    units), relative errors those over the reference's peak; times in s.
    """
    config = task.config or Config(BASELINE_FAMILY, "exudyn", task.step)
    row = {"benchmark": task.benchmark, "engine": config.engine, "family": config.family, "label": config.label,
           "step": config.step if config.step is not None else task.sample, "sample": config.run_sample(task.sample),
           "newton_tolerance": _newton_tolerance(config),
           "options": dict(config.options), "status": data["status"], "repeats": data["repeats"],
           "solve_time": data["solve_time"], "call_time": data.get("call_time", float("nan")),
           "process_time": data.get("process_time", float("nan")), "steps": data.get("steps", 0),
           "newton_iterations": data.get("newton_iterations", 0), "errors": {}, "relative_errors": {},
           "reference_errors": {n: v["estimated_error"] for n, v in ref_info["outputs"].items()}}
    top = metrics.peaks(reference)
    if data["outputs"] is not None and data["status"] == "ok":
        row["errors"] = metrics.max_errors(data["outputs"], _on_run_grid(reference, data.get("times")))
        row["relative_errors"] = {n: e / top[n] for n, e in row["errors"].items()}
        row["peaks"] = top
        row["max_relative_error"] = max(row["relative_errors"].values())
        row["reference_limited"] = any(row["errors"][n] < REFERENCE_LIMIT * ref_info["outputs"][n]["estimated_error"]
                                       for n in row["errors"])
    else:
        row["max_relative_error"] = float("nan")
        row["reference_limited"] = False
    if "package_outputs" in data:   # the package's default at the same step, timed interleaved with the baseline
        errors = metrics.max_errors(data["package_outputs"], reference)
        row.update(package_solve_time=data["package_solve_time"], package_call_time=data["package_call_time"],
                   package_process_time=data["package_process_time"],
                   package_max_relative_error=max(errors[n] / top[n] for n in errors))
    return row


def _on_run_grid(reference, times):
    """The outputs of ``reference`` at a run's sample ``times`` (s), a subset of the reference's own
    (a run sampled more coarsely than the grid, :meth:`~.plan.Config.run_sample`); the reference
    itself when ``times`` is None or its own."""
    if times is None or len(times) == len(reference.times):
        return reference
    times = np.asarray(times)
    index = np.abs(reference.times[:, None] - times[None, :]).argmin(axis=0)
    if np.abs(reference.times[index] - times).max() > 1e-9:
        raise ValueError("a run's sample times are not among its reference's")
    return {name: np.asarray(values)[index] for name, values in reference.outputs.items()}


def scaling_fit(rows) -> dict:
    """Per engine: exponent of time per simulated second against element count (least squares in
    log-log, :func:`~ancf_models.metrics.fitted_exponent`), over all counts ("all") and over counts
    >= 20 ("from_20", where per-step overheads no longer dominate)."""
    out = {}
    for engine in sorted({r["engine"] for r in rows}):
        ok = [r for r in rows if r["engine"] == engine and r["status"] == "ok"]
        fits = {}
        for label, subset in (("all", ok), ("from_20", [r for r in ok if r["elements"] >= 20])):
            if len(subset) >= 2:
                fits[label] = metrics.fitted_exponent([r["elements"] for r in subset],
                                                      [r["time_per_simulated_second"] for r in subset])
        out[engine] = fits
    return out


def default_run(report: dict, benchmark: str, engine: str = "exudyn"):
    """The report's run of ``engine`` with the package's defaults on the named case ``benchmark``
    (the engine's family of :data:`~.plan.ENGINE_FAMILIES`, default step), or None."""
    family = ENGINE_FAMILIES.get(engine, REFERENCE_FAMILY)
    for row in report["runs"]:
        if (row["benchmark"] == benchmark and row["engine"] == engine and row["status"] == "ok"
                and row["step"] == DEFAULT_STEP and row["family"] == family):
            return row
    return None


def time_at_error(rows, error: float, key: str) -> tuple:
    """Time (s, the rows' ``key``) at which the curve of ``rows`` reaches the relative ``error``:
    log-log interpolation between neighbouring points, extrapolated from the end points;
    returns ``(time, how)``, ``how`` one of "interpolated", "extrapolated", "too few points"."""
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


def baseline_comparison(report: dict) -> list:
    """Per benchmark: the baseline against the package's default at equal step and at equal error.

    Equal step: medians of the interleaved runs at the default step.  Equal
    error: the baseline's solve time (s) interpolated (log-log, over its steps) to
    the package default's largest relative error, over the package's solve
    time at the default step.
    """
    out = []
    for name in report["benchmarks"]:
        rows = [r for r in report["baseline"] if r["benchmark"] == name and r["status"] == "ok"]
        same = next((r for r in rows if r["step"] == DEFAULT_STEP and "package_solve_time" in r), None)
        if same is None:
            continue
        at_error, how = time_at_error(rows, same["package_max_relative_error"], "solve_time")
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


def reference_vs_exudyn(report: dict) -> list:
    """Per benchmark and step: reference GA solve time over Exudyn GA solve time (s/s, default settings),
    from the runs of the two families (measured at different moments; the target uses the interleaved
    ``engines_same_step`` measurement instead)."""
    out = []
    for name in report["benchmarks"]:
        exu = {r["step"]: r for r in report["runs"] if r["benchmark"] == name and r["family"] == DEFAULT_FAMILY
               and r["status"] == "ok"}
        for r in report["runs"]:
            if r["benchmark"] == name and r["family"] == REFERENCE_FAMILY and r["status"] == "ok" and r["step"] in exu:
                out.append({"benchmark": name, "step": r["step"], "reference_solve_time": r["solve_time"],
                            "exudyn_solve_time": exu[r["step"]]["solve_time"],
                            "ratio": r["solve_time"] / exu[r["step"]]["solve_time"]})
    return out


def recommend_defaults(report: dict) -> dict:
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
    for family in dict.fromkeys(r["family"] for r in runs if r["family"].startswith(DEFAULT_FAMILY + " ")):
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


def targets(report: dict) -> list:
    """The issue's four targets, each a ratio from this run, with its limit and verdict
    (``passed`` None when the ratio could not be measured); set on the engines of
    :data:`~.plan.TARGET_ENGINES` only."""
    out = []

    def add(name, value, limit, passes, detail):
        """Append the target ``name``: ``value`` against ``limit``, passed if ``passes``."""
        out.append({"target": name, "value": value, "limit": limit,
                    "passed": bool(passes) if math.isfinite(value) else None, "detail": detail})

    _targets(report, add)
    if report.get("plan", {}).get("quick"):   # 0.1 s runs: the per-call set-up and noise dominate the ratios
        for t in out:
            t.update(passed=None, detail=f"{QUICK_VERDICT} (its runs are too short for this ratio); {t['detail']}")
    return out


def _targets(report: dict, add) -> None:
    """Call ``add(name, value, limit, passes, detail)`` for each target this report has measured."""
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
    pairs = [r for r in report.get("engines_same_step", []) if "ratio" in r]
    if pairs:
        worst = max(pairs, key=lambda r: r["ratio"])
        add("reference GA / Exudyn GA at the same step", worst["ratio"], 2.0, worst["ratio"] <= 2.0,
            ", ".join(f"{r['benchmark']} {r['ratio']:.2f}" for r in pairs) + f" (h = {DEFAULT_STEP:g} s)")
    for engine, fits in report["scaling_fit"].items():
        if engine not in TARGET_ENGINES:
            continue
        value = fits.get("all", float("nan"))
        add(f"scaling exponent, {engine}", value, 1.0, value <= 1.0,
            f"all counts {value:.2f}, from 20 elements {fits.get('from_20', float('nan')):.2f}")
