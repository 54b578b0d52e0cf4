"""Is the error estimate honest?  Runs with ``estimate_error=True`` against the truth.

plan (:func:`plan`: the named cases with a shipped converged solution and changed parameter
sets, each at several settings: meshes and steps) -> measure (:func:`measure`: each setting
with its estimate; the truth of a changed parameter set is its ``converge`` limit, computed
here on a small ladder) -> analyse (:func:`analyse`: per output and setting the estimated
error, the true error and their ratio; :func:`verdict`: the two criteria of issue 18).

The criteria: where the true error exceeds :data:`RESOLVED` times the truth's error bar, the
estimate lies within a factor :data:`FACTOR` of it in at least :data:`SHARE` of the pairs;
and where the true error exceeds :data:`LARGE` of the output's peak, the estimate is never
below a :data:`FACTOR`-th of it.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from ..accuracy import converged
from ..engines import engine_profile
from ..model.specification import Specification, mechanism_of
from ..model.values import Value
from . import converge
from .sweeps import Case, run_cases

#: A true error is resolved where it exceeds this many times the truth's error bar.
RESOLVED = 10.0
#: The estimate must lie within this factor of a resolved true error ...
FACTOR = 3.0
#: ... in at least this share of the pairs ...
SHARE = 0.9
#: ... and never below 1/FACTOR of a true error above this fraction of the output's peak.
LARGE = 0.01


class Setting(Value):
    """One setting of a case: the mesh ``factor`` (the engine's discretisation that many times finer, its
    profile's ``refine``: an ANCF engine's elements) and the ``step`` (s)."""

    factor: int
    step: float


class Subject(Value):
    """A case whose runs are estimated: ``spec`` over 0..``t_end`` (s) sampled every ``sample`` s,
    on ``engine`` at each of ``settings``; ``truth``: the name of its shipped converged solution, or
    None: converge it here on ``ladder`` (a :class:`~ancf_models.problems.ladders.Ladder`)."""

    label: str
    spec: Specification
    t_end: float
    sample: float
    settings: tuple
    engine: str
    truth: str | None = None
    ladder: Any = None


class Pair(Value):
    """One output of one setting: the estimated and the true largest error over time (output
    units), the truth's error bar and the output's peak."""

    label: str
    engine: str
    factor: int
    step: float
    output: str
    estimated: float
    true: float
    bar: float
    peak: float

    @property
    def ratio(self) -> float:
        """estimated / true."""
        return self.estimated / self.true if self.true > 0 else math.inf

    @property
    def resolved(self) -> bool:
        """Whether the true error exceeds RESOLVED times the truth's error bar."""
        return self.true > RESOLVED * self.bar


def runs(subject: Subject) -> list:
    """The sweep's cases of ``subject``: each setting, with its estimate."""
    profile = engine_profile(subject.engine)
    cases = []
    for s in subject.settings:
        model, settings = profile.discretised(subject.spec, s.factor, dict(t_end=subject.t_end, step=s.step,
                                                                          sample=subject.sample, estimate_error=True))
        cases.append(Case(model, subject.engine, settings, label=f"{subject.label} x{s.factor} h={s.step:g}"))
    return cases


def truth(subject: Subject, executor=None, progress=None, journal=None) -> tuple:
    """``(times, {output: values}, {output: error bar})`` of ``subject``'s converged solution:
    shipped, or converged here on its ladder (the limit with the smaller bar, per output)."""
    if subject.truth is not None:
        solution = converged.load(subject.truth)
        return solution.times, solution.values, {o: float(b.max()) for o, b in solution.bars.items()}
    mech = mechanism_of(subject.spec)
    engines = converge.continuum_engines()
    measured = converge.measure(subject.label, mech, subject.ladder, engines, executor, progress, journal,
                                t_end=subject.t_end, sample=subject.sample)
    chosen = converge.solution(converge.limits_of(measured, subject.ladder, [o.name for o in mech.outputs]))
    times = next(iter(chosen.values()))[0].times
    return times, {o: lim.values for o, (lim, _) in chosen.items()}, {o: float(lim.bar.max())
                                                                      for o, (lim, _) in chosen.items()}


def analyse(subject: Subject, results: list, true: tuple) -> list:
    """The :class:`Pair` s of ``subject``'s ``results`` (one per setting, in order) against ``true``
    (from :func:`truth`)."""
    times, values, bars = true
    pairs = []
    for setting, result in zip(subject.settings, results):
        found = result.errors["outputs"]
        for output in result.outputs:
            exact = np.interp(result.times, times, values[output])
            estimated = found[output]["error"] if output in found else math.nan   # not estimated
            pairs.append(Pair(subject.label, subject.engine, setting.factor, setting.step, output, estimated,
                              float(np.abs(np.asarray(result[output]) - exact).max()), bars[output],
                              float(np.abs(values[output]).max())))
    return pairs


def measure(subjects, executor=None, progress=None, journal=None) -> list:
    """The :class:`Pair` s of every subject."""
    out = []
    for subject in subjects:
        true = truth(subject, executor, progress, journal)
        out += analyse(subject, run_cases(runs(subject), executor, progress, journal), true)
    return out


def verdict(pairs) -> dict:
    """The two criteria over ``pairs``: ``within``, the share of resolved pairs whose estimate lies
    within FACTOR of the true error (of ``resolved`` pairs; a pair not estimated, its estimate
    NaN because its runs failed, counts as outside), and ``low``: the pairs whose true error
    exceeds LARGE of peak and whose estimate lies below 1/FACTOR of it (must be none);
    ``not_estimated``: how many pairs have no estimate."""
    resolved = [p for p in pairs if p.resolved]
    within = [p for p in resolved if 1.0 / FACTOR <= p.ratio <= FACTOR]
    low = [p for p in pairs if p.true > LARGE * p.peak and p.ratio < 1.0 / FACTOR]
    return {"pairs": len(pairs), "resolved": len(resolved), "within": len(within),
            "not_estimated": sum(math.isnan(p.estimated) for p in pairs),
            "share": len(within) / len(resolved) if resolved else math.nan, "low": low,
            "passed": bool(resolved) and len(within) >= SHARE * len(resolved) and not low}


def changed(spec: Specification, **fields) -> Specification:
    """``spec`` with ``fields`` changed (nested beam fields as ``beam__field``)."""
    direct = {k: v for k, v in fields.items() if "__" not in k}
    for key, value in fields.items():
        if "__" in key:
            beam, name = key.split("__")
            direct[beam] = dataclasses.replace(getattr(spec, beam), **{name: value})
    return dataclasses.replace(spec, **direct)
