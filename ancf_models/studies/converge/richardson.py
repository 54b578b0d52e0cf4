"""One engine's converged limit of one case: the step and mesh ladders combined.

With ``u(m, h)`` the history of an output at mesh factor m and step h, the
finest run ``u(M, H)`` is corrected by the step ladder on the finest mesh and by
the mesh ladder at the finest step (:func:`.analyse.extrapolate`), assuming the
two errors add.  How far they do not is measured by the cross run ``u(M/2, 2H)``:
the step correction on the second-finest mesh differs from that on the finest
by the cross term, which is added to the error bar (times the safety factor).  No bar is
smaller than :data:`PRECISION_FLOOR` of the output's peak.

On an engine with an error-controlled integrator the time ladder is in its relative tolerance
(:func:`.analyse.tolerance_bar`), on the second-finest mesh where there are three or more: not
extrapolated, its difference to the next-coarser tolerance is the time part of the bar, and the
cross term is how much that difference changes from the third-finest mesh to the second-finest
(:meth:`~ancf_models.problems.ladders.Ladder.time_meshes`).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .analyse import SAFETY, Direction, extrapolate, moving_max, tolerance_bar, window

#: The smallest error bar, relative to the output's peak: below it the solvers' own precision
#: (Newton tolerances, round-off), not the discretisation, decides (docs/accuracy.md).
PRECISION_FLOOR = 1e-7
#: Formal orders: generalized-alpha in the step; cubic Hermite elements in the mesh
#: (displacements; derived quantities such as slopes converge more slowly, which the
#: observed order shows).
STEP_ORDER = 2.0
MESH_ORDER = 4.0


@dataclass(eq=False)   # holds arrays: compared by identity
class Limit:
    """The converged limit of one output on one engine.

    times: the sample grid (s, or load factors); values: the extrapolated history
    (output units); bar: its error bar per sample (>= 0, output units); step, mesh:
    the two :class:`~.analyse.Direction` (step None for a static case); cross: the
    largest cross term (output units); peak: the largest magnitude of ``values``.
    """

    engine: str
    output: str
    times: np.ndarray
    values: np.ndarray
    bar: np.ndarray
    mesh: Direction
    step: Direction | None = None
    cross: float = 0.0
    peak: float = field(init=False)

    def __post_init__(self):
        self.peak = float(np.abs(self.values).max())

    @property
    def relative_bar(self) -> float:
        """The largest error bar over the peak."""
        return float(self.bar.max() / self.peak) if self.peak else float("inf")


def limit(engine: str, output: str, runs: dict, meshes, steps, kind: str = "step", time_meshes=None) -> Limit:
    """The :class:`Limit` of ``output`` from ``runs``: ``(mesh factor, time rung) -> Result`` of one
    engine holding every run of the ladder; ``steps``: its time rungs, the steps (s; empty for a
    static case) or, with ``kind`` ``"tolerance"``, the relative tolerances of an adaptive
    integrator (no extrapolation in time: :func:`.analyse.tolerance_bar`); ``time_meshes``: the mesh
    factors of the time ladder and of the cross run (default the finest and the second-finest,
    :meth:`~ancf_models.problems.ladders.Ladder.time_meshes`)."""
    finest_mesh = meshes[-1]
    finest_step = steps[-1] if steps else None
    finest = runs[(finest_mesh, finest_step)]
    times, u = finest.times, np.asarray(finest[output], dtype=float)
    half_width = window(times, u)
    mesh_levels = [runs[(m, finest_step)][output] for m in meshes]
    c_mesh, bar_mesh, mesh = extrapolate(mesh_levels, 2.0, MESH_ORDER, half_width, "mesh")
    values = u + c_mesh
    floor = PRECISION_FLOOR * float(np.abs(values).max())
    bar = np.maximum(bar_mesh, floor)
    if not steps:
        return Limit(engine, output, times, values, bar, mesh)
    time_mesh, cross_mesh = (finest_mesh, meshes[-2]) if time_meshes is None else time_meshes
    step_levels = [runs[(time_mesh, h)][output] for h in steps]
    coarser = (np.asarray(runs[(cross_mesh, steps[-1])][output]) - np.asarray(runs[(cross_mesh, steps[-2])][output]))
    if kind == "tolerance":   # the bar is the difference itself; the cross term how much it changes with the mesh
        bar_step, step = tolerance_bar(step_levels, half_width)
        c_step = np.zeros_like(u)
        cross = np.abs((step_levels[-1] - step_levels[-2]) - coarser)
    else:
        c_step, bar_step, step = extrapolate(step_levels, 2.0, STEP_ORDER, half_width, "step")
        cross = np.abs(c_step - coarser / (2.0 ** step.order - 1.0))
    values = values + c_step
    bar = bar + bar_step + SAFETY * moving_max(cross, half_width)
    return Limit(engine, output, times, values, bar, mesh, step, float(cross.max()))


def agreement(a: Limit, b: Limit) -> float:
    """How far two limits of one output agree: the largest ``|a - b| / (bar_a + bar_b)`` over
    the samples (at most 1: they agree within their joint error bars)."""
    joint = a.bar + b.bar
    gap = np.abs(a.values - b.values)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(joint > 0, gap / joint, np.where(gap > 0, np.inf, 0.0))
    return float(ratio.max())
