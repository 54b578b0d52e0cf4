"""How far is the indicator (the run's own time-step part) from the truth and from the estimate?

    python benchmarks/indicator_calibration.py [OUT.csv]

Every dynamic case with a shipped converged solution, on each engine, at its default step, twice
it and half it: each run with ``estimate_error=True``, so that it carries both the indicator
(``errors["indicator"]``, :mod:`ancf_models.accuracy.indicator`) and the thorough estimate, and is
compared with the converged solution (the true error).  Then mechanisms with rigid parts that
have no converged solution (point masses inside an element and at the tip, a disc clamped at the
tip, the rigid crank of ``examples/rigid_crank.toml``, and random draws of point masses and discs
on the pendulum), their truth the same mechanism on twice
the elements at a 16th of the step, on Exudyn (the continuum every engine approximates).  Prints
one row per output and the summary docs/honesty.md quotes; writes the rows as CSV (default
indicator_calibration.csv).  A few minutes on 2 cores.
"""
import dataclasses
import math
import sys

import numpy as np

from ancf_models import (
    BeamPoint,
    BodyPoint,
    ClampToBody,
    NodeRef,
    Pendulum,
    PointMass,
    RigidBody,
    mechanism_of,
    simulate,
)
from ancf_models.accuracy import converged
from ancf_models.accuracy.estimate import against_converged
from ancf_models.engines import engine_profile
from ancf_models.errors import BadInput, SimulationError
from ancf_models.model.mechanism_files import load_model
from ancf_models.problems.ladders import converge_case
from ancf_models.result import FLAG_RELATIVE
from ancf_models.runtime.atomic import write_csv

ENGINES = ("exudyn", "reference", "ffr")
CASES = ("pendulum", "slider-crank-eq45", "slider-crank-eq46", "flexible-pendulum", "four-bar", "hub-beam",
         "spin-up-beam", "pendulum-tip-mass", "slider-crank-eq45-slider-mass")
#: The default step times these.
STEP_FACTORS = (2.0, 1.0, 0.5)
#: Within this factor counts as agreeing.
FACTOR = 3.0
#: Random pendulums with rigid parts (:func:`random_rigid_parts`) and the seed of their draws.
RANDOM_DRAWS = 4
SEED = 29
#: A true error below this fraction of peak is round-off (the spin-up beam's prescribed hub angle):
#: no ratio is formed with it.
ROUND_OFF = 1e-12


def rigid_parts():
    """``(label, mechanism, t_end, step)`` of mechanisms with rigid parts and no converged solution."""
    pendulum = mechanism_of(Pendulum())
    length = pendulum.beams[0].beam.length
    tip = NodeRef("beam", pendulum.beams[0].beam.elements)
    yield "point mass inside an element", dataclasses.replace(
        pendulum, point_masses=(PointMass(BeamPoint("beam", 0.27), 2.0),)), 1.0, 1e-3
    yield "point mass at the tip", dataclasses.replace(pendulum, point_masses=(PointMass(tip, 0.5),)), 1.0, 1e-3
    yield "disc clamped at the tip", dataclasses.replace(
        pendulum, bodies=(RigidBody("disc", 1.0, 2e-3, position=(length, 0.0)),),
        joints=pendulum.joints + (ClampToBody(tip, BodyPoint("disc")),)), 1.0, 1e-3
    yield "rigid crank (examples/rigid_crank.toml)", load_model("examples/rigid_crank.toml"), 1.0, 1e-3
    yield from random_rigid_parts(pendulum, tip)


