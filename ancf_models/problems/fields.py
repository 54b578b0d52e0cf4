"""Changing specification fields by name, as the command line's ``--set NAME=VALUE`` does."""
from __future__ import annotations

import dataclasses

from ..errors import BadInput
from ..model import checks
from ..model.mechanism import Beam


def field_names(spec) -> list:
    """Every settable field of ``spec``: its own numeric fields and ``<beam>.<field>`` of Beam fields."""
    names = []
    for f in dataclasses.fields(spec):
        value = getattr(spec, f.name)
        if isinstance(value, Beam):
            names += [f"{f.name}.{g.name}" for g in dataclasses.fields(Beam)]
        elif not isinstance(value, str):
            names.append(f.name)
    return names


def parse_assignment(text: str) -> tuple:
    """``"NAME=VALUE"`` -> ``(NAME, float VALUE)``; ValueError if malformed."""
    name, sep, value = text.partition("=")
    name, value = name.strip(), value.strip()
    if not sep or not name or not value:
        raise BadInput(f"--set expects NAME=VALUE, got {checks.shown(text)}")
    try:
        number = float(value)
    except ValueError:
        raise BadInput(f"--set {checks.shown(name)}: value must be a number, got {checks.shown(value)}") from None
    return name, number


def _current(spec, name: str):
    """The present value of the field ``name`` (``<beam>.<field>`` for a Beam's) of ``spec``."""
    beam, dot, attr = name.partition(".")
    return getattr(getattr(spec, beam), attr) if dot else getattr(spec, name)


def _as_field(current, value):
    """``value`` (a number from the command line) as an integer where the field holds one and the
    number is integral (``elements=0`` is then refused as ``got 0``, not ``got 0.0``)."""
    integral = isinstance(current, int) and not isinstance(current, bool)
    return int(value) if integral and isinstance(value, float) and value.is_integer() else value


def with_fields(spec, assignments: dict):
    """A copy of ``spec`` with the fields named in ``assignments`` replaced (and re-validated)."""
    allowed = field_names(spec)
    direct: dict[str, object] = {}
    nested: dict[str, dict[str, float]] = {}
    for name, value in assignments.items():
        if name not in allowed:
            raise BadInput(f"unknown field {checks.shown(name)} for {type(spec).__name__}"
                           f"{checks.nearest(name, allowed)}; allowed: {', '.join(allowed)}")
        value = _as_field(_current(spec, name), value)
        if "." in name:
            beam, attr = name.split(".", 1)
            nested.setdefault(beam, {})[attr] = value
        else:
            direct[name] = value
    for beam, changes in nested.items():
        direct[beam] = dataclasses.replace(getattr(spec, beam), **changes)
    return dataclasses.replace(spec, **direct)
