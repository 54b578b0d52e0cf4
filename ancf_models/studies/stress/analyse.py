"""What the stress studies found: ``*_summary(plan, [(meta, Outcome), ...]) -> dict`` (JSON-ready).

Each summary turns the outcomes of its study's cases (:mod:`ancf_models.studies.stress.cases`) into
plain data: one record per case (:meth:`~ancf_models.studies.sweeps.Outcome.record`:
ran or failed, time reached, cause, effort) with its metrics, and the
study's findings (largest step that runs, stiffest modulus that runs, ...).
The metrics are :mod:`ancf_models.accuracy.metrics`; errors are in the outputs' units
(rad, m), times in s, energies in J.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from ...accuracy import metrics
from ...problems.exact import rigid_pendulum_angle
from ...problems.paper import SliderCrank
from ...settings import DEFAULT_STEP
from .plan import LONG_MODEL, PARTED, STEP_MODELS, STEP_TOLERANCES, Plan, variant


# ================================================================ helpers
def _by(items, *keys) -> dict:
    """Group ``(meta, outcome)`` items by the values of ``keys`` in their meta (insertion order)."""
    groups: dict[tuple, list] = {}
    for meta, outcome in items:
        groups.setdefault(tuple(meta[k] for k in keys), []).append((meta, outcome))
    return groups


def _by_step(runs) -> list:
    """``(meta, outcome)`` items sorted by their meta's step, finest first."""
    return sorted(runs, key=lambda item: item[0]["step"])


def _subsample(times, values, most: int = 401) -> dict:
    """A history thinned to at most about ``most`` samples: ``{"time": [...], "value": [...]}``."""
    every = max(1, int(math.ceil(len(times) / most)))
    return {"time": [float(t) for t in times[::every]], "value": [float(v) for v in values[::every]]}


def _rigid_error(spec, result) -> float:
    """Largest |angle - rigid pendulum angle| (rad) of a result of the pendulum ``spec``."""
    rigid = rigid_pendulum_angle(result.times, spec.length, spec.gravity, spec.initial_angle)
    return metrics.max_difference(result["angle"], rigid)


def _pendulum_row(meta, o, **fields) -> dict:
    """A pendulum's record with its largest difference (rad) from the rigid pendulum and its
    largest tip deflection (m); the pendulum is the named one with the fields of ``meta``."""
    spec = variant("pendulum", **{k: meta[k] for k in ("youngs_modulus", "initial_angle", "elements") if k in meta})
    return o.record(lambda r: {"rigid_error": _rigid_error(spec, r),
                               "max_tip_deflection": metrics.peak(r["tip_deflection"])}, **fields)


# ================================================================ step and jump
def step_summary(plan: Plan, items) -> dict:
    """Per model and integrator: each step's record and errors against its finest step, the
    largest step that runs (and its error), the largest step within :data:`STEP_TOLERANCES`,
    and the failing steps."""
    out: dict[str, Any] = {}
    for (model, label), runs in _by(items, "model", "integrator").items():
        runs = _by_step(runs)
        primary, tolerance = STEP_TOLERANCES[model]
        reference = runs[0][1].result
        rows = []
        for meta, o in runs:
            errors = None
            if o.ok and reference is not None and o.result is not reference:
                errors = metrics.max_errors(o.result.outputs, reference)
            rows.append(o.record(step=meta["step"], errors=errors, finest=o.result is reference))
        ran = [r for r in rows if r["ok"]]
        accurate = [r for r in ran if r["finest"] or (r["errors"] and r["errors"][primary] <= tolerance)]
        largest = max(ran, key=lambda r: r["step"]) if ran else None
        out.setdefault(model, {})[label] = {
            "primary_output": primary, "tolerance": tolerance, "reference_step": runs[0][0]["step"],
            "largest_step_that_runs": largest and largest["step"],
            "error_there": largest and largest["errors"] and largest["errors"][primary],
            "largest_accurate_step": max((r["step"] for r in accurate), default=None),
            "failing_steps": [{"step": r["step"], "time_reached": r["time_reached"], "cause": r["cause"]}
                              for r in rows if not r["ok"]],
            "runs": rows}
    return out


