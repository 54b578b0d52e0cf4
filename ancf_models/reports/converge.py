"""What the ``converge`` study returns, as text, figures and the package's data files.

:func:`write_solution` writes a case's converged solution where
:mod:`ancf_models.accuracy.converged` reads it: ``<case>.csv`` (time, then each output and
its error bar) and ``<case>.json`` (how it was made).
"""
from __future__ import annotations

import os

import numpy as np

from ..accuracy.converged import BAR
from ..errors import BadInput
from ..result import percent
from ..runtime.atomic import save_figure, write_csv, write_json
from ..studies.converge.richardson import PRECISION_FLOOR
from .figures import WIDTH, curve_styles, legend_outside, output_words, plt, styled


def write_solution(folder, name: str, solution: dict, units: dict, record: dict, time_label: str = "time") -> list:
    """Write the converged solution of case ``name`` into ``folder``: ``solution`` maps each
    output to ``(Limit, agreement)`` (from :func:`~ancf_models.studies.converge.solution`);
    ``record`` (plain data: ladders, engines' limits, versions) goes into the JSON with the
    chosen engine and agreement of each output; the first column is headed ``time_label`` (a static
    case's load path label).  Returns the paths written."""
    outputs = list(solution)
    times = solution[outputs[0]][0].times
    columns = [times]
    for output in outputs:
        lim, _ = solution[output]
        if lim.times.shape != times.shape or not np.allclose(lim.times, times):
            raise BadInput(f"converged outputs of {name} lie on different sample grids")
        columns += [lim.values, lim.bar]
    header = [time_label] + [c for o in outputs for c in (o, BAR + o)]
    csv_path, json_path = os.path.join(folder, f"{name}.csv"), os.path.join(folder, f"{name}.json")
    os.makedirs(folder, exist_ok=True)
    write_csv(csv_path, header, np.column_stack(columns).tolist())
    chosen = {o: {"engine": lim.engine, "relative_bar": lim.relative_bar, "agreement": agreement}
              for o, (lim, agreement) in solution.items()}
    write_json(json_path, {**record, "case": name, "units": units, "chosen": chosen})
    return [csv_path, json_path]


def _orders(direction, lim) -> str:
    """The observed orders of a ladder, or why there are none: no such ladder ("-"), or
    differences at round-off (below the limit's precision floor), where orders mean nothing."""
    if direction is None:
        return "-"
    if max(direction.differences) <= PRECISION_FLOOR * lim.peak:
        return "round-off"
    shown = " ".join(f"{p:.2f}" if np.isfinite(p) else "-" for p in direction.orders) or "-"
    return f"tol {shown}" if direction.kind == "tolerance" else shown


def format_table(report) -> str:
    """Per output and engine of a :class:`~ancf_models.studies.converge.CaseReport`: the largest
    error bar in % of the output's peak (:func:`~ancf_models.result.percent`), the observed orders
    in time (steps, or tolerances) and mesh, the cross term, the error
    against the exact solution where there is one; then which limit is the converged solution
    and how far the engines' limits agree."""
    exact = report.exact_errors
    lines = [f"{report.case.name} (ladder: meshes x{', x'.join(map(str, report.ladder.meshes))}"
             + (f"; steps {', '.join(f'{h:g}' for h in report.ladder.steps)} s" if report.ladder.steps else "")
             + (f"; tolerances {', '.join(f'{t:g}' for t in report.ladder.tolerances)} on an adaptive engine"
                if report.ladder.tolerances else "")
             + f"; {report.wall:.0f} s):",
             f"  {'output':<24} {'engine':<10} {'bar, of peak':>12} {'time orders':>14} {'mesh orders':>17} "
             f"{'exact err/bar':>13}  agreement"]
    for output, by_engine in report.limits.items():
        chosen, agreement = report.solution[output]
        for engine, lim in by_engine.items():
            orders = [_orders(d, lim) for d in (lim.step, lim.mesh)]
            held = exact.get(output, {}).get(engine)
            against = f"{held['error_over_bar']:.2f}" if held else "-"
            mark = "*" if lim is chosen else " "
            tail = (f"{agreement:.2f}" if agreement is not None else "-") if lim is chosen else ""
            lines.append(f"  {output:<24} {engine:<9}{mark} {percent(lim.relative_bar):>12} {orders[0]:>14} "
                         f"{orders[1]:>17} {against:>13}  {tail}")
    lines.append("  * the converged solution; agreement: the largest |difference| of the engines' limits over "
                 "their joint error bars (<= 1: they agree); exact err/bar <= 1: the bar holds the exact error")
    return "\n".join(lines)


#: The smallest value a panel of :func:`draw` shows, relative to the output's peak (a thousandth of
#: the converged solutions' precision floor).
DRAWN_FLOOR = 1e-10


def draw(path, report) -> None:
    """One panel per output of a :class:`~ancf_models.studies.converge.CaseReport`: each engine's
    error bar over time, the difference of the engines' limits and, where there is one, each
    limit's error against the exact solution (log scale, in the output's unit; values below
    :data:`DRAWN_FLOOR` of the output's peak, e.g. the limits' zero difference at the start, are
    drawn at that level, the panel's bottom); each engine in its colour, the legend beneath."""
    @styled
    def drawn():
        outputs = list(report.limits)
        fig, axes = plt.subplots(len(outputs), 1, figsize=(WIDTH, 1.6 + 2.3 * len(outputs)), sharex=True,
                                 squeeze=False, layout="constrained")
        for ax, output in zip(axes[:, 0], outputs):
            limits = list(report.limits[output].values())
            styles = curve_styles([lim.engine for lim in limits])
            floor = DRAWN_FLOOR * max(lim.peak for lim in limits) or DRAWN_FLOOR
            for lim in limits:
                colour = styles[lim.engine]["color"]
                ax.semilogy(lim.times, np.maximum(lim.bar, floor), color=colour, ls="-",
                            label=f"{lim.engine}: error bar")
                if report.exact is not None:
                    ax.semilogy(lim.times, np.maximum(np.abs(lim.values - report.exact[output]), floor), ":",
                                color=colour, label=f"{lim.engine}: error against the exact solution")
            for other in limits[1:]:
                ax.semilogy(other.times, np.maximum(np.abs(other.values - limits[0].values), floor), "--",
                            color="0.3", label=f"|{other.engine} − {limits[0].engine}|")
            ax.set_ylim(bottom=floor)
            ax.set_title(output_words(output))
            ax.set_ylabel(f"error ({report.units.get(output, '')})")
            ax.grid(True, which="both")
        axes[-1, 0].set_xlabel("load parameter" if report.case.static else "time (s)")
        legend_outside(fig, axes)
        fig.suptitle(f"{report.case.name}: error bars of the converged limits")
        save_figure(fig, path)

    drawn()
