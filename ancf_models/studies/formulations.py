"""Convergence and large-deformation studies comparing the two ANCF engines: the package's default
engine (Exudyn's cable element) and the reference engine (the paper's element).

Each function plans its runs, measures them through
:func:`ancf_models.studies.sweeps.run_cases` and returns the analysed plain data
(NumPy arrays, dicts); ``examples/convergence_studies.py`` draws them and
docs/validation.md quotes their numbers.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from ..accuracy import metrics
from ..engines import DEFAULT_ENGINE, REFERENCE_ENGINE
from ..problems.elastica import tip_displacement
from ..problems.paper import Cantilever, Pendulum, SliderCrank
from .sweeps import Case, run_cases

#: The engines compared: the default engine first, then the reference engine.
COMPARED = (DEFAULT_ENGINE, REFERENCE_ENGINE)


def engine_difference(spec_for, counts, outputs, step: float, t_end=None, executor=None, progress=None) -> dict:
    """Largest difference over time between the engines, per output and element count.

    spec_for: element count -> specification.  Returns
    ``{"elements": counts, output: array of max |default - reference engine|, ...,
    output + "_peak": array of the reference's peak}``.
    """
    cases = [Case(spec_for(n), engine, dict(step=step, t_end=t_end)) for n in counts for engine in COMPARED]
    results = run_cases(cases, executor, progress)
    data = {"elements": np.asarray(counts)}
    for name in outputs:
        pairs = list(zip(results[0::2], results[1::2]))
        data[name] = np.array([metrics.max_difference(a[name], b[name]) for a, b in pairs])
        data[name + "_peak"] = np.array([metrics.peak(b[name]) for _, b in pairs])
    return data


def pendulum_mesh_study(counts=(2, 5, 10, 20, 40), step: float = 2.5e-4, **kw) -> dict:
    """Engine difference of the pendulum's outputs against its element count."""
    return engine_difference(lambda n: Pendulum(elements=n), counts, ("angle", "tip_deflection"), step, **kw)


def rod_mesh_study(counts=(4, 8, 16), moment: str = "eq46", step: float = 2.5e-4, **kw) -> dict:
    """Engine difference of the slider-crank's outputs against the rod's element count."""
    def spec(n):
        base = SliderCrank(moment=moment)
        return dataclasses.replace(base, rod=dataclasses.replace(base.rod, elements=n))
    return engine_difference(spec, counts, ("crank_angle", "slider_x", "rod_midpoint_deflection"), step, **kw)


def cantilever_study(counts=(4, 8, 16, 32, 64), load_parameter: float = 10.0, load_steps: int = 10,
                     executor=None, progress=None) -> dict:
    """Tip error over length against the elastica, per engine and element count.

    Returns ``{"elements": counts, "load_parameter": k of each load step,
    engine: array (len(counts), load_steps) of max(|du|, |dv|) / L}``.
    """
    cases = [Case(Cantilever(elements=n, load_parameter=load_parameter), engine,
                  dict(load_steps=load_steps), static=True) for n in counts for engine in COMPARED]
    results = run_cases(cases, executor, progress)
    ks = results[0].times
    exact = np.array([tip_displacement(k) for k in ks])
    data = {"elements": np.asarray(counts), "load_parameter": ks}
    for j, engine in enumerate(COMPARED):
        errors = []
        for n, r in zip(counts, results[j::2]):
            length = Cantilever(elements=n, load_parameter=load_parameter).length
            du = np.abs(-r["tip_x_displacement"] / length - exact[:, 0])
            dv = np.abs(-r["tip_y_displacement"] / length - exact[:, 1])
            errors.append(np.maximum(du, dv))
        data[engine] = np.array(errors)
    return data


def parting_study(moment: str = "eq45", t_end: float = 2.0, step: float = 2.5e-4, thresholds=(0.01, 0.05, 0.2),
                  executor=None, progress=None) -> dict:
    """Where the formulations part on the slider-crank: the two compared engines' outputs over
    time and, for the rod mid-point deflection, the first time their difference
    exceeds each fraction in ``thresholds`` of the running peak magnitude."""
    spec = SliderCrank(moment=moment)
    default_result, reference_result = run_cases([Case(spec, e, dict(t_end=t_end, step=step)) for e in COMPARED],
                                                executor, progress)
    name = "rod_midpoint_deflection"
    diff = np.abs(default_result[name] - reference_result[name])
    # the first samples are left out: the running peak is still about zero there
    parted = {fraction: metrics.parting_time(reference_result.times, default_result[name], reference_result[name],
                                             fraction, scale=reference_result[name], after=0.05)
              for fraction in thresholds}
    return {COMPARED[0]: default_result, COMPARED[1]: reference_result, "difference": diff, "parted_at": parted}
