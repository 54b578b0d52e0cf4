"""How a converged solution was made, as plain data: the record shipped beside it."""
from __future__ import annotations

import datetime

import numpy as np

from ...runtime.provenance import plain, versions


def _direction(direction) -> dict | None:
    """A :class:`~.analyse.Direction` as plain data (None: no such ladder)."""
    if direction is None:
        return None
    return {"kind": direction.kind, "ratio": direction.ratio, "differences": list(direction.differences),
            "observed_orders": [o if np.isfinite(o) else None for o in direction.orders],
            "order_used": direction.order, "asymptotic": direction.asymptotic, "safety": direction.safety}


def limit_record(lim) -> dict:
    """One engine's :class:`~.limit.Limit` of one output as plain data."""
    return {"peak": lim.peak, "largest_bar": float(lim.bar.max()), "relative_bar": lim.relative_bar,
            "step": _direction(lim.step), "mesh": _direction(lim.mesh), "cross_term": lim.cross}


def exact_errors(limits: dict, exact: dict | None) -> dict:
    """Per output and engine of ``limits`` (``{output: {engine: Limit}}``), where there is an
    ``exact`` solution (output -> values on the limits' grid): the limit's largest error
    against it, relative to its peak, and that error over the limit's error bar at the same
    sample, the largest (at most 1: the bar holds it)."""
    if exact is None:
        return {}
    out: dict = {}
    for output, by_engine in limits.items():
        exact_values = np.asarray(exact[output])
        for engine, lim in by_engine.items():
            gap = np.abs(lim.values - exact_values)
            with np.errstate(divide="ignore", invalid="ignore"):
                held = np.where(lim.bar > 0, gap / lim.bar, np.where(gap > 0, np.inf, 0.0))
            out.setdefault(output, {})[engine] = {"error": float(gap.max()), "error_over_bar": float(held.max()),
                                                  "relative_error": float(gap.max() / lim.peak)}
    return out


def record(report) -> dict:
    """The record of a :class:`~ancf_models.studies.converge.CaseReport`: specification, ladder,
    span, each engine's limits (orders, bars, cross terms), the chosen limits, the comparison
    with the exact solution, the cost, the versions and when it was made."""
    entry = report.case
    return {"specification": plain(entry.specification()), "ladder": plain(report.ladder),
            "t_end": entry.t_end, "sample": entry.sample, "load_steps": None if entry.t_end else entry.load_steps,
            "limits": {o: {e: limit_record(lim) for e, lim in by_engine.items()}
                       for o, by_engine in report.limits.items()},
            "exact": report.exact_errors, "solve_time": report.cost, "wall_s": round(report.wall, 1),
            "versions": versions(),
            "written": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")}
