"""Checks of the file system, before anything is run or written: a file's folder exists and is
writable, an output folder can be made.  Each raises ValueError naming the option or parameter
(``name``) and the path; nothing is created.  (Kept out of :mod:`ancf_models.model`, which
describes mechanisms and does no I/O checks of its own.)
"""
from __future__ import annotations

import os

from ..errors import PATH_SHOWN, BadInput, shown


def writable_file(name: str, path) -> str:
    """``path`` if it names a file (not a folder) in a folder that exists and is writable,
    else raise (nothing is created)."""
    if not isinstance(path, (str, os.PathLike)):
        raise BadInput(f"{name} must be a path, got {shown(path, PATH_SHOWN)}")
    text = os.fspath(path)
    if not text or text.endswith(os.sep) or (os.altsep and text.endswith(os.altsep)):
        raise BadInput(f"{name}: {shown(text, PATH_SHOWN)} names a folder; give a file name")
    if os.path.isdir(text):
        raise BadInput(f"{name}: {shown(text, PATH_SHOWN)} is a folder; give a file name")
    _writable_folder(name, os.path.dirname(os.path.abspath(text)))
    return text


def _writable_folder(name: str, folder: str) -> None:
    """Raise unless ``folder`` exists, is a folder and is writable."""
    if not os.path.exists(folder):
        raise BadInput(f"{name}: folder {shown(folder, PATH_SHOWN)} does not exist")
    if not os.path.isdir(folder):
        raise BadInput(f"{name}: {shown(folder, PATH_SHOWN)} is not a folder")
    if not os.access(folder, os.W_OK):
        raise BadInput(f"{name}: folder {shown(folder, PATH_SHOWN)} is not writable")


def output_folder(name: str, path) -> str:
    """``path`` (absolute) if it is, or can be made as, a writable folder, else raise; nothing is created."""
    if not isinstance(path, (str, os.PathLike)) or not os.fspath(path):
        raise BadInput(f"{name} must be a folder's path, got {shown(path, PATH_SHOWN)}")
    folder = os.path.abspath(os.fspath(path))
    if os.path.exists(folder) and not os.path.isdir(folder):
        raise BadInput(f"{name}: {shown(folder, PATH_SHOWN)} exists and is not a folder")
    _writable_folder(name, folder if os.path.isdir(folder) else os.path.dirname(folder))
    return folder
