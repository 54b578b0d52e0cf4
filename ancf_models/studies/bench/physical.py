"""The benchmark's physical errors: every run against its case's converged solution
(:mod:`ancf_models.accuracy.converged`, the beam's motion converged in step and mesh), the cheapest
front of solve time against that error, the cheapest setting reaching a fraction of each
output's peak, and what each engine's default setting is worth.

A run's physical error of an output is its largest difference over time from the converged
solution on the run's samples (output units), with that solution's largest error bar beside
it; relative errors are over the converged solution's peak.  An error is known to be at most
``error + bar``: a setting *reaches* a fraction ``x`` of peak when ``error + bar <= x * peak``
for the outputs concerned, the rule of ``simulate(accuracy=...)``
(:func:`ancf_models.accuracy.table.choose`), which this module shares.
"""
from __future__ import annotations

import math

from ...accuracy import converged
from ...accuracy.table import choose, table_row
from ...engines import engine_profile
from ...settings import DEFAULT_SAMPLE, DEFAULT_STEP

#: The fractions of peak whose cheapest settings the report gives (1 % and 0.1 %).
THRESHOLDS = (1e-2, 1e-3)
#: The name of the front over every output at once (each run's largest relative physical error).
EVERY_OUTPUT = "every output"
#: The name of the front over every engine at once.
EVERY_ENGINE = "every engine"


def solution_of(name: str, t_end: float):
    """The shipped converged solution of the named case ``name`` if there is one and it spans
    0..``t_end`` (s); else None."""
    if name not in converged.names():
        return None
    solution = converged.load(name)
    return solution if solution.times[-1] >= t_end * (1 - 1e-12) else None


def converged_entry(solution) -> dict | None:
    """What a report records of a case's converged solution: its per-output peaks and largest
    error bars (output units), and where it comes from; None without one."""
    if solution is None:
        return None
    return {"case": solution.name, "peaks": {o: solution.peak(o) for o in solution.values},
            "bars": {o: float(b.max()) for o, b in solution.bars.items()}}


#: The fields of a report's run that :func:`physical_errors` sets.
PHYSICAL_FIELDS = ("physical_errors", "physical_bars", "converged_peaks", "max_physical_relative_error")
#: The start of the report's note on a case without a converged solution.
NO_SOLUTION = "no converged solution of "


def compare(report: dict) -> None:
    """Compare every run of ``report`` (``runs`` and ``baseline``) from its ``histories`` with the
    converged solution of its case shipped now (:func:`solution_of`): its :data:`PHYSICAL_FIELDS`
    and the case's ``converged`` entry (:func:`converged_entry`) set afresh, and a note for each
    case without one; in place."""
    report["notes"] = [n for n in report["notes"] if not n.startswith(NO_SOLUTION)]
    for name, entry in report["benchmarks"].items():
        solution = solution_of(name, entry["t_end"])
        entry["converged"] = converged_entry(solution)
        if solution is None:
            report["notes"].append(f"{NO_SOLUTION}{name} is shipped (python -m ancf_models converge {name} "
                                   f"--write): its runs have no physical errors")
        histories = report["histories"].get(name, {})
        for row in report["runs"] + report["baseline"]:
            if row["benchmark"] != name:
                continue
            for key in PHYSICAL_FIELDS:
                row.pop(key, None)
            if row["label"] in histories:
                history = dict(histories[row["label"]])
                row.update(physical_errors(solution, history.pop("time"), history))


def physical_errors(solution, times, outputs: dict) -> dict:
    """The fields of a report's run for its ``outputs`` (name -> values at ``times``, s) against the
    converged ``solution`` (None: no fields): ``physical_errors``, ``physical_bars`` (the solution's
    largest error bar, interpolation included), ``converged_peaks`` (output units), and
    ``max_physical_relative_error`` (the largest error over peak, bars not included)."""
    if solution is None or outputs is None:
        return {}
    found = solution.errors(times, {n: v for n, v in outputs.items() if n in solution.values})
    return {"physical_errors": {n: e["error"] for n, e in found.items()},
            "physical_bars": {n: e["bar"] for n, e in found.items()},
            "converged_peaks": {n: e["peak"] for n, e in found.items()},
            "max_physical_relative_error": max((e["relative"] for e in found.values()), default=math.nan)}


def front(points) -> list:
    """The indices (in ``points``' order) of the cheapest front of ``points``, pairs ``(cost,
    error)``: those that no other point dominates (costs no more and errs no more, one of the two
    strictly less).  Points with a non-finite coordinate are on no front; of equal points the
    first is kept."""
    finite = sorted((c, e, i) for i, (c, e) in enumerate(points) if math.isfinite(c) and math.isfinite(e))
    out, best = [], math.inf
    for cost, error, i in finite:
        if error < best:
            out.append(i)
            best = error
    return sorted(out)


