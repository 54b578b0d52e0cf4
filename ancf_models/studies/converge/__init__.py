"""The ``converge`` study: each named case converged in the step and the mesh, on both ANCF
engines, with an error bar for every sample.

plan (:mod:`.plan`: the ladders) -> measure (:mod:`.measure`: one sweep) -> analyse
(:mod:`.analyse` and :mod:`.limit`: Richardson extrapolation in each direction with the
observed orders, each engine's limit, the two limits' agreement) -> the converged solution
(:func:`solution`: the limit with the smaller error bar, per output), which
:mod:`ancf_models.reports.converge` writes as the package's data
(:mod:`ancf_models.converged` reads it).
"""
from __future__ import annotations

from .limit import Limit, agreement, limit
from .measure import measure
from .plan import Ladder, refined

__all__ = ["Ladder", "Limit", "agreement", "analyse", "limit", "measure", "refined", "solution"]


def analyse(runs: dict, ladder: Ladder, outputs) -> dict:
    """Each engine's :class:`Limit` of each of ``outputs``, from ``runs`` (:func:`measure`):
    ``{output: {engine: Limit}}``."""
    return {output: {engine: limit(engine, output, by_setting, ladder.meshes, ladder.steps)
                     for engine, by_setting in runs.items()}
            for output in outputs}


def solution(limits: dict) -> dict:
    """Per output (``limits`` from :func:`analyse`): the chosen :class:`Limit` (the engine whose
    largest error bar is the smallest), and the two engines' agreement (:func:`agreement`,
    at most 1 when they agree within their joint error bars; None with one engine):
    ``{output: (Limit, agreement)}``."""
    out = {}
    for output, by_engine in limits.items():
        chosen = min(by_engine.values(), key=lambda lim: float(lim.bar.max()))
        others = [lim for lim in by_engine.values() if lim is not chosen]
        out[output] = (chosen, max((agreement(chosen, o) for o in others), default=None))
    return out
