"""The benchmark's analysis: from the raw measurements of :mod:`.measure` to the
report (plain data): errors against the references, the baseline comparison,
the scaling fit, the defaults' rule and the targets."""
from __future__ import annotations

import math
import os
import platform
from dataclasses import asdict
from typing import Any

import numpy as np

from ...accuracy import metrics
from ...engines import DEFAULT_ENGINE, engine_name, engine_profile
from ...engines.profile import TARGET_KINDS
from ...errors import BadInput
from ...runtime.provenance import versions
from ...settings import DEFAULT_NEWTON_TOLERANCE, DEFAULT_STEP
from .floor import floor_time
from .measure import baseline_script
from .physical import cheapest, compare, defaults_worth, fronts
from .plan import BASELINE_FAMILY, BASELINE_NEWTON_TOLERANCE, Config, configurations, reference_step

#: A solver setting may become the default only if it raises no benchmark's largest
#: relative error by more than this fraction at any measured step ...
DEFAULT_ERROR_SLACK = 0.01
#: ... and saves more than this fraction of the solve time at the default step (timing noise).
DEFAULT_TIME_MARGIN = 0.03
#: The verdict of every target in a quick run (``Plan.quick``).
QUICK_VERDICT = "not measured in --quick"
#: A row's error is resolved only where it is at least this many times the reference's estimated error.
REFERENCE_LIMIT = 3.0


def _machine() -> dict:
    """The machine and the versions of Python, the package, Exudyn, NumPy and SciPy."""
    return {"platform": platform.platform(), "cpus": os.cpu_count(), **versions()}


def analyse(plan, benches, engines, ref_results, tasks, timed) -> dict:
    """The report (plain data) from the raw measurements.

    plan: the :class:`~.plan.Plan`; benches: the named cases measured;
    ref_results: ``{(case name, engine, factor): Result}`` of
    :func:`~.measure.measure_references`; tasks, timed: the timed tasks and
    their results (:func:`~.measure.run_timed`).  Per case and engine the
    reference's Richardson check; per run its errors (output units) against its engine's
    reference, and its outputs' time histories (``histories``: case -> run label -> ``time`` and
    each output, arrays; :func:`reanalyse` compares them with the converged solutions); the
    baseline, overhead, engine and scaling timings (s); then the derived parts of
    :func:`reanalyse`.
    """
    report: dict[str, Any] = {"machine": _machine(), "plan": asdict(plan), "engines": list(engines),
                              "ladders": ladders(plan, engines), "benchmarks": {}, "runs": [], "baseline": [],
                              "overhead": [], "engines_same_step": [], "scaling": [], "notes": [],
                              "histories": {}}
    for engine in engines:
        given = engine_profile(engine).timing.baseline
        if given is not None and baseline_script(engine) is None:
            report["notes"].append(f"{given} not found: no baseline measured for {engine}")
        report["notes"] += _notes(plan, engine)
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
            engine = task.config.engine if task.config else task.engine
            reference = ref_results[task.benchmark, engine, 1]
            row = run_row(task, data, reference, report["benchmarks"][task.benchmark]["references"][engine])
            report["runs" if task.kind == "config" else "baseline"].append(row)
            if data["outputs"] is not None and data["status"] == "ok":
                report["histories"].setdefault(task.benchmark, {})[row["label"]] = {"time": data["times"],
                                                                                     **data["outputs"]}
        elif task.kind == "engines":
            report["engines_same_step"].append(same_step_row(task, data))
        elif task.kind == "overhead":
            report["overhead"].append({"benchmark": task.benchmark, "engine": task.engine, "t_end": task.t_end, **data,
                                       "ratio_call_to_bare": data["call_time"] / data["bare_solve_time"],
                                       "ratio_solve_to_bare": data["solve_time"] / data["bare_solve_time"]})
        else:
            report["scaling"].append({"engine": task.engine, "elements": task.elements, "t_end": task.t_end,
                                      "status": data["status"], "solve_time": data["solve_time"],
                                      "time_per_simulated_second": data["solve_time"] / task.t_end,
                                      "modes": data.get("modes", ""),
                                      "steps": data["steps"], "newton_iterations": data["newton_iterations"]})
    return reanalyse(report)


