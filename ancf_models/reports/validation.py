"""The validation report: a text table, CSV data and figures per case."""
from __future__ import annotations

import os

import numpy as np

from .files import write_csv


def format_table(rows) -> str:
    """The comparison rows (:class:`ancf_models.studies.validate.Row`) as a fixed-width text table."""
    head = f"{'benchmark':<19} {'output':<24} {'max |diff|':>11} {'peak':>10} {'ratio':>9}  {'tolerance':<16} result"
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(f"{r.benchmark:<19} {r.output:<24} {r.max_difference:11.3e} {r.peak:10.3e} "
                     f"{r.ratio:9.2e}  {r.tolerance.describe():<16} {'pass' if r.passed else 'FAIL'}")
    return "\n".join(lines)


def write_outputs(out_dir: str, runs, rows) -> list:
    """Per case a CSV of both engines' outputs and a PNG comparing them, and ``summary.csv``
    of the rows, into ``out_dir`` (made if missing); returns the paths."""
    from .figures import plot_comparison

    os.makedirs(out_dir, exist_ok=True)
    paths = []
    for case, exu_result, ref_result in runs:
        names = list(case.tolerances)
        header = ["time"] + [f"{n}_exudyn" for n in names] + [f"{n}_reference" for n in names]
        table = np.column_stack([exu_result.times] + [exu_result[n] for n in names] + [ref_result[n] for n in names])
        path = os.path.join(out_dir, f"{case.name}.csv")
        write_csv(path, header, table.tolist())
        figure = os.path.join(out_dir, f"{case.name}.png")
        plot_comparison(exu_result, ref_result, figure, title=case.name)
        paths += [path, figure]
    summary = os.path.join(out_dir, "summary.csv")
    write_csv(summary, ["benchmark", "output", "max_difference", "peak", "ratio", "allowed", "passed"],
              [[r.benchmark, r.output, r.max_difference, r.peak, r.ratio, r.allowed, int(r.passed)] for r in rows],
              fmt="%r")
    return paths + [summary]
