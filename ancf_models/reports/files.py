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

import numpy as np

from .. import folders


@contextlib.contextmanager
def atomic_path(path, name: str = "output"):
    """Yield a temporary path beside ``path``; on success rename it to ``path``.

    The temporary file is created with mode 0666 less the umask, as ``open`` would
    create ``path`` itself, so the file keeps the user's permissions once renamed.
    ``name`` labels the ValueError raised when the folder is missing or read-only.
    """
    path = folders.writable_file(name, path)
    tmp = _new_file(os.path.dirname(os.path.abspath(path)), os.path.splitext(path)[1])
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _new_file(folder: str, suffix: str) -> str:
    """Create a new empty file ``.tmp-<random><suffix>`` in ``folder`` (mode 0666 less the umask)."""
    while True:
        tmp = os.path.join(folder, f".tmp-{os.urandom(6).hex()}{suffix}")
        try:
            os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        except FileExistsError:
            continue
        return tmp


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