def jump_summary(plan: Plan, items, step=None) -> dict:
    """The eq. 46 runs of the step study split at the jump t_c (s): per integrator, the errors
    before and after it against the finest step and their observed orders.  ``step`` (the
    step study's summary) is not needed: the split needs the results."""
    out: dict[str, Any] = {}
    crank = STEP_MODELS["slider-crank-eq46"][0]
    assert isinstance(crank, SliderCrank)
    t_c = crank.moment_cutoff
    for (model, label), runs in _by(items, "model", "integrator").items():
        if model != "slider-crank-eq46":
            continue
        runs = _by_step(runs)
        reference = runs[0][1].result
        rows = []
        for meta, o in runs[1:]:
            row = {"step": meta["step"], "ok": o.ok}
            if o.ok and reference is not None:
                before = reference.times <= t_c + 1e-9
                for name in ("slider_x", "rod_midpoint_deflection"):
                    diff = np.abs(o.result[name] - reference[name])
                    row[f"{name}_before"] = float(diff[before].max())
                    row[f"{name}_after"] = float(diff[~before].max())
            rows.append(row)
        for a, b in zip(rows, rows[1:]):
            for key in ("slider_x_before", "slider_x_after"):
                b[f"order_{key}"] = metrics.observed_order(a["step"], a.get(key), b["step"], b.get(key))
        out[label] = {"moment_cutoff": t_c, "reference_step": runs[0][0]["step"], "runs": rows}
    return out


# ================================================================ meshes and stiffness
def element_summary(plan: Plan, items) -> dict:
    """Per engine: each mesh's final angle (rad), largest tip deflection (m) and angle difference
    from the finest mesh that ran (rad), its engine options, and the most elements that run."""
    out: dict[str, Any] = {}
    for (engine,), runs in _by(items, "engine").items():
        ran = [(m, o) for m, o in runs if o.ok]
        finest = max(ran, key=lambda item: item[0]["elements"])[1].result["angle"] if ran else None
        rows = [o.record(lambda r: {"final_angle": float(r["angle"][-1]),
                                    "max_tip_deflection": metrics.peak(r["tip_deflection"]),
                                    "angle_difference_to_finest": metrics.max_difference(r["angle"], finest)},
                         elements=m["elements"], options=m["options"]) for m, o in runs]
        out[engine] = {"step": DEFAULT_STEP, "most_elements_that_run": max((r["elements"] for r in rows if r["ok"]),
                                                                         default=None), "runs": rows}
    return out


def stiffness_summary(plan: Plan, items) -> dict:
    """Per engine and step: each modulus's difference from the rigid pendulum, and the softest
    and stiffest moduli (N/m^2) that run."""
    out: dict[str, Any] = {}
    for (engine, h), runs in _by(items, "engine", "step").items():
        rows = [_pendulum_row(m, o, youngs_modulus=m["youngs_modulus"]) for m, o in runs]
        ran = [r["youngs_modulus"] for r in rows if r["ok"]]
        out.setdefault(engine, {})[f"{h:g}"] = {"step": h, "softest_that_runs": min(ran, default=None),
                                                "stiffest_that_runs": max(ran, default=None), "runs": rows}
    return out


def stiff_settings_summary(plan: Plan, items) -> dict:
    """Per modulus: each engine setting's record (with its engine) and difference from the rigid pendulum."""
    keys = ("settings", "elements", "step", "newton_tolerance", "options", "youngs_modulus", "engine")
    return {f"{E:g}": [_pendulum_row(m, o, **{k: m[k] for k in keys}) for m, o in runs]
            for (E,), runs in _by(items, "youngs_modulus").items()}


# ================================================================ energy
def _energy_measure(mechanism, options=None):
    """A ``measure(result)`` for Outcome.record: the energy metrics of a ``velocities=True`` result
    of ``mechanism`` run with the engine ``options``: drift and final error
    relative to the largest kinetic energy, largest kinetic and strain energies (J), the
    relative energy error against time."""
    def measure(r):
        """The energy metrics of the result ``r``."""
        parts = metrics.energies(mechanism, r, options)
        error = (parts["total"] - parts["total"][0]) / parts["kinetic"].max()
        return {"drift": metrics.energy_drift(parts), "final_error": float(error[-1]),
                "kinetic_max": float(parts["kinetic"].max()), "strain_max": float(parts["strain"].max()),
                "relative_energy_error": _subsample(r.times, error)}
    return measure


def energy_summary(plan: Plan, items) -> dict:
    """Per engine and spectral radius: the energy record of the undamped pendulum, with the engine
    options it ran with (the engine's ``conservative_options``)."""
    mechanism = variant("pendulum").mechanism()
    out: dict[str, Any] = {}
    for meta, o in items:
        row = o.record(_energy_measure(mechanism, meta["options"]), spectral_radius=meta["spectral_radius"],
                       step=DEFAULT_STEP, t_end=plan.energy_t_end, options=meta["options"])
        out.setdefault(meta["engine"], {})[f"{meta['spectral_radius']:g}"] = row
    return out


# ================================================================ the long slider-crank and its dead centres
def _parted(a, b):
    """First time (s) at which the crank angles of results ``a`` and ``b`` differ by more than
    :data:`PARTED` (rad), or None."""
    return metrics.parting_time(a.times, a["crank_angle"], b["crank_angle"], PARTED)


