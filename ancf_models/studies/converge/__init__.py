"""The ``converge`` study: each case converged in the step and the mesh, on every engine whose
limit is the continuum's (the ANCF engines), with an error bar for every sample.

plan (:mod:`ancf_models.problems.ladders`: the cases and their ladders; :mod:`ancf_models.model.refine`:
refined meshes) -> measure (:mod:`.measure`: one sweep) -> analyse (:mod:`.analyse` and :mod:`.limit`:
Richardson extrapolation in each direction with the observed orders, each engine's limit, the
two limits' agreement) -> the converged solution (:func:`solution`: per output the limit with
the smaller error bar), which :mod:`ancf_models.reports.converge` writes as the package's data
(:mod:`ancf_models.accuracy.converged` reads it).
"""
from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field

from ...engines import available_engines, engine_profile
from ...errors import BadInput
from ...model.refine import refined
from ...model.specification import mechanism_of
from ...problems.ladders import CONVERGE, CONVERGE_NAMES, ConvergeCase, Ladder, converge_case
from .measure import adaptive_rungs, measure
from .record import exact_errors
from .richardson import Limit, agreement, limit

__all__ = ["CONVERGE", "CONVERGE_NAMES", "CaseReport", "ConvergeCase", "Ladder", "Limit", "agreement",
           "continuum_engines", "converge", "converge_case", "limits_of", "refined", "solution"]


def continuum_engines(names=None) -> tuple:
    """The engines among ``names`` (default: every one that loads) whose limit in step and mesh is
    the continuum's (their profile's ``continuum``)."""
    return tuple(e for e in available_engines(names) if engine_profile(e).continuum)


def limits_of(runs: dict, ladder: Ladder, outputs) -> dict:
    """Each engine's :class:`Limit` of each of ``outputs``, from ``runs`` (:func:`.measure.measure`):
    ``{output: {engine: Limit}}``."""
    adaptive = {engine: adaptive_rungs(ladder, engine) for engine in runs}
    return {output: {engine: limit(engine, output, by_setting, ladder.meshes, ladder.rungs(adaptive[engine]),
                                   "tolerance" if adaptive[engine] else "step", ladder.time_meshes(adaptive[engine]))
                     for engine, by_setting in runs.items()}
            for output in outputs}


def solution(limits: dict) -> dict:
    """Per output (``limits`` from :func:`limits_of`): the chosen :class:`Limit` (the engine whose
    largest error bar is the smallest) and the engines' agreement (:func:`agreement` of the
    chosen limit with each other one, the largest; at most 1 when they agree within their
    joint error bars; None with one engine): ``{output: (Limit, agreement)}``."""
    out = {}
    for output, by_engine in limits.items():
        chosen = min(by_engine.values(), key=lambda lim: float(lim.bar.max()))
        others = [lim for lim in by_engine.values() if lim is not chosen]
        out[output] = (chosen, max((agreement(chosen, o) for o in others), default=None))
    return out


@dataclass(eq=False)   # holds Limits (arrays): compared by identity
class CaseReport:
    """What ``converge`` found for one case: its :class:`ConvergeCase`, the ladder used, the
    engines' ``limits`` (:func:`limits_of`), the ``solution`` (:func:`solution`), the units,
    the ``exact`` solution where the case has one (output -> values on the limits' grid), each
    limit's error against it (:func:`.record.exact_errors`), ``cost``: engine -> total solve time
    (s) of its runs, ``wall`` (s) of the whole, and the ``time_label`` of its samples (a static
    case's load path label)."""

    case: ConvergeCase
    ladder: Ladder
    limits: dict
    solution: dict
    units: dict
    exact: dict | None = None
    exact_errors: dict = field(default_factory=dict)
    cost: dict = field(default_factory=dict)
    wall: float = 0.0
    time_label: str = "time"


def converge(name: str, engines=None, quick: bool = False, executor=None, progress=None,
             journal=None) -> CaseReport:
    """Converge the case ``name`` (:data:`CONVERGE_NAMES`) on ``engines`` (default
    :func:`continuum_engines`; each must be one), with its ladder or its ``quick`` one."""
    entry = converge_case(name)
    names = continuum_engines() if engines is None else tuple(engines)
    for engine in names:
        if not engine_profile(engine).continuum:
            raise BadInput(f"engines: {engine!r} is not converged to the continuum (its profile's continuum "
                             f"is False); converge runs {', '.join(continuum_engines())}")
    if not names:
        raise BadInput("engines: none given")
    ladder = entry.quick if quick else entry.ladder
    spec = entry.specification()
    mech = mechanism_of(spec)
    start = time.perf_counter()
    run = dict(load_steps=entry.load_steps) if entry.static else dict(t_end=entry.t_end, sample=entry.sample)
    runs = measure(name, mech, ladder, names, executor, progress, journal, **run)
    outputs = [o.name for o in mech.outputs]
    limits = limits_of(runs, ladder, outputs)
    path = spec.load_path() if entry.static else None
    if path is not None:   # the load factors as the values of the specification's load parameter
        limits = {o: {e: dataclasses.replace(lim, times=lim.times * path[1]) for e, lim in by.items()}
                  for o, by in limits.items()}
    any_limit = next(iter(limits[outputs[0]].values()))
    exact = entry.exact(spec, any_limit.times) if entry.exact is not None else None
    cost = {engine: sum(r.solve_time for r in by_setting.values()) for engine, by_setting in runs.items()}
    return CaseReport(entry, ladder, limits, solution(limits), {o.name: o.unit for o in mech.outputs}, exact,
                      exact_errors(limits, exact), cost, time.perf_counter() - start,
                      path[0] if path is not None else "time")
