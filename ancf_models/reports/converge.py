"""What the ``converge`` study returns, as text, figures and the package's data files.

:func:`write_solution` writes a case's converged solution where
:mod:`ancf_models.converged` reads it: ``<case>.csv`` (time, then each output and
its error bar) and ``<case>.json`` (how it was made).
"""
from __future__ import annotations

import os

import numpy as np

from ..converged import BAR
from .files import save_figure, write_csv, write_json


def _direction(direction) -> dict:
    """A :class:`~ancf_models.studies.converge.analyse.Direction` as plain data."""
    if direction is None:
        return None
    return {"ratio": direction.ratio, "differences": list(direction.differences),
            "observed_orders": [o if np.isfinite(o) else None for o in direction.orders],
            "order_used": direction.order, "asymptotic": direction.asymptotic, "safety": direction.safety}


def limit_record(lim) -> dict:
    """One engine's :class:`~ancf_models.studies.converge.limit.Limit` of one output, as plain data."""
    return {"engine": lim.engine, "peak": lim.peak, "largest_bar": float(lim.bar.max()),
            "relative_bar": lim.relative_bar, "step": _direction(lim.step), "mesh": _direction(lim.mesh),
            "cross_term": lim.cross}


def write_solution(folder, name: str, solution: dict, units: dict, record: dict) -> list:
    """Write the converged solution of case ``name`` into ``folder``: ``solution`` maps each
    output to ``(Limit, agreement)`` (from :func:`~ancf_models.studies.converge.solution`);
    ``record`` (plain data: ladders, engines' limits, versions) goes into the JSON with the
    chosen engine and agreement of each output.  Returns the paths written."""
    outputs = list(solution)
    times = solution[outputs[0]][0].times
    columns = [times]
    for output in outputs:
        lim, _ = solution[output]
        if lim.times.shape != times.shape or not np.allclose(lim.times, times):
            raise ValueError(f"converged outputs of {name} lie on different sample grids")
        columns += [lim.values, lim.bar]
    header = ["time"] + [c for o in outputs for c in (o, BAR + o)]
    csv_path, json_path = os.path.join(folder, f"{name}.csv"), os.path.join(folder, f"{name}.json")
    os.makedirs(folder, exist_ok=True)
    write_csv(csv_path, header, np.column_stack(columns).tolist(), fmt="%.15g")
    chosen = {o: {"engine": lim.engine, "relative_bar": lim.relative_bar, "agreement": agreement}
              for o, (lim, agreement) in solution.items()}
    write_json(json_path, {**record, "case": name, "units": units, "chosen": chosen})
    return [csv_path, json_path]


def format_table(name: str, limits: dict, solution: dict) -> str:
    """Per output and engine: the largest error bar over the peak, the observed orders in step
    and mesh, the cross term; then the chosen limit and the engines' agreement."""
    lines = [f"{name}:", f"  {'output':<26} {'engine':<10} {'bar/peak':>9}  {'step orders':<18} "
                         f"{'mesh orders':<18} agreement"]
    for output, by_engine in limits.items():
        chosen, agreement = solution[output]
        for engine, lim in by_engine.items():
            orders = [" ".join(f"{p:.2f}" if np.isfinite(p) else "-" for p in d.orders) if d else "static"
                      for d in (lim.step, lim.mesh)]
            mark = "*" if lim is chosen else " "
            tail = (f"{agreement:.2f}" if agreement is not None else "-") if lim is chosen else ""
            lines.append(f"  {output:<26} {engine:<9}{mark} {lim.relative_bar:9.2e}  {orders[0]:<18} "
                         f"{orders[1]:<18} {tail}")
    lines.append("  (* the converged solution; agreement: largest |difference| of the two engines' limits "
                 "over their joint error bars, <= 1: they agree)")
    return "\n".join(lines)


def draw(path, name: str, limits: dict, units: dict) -> None:
    """One panel per output: each engine's error bar over time (log scale, output units)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    outputs = list(limits)
    fig, axes = plt.subplots(len(outputs), 1, figsize=(7, 2.4 * len(outputs)), sharex=True, squeeze=False)
    for ax, output in zip(axes[:, 0], outputs):
        for engine, lim in limits[output].items():
            ax.semilogy(lim.times, np.maximum(lim.bar, 1e-300), label=f"{engine} error bar")
            gap = np.abs(lim.values - next(iter(limits[output].values())).values)
            if engine != next(iter(limits[output])):
                ax.semilogy(lim.times, np.maximum(gap, 1e-300), ":", label="difference of the limits")
        ax.set_ylabel(f"{output} ({units.get(output, '')})")
        ax.legend(fontsize=7, loc="best")
    axes[-1, 0].set_xlabel("time (s)")
    fig.suptitle(f"{name}: error bars of the converged limits")
    fig.tight_layout()
    save_figure(fig, path)