def random_rigid_parts(pendulum, tip, draws=RANDOM_DRAWS, seed=SEED):
    """``(label, mechanism, t_end, step)`` of ``draws`` random pendulums with rigid parts: a point mass
    (0.2-3 kg) at a random place of the beam (5-95 % of its length), a disc (0.2-2 kg, 1e-4 to 1e-2
    kg m^2) clamped at its tip, or both, in turn."""
    rng = np.random.default_rng(seed)
    length = pendulum.beams[0].beam.length
    for k in range(draws):
        mass, place = rng.uniform(0.2, 3.0), rng.uniform(0.05, 0.95)
        disc_mass, disc_inertia = rng.uniform(0.2, 2.0), 10 ** rng.uniform(-4.0, -2.0)
        point = (PointMass(BeamPoint("beam", place * length), mass),) if k % 3 != 1 else ()
        disc = k % 3 != 0
        mechanism = dataclasses.replace(
            pendulum, point_masses=point,
            bodies=(RigidBody("disc", disc_mass, disc_inertia, position=(length, 0.0)),) if disc else (),
            joints=pendulum.joints + ((ClampToBody(tip, BodyPoint("disc")),) if disc else ()))
        parts = ([f"point mass {mass:.2g} kg at {place:.2f} of the beam"] if point else []) + \
            ([f"disc {disc_mass:.2g} kg, {disc_inertia:.1e} kg m^2 at the tip"] if disc else [])
        yield f"random draw {k + 1}: " + " and ".join(parts), mechanism, 1.0, 1e-3


def rows_of(label, engine, factor, result, true_errors, peaks):
    """One row per output of ``result``: indicator, estimate and true error, each over the peak."""
    rows = []
    for name in result.outputs:
        est = result.errors["outputs"].get(name, {})
        rows.append({"case": label, "engine": engine, "step": result.step, "step_factor": factor, "output": name,
                     "indicator": result.errors["indicator"][name]["relative"],
                     "estimate": est.get("relative", math.nan), "estimate_time_part": est.get("time_part", math.nan)
                     / peaks[name], "true": true_errors[name] / peaks[name],
                     "outside": not result.info.get("small_deformation", {}).get("within", True)})
    return rows


def measure():
    rows = []
    for name in CASES:
        case = converge_case(name)
        spec, solution = case.specification(), converged.load(name)
        for engine in ENGINES:
            default = None
            for factor in STEP_FACTORS:
                try:
                    first = simulate(spec, engine=engine, t_end=case.t_end, sample=case.sample)
                    default = default or first.step
                    step = default * factor
                    result = simulate(spec, engine=engine, t_end=case.t_end, step=step,
                                      sample=max(case.sample, step), estimate_error=True)
                except (SimulationError, BadInput) as error:
                    print(f"{name} {engine} x{factor:g}: {str(error).splitlines()[0][:100]}")
                    continue
                found = against_converged(mechanism_of(spec), result)["outputs"]
                rows += rows_of(name, engine, factor, result, {n: e["error"] for n, e in found.items()},
                                {n: solution.peak(n) for n in result.outputs})
                print(f"{name} {engine} x{factor:g} done", flush=True)
    for label, mechanism, t_end, step in rigid_parts():
        fine, _ = engine_profile("exudyn").refine(mechanism, {})
        truth = simulate(fine, t_end=t_end, step=step / 16, sample=step)
        for engine in ENGINES:
            for factor in STEP_FACTORS:
                try:
                    result = simulate(mechanism, engine=engine, t_end=t_end, step=step * factor,
                                      sample=step * max(factor, 1.0), estimate_error=True)
                except (SimulationError, BadInput) as error:
                    print(f"{label} {engine} x{factor:g}: {str(error).splitlines()[0][:100]}")
                    continue
                every = round((result.times[1] - result.times[0]) / step)
                errors = {n: float(np.abs(np.asarray(result[n]) - np.asarray(truth[n])[::every]).max())
                          for n in result.outputs}
                rows += rows_of(label, engine, factor, result, errors,
                                {n: float(np.abs(truth[n]).max()) for n in result.outputs})
                print(f"{label} {engine} x{factor:g} done", flush=True)
    return rows


def counted(rows) -> list:
    """The pairs the calibration counts: a true error above ROUND_OFF and an estimate made."""
    return [r for r in rows if r["true"] > ROUND_OFF and math.isfinite(r["estimate"]) and r["estimate"] > 0]