def _relative(row: dict, output: str) -> float:
    """The physical error of ``output`` (or, for :data:`EVERY_OUTPUT`, the largest) of a run over peak."""
    if output == EVERY_OUTPUT:
        return row.get("max_physical_relative_error", math.nan)
    error = row.get("physical_errors", {}).get(output, math.nan)
    return error / row["converged_peaks"][output] if math.isfinite(error) else math.nan


def fronts(report: dict) -> dict:
    """The cheapest fronts of solve time against physical error: benchmark -> output (and
    :data:`EVERY_OUTPUT`) -> engine (and :data:`EVERY_ENGINE`) -> the labels of the runs on it, by
    increasing solve time."""
    out: dict = {}
    for name, entry in report["benchmarks"].items():
        if not entry.get("converged"):
            continue
        rows = [r for r in report["runs"]
                if r["benchmark"] == name and r["status"] == "ok" and r.get("physical_errors")]
        engines = list(dict.fromkeys(r["engine"] for r in rows))
        out[name] = {}
        for output in (*entry["converged"]["peaks"], EVERY_OUTPUT):
            out[name][output] = {}
            for engine in (*engines, EVERY_ENGINE):
                mine = [r for r in rows if engine in (EVERY_ENGINE, r["engine"])]
                on = front([(r["solve_time"], _relative(r, output)) for r in mine])
                out[name][output][engine] = [mine[i]["label"] for i in sorted(on, key=lambda i: mine[i]["solve_time"])]
    return out


def _setting(row: dict) -> dict:
    """What names a run's setting in the report's cheapest and default entries."""
    return {key: row.get(key) for key in ("label", "family", "mesh", "elements", "modes", "step", "solve_time")}


def cheapest(report: dict, thresholds=THRESHOLDS) -> list:
    """For every benchmark with a converged solution, output (and :data:`EVERY_OUTPUT`), engine and
    fraction of peak in ``thresholds``: the cheapest run (by solve time) that reaches it, as
    ``simulate(accuracy=...)`` would choose it on the default sample grid (its step divides it);
    ``setting`` None where none does, else the run's setting and ``bounds`` ((error + bar) / peak of
    the outputs concerned)."""
    table = [table_row(r) for r in report["runs"]]
    out = []
    for name, entry in report["benchmarks"].items():
        if not entry.get("converged"):
            continue
        by_label = {r["label"]: r for r in report["runs"] if r["benchmark"] == name}
        outputs = list(entry["converged"]["peaks"])
        engines = list(dict.fromkeys(r["engine"] for r in report["runs"] if r["benchmark"] == name))
        for output in (*outputs, EVERY_OUTPUT):
            names = outputs if output == EVERY_OUTPUT else [output]
            for engine in engines:
                for x in thresholds:
                    picked = choose(table, name, engine, dict.fromkeys(names, x), True, entry["t_end"],
                                    DEFAULT_SAMPLE, ())
                    row = None if picked is None else by_label[picked[0]["label"]]
                    out.append({"benchmark": name, "output": output, "engine": engine, "threshold": x,
                                "setting": None if row is None else _setting(row),
                                "bounds": None if picked is None else picked[2]})
    return out


def defaults_worth(report: dict) -> list:
    """Per benchmark with a converged solution and engine: the engine's default run (its profile's
    reference family at the package's default step, the case's own mesh) and its physical error of
    every output (output units and relative to peak, with the converged solution's bar, in both),
    with its self-convergence error (relative) beside it."""
    out = []
    for name, entry in report["benchmarks"].items():
        if not entry.get("converged"):
            continue
        for engine in report["engines"]:
            family = engine_profile(engine).reference_family
            row = next((r for r in report["runs"] if r["benchmark"] == name and r["engine"] == engine
                        and r["family"] == family and r["step"] == DEFAULT_STEP and r.get("mesh", 1) == 1
                        and r["status"] == "ok" and r.get("physical_errors")), None)
            if row is None:
                continue
            out.append({"benchmark": name, "engine": engine, **_setting(row),
                        "outputs": {o: {"error": e, "relative": e / row["converged_peaks"][o],
                                        "bar": row["physical_bars"][o],
                                        "bar_relative": row["physical_bars"][o] / row["converged_peaks"][o],
                                        "self_convergence": row["relative_errors"].get(o, math.nan)}
                                    for o, e in row["physical_errors"].items()}})
    return out
