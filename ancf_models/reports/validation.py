"""The validation report: a text table, CSV data and figures per case."""
from __future__ import annotations

import os

import numpy as np

from ..runtime.atomic import write_csv
from .figures import plot_comparison
from .shapes import draw_shapes


def format_table(rows, skipped=()) -> str:
    """The comparison rows (:class:`ancf_models.studies.validate.Row`) as a fixed-width text table, then a
    line for each output left out (:class:`ancf_models.studies.validate.Skipped`).

    Every difference and allowed value is absolute, in the output's unit; ``diff/peak`` is the
    difference over the reference's peak magnitude, ``used`` the difference over the allowed value
    and ``tolerance`` how the allowed value is given (absolute, or a fraction of the peak).
    """
    width = max([18] + [len(r.benchmark) for r in rows])      # the case names' column fits the longest
    head = (f"{'benchmark':<{width}} {'engine':<7} {'output':<24} {'max |diff|':>10} {'unit':<4} {'diff/peak':>9} "
            f"{'allowed':>9} {'used':>5}  {'tolerance':<15} result")
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(f"{r.benchmark:<{width}} {r.engine:<7} {r.output:<24} {r.max_difference:10.2e} {r.unit:<4} "
                     f"{r.ratio:9.1e} {r.allowed:9.2e} {100 * r.used:4.0f}%  "
                     f"{r.tolerance.describe():<15} {'pass' if r.passed else 'FAIL'}")
    lines += [f"not compared: {s.benchmark} {s.engine} {s.output}: {s.reason}" for s in skipped]
    return "\n".join(lines)


def format_accuracy(rows) -> str:
    """The :class:`ancf_models.studies.validate.Accuracy` rows: each engine's error against the
    converged solution, beside that solution's error bar (an error within the bar is given as
    at most the bar)."""
    if not rows:
        return "no converged solution is shipped for these cases (python -m ancf_models converge --write)"
    head = (f"{'benchmark':<19} {'engine':<9} {'output':<24} {'error vs converged':>20} {'of peak':>9}  "
            f"{'converged error bar':>19}")
    lines = ["against the converged solutions (ancf_models/data/converged):", head, "-" * len(head)]
    for r in rows:
        error = f"{r.error:.3e}" if r.resolved else f"<= {r.bar:.1e}"
        lines.append(f"{r.benchmark:<19} {r.engine:<9} {r.output:<24} {error:>16} {r.unit:<3} {r.relative:9.2e}  "
                     f"{r.bar:15.2e} {r.unit}")
    return "\n".join(lines)


def write_outputs(out_dir: str, runs, rows) -> list:
    """Per case a CSV of every engine's outputs (columns ``<output>_<engine>``), a PNG
    comparing them with the reference engine's and ``<case>_shapes.png`` (the reference
    engine's configurations at several instants), and ``summary.csv`` of the rows, into
    ``out_dir`` (made if missing); returns the paths."""
    os.makedirs(out_dir, exist_ok=True)
    paths = []
    for case, results in runs:
        names = list(next(iter(results.values())).outputs)
        header = ["time"] + [f"{n}_{engine}" for engine in results for n in names]
        times = next(iter(results.values())).times
        table = np.column_stack([times] + [r[n] for r in results.values() for n in names])
        path = os.path.join(out_dir, f"{case.name}.csv")
        write_csv(path, header, table.tolist())
        figure = os.path.join(out_dir, f"{case.name}.png")
        plot_comparison(list(results.values()), figure, title=case.name)
        shapes = os.path.join(out_dir, f"{case.name}_shapes.png")
        reference = next(iter(results.values()))
        draw_shapes(case.spec.mechanism(), reference, shapes, title=case.name)
        paths += [path, figure, shapes]
    summary = os.path.join(out_dir, "summary.csv")
    write_csv(summary, ["benchmark", "engine", "output", "max_difference", "peak", "ratio", "allowed", "passed"],
              [[r.benchmark, r.engine, r.output, r.max_difference, r.peak, r.ratio, r.allowed, int(r.passed)]
               for r in rows], fmt="%r")
    return paths + [summary]
