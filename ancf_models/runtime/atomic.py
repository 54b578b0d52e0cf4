"""Writing files so that nothing is left half-written: one atomic writer for CSV, JSON, NPZ and PNG.

Every file is written to a temporary file beside its destination and renamed
into place when complete; on any error the temporary file is removed and the
destination is untouched.  Several files that belong together (a CSV and its
record) are all written to temporary files first and renamed only when every
one is complete, so that a full disk leaves all of them as they were; their
renames are made under an exclusive lock of their folder, so that two runs
writing the same files leave one run's files, never a mix.

A failure of the file system while writing raises :class:`OSError` naming the
destination (not the temporary file) in its ``filename``, with the system's
reason in ``strerror``: the command line reports it as one line.
"""
from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os

import numpy as np

from . import path_checks

try:
    import fcntl as _fcntl
    fcntl: object | None = _fcntl
except ImportError:        # not on Windows: renames made together are then not locked
    fcntl = None


@contextlib.contextmanager
def atomic_path(path, name: str = "output"):
    """Yield a temporary path beside ``path``; on success rename it to ``path``.

    The temporary file is created with mode 0666 less the umask, as ``open`` would
    create ``path`` itself, so the file keeps the user's permissions once renamed.
    ``name`` labels the ValueError raised when the folder is missing or read-only,
    or when ``path`` is a folder.  An OSError while writing or renaming is raised
    again naming ``path`` (see the module documentation).
    """
    with atomic_paths([path], name) as (tmp,):
        yield tmp


@contextlib.contextmanager
def atomic_paths(paths, name: str = "output"):
    """Yield temporary paths beside each of ``paths``; when the block ends without an error,
    rename each to its destination, in order (see :func:`atomic_path`)."""
    paths = [path_checks.writable_file(name, path) for path in paths]
    temporary = []
    try:
        for path in paths:
            temporary.append(_new_file(os.path.dirname(os.path.abspath(path)), os.path.splitext(path)[1]))
        yield tuple(temporary)
        with _folder_lock(os.path.dirname(os.path.abspath(paths[0])), len(paths) > 1):
            for path, tmp in zip(paths, temporary):
                os.replace(tmp, path)
    except OSError as error:
        by_name = dict(zip(temporary, paths))
        path = by_name.get(error.filename, paths[min(len(temporary), len(paths) - 1)])
        raise type(error)(error.errno, error.strerror or str(error), path) from None
    finally:
        for tmp in temporary:
            if os.path.exists(tmp):
                os.unlink(tmp)


@contextlib.contextmanager
def _folder_lock(folder: str, wanted: bool = True):
    """Hold an exclusive lock (``flock``) of ``folder`` while the block runs, where the system
    has one and ``wanted``: files renamed together under it are never interleaved with those of
    another writer in the same folder.  Nothing is created."""
    if not wanted or fcntl is None:
        yield
        return
    fd = os.open(folder, os.O_RDONLY)
    try:
        _fcntl.flock(fd, _fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)    # releases the lock


def write_texts(files: dict, name: str = "output") -> None:
    """Write the texts of ``files`` (path -> str, UTF-8) together: every one to a temporary
    file first, then each renamed into place in the order given (:func:`atomic_paths`)."""
    with atomic_paths(list(files), name) as temporary:
        for tmp, text in zip(temporary, files.values()):
            try:
                with open(tmp, "w", encoding="utf-8", newline="") as fh:
                    fh.write(text)
            except OSError as error:
                error.filename = tmp   # named as its destination by atomic_paths
                raise


def _new_file(folder: str, suffix: str) -> str:
    """Create a new empty file ``.tmp-<random><suffix>`` in ``folder`` (mode 0666 less the umask)."""
    while True:
        tmp = os.path.join(folder, f".tmp-{os.urandom(6).hex()}{suffix}")
        try:
            os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        except FileExistsError:
            continue
        return tmp


def cell(value, fmt: str | None = None) -> str:
    """A CSV cell: floats as the shortest text that reads back as the same double (``repr``), or with
    ``fmt`` when one is given (a table that rounds on purpose); NaN as an empty cell; dicts as
    sorted JSON; else ``str``."""
    if isinstance(value, (float, np.floating)):
        return "" if math.isnan(value) else repr(float(value)) if fmt is None else fmt % value
    if isinstance(value, dict):
        return json.dumps(value, sort_keys=True)
    return str(value)


def csv_text(header, rows, fmt: str | None = None) -> str:
    """``rows`` (sequences of cells, see :func:`cell`) under ``header`` as CSV text; cells holding
    commas are quoted."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(header)
    writer.writerows([cell(v, fmt) for v in row] for row in rows)
    return out.getvalue()


def write_csv(path, header, rows, fmt: str | None = None, name: str = "output") -> None:
    """Write ``rows`` (sequences of cells, see :func:`cell`) under ``header`` as CSV to ``path``,
    atomically; cells holding commas are quoted."""
    write_texts({path: csv_text(header, rows, fmt)}, name)


def _jsonable(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def json_text(data, allow_nan: bool = False) -> str:
    """``data`` (NumPy values allowed) as indented JSON text."""
    return json.dumps(data, indent=1, default=_jsonable, allow_nan=allow_nan)


def write_json(path, data, allow_nan: bool = False, name: str = "output") -> None:
    """Write ``data`` (NumPy values allowed) as indented JSON to ``path``, atomically."""
    write_texts({path: json_text(data, allow_nan)}, name)


def write_npz(path, arrays: dict, name: str = "output") -> None:
    """Write the NumPy ``arrays`` (key -> array) compressed to ``path`` (NPZ), atomically."""
    with atomic_path(path, name) as tmp, open(tmp, "wb") as fh:
        np.savez_compressed(fh, **arrays)


def save_figure(fig, path) -> None:
    """Save the matplotlib figure ``fig`` to ``path`` (PNG, 120 dpi), atomically, then close it."""
    import matplotlib.pyplot as plt  # only here: matplotlib costs ~0.4 s of start-up (a figure has loaded it)

    try:
        with atomic_path(path, "figure") as tmp:
            fig.savefig(tmp, dpi=120)
    finally:
        plt.close(fig)