def ladders(plan, engines) -> dict:
    """What ``plan`` measures of each engine, from its profile: engine -> family name -> the labels of
    its runs (``h=0.001``, ``rtol=1e-03``), the families ``plan.families`` leaves out omitted."""
    out: dict[str, dict] = {}
    for config in configurations(plan, engines):
        out.setdefault(engine_name(config.engine), {}).setdefault(config.family, []).append(config.point)
    return out


def _notes(plan, engine: str) -> list:
    """What the report's numbers of ``engine`` are measured against and how: its profile's notes, and
    which of its steps are sampled on a coarser grid."""
    profile = engine_profile(engine)
    coarse = sorted({p.step for family in profile.bench for p in plan.points(family)
                     if p.step is not None and p.step > plan.sample}, reverse=True)
    notes = list(profile.notes)
    if coarse:
        notes.append(f"{engine} steps above the sample interval (" + ", ".join(f"{h:g}" for h in coarse) + " s) are "
                     "sampled on the coarsest common grid (a row's sample): their errors are the largest over "
                     "those samples only")
    return notes


def same_step_row(task, data: dict) -> dict:
    """One row of ``engines_same_step`` from an "engines" task: the median solve times (s) of each
    engine, ``<engine>_ratio`` its solve time over that of the engine it is timed against
    (``against``), and each engine's time per step (s); with its floor (:mod:`.floor`),
    ``<engine>_floor_flops_per_step``, ``<engine>_floor_time_per_step`` (s, at the ``rate``
    measured beside it) and ``<engine>_measured_over_floor``."""
    row = {"benchmark": task.benchmark, "step": DEFAULT_STEP, "against": task.engine, **data}
    for engine in task.others:
        row[f"{engine}_ratio"] = data[f"{engine}_solve_time"] / data[f"{task.engine}_solve_time"]
    if data.get("steps"):
        for engine in (*task.others, task.engine):
            per_step = row[f"{engine}_time_per_step"] = data[f"{engine}_solve_time"] / data["steps"]
            if f"{engine}_floor" in data:
                flops = row[f"{engine}_floor_flops_per_step"] = data[f"{engine}_floor"]["total"]
                floor = row[f"{engine}_floor_time_per_step"] = floor_time(flops, data["rate"])
                row[f"{engine}_measured_over_floor"] = per_step / floor
    return row


def reanalyse(report: dict) -> dict:
    """Recompute the derived parts of a report (physical errors, comparisons, defaults, targets,
    fronts) from its measurements; returns the report, changed in place.  With its ``histories``
    (a report just measured, or read with them), every run is compared again with the converged
    solution its case has now (:func:`~.physical.compare`); without them, the physical errors it
    holds are kept."""
    for row in report["runs"] + report["baseline"]:   # reports written before rows carried them
        refs = report["benchmarks"][row["benchmark"]]["references"][row["engine"]]["outputs"]
        row.setdefault("reference_errors", {n: v["estimated_error"] for n, v in refs.items()})
    if "histories" in report:
        compare(report)
    report["scaling_fit"] = scaling_fit(report["scaling"])
    report["baseline_comparison"] = baseline_comparison(report)
    report["families_same_step"] = families_same_step(report)
    report["defaults"] = recommend_defaults(report)
    report["targets"] = targets(report)
    report["fronts"] = fronts(report)
    report["cheapest"] = cheapest(report)
    report["defaults_worth"] = defaults_worth(report)
    return report


def _newton_tolerance(config: Config) -> float:
    """The Newton tolerance a configuration ran with (NaN for explicit and solve_ivp runs, no Newton)."""
    if not config.implicit:
        return float("nan")
    if config.family == BASELINE_FAMILY:
        return BASELINE_NEWTON_TOLERANCE
    return config.newton_tolerance if config.newton_tolerance is not None else DEFAULT_NEWTON_TOLERANCE


