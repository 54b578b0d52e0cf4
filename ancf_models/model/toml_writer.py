"""TOML text of plain data (dicts, lists, numbers, strings), as mechanism files are written
(:mod:`~ancf_models.model.mechanism_files`): floats by ``repr``, so that they read back bit for bit."""
from __future__ import annotations

import numbers

from ..errors import BadInput


def toml_lines(table: dict, prefix: str = "") -> list:
    """TOML lines of ``table``: plain values as ``key = value``, then non-empty dicts of
    values as ``[section]`` and non-empty lists of dicts as ``[[section]]`` (their values inline)."""
    lines = [f"{toml_key(k)} = {toml_value(v)}" for k, v in table.items() if not _section(v)]
    for key, value in table.items():
        name = prefix + toml_key(key)
        if isinstance(value, dict) and _section(value):
            plain = not all(_section(v) for v in value.values())
            lines += (["", f"[{name}]"] if plain else []) + toml_lines(value, name + ".")
        elif _section(value):
            for item in value:
                lines += ["", f"[[{name}]]"] + [f"{toml_key(k)} = {toml_value(v)}" for k, v in item.items()]
    return lines


def _section(value) -> bool:
    """Whether ``value`` is written as a section: a non-empty dict, or a non-empty list of dicts."""
    if isinstance(value, dict):
        return bool(value)
    return isinstance(value, list) and bool(value) and all(isinstance(v, dict) for v in value)


def toml_key(key: str) -> str:
    """``key`` bare if it may be, else as a quoted string."""
    bare = key and all(c.isascii() and (c.isalnum() or c in "-_") for c in key)
    return key if bare else toml_value(key)


def toml_value(value) -> str:
    """One TOML value: floats by ``repr`` (exact), strings quoted, lists and dicts inline."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    if isinstance(value, str):
        escaped = "".join(f"\\{c}" if c in '"\\' else f"\\u{ord(c):04x}" if ord(c) < 0x20 or ord(c) == 0x7F
                          else c for c in value)
        return f'"{escaped}"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{toml_key(k)} = {toml_value(v)}" for k, v in value.items()) + " }"
    raise BadInput(f"cannot write {type(value).__name__} {value!r} to TOML")
