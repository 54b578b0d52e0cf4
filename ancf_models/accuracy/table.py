"""``simulate(accuracy=...)`` on a named case: the cheapest measured setting that meets an accuracy.

It reads the shipped work-precision table ``work_precision.csv`` (written by
``python -m ancf_models bench --write-table``; its columns are :data:`TABLE_COLUMNS`) and
imports no study.  A row is one measured setting of one engine on one benchmark: the mesh
(``mesh``: the factor on the case's own discretisation, ``elements`` per beam, the ``modes`` per
beam of a modal engine), the step and the solver options; its solve time (s); per output its
self-convergence error (``error:``, against the engine's own finest step on the case's own
mesh, NaN on other meshes) and its physical error (``physical_error:``, against the case's
converged solution, :mod:`ancf_models.accuracy.converged`) with that solution's error bar
(``physical_bar:``) and peak (``converged_peak:``), in the output's unit.

A setting meets an accuracy when its physical error plus the converged solution's error bar is
within it for every output concerned (:func:`choose`).  The table applies to a run whose
problem is a benchmark's (:func:`table_case`: the same mechanism on any mesh, within the
case's span) on an engine the table measured there with physical errors; the chosen setting's
mesh then replaces the specification's.  Any other run is refined until its error estimate
meets the accuracy (:mod:`ancf_models.accuracy.adaptive`).
"""
from __future__ import annotations

import csv
import json
import math
import os
import sys

from ..data import WORK_PRECISION_TABLE
from ..engines import DEFAULT_ENGINE, engine_profile
from ..errors import BadInput, shown
from ..model.specification import Specification, mechanism_of
from ..problems.cases import CASES
from ..settings import DEFAULT_SAMPLE, RunSettings
from .estimate import problem

#: The shipped table that ``accuracy=`` chooses from.
TABLE = WORK_PRECISION_TABLE
#: The outputs of the named cases, in the order of the table's columns.
OUTPUT_NAMES = ("angle", "tip_deflection", "crank_angle", "slider_x", "rod_midpoint_deflection")
#: Per-output column prefix -> the key of a benchmark run's dict of that quantity.
PER_OUTPUT = {"error": "errors", "peak": "peaks", "reference_error": "reference_errors",
              "physical_error": "physical_errors", "physical_bar": "physical_bars",
              "converged_peak": "converged_peaks"}
#: The columns of a work-precision table.
TABLE_COLUMNS = (["benchmark", "engine", "family", "label", "mesh", "elements", "modes", "step", "newton_tolerance",
                  "options", "status", "repeats", "solve_time", "call_time", "process_time", "steps",
                  "newton_iterations", "max_relative_error", "reference_limited", "max_physical_relative_error"]
                 + [f"{prefix}:{n}" for prefix in PER_OUTPUT for n in OUTPUT_NAMES])
#: The columns that hold text (``options``: JSON); every other one holds a number.
TEXT_COLUMNS = ("benchmark", "engine", "family", "label", "elements", "modes", "options", "status",
                "reference_limited")


def _number(value) -> float:
    """A table cell as a number: NaN for an empty cell or none."""
    return float(value) if value not in ("", None) else math.nan


def read_table(path=TABLE) -> list:
    """Rows of a work-precision table as dicts (numbers as floats, NaN where empty; options as dicts);
    ValueError for a missing table or one in another format."""
    if not os.path.isfile(path):
        raise BadInput(f"no work-precision table {os.fspath(path)!r}: make it with "
                         f"python -m ancf_models bench --write-table")
    with open(path, newline="") as fh:
        reader = csv.DictReader(fh)
        rows = list(reader)
    if tuple(reader.fieldnames or ()) != tuple(TABLE_COLUMNS):
        raise BadInput(f"{os.fspath(path)}: its columns are not those of today's work-precision table; "
                         f"regenerate it with python -m ancf_models bench --write-table")
    for row in rows:
        row["options"] = json.loads(row["options"]) if row["options"] else {}
        for key, value in list(row.items()):
            if key not in TEXT_COLUMNS:
                row[key] = _number(value)
    return rows


