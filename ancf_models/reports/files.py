"""Writing files so that nothing is left half-written: one atomic writer for CSV, JSON and PNG.

Every file is written to a temporary file beside its destination and renamed
into place when complete; on any error the temporary file is removed and the
destination is untouched.
"""
from __future__ import annotations

import contextlib
import csv
import json
import math
import os
import tempfile

import numpy as np

from ..model import checks


@contextlib.contextmanager
def atomic_path(path, name: str = "output"):
    """Yield a temporary path beside ``path``; on success rename it to ``path``.

    ``name`` labels the ValueError raised when the folder is missing or read-only.
    """
    path = checks.writable_file(name, path)
    suffix = os.path.splitext(path)[1]
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(os.path.abspath(path)), prefix=".tmp-", suffix=suffix)
    os.close(fd)
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def cell(value, fmt: str = "%.12g") -> str:
    """A CSV cell: floats with ``fmt`` (NaN as an empty cell), dicts as sorted JSON, else ``str``."""
    if isinstance(value, (float, np.floating)):
        return "" if math.isnan(value) else fmt % value
    if isinstance(value, dict):
        return json.dumps(value, sort_keys=True)
    return str(value)


def write_csv(path, header, rows, fmt: str = "%.12g", name: str = "output") -> None:
    """Write ``rows`` (sequences of cells, see :func:`cell`) under ``header`` as CSV to ``path``,
    atomically; cells holding commas are quoted."""
    with atomic_path(path, name) as tmp, open(tmp, "w", newline="") as fh:
        writer = csv.writer(fh, lineterminator="\n")
        writer.writerow(header)
        writer.writerows([cell(v, fmt) for v in row] for row in rows)


def _jsonable(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def write_json(path, data, allow_nan: bool = False, name: str = "output") -> None:
    """Write ``data`` (NumPy values allowed) as indented JSON to ``path``, atomically."""
    with atomic_path(path, name) as tmp, open(tmp, "w") as fh:
        json.dump(data, fh, indent=1, default=_jsonable, allow_nan=allow_nan)


def save_figure(fig, path) -> None:
    """Save the matplotlib figure ``fig`` to ``path`` (PNG, 120 dpi), atomically, then close it."""
    import matplotlib.pyplot as plt

    try:
        with atomic_path(path, "figure") as tmp:
            fig.savefig(tmp, dpi=120)
    finally:
        plt.close(fig)