def dead_centres(result, crank: float, rod: float, until, compared: bool) -> list:
    """Passages of the crank through k pi (k >= 1) of a slider-crank ``result`` with crank and
    rod lengths ``crank``, ``rod`` (m): time (s), slider x (m) against the rigid value, rod
    deflection (m), and whether the run is still step-converged there (before ``until``, s;
    None unless ``compared`` with a second step)."""
    angle = np.abs(result["crank_angle"])
    rows = []
    for k in range(1, int(angle.max() / math.pi) + 1):
        i = int(np.argmax(angle >= k * math.pi))
        rigid = rod + crank if k % 2 == 0 else rod - crank
        rows.append({"k": k, "time": float(result.times[i]), "slider_x": float(result["slider_x"][i]),
                     "rigid_slider_x": rigid, "deviation": float(result["slider_x"][i] - rigid),
                     "rod_midpoint_deflection": float(result["rod_midpoint_deflection"][i]),
                     "step_converged": (until is None or result.times[i] < until) if compared else None})
    return rows


def long_summary(plan: Plan, items) -> dict:
    """Per engine: each step's revolutions, smallest slider x (m), largest rod deflection (m) and
    histories; when the two steps part (s); the dead centres of the finest step; and when the
    first two engines part."""
    spec = variant(LONG_MODEL)
    out: dict[str, Any] = {"t_end": plan.long_t_end, "parted_threshold_rad": PARTED, "engines": {}}
    finest = {}
    for (engine,), runs in _by(items, "engine").items():
        runs = _by_step(runs)
        rows = [o.record(lambda r: {"revolutions": float(r["crank_angle"][-1] / (2 * math.pi)),
                                    "min_slider_x": float(r["slider_x"].min()),
                                    "max_rod_deflection": metrics.peak(r["rod_midpoint_deflection"]),
                                    "series": {n: _subsample(r.times, r[n]) for n in r.outputs}},
                         step=m["step"]) for m, o in runs]
        results = [o.result for _, o in runs]
        compared = len(results) > 1 and all(results[:2])
        until = _parted(results[0], results[1]) if compared else None
        entry = {"runs": rows, "steps_part_at": until, "steps_compared": compared}
        if results[0] is not None:
            finest[engine] = results[0]
            entry["dead_centres"] = dead_centres(results[0], spec.crank.length, spec.rod.length, until, compared)
        out["engines"][engine] = entry
    if len(finest) > 1:
        (first, a), (second, b) = list(finest.items())[:2]
        out["engines_part_at"] = _parted(a, b)
        out["engines_compared"] = [first, second]
    return out


def dead_centres_summary(plan: Plan, items, long: dict) -> dict:
    """Per engine: the dead-centre passages of :func:`long_summary`'s ``long`` (None where the
    finest step failed)."""
    return {engine: entry.get("dead_centres") for engine, entry in long["engines"].items()}


def dead_start_summary(plan: Plan, items) -> dict:
    """Starts from the initial dead centre: crank angle (rad) at the end and per unit moment
    (rad / N m; for the rigid mechanism independent of M0), per engine."""
    return {engine: [o.record(lambda r, m=m: {"final_crank_angle": float(r["crank_angle"][-1]),
                                              "angle_per_moment": float(r["crank_angle"][-1] / m["moment_amplitude"])},
                              moment_amplitude=m["moment_amplitude"])
                     for m, o in runs] for (engine,), runs in _by(items, "engine").items()}


# ================================================================ initial angle and determinism
def initial_angle_summary(plan: Plan, items) -> dict:
    """Per engine: each initial angle's difference from the rigid pendulum; with two engines or more
    also ``engine_difference``, the largest angle difference (rad) of the first two per initial angle."""
    out = {engine: [_pendulum_row(m, o, initial_angle=m["initial_angle"]) for m, o in runs]
           for (engine,), runs in _by(items, "engine").items()}
    if len(out) > 1:
        out["engine_difference"] = [
            {"initial_angle": a, "engines": [runs[0][0]["engine"], runs[1][0]["engine"]],
             "max_angle_difference": metrics.max_difference(runs[0][1].result["angle"], runs[1][1].result["angle"])}
            for (a,), runs in _by(items, "initial_angle").items() if all(o.ok for _, o in runs[:2])]
    return out


def determinism_summary(plan: Plan, items) -> dict:
    """Per engine and model: are both pool runs and the run in this process bit-identical?"""
    out: dict[str, Any] = {}
    for (engine, model), runs in _by(items, "engine", "model").items():
        copies = {m["copy"]: o for m, o in runs}
        failed = [o for o in copies.values() if not o.ok]
        if failed:
            out.setdefault(engine, {})[model] = {"ok": False, "cause": failed[0].cause}
            continue
        first, second, here = (copies[k].result for k in (0, 1, "here"))
        out.setdefault(engine, {})[model] = {"ok": True, "pool_runs_identical": metrics.same_run(first, second),
                                             "identical_to_this_process": metrics.same_run(first, here)}
    return out
