"""``score``: a time history of any code, read from a CSV file, against a converged solution."""
from __future__ import annotations

import csv
import math

import numpy as np

from ..errors import BadInput
from ..result import percent

#: The longest part of a bad cell an error message quotes.
QUOTED = 40


def read_history(path) -> tuple:
    """``(times, {column: values})`` of a CSV file with a header row: the first column is the
    time (s, increasing), the others are outputs named by their headers.  Bad files are a
    ValueError naming the file and the line."""
    try:
        with open(path, newline="") as fh:
            rows = list(csv.reader(fh))
    except (OSError, UnicodeDecodeError) as error:
        raise BadInput(f"{path}: cannot read it ({type(error).__name__}: {error})") from None
    if len(rows) < 3:
        raise BadInput(f"{path}: needs a header row and at least two rows of numbers")
    header = [h.strip() for h in rows[0]]
    if len(header) < 2 or len(set(header)) != len(header):
        raise BadInput(f"{path}: the header must name the time and at least one output, each once")
    table = []
    for number, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise BadInput(f"{path}: line {number} has {len(row)} cells, the header {len(header)}")
        try:
            values = [float(cell) for cell in row]
        except ValueError:
            bad = next(c for c in row if not _is_number(c))
            raise BadInput(f"{path}: line {number}: not a number: {bad[:QUOTED]!r}") from None
        if not all(math.isfinite(v) for v in values):
            raise BadInput(f"{path}: line {number}: a value is not finite")
        table.append(values)
    data = np.array(table)
    times = data[:, 0]
    if np.any(np.diff(times) <= 0):
        raise BadInput(f"{path}: the times (first column, {header[0]!r}) must increase")
    return times, {name: data[:, i] for i, name in enumerate(header[1:], start=1)}


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def format_score(path, solution, errors: dict, ignored) -> str:
    """Each output's largest error (in its unit and as a percentage of the converged peak,
    :func:`~ancf_models.result.percent`, and when), with the converged solution's error bar beside
    it; ``ignored``: columns the solution lacks."""
    units = solution.units
    width = max([5] + [len(units.get(name, "")) for name in errors])
    at = "at t" if solution.time_label == "time" else f"at {solution.time_label}"
    when_width = max(10, len(at))
    lines = [f"{path} against the converged solution of {solution.name}:",
             f"  {'output':<26} {'largest error':>{12 + width}} {'of peak':>9} {at:>{when_width}}  "
             f"{'converged error bar':>{19 + width}}"]
    for name, e in errors.items():
        unit = units.get(name, "")
        note = "  (within the bar: not resolved)" if e["error"] <= e["bar"] else ""
        when = f"{e['time']:{when_width - 2}.4g} s" if solution.time_label == "time" else f"{e['time']:{when_width}.4g}"
        lines.append(f"  {name:<26} {e['error']:11.3e} {unit:<{width}} {percent(e['relative']):>9} {when}  "
                     f"{e['bar']:18.2e} {unit:<{width}}{note}".rstrip())
    if not errors:
        lines.append(f"  no column names an output of {solution.name} ({', '.join(solution.values)})")
    if ignored:
        lines.append(f"  columns not in the converged solution, ignored: {', '.join(ignored)}")
    return "\n".join(lines)
