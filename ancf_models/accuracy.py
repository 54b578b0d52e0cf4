"""``simulate(accuracy=...)``: the cheapest measured setting that meets an accuracy.

It reads the shipped work-precision table ``work_precision.csv`` (written by
``python -m ancf_models bench --write-table``; its columns are
:data:`TABLE_COLUMNS`) and imports no study.
"""
from __future__ import annotations

import csv
import json
import math
import os
from pathlib import Path

from .engines import DEFAULT_ENGINE
from .model.specification import Specification
from .problems.cases import BENCHMARK_NAMES, case_of
from .settings import DEFAULT_SAMPLE, RunSettings

#: The shipped table that ``accuracy=`` chooses from.
TABLE = Path(__file__).with_name("work_precision.csv")
#: The outputs of the named cases, in the order of the table's columns.
OUTPUT_NAMES = ("angle", "tip_deflection", "crank_angle", "slider_x", "rod_midpoint_deflection")
#: The columns of a work-precision table.
TABLE_COLUMNS = (["benchmark", "engine", "family", "label", "step", "newton_tolerance", "options", "status",
                  "repeats", "solve_time", "call_time", "process_time", "steps", "newton_iterations",
                  "max_relative_error", "reference_limited"]
                 + [f"error:{n}" for n in OUTPUT_NAMES] + [f"peak:{n}" for n in OUTPUT_NAMES]
                 + [f"reference_error:{n}" for n in OUTPUT_NAMES])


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
    """The named case of a model specification (raises ValueError for any other)."""
    try:
        case = case_of(spec)
        if not case.benchmarked:
            raise ValueError(case.name)
        return case.name
    except ValueError:
        raise ValueError(f"accuracy= chooses from measurements of the benchmarks {BENCHMARK_NAMES}; "
                         f"no table covers a {type(spec).__name__}: give step= instead") from None


def settings_for_accuracy(spec: Specification, accuracy, engine: str = DEFAULT_ENGINE, t_end: float | None = None,
                          sample: float | None = None, outputs=None, table=None) -> tuple:
    """The cheapest measured settings of ``engine`` meeting ``accuracy`` on ``spec``'s benchmark.

    - ``accuracy``: a float, the largest acceptable error of every output (or of
      ``outputs``) as a fraction of its peak magnitude (e.g. 1e-3); or a dict
      ``{output: largest absolute error in its unit}``.
    - ``t_end``, ``sample``: the run's (None: the defaults); settings whose step does not
      divide them are skipped.

    A setting meets the accuracy when its measured error plus the estimated
    error of the reference it was measured against is within it, for every
    output concerned.  Returns ``(simulate keyword arguments, info)``; ``info``
    names the chosen row and these error bounds.  Raises ValueError when no measured setting
    meets the accuracy.  The table was measured on the paper's parameters;
    for changed parameters it is a guide, not a guarantee.
    """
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
    measured = sorted({r["engine"] for r in rows if r["benchmark"] == name})
    if engine not in measured:
        raise ValueError(f"accuracy: the work-precision table holds no measurement of engine {engine!r} on {name} "
                         f"(it has {', '.join(measured) or 'none'}): give step= instead")
    t_end = spec.default_t_end if t_end is None else t_end
    if t_end is None:
        raise ValueError(f"accuracy: {type(spec).__name__} has no default end time: give t_end")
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
