"""How far is the indicator from the truth and from the estimate?  Runs on every engine.

measure (:func:`measure`): each named dynamic case with a shipped converged solution, on each
engine, at its default step, twice it and half it, with ``estimate_error=True``, so that each run
carries both the indicator (``errors["indicator"]``, :mod:`ancf_models.accuracy.indicator`) and
the thorough estimate, and is compared with the converged solution (the true error); and
mechanisms without one (:func:`rigid_parts`: point masses, discs, a rigid crank, random draws),
their truth the same mechanism on twice the elements at a 16th of the step, on the default engine
(the continuum every engine approximates) -> tally (:func:`counted`, :func:`tally`, :func:`summary`,
:func:`by_case`): how many pairs have the indicator within :data:`FACTOR` of the estimate and of
the true error, and how many off by more than 10 % of peak it leaves silent.
``python benchmarks/indicator_calibration.py`` runs it all (docs/honesty.md).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..accuracy import converged
from ..accuracy.estimate import against_converged
from ..api import simulate
from ..engines import DEFAULT_ENGINE, engine_profile
from ..engines import ENGINES as REGISTERED
from ..errors import BadInput, SimulationError
from ..model.mechanism import ClampToBody, PointMass, RigidBody
from ..model.mechanism_files import load_model
from ..model.refs import BeamPoint, BodyPoint, NodeRef
from ..model.specification import mechanism_of
from ..problems.ladders import converge_case
from ..problems.paper import Pendulum, SliderCrank
from ..result import FLAG_RELATIVE

#: Every registered engine.
ENGINES = tuple(REGISTERED)
CASES = ("pendulum", "slider-crank-eq45", "slider-crank-eq46", "flexible-pendulum", "four-bar", "hub-beam",
         "spin-up-beam", "pendulum-tip-mass", "slider-crank-eq45-slider-mass")
#: The default step times these.
STEP_FACTORS = (2.0, 1.0, 0.5)
#: Within this factor counts as agreeing.
FACTOR = 3.0
#: Random pendulums with rigid parts (:func:`random_rigid_parts`) and the seed of their draws.
RANDOM_DRAWS = 4
SEED = 29
#: Random slider blocks on eq. 45's slider-crank (:func:`random_slider_blocks`).
SLIDER_DRAWS = 2
#: A true error below this fraction of peak is round-off (the spin-up beam's prescribed hub angle):
#: no ratio is formed with it.
ROUND_OFF = 1e-12


def rigid_parts(crank_file=None):
    """``(label, mechanism, t_end, step)`` of mechanisms with rigid parts and no converged solution:
    the pendulum with a point mass inside an element, at its tip, with a disc clamped at its tip,
    the rigid crank of the mechanism file ``crank_file`` (examples/rigid_crank.toml) where given,
    :func:`random_rigid_parts` and :func:`random_slider_blocks`."""
    pendulum = mechanism_of(Pendulum())
    length = pendulum.beams[0].beam.length
    tip = NodeRef("beam", pendulum.beams[0].beam.elements)
    yield "point mass inside an element", dataclasses.replace(
        pendulum, point_masses=(PointMass(BeamPoint("beam", 0.27), 2.0),)), 1.0, 1e-3
    yield "point mass at the tip", dataclasses.replace(pendulum, point_masses=(PointMass(tip, 0.5),)), 1.0, 1e-3
    yield "disc clamped at the tip", dataclasses.replace(
        pendulum, bodies=(RigidBody("disc", 1.0, 2e-3, position=(length, 0.0)),),
        joints=pendulum.joints + (ClampToBody(tip, BodyPoint("disc")),)), 1.0, 1e-3
    if crank_file is not None:
        yield "rigid crank (examples/rigid_crank.toml)", load_model(crank_file), 1.0, 1e-3
    yield from random_rigid_parts(pendulum, tip)
    yield from random_slider_blocks()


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


def random_slider_blocks(draws=SLIDER_DRAWS, seed=SEED):
    """``(label, mechanism, t_end, step)`` of ``draws`` slider-cranks of eq. 45 with a slider block of a
    random mass (0.01-0.5 kg, a rigid body on the slider's pin) over the named slider-block case's span."""
    rng = np.random.default_rng(seed + 1)
    span = converge_case("slider-crank-eq45-slider-mass").t_end
    for k in range(draws):
        mass = rng.uniform(0.01, 0.5)
        yield f"random slider block {k + 1}: {mass:.2g} kg", mechanism_of(SliderCrank(slider_mass=mass)), span, 1e-3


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


def measure(cases=CASES, engines=ENGINES, factors=STEP_FACTORS, mechanisms=(), truth_engine=DEFAULT_ENGINE,
            log=print) -> list:
    """Rows (:func:`rows_of`) of the named ``cases`` and the ``mechanisms`` (``(label, mechanism, t_end,
    step)``, :func:`rigid_parts`; their truth on ``truth_engine``) on ``engines`` at the default step
    times each of ``factors``; a run that fails or is refused is left out, and ``log`` told so."""
    rows = []
    for name in cases:
        case = converge_case(name)
        spec, solution = case.specification(), converged.load(name)
        for engine in engines:
            default = None
            for factor in factors:
                try:
                    if default is None:   # the engine's default step on the case, found once
                        default = simulate(spec, engine=engine, t_end=case.t_end, sample=case.sample).step
                    step = default * factor
                    result = simulate(spec, engine=engine, t_end=case.t_end, step=step,
                                      sample=max(case.sample, step), estimate_error=True)
                except (SimulationError, BadInput) as error:
                    log(f"{name} {engine} x{factor:g}: {str(error).splitlines()[0][:100]}")
                    continue
                compared = against_converged(mechanism_of(spec), result)
                if compared is None:
                    raise ValueError(f"cases: {name!r} has no converged solution over {case.t_end} s")
                rows += rows_of(name, engine, factor, result, {n: e["error"] for n, e in compared["outputs"].items()},
                                {n: solution.peak(n) for n in result.outputs})
                log(f"{name} {engine} x{factor:g} done")
    for label, mechanism, t_end, step in mechanisms:
        fine, _ = engine_profile(truth_engine).refine(mechanism, {})
        truth = simulate(fine, engine=truth_engine, t_end=t_end, step=step / 16, sample=step)
        for engine in engines:
            for factor in factors:
                try:
                    result = simulate(mechanism, engine=engine, t_end=t_end, step=step * factor,
                                      sample=step * max(factor, 1.0), estimate_error=True)
                except (SimulationError, BadInput) as error:
                    log(f"{label} {engine} x{factor:g}: {str(error).splitlines()[0][:100]}")
                    continue
                every = round((result.times[1] - result.times[0]) / step)
                errors = {n: float(np.abs(np.asarray(result[n]) - np.asarray(truth[n])[::every]).max())
                          for n in result.outputs}
                rows += rows_of(label, engine, factor, result, errors,
                                {n: float(np.abs(truth[n]).max()) for n in result.outputs})
                log(f"{label} {engine} x{factor:g} done")
    return rows


def counted(rows) -> list:
    """The pairs the calibration counts: a true error above ROUND_OFF and an estimate made."""
    return [r for r in rows if r["true"] > ROUND_OFF and math.isfinite(r["estimate"]) and r["estimate"] > 0]


def near(a: float, b: float) -> bool:
    """Whether ``a`` is within FACTOR of ``b``."""
    return 1 / FACTOR <= a / b <= FACTOR


def tally(rows, engine: str = "all") -> dict:
    """Of ``engine``'s rows (``"all"``: every engine's): the :func:`counted` ``pairs``; how many have the
    indicator within FACTOR of the estimate (``near_estimate``) and of the true error
    (``near_true``), the estimate within FACTOR of the true error (``estimate_near_true``); the
    rows off by more than FLAG_RELATIVE of peak (``large``), those the indicator flags
    (``flagged``), those only the small-deformation range line flags (``flagged_by_range``: the run reported
    outside its small-deformation range) and those left ``silent``; and the indicator over the
    true error of the pairs (``ratios``)."""
    mine = [r for r in rows if engine in ("all", r["engine"])]
    finite = counted(mine)
    large = [r for r in mine if r["true"] > FLAG_RELATIVE]
    quiet = [r for r in large if r["indicator"] <= FLAG_RELATIVE]
    return {"pairs": len(finite), "near_estimate": sum(near(r["indicator"], r["estimate"]) for r in finite),
            "near_true": sum(near(r["indicator"], r["true"]) for r in finite),
            "estimate_near_true": sum(near(r["estimate"], r["true"]) for r in finite), "large": len(large),
            "flagged": len(large) - len(quiet), "flagged_by_range": sum(r["outside"] for r in quiet),
            "silent": sum(not r["outside"] for r in quiet),
            "ratios": np.array([r["indicator"] / r["true"] for r in finite])}


def summary(rows) -> list:
    """Lines of :func:`tally`, per engine and for all."""
    lines = []
    for engine in ENGINES + ("all",):
        t = tally(rows, engine)
        ratios = t["ratios"]
        lines.append(f"{engine:9s} pairs {t['pairs']:3d}: indicator within {FACTOR:g}x of the estimate "
                     f"{t['near_estimate']:3d}, of the true error {t['near_true']:3d} (estimate within {FACTOR:g}x "
                     f"of the true {t['estimate_near_true']:3d}); indicator / true median {np.median(ratios):.2g}, "
                     f"10-90 % {np.quantile(ratios, 0.1):.2g}..{np.quantile(ratios, 0.9):.2g}; true > "
                     f"{100 * FLAG_RELATIVE:g} % of peak: {t['large']}, flagged by the indicator {t['flagged']}, by "
                     f"the small-deformation range {t['flagged_by_range']}, silent {t['silent']}")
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