def run_row(task, data: dict, reference, ref_info: dict) -> dict:
    """One row of the report's ``runs`` (a "config" task) or ``baseline`` (a "baseline" task).

    data: the task's measurement; reference: its engine's reference Result;
    ref_info: that reference's entry of the report (its Richardson check).  Errors are the largest
    differences over time from the reference (output units; the self-convergence error, on the
    case's own mesh only: a run on another mesh has none), relative errors those over the
    reference's peak; times in s.  (The physical errors: :func:`reanalyse`.)
    """
    config = task.config or Config(BASELINE_FAMILY, task.engine, task.step)
    row = {"benchmark": task.benchmark, "engine": config.engine, "family": config.family, "label": config.label,
           "mesh": config.mesh, "elements": data.get("elements", ""), "modes": data.get("modes", ""),
           "step": config.step if config.step is not None else task.sample, "sample": config.run_sample(task.sample),
           "newton_tolerance": _newton_tolerance(config),
           "options": dict(config.options), "status": data["status"], "repeats": data["repeats"],
           "solve_time": data["solve_time"], "call_time": data.get("call_time", float("nan")),
           "process_time": data.get("process_time", float("nan")), "steps": data.get("steps", 0),
           "newton_iterations": data.get("newton_iterations", 0), "errors": {}, "relative_errors": {},
           "reference_errors": {n: v["estimated_error"] for n, v in ref_info["outputs"].items()}}
    top = metrics.peaks(reference)
    if config.mesh != 1:
        row.update(max_relative_error=float("nan"), reference_limited=False, reference_errors={})
    elif data["outputs"] is not None and data["status"] == "ok":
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
        errors = metrics.max_errors(data["package_outputs"], _on_run_grid(reference, data.get("times")))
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
        raise BadInput("a run's sample times are not among its reference's")
    return {name: np.asarray(values)[index] for name, values in reference.outputs.items()}