def table_row(run: dict) -> dict:
    """A run of a benchmark report (``bench``'s ``runs``) as a row of the table, as :func:`read_table`
    returns it (numbers as floats, NaN where it has none)."""
    out: dict[str, object] = {}
    for column in TABLE_COLUMNS:
        prefix, _, output = column.partition(":")
        if output:
            out[column] = _number(run.get(PER_OUTPUT[prefix], {}).get(output))
        elif column == "options":
            out[column] = dict(run.get("options", {}))
        elif column in TEXT_COLUMNS:
            out[column] = str(run.get(column, ""))
        else:
            out[column] = _number(run.get(column, 1 if column == "mesh" else None))
    return out


#: The smallest fraction of an output's peak that ``accuracy=`` accepts: the doubles' relative resolution.
RESOLUTION = sys.float_info.epsilon


def requested_bounds(spec: Specification, accuracy, outputs=None) -> tuple:
    """``(limits, relative)``: ``{output: largest error}`` of the request ``accuracy`` on ``spec``'s
    outputs (or ``outputs``): a float is a fraction of each output's peak (``relative`` True), a dict
    absolute errors in the outputs' units.  ValueError for a bad request or an unknown output."""
    if isinstance(accuracy, dict):
        if not accuracy or not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                                   and v > 0 for v in accuracy.values()):
            raise BadInput(f"accuracy: every value must be a positive number, got {shown(accuracy)}")
        limits = {k: float(v) for k, v in accuracy.items()}
        relative = False
        left_out = [] if outputs is None else [n for n in limits if n not in outputs]
        if left_out:
            raise BadInput(f"accuracy names {', '.join(map(shown, left_out))}, which outputs= leaves out "
                           f"(outputs: {shown(list(outputs))}): its error would go unchecked; add it to "
                           f"outputs or leave it out of accuracy")
    else:
        if isinstance(accuracy, bool) or not isinstance(accuracy, (int, float)) or not math.isfinite(accuracy) \
                or accuracy <= 0:
            raise BadInput(f"accuracy must be a positive number (fraction of each output's peak) or a dict "
                             f"{{output: absolute error}}, got {accuracy!r}")
        if accuracy < RESOLUTION:
            raise BadInput(f"accuracy must be at least {RESOLUTION:.3g} (a fraction of each output's peak: below "
                           f"the doubles' relative resolution no run can meet or check it), got {accuracy!r}")
        names = outputs if outputs is not None else [o.name for o in mechanism_of(spec).outputs]
        if not names:
            raise BadInput(f"accuracy {accuracy!r}: no output to meet it (outputs: {shown(names)}); name at least "
                           f"one output")
        limits = {n: float(accuracy) for n in names}
        relative = True
    known = {o.name for o in mechanism_of(spec).outputs}
    unknown = set(limits) - known
    if unknown:
        raise BadInput(f"accuracy: unknown output(s) {sorted(unknown)}; outputs are {sorted(known)}")
    return limits, relative


def bounds(row: dict, names, relative: bool) -> dict:
    """The error bound of each output of ``names`` of a table row: its physical error plus the
    converged solution's error bar, over the converged peak if ``relative`` (NaN where unmeasured)."""
    return {n: (row[f"physical_error:{n}"] + row[f"physical_bar:{n}"]) / (row[f"converged_peak:{n}"] if relative
                                                                          else 1.0) for n in names}


def choose(rows, name: str, engine: str, limits: dict, relative: bool, t_end: float, sample: float,
           jumps=()) -> tuple | None:
    """The cheapest row (by solve time) of ``rows`` (table rows) of ``engine`` on the benchmark ``name``
    whose :func:`bounds` are within ``limits`` and whose step suits a run to ``t_end`` sampled every
    ``sample`` (s; it divides both and the load laws' ``jumps``; a ``solve_ivp`` row runs at the
    sample interval): ``(row, step, bounds)``, or None."""
    candidates = []
    for row in rows:
        if row["benchmark"] != name or row["engine"] != engine or row["status"] != "ok":
            continue
        found = bounds(row, limits, relative)
        if not all(found[n] <= limits[n] for n in limits):   # NaN (unmeasured) never meets
            continue
        step = sample if "rtol" in row["options"] else row["step"]
        try:
            RunSettings(t_end=t_end, step=step, sample=sample).check_jumps(jumps)
        except ValueError:
            continue
        candidates.append((row["solve_time"], row, step, found))
    if not candidates:
        return None
    _, row, step, found = min(candidates, key=lambda c: c[0])
    return row, step, found


