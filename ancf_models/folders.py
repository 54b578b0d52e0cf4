"""Checks of the file system, before anything is run or written: a file's folder exists and is
writable, an output folder can be made.  Each raises ValueError naming the option or parameter
(``name``) and the path; nothing is created.  (Kept out of :mod:`ancf_models.model`, which
describes mechanisms and does no I/O checks of its own.)
"""
from __future__ import annotations

import os


def writable_file(name: str, path) -> str:
    """``path`` if its folder exists and is writable, else raise (nothing is created)."""
    folder = os.path.dirname(os.path.abspath(os.fspath(path)))
    if not os.path.isdir(folder):
        raise ValueError(f"{name}: folder {folder!r} does not exist")
    if not os.access(folder, os.W_OK):
        raise ValueError(f"{name}: folder {folder!r} is not writable")
    return os.fspath(path)


def output_folder(name: str, path) -> str:
    """``path`` (absolute) if it is, or can be made as, a writable folder, else raise; nothing is created."""
    folder = os.path.abspath(os.fspath(path))
    if os.path.exists(folder) and not os.path.isdir(folder):
        raise ValueError(f"{name}: {folder!r} exists and is not a folder")
    writable_file(name, os.path.join(folder if os.path.isdir(folder) else os.path.dirname(folder), "x"))
    return folder
