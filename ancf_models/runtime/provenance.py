"""What a result file was made from: the record written beside it (``x.csv`` -> ``x.csv.json``).

The record holds the specification and the settings as plain data (each
dataclass as its type name and fields), the engine, and the versions of the
package, Exudyn, NumPy and SciPy (read with :mod:`importlib.metadata`, so that
recording them imports none of them), so that any figure can be reproduced.

It also names the result file's SHA-256 checksum and size (``sha256``, ``bytes``):
two files cannot be replaced by one rename, so a reader tells a record that does
not describe the file beside it (written by another run, or a run stopped between
the two renames) by the checksum; :func:`read_record` refuses such a pair.
"""
from __future__ import annotations

import dataclasses
import datetime
import enum
import hashlib
import json
import math
import os
import platform
import re
import sys

import numpy as np

from ..errors import BadInput

#: The distributions whose versions every record carries.
VERSIONED = ("ancf-models", "exudyn", "numpy", "scipy")
_INSTALLED = None


def _installed() -> dict:
    """Normalised distribution name -> version, from the ``<name>-<version>.dist-info`` folders on
    ``sys.path`` (the first of each name wins, as for imports)."""
    found: dict[str, str] = {}
    for entry in sys.path:
        try:
            names = os.listdir(entry or ".")
        except OSError:
            continue
        for name in names:
            if name.endswith(".dist-info") and "-" in name:
                dist, _, ver = name[:-len(".dist-info")].partition("-")
                found.setdefault(_normalised(dist), ver)
    return found


def _normalised(name: str) -> str:
    """A distribution name as its dist-info folder spells it (PEP 503, with underscores)."""
    return re.sub(r"[-_.]+", "_", name).lower()


def version(distribution: str):
    """The installed version of ``distribution``, or None if it is not installed.

    Read from the installed metadata as :func:`importlib.metadata.version` does; its
    dist-info folder name is looked up first, since importing :mod:`importlib.metadata`
    costs a tenth of a whole ``run`` command's start-up.
    """
    global _INSTALLED
    if _INSTALLED is None:
        _INSTALLED = _installed()
    found = _INSTALLED.get(_normalised(distribution))
    if found is not None:
        return found
    import importlib.metadata  # only here (e.g. an .egg-info installation): it costs start-up time, see above

    try:
        return importlib.metadata.version(distribution)
    except importlib.metadata.PackageNotFoundError:
        return None


def versions() -> dict:
    """Python's version and that of each of :data:`VERSIONED` (None where not installed)."""
    return {"python": platform.python_version(), **{name: version(name) for name in VERSIONED}}


def plain(value):
    """``value`` as JSON-ready plain data: a dataclass as ``{"type": name, "fields": {...}}``,
    tuples and lists as lists, dicts with string keys, NumPy scalars and arrays as numbers and
    lists, non-finite floats as strings ("nan", "inf"), anything else as its ``repr``."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {"type": type(value).__name__,
                "fields": {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value)}}
    if isinstance(value, enum.Enum):
        return value.name
    if isinstance(value, (bool, int, str)) or value is None:
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else repr(value)
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (tuple, list)):
        return [plain(v) for v in value]
    if isinstance(value, (np.ndarray, np.generic)):   # NumPy scalars and arrays
        return plain(value.tolist())
    return repr(value)


def record(run: dict, file: str, content: bytes) -> dict:
    """The JSON record of the result file ``file`` (its name) whose bytes are ``content``, from a
    result's ``run`` (the function, engine, specification, settings and any further entries, e.g.
    the command line), with the file's checksum and size, the versions and the time it was written."""
    return {"file": file, "sha256": hashlib.sha256(content).hexdigest(), "bytes": len(content),
            **{name: plain(value) for name, value in run.items()}, "versions": versions(),
            "written": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")}


def record_path(path) -> str:
    """The path of the record of the result file ``path``: ``path`` + ``.json``."""
    return f"{os.fspath(path)}.json"


def read_record(path) -> dict:
    """The record of the result file ``path`` (e.g. ``x.csv``), read from ``x.csv.json``, if it
    describes that file as it is (checksum and size); else ValueError naming both.  OSError if
    either cannot be read."""
    with open(record_path(path), "rb") as fh:
        try:
            data = json.loads(fh.read())
        except ValueError:
            raise BadInput(f"{record_path(path)}: not a JSON record") from None
    with open(path, "rb") as fh:
        content = fh.read()
    if not isinstance(data, dict) or data.get("sha256") != hashlib.sha256(content).hexdigest() \
            or data.get("bytes") != len(content):
        raise BadInput(f"{record_path(path)} does not describe {os.fspath(path)} as it is (checksum "
                         f"mismatch: written by another run, or the run stopped between the two files)")
    return data