def scaling_fit(rows) -> dict:
    """Per engine: exponent of time per simulated second against element count (least squares in
    log-log, :func:`~ancf_models.accuracy.metrics.fitted_exponent`), over all counts ("all") and over counts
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


def default_run(report: dict, benchmark: str, engine: str = DEFAULT_ENGINE):
    """The report's run of ``engine`` with the package's defaults on the named case ``benchmark``
    (the reference family of the engine's profile at the default step), or None."""
    family = engine_profile(engine).reference_family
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
        out.append({"benchmark": name, "engine": same["engine"], "step": DEFAULT_STEP,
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


def families_same_step(report: dict) -> list:
    """Per engine timed against another (its profile's ``timing.same_step_as``), benchmark and step: the
    solve time of its reference family over that of the other's (s/s, default settings), from the runs of
    the two families (measured at different moments; the target uses the interleaved
    ``engines_same_step`` measurement instead)."""
    out = []
    for engine in report["engines"]:
        against = engine_profile(engine).timing.same_step_as
        if against is None or against not in report["engines"]:
            continue
        mine, theirs = engine_profile(engine).reference_family, engine_profile(against).reference_family
        for name in report["benchmarks"]:
            other = {r["step"]: r for r in report["runs"] if r["benchmark"] == name and r["family"] == theirs
                     and r["status"] == "ok"}
            for r in report["runs"]:
                if r["benchmark"] == name and r["family"] == mine and r["status"] == "ok" and r["step"] in other:
                    out.append({"benchmark": name, "engine": engine, "against": against, "step": r["step"],
                                "solve_time": r["solve_time"], "against_solve_time": other[r["step"]]["solve_time"],
                                "ratio": r["solve_time"] / other[r["step"]]["solve_time"]})
    return out


def recommend_defaults(report: dict) -> dict:
    """The rule the default engine's defaults follow, applied to this run's measurements.

    Every variant family of the default engine (a profile family with ``variant``) is compared
    with its reference family (its defaults, e.g. "exudyn GA") step by step: its worst ratio of
    largest relative errors over all benchmarks and steps, and its mean ratio
    of solve times at the default step.  A family qualifies when the former is
    at most ``1 + DEFAULT_ERROR_SLACK``; the recommendation is the qualifying
    family that is fastest by more than ``DEFAULT_TIME_MARGIN``, or the
    current defaults when none is.
    """
    profile = engine_profile(DEFAULT_ENGINE)
    default = profile.reference_family
    variants = {f.name for f in profile.bench if f.variant}
    runs = [r for r in report["runs"] if r["engine"] == DEFAULT_ENGINE and r["status"] == "ok"]
    base = {(r["benchmark"], r["step"]): r for r in runs if r["family"] == default}
    families = []
    for family in dict.fromkeys(r["family"] for r in runs if r["family"] in variants):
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
    best = min(faster, key=lambda f: f["time_ratio_at_default_step"])["family"] if faster else default
    return {"engine": DEFAULT_ENGINE, "families": families, "recommended": best,
            "rule": f"error ratio <= {1 + DEFAULT_ERROR_SLACK:g} at every step and benchmark, "
                    f"time ratio < {1 - DEFAULT_TIME_MARGIN:g} at h = {DEFAULT_STEP:g} s"}


def targets(report: dict) -> list:
    """The performance targets of the engines' profiles (:class:`~ancf_models.engines.profile.Target`,
    docs/performance.md), each a ratio from this run, with its limit and verdict (``passed`` None
    when the ratio could not be measured), ordered by kind (:data:`~ancf_models.engines.profile.TARGET_KINDS`)."""
    out = []
    declared = [(engine, target) for engine in report["engines"] for target in engine_profile(engine).timing.targets]
    for kind in TARGET_KINDS:
        for engine, target in declared:
            if target.kind == kind:
                measured = (_same_step(report, engine, target.against) if kind == "same_step"
                            else _MEASURES[kind](report, engine))
                if measured is not None:
                    value, detail = measured
                    out.append({"target": target.name, "value": value, "limit": target.limit,
                                "passed": target.passes(value) if math.isfinite(value) else None, "detail": detail})
    if report.get("plan", {}).get("quick"):   # 0.1 s runs: the per-call set-up and noise dominate the ratios
        for t in out:
            t.update(passed=None, detail=f"{QUICK_VERDICT} (its runs are too short for this ratio); {t['detail']}")
    return out


def _overhead(report: dict, engine: str):
    """The worst whole call over bare solve of ``engine``, with the ratio of each benchmark; None if unmeasured."""
    rows = [r for r in report["overhead"] if r["engine"] == engine]
    if not rows:
        return None
    return (max(r["ratio_call_to_bare"] for r in rows),
            ", ".join(f"{r['benchmark']} {r['ratio_call_to_bare']:.3f}" for r in rows))


def _baseline(report: dict, engine: str):
    """The smallest speed-up over the hand-written baseline at equal error, per benchmark; None if unmeasured."""
    rows = [r for r in report["baseline_comparison"] if r["engine"] == engine]
    if not rows:
        return None
    return (min(r["ratio_equal_error"] for r in rows),
            ", ".join(f"{r['benchmark']} {r['ratio_equal_error']:.2f} ({r['equal_error_how']}; equal step "
                      f"{r['ratio_equal_step']:.2f})" for r in rows))


def _same_step(report: dict, engine: str, against: str | None = None):
    """The largest solve-time ratio of ``engine`` over the engine it is timed against (or over
    ``against``, timed beside it), at the same step, with each benchmark's; None if unmeasured."""
    rows, ratios = [], []
    for row in report.get("engines_same_step", []):
        other = against or row["against"]
        if other != engine and f"{engine}_solve_time" in row and f"{other}_solve_time" in row:
            rows.append(row)
            ratios.append(row[f"{engine}_solve_time"] / row[f"{other}_solve_time"])
    if not rows:
        return None
    return (max(ratios), ", ".join(f"{r['benchmark']} {ratio:.2f}" for r, ratio in zip(rows, ratios))
            + f" (h = {DEFAULT_STEP:g} s)")


def _scaling(report: dict, engine: str):
    """The fitted scaling exponent of ``engine`` over all element counts; None if unmeasured."""
    if engine not in report["scaling_fit"]:
        return None
    fits = report["scaling_fit"][engine]
    return fits.get("all", float("nan")), scaling_text(fits)


def scaling_text(fits: dict) -> str:
    """The scaling exponents of one engine (:func:`scaling_fit`) as text, saying where a fit had too few
    element counts instead of showing NaN."""
    return f"all counts {exponent_text(fits.get('all'))}, from 20 elements {exponent_text(fits.get('from_20'))}"


def exponent_text(value) -> str:
    """A fitted exponent to two decimals, or why there is none (a fit needs two element counts)."""
    return f"{value:.2f}" if value is not None and math.isfinite(value) else "not fitted (fewer than two counts)"


#: Target kind -> ``measure(report, engine) -> (value, detail) | None`` (same_step: :func:`_same_step`).
_MEASURES = {"overhead": _overhead, "baseline": _baseline, "scaling": _scaling}