def near(a: float, b: float) -> bool:
    """Whether ``a`` is within FACTOR of ``b``."""
    return 1 / FACTOR <= a / b <= FACTOR


def summary(rows) -> list:
    """Lines: per engine, of the pairs whose true error exceeds ROUND_OFF, how many have an indicator
    within FACTOR of the estimate and of the true error, and how many of those off by more than
    FLAG_RELATIVE of peak the summary leaves silent (the indicator below the flag and the run not
    reported outside its engine's small-deformation range)."""
    lines = []
    for engine in ENGINES + ("all",):
        mine = [r for r in rows if engine in ("all", r["engine"])]
        finite = counted(mine)
        near_est = sum(near(r["indicator"], r["estimate"]) for r in finite)
        near_true = sum(near(r["indicator"], r["true"]) for r in finite)
        est_true = sum(near(r["estimate"], r["true"]) for r in finite)
        large = [r for r in mine if r["true"] > FLAG_RELATIVE]
        silent = [r for r in large if r["indicator"] <= FLAG_RELATIVE and not r["outside"]]
        flagged_by_range = sum(r["indicator"] <= FLAG_RELATIVE and r["outside"] for r in large)
        ratios = np.array([r["indicator"] / r["true"] for r in finite])
        lines.append(f"{engine:9s} pairs {len(finite):3d}: indicator within {FACTOR:g}x of the estimate {near_est:3d}, "
                     f"of the true error {near_true:3d} (estimate within {FACTOR:g}x of the true {est_true:3d}); "
                     f"indicator / true median {np.median(ratios):.2g}, 10-90 % {np.quantile(ratios, 0.1):.2g}"
                     f"..{np.quantile(ratios, 0.9):.2g}; true > {100 * FLAG_RELATIVE:g} % of peak: {len(large)}, "
                     f"flagged by the indicator {len(large) - len(silent) - flagged_by_range}, by the FFR's range "
                     f"{flagged_by_range}, silent {len(silent)}")
    return lines


def by_case(rows) -> list:
    """Markdown rows of docs/honesty.md's table by case and engine, over the :func:`counted` pairs:
    the pairs, the indicator over the true error (median and range), how many of those within
    FACTOR, and the estimate over the true error (median)."""
    groups: dict = {}
    for r in counted(rows):
        groups.setdefault((r["case"], r["engine"]), []).append(r)
    lines = []
    for (name, engine), mine in groups.items():
        ratios = np.array([r["indicator"] / r["true"] for r in mine])
        estimates = np.array([r["estimate"] / r["true"] for r in mine])
        within = sum(near(r["indicator"], r["true"]) for r in mine)
        lines.append(f"| {name} | {engine} | {len(mine)} | {np.median(ratios):.2g} ({ratios.min():.2g}-"
                     f"{ratios.max():.2g}) | {within} | {np.median(estimates):.2g} |")
    return lines


def main(path="indicator_calibration.csv"):
    rows = measure()
    print(f"{'case':40s} {'engine':9s} {'step':>8s} {'output':26s} {'indicator':>9s} {'estimate':>9s} "
          f"{'true':>9s} {'ind/true':>8s} {'est/true':>8s}")
    for r in rows:
        ratios = f"{r['indicator'] / r['true']:8.2g} {r['estimate'] / r['true']:8.2g}"
        print(f"{r['case']:40s} {r['engine']:9s} {r['step']:8.2g} {r['output']:26s} {r['indicator']:9.2e} "
              f"{r['estimate']:9.2e} {r['true']:9.2e} {ratios}")
    print("\n".join(summary(rows)))
    print("\n".join(by_case(rows)))
    names = list(rows[0])
    write_csv(path, names, [[r[n] for n in names] for r in rows])


if __name__ == "__main__":
    main(*sys.argv[1:])
