"""Writing files so that nothing is left half-written."""
from __future__ import annotations

import contextlib
import os
import tempfile

from . import checks


@contextlib.contextmanager
def atomic_path(path, name: str = "output"):
    """Yield a temporary path beside ``path``; on success rename it to ``path``.

    On any error the temporary file is removed and ``path`` is untouched.
    ``name`` labels the ValueError raised when the folder is missing or
    read-only.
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
