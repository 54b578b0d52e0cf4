"""``score``: a time history of any code, read from a CSV file, against a converged solution."""
from __future__ import annotations

import contextlib
import csv
import math
from array import array

import numpy as np

from ..errors import BadInput
from ..result import percent

#: The longest part of a bad cell an error message quotes.
QUOTED = 40


@contextlib.contextmanager
def _csv_rows(path):
    """A csv reader of the file ``path``, row by row; a file that cannot be read, or a row csv cannot
    parse (a cell longer than its field limit), as a BadInput naming the file (and the line)."""
    try:
        with open(path, newline="") as fh:
            rows = csv.reader(fh)
            try:
                yield rows
            except csv.Error as error:
                raise BadInput(f"{path}: line {rows.line_num}: not a CSV row ({error}; a cell may hold at most "
                               f"{csv.field_size_limit()} characters)") from None
    except (OSError, UnicodeDecodeError) as error:
        raise BadInput(f"{path}: cannot read it ({type(error).__name__}: {error})") from None


def read_history(path, keep=None) -> tuple:
    """``(times, {column: values})`` of a CSV file with a header row: the first column is the
    time (s, increasing), the others are outputs named by their headers; of these only the columns
    ``keep`` names are kept (all by default), and the file is read row by row, so that memory holds
    only the kept values.  Bad files are a BadInput naming the file and the line: a row of the wrong
    length, a cell that is not a finite number, a cell longer than csv's field limit, times that do
    not increase."""
    with _csv_rows(path) as rows:
        return _history(path, rows, keep)


def header_of(path) -> list:
    """The column names of the CSV file ``path`` (its first row, stripped), the rest unread;
    BadInput as :func:`read_history`'s."""
    with _csv_rows(path) as rows:
        return [h.strip() for h in next(rows, [])]


def _history(path, rows, keep) -> tuple:
    """:func:`read_history` of the rows of a csv reader."""
    header = [h.strip() for h in next(rows, [])]
    if len(header) < 2 or len(set(header)) != len(header):
        raise BadInput(f"{path}: the header must name the time and at least one output, each once")
    kept = [0] + [i for i, name in enumerate(header[1:], start=1) if keep is None or name in keep]
    columns: list = [array("d") for _ in kept]
    for row in rows:
        number = rows.line_num
        if len(row) != len(header):
            raise BadInput(f"{path}: line {number} has {len(row)} cells, the header {len(header)}")
        try:
            values = [float(cell) for cell in row]
        except ValueError:
            bad = next(c for c in row if not _is_number(c))
            raise BadInput(f"{path}: line {number}: not a number: {bad[:QUOTED]!r}") from None
        if not all(math.isfinite(v) for v in values):
            raise BadInput(f"{path}: line {number}: a value is not finite")
        if columns[0] and values[0] <= columns[0][-1]:
            raise BadInput(f"{path}: line {number}: the times (first column, {header[0]!r}) must increase")
        for column, i in zip(columns, kept):
            column.append(values[i])
    if len(columns[0]) < 2:
        raise BadInput(f"{path}: needs a header row and at least two rows of numbers")
    times, *outputs = (np.frombuffer(column, dtype=float) for column in columns)
    return times, {header[i]: values for i, values in zip(kept[1:], outputs)}


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def format_score(path, solution, errors: dict, ignored) -> str:
    """Each output's largest error (in its unit and as a percentage of the converged peak,
    :func:`~ancf_models.result.percent`, and when), with the converged solution's error bar beside
    it; ``ignored``: columns the solution lacks; the solution's outputs the file lacks are named as not
    scored."""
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
    lacking = [name for name in solution.values if name not in errors]
    if errors and lacking:
        lines.append(f"  outputs of {solution.name} the file has no column for, not scored: {', '.join(lacking)}")
    if ignored:
        lines.append(f"  columns not in the converged solution, ignored: {', '.join(ignored)}")
    return "\n".join(lines)