def table_case(spec: Specification, engine: str = DEFAULT_ENGINE, t_end: float | None = None, table=None):
    """The named case whose rows of the table answer ``accuracy=`` for ``spec`` on ``engine`` over
    0..``t_end`` (s; None: the default): a benchmark with the same problem (the same mechanism on
    any mesh, :func:`ancf_models.accuracy.estimate.problem`) and at least as long a span, of which the table
    holds physical errors of ``engine``; else None."""
    key = problem(mechanism_of(spec))
    t_end = spec.default_t_end if t_end is None else t_end
    named = next((c for c in CASES if c.benchmarked and problem(mechanism_of(c.spec)) == key), None)
    if named is None or named.t_end is None or t_end is None or t_end > named.t_end * (1 + 1e-12):
        return None
    rows = read_table() if table is None else table
    measured = any(r["benchmark"] == named.name and r["engine"] == engine and r["status"] == "ok"
                   and math.isfinite(r["max_physical_relative_error"]) for r in rows)
    return named if measured else None


def settings_for_accuracy(spec: Specification, accuracy, engine: str = DEFAULT_ENGINE, t_end: float | None = None,
                          sample: float | None = None, outputs=None, table=None) -> tuple:
    """The cheapest measured setting of ``engine`` meeting ``accuracy`` on ``spec``'s benchmark.

    - ``accuracy``: a float, the largest acceptable error of every output (or of ``outputs``) as
      a fraction of its peak magnitude (e.g. 1e-3); or a dict ``{output: largest absolute error
      in its unit}``.
    - ``t_end``, ``sample``: the run's (None: the defaults); settings whose step does not divide
      them are skipped.

    Returns ``(model, simulate keyword arguments, info)``: the model is the case's own on the
    chosen mesh; ``info`` names the chosen row, its mesh and its error bounds (:func:`bounds`).
    Raises ValueError when the table does not answer for ``spec`` (:func:`table_case`) or no
    measured setting meets the accuracy (saying how close the best came and the converged
    solution's error bar).
    """
    limits, relative = requested_bounds(spec, accuracy, outputs)
    rows = read_table() if table is None else table
    named = table_case(spec, engine, t_end, rows)
    if named is None:
        raise BadInput(f"accuracy: the work-precision table holds no physical errors of engine {engine!r} on a "
                         f"benchmark with the problem of this {type(spec).__name__} over its span")
    t_end = named.t_end if t_end is None else t_end
    sample = DEFAULT_SAMPLE if sample is None else sample
    jumps = mechanism_of(spec).jump_times()
    picked = choose(rows, named.name, engine, limits, relative, t_end, sample, jumps)
    if picked is None:
        measured = [r for r in rows if r["benchmark"] == named.name and r["engine"] == engine and r["status"] == "ok"
                    and math.isfinite(max(bounds(r, limits, True).values()))]
        best = min(measured, key=lambda r: max(bounds(r, limits, True).values()), default=None)
        hint = "" if best is None else (
            f"; the most accurate measured setting, {best['label']}, is within "
            f"{max(bounds(best, limits, True).values()):.2g} of peak, of which the converged solution's "
            f"error bar is {max(best[f'physical_bar:{n}'] / best[f'converged_peak:{n}'] for n in limits):.2g}")
        others = [(e, other[0]) for e in sorted({r["engine"] for r in rows if r["benchmark"] == named.name} - {engine})
                  if (other := choose(rows, named.name, e, limits, relative, t_end, sample, jumps)) is not None]
        if others:
            hint += "; measured settings of " + ", ".join(
                f"engine {e!r} meet it (its cheapest: {r['label']}, {r['solve_time']:.2g} s)" for e, r in others)
        raise BadInput(f"accuracy {accuracy!r}: no measured {engine} setting of {named.name} meets it "
                         f"(with t_end = {t_end:g} s, sample = {sample:g} s){hint}")
    row, step, found = picked
    kwargs = {"step": step}
    if not math.isnan(row["newton_tolerance"]):
        kwargs["newton_tolerance"] = row["newton_tolerance"]
    if row["options"]:
        kwargs["options"] = dict(row["options"])
    model, kwargs = engine_profile(engine).discretised(named.spec, int(row["mesh"]), kwargs)
    info = {"requested": accuracy, "method": "table", "benchmark": named.name, "chosen": row["label"],
            "mesh": int(row["mesh"]), "elements": row["elements"], "modes": row["modes"], "error_bounds": found,
            "relative": relative, "measured_solve_time": row["solve_time"]}
    return model, kwargs, info
