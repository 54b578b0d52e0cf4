"""The validation report: a text table, CSV data and figures per case."""
from __future__ import annotations

import os

import numpy as np

from ..result import percent
from ..runtime.atomic import write_csv
from .figures import plot_comparison
from .shapes import draw_shapes
from .text import columns

#: The line under the validation table saying what its relative columns mean.
TABLE_NOTE = ("of peak: the largest difference as a percentage of the reference engine's peak magnitude of the "
              "output;\n"
              "used: the difference over the allowed value")
#: The lines under the table against the converged solutions saying what its entries mean.
ACCURACY_NOTE = ("of peak: the error as a percentage of the converged output's peak magnitude;\n"
                 "<= BAR (e.g. <= 2.2e-04 rad): the error is within the converged solution's error bar BAR, in the "
                 "output's unit:\nnot resolved, it is at most that bar")


def format_table(rows, skipped=()) -> str:
    """The comparison rows (:class:`ancf_models.studies.validate.Row`) as a fixed-width text table
    (:func:`~ancf_models.reports.text.columns`: the columns line up whatever the unit or the case's
    name), then a line for each output left out (:class:`ancf_models.studies.validate.Skipped`) and
    :data:`TABLE_NOTE`.

    Every difference and allowed value is absolute, in the output's unit; ``of peak`` is the
    difference as a percentage of the reference's peak magnitude
    (:func:`~ancf_models.result.percent`), ``used`` the difference over the allowed value and
    ``tolerance`` how the allowed value is given (absolute, or a percentage of the peak).
    """
    head = ["benchmark", "engine", "output", "max |diff|", "unit", "of peak", "allowed", "used", "tolerance",
            "result"]
    cells = [[r.benchmark, r.engine, r.output, f"{r.max_difference:.2e}", r.unit, percent(r.ratio),
              f"{r.allowed:.2e}", f"{100 * r.used:.0f}%", r.tolerance.describe(), "pass" if r.passed else "FAIL"]
             for r in rows]
    lines = columns(head, cells, right={3, 5, 6, 7})
    lines += [f"not compared: {s.benchmark} {s.engine} {s.output}: {s.reason}" for s in skipped]
    return "\n".join(lines + [TABLE_NOTE])


def format_accuracy(rows) -> str:
    """The :class:`ancf_models.studies.validate.Accuracy` rows: each engine's error against the
    converged solution, in the output's unit and as a percentage of its peak, beside that
    solution's error bar (an error within the bar is given as at most the bar, ``<= BAR``), then
    :data:`ACCURACY_NOTE`."""
    if not rows:
        return "no converged solution is shipped for these cases (python -m ancf_models converge --write)"
    head = ["benchmark", "engine", "output", "error vs converged", "unit", "of peak", "converged error bar",
            "unit"]
    cells = [[r.benchmark, r.engine, r.output, f"{r.error:.3e}" if r.resolved else f"<= {r.bar:.1e}", r.unit,
              percent(r.relative), f"{r.bar:.2e}", r.unit] for r in rows]
    lines = ["against the converged solutions (ancf_models/data/converged):", *columns(head, cells, right={3, 5, 6})]
    return "\n".join(lines + [ACCURACY_NOTE])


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
