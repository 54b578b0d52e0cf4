"""Places on a mechanism: a node of a beam, a point along a beam, a point of a rigid body; and the
rigid body itself as engines report it."""
from __future__ import annotations

import numbers

from ..errors import BadInput
from . import checks
from .values import Value


class NodeRef(Value):
    """Node ``index`` of beam ``beam``; negative indices count from the end (-1: last)."""

    beam: str
    index: int

    def __post_init__(self):
        _check_beam_name(self.beam)
        if isinstance(self.index, bool) or not isinstance(self.index, numbers.Integral):
            raise BadInput(f"index must be an integer (a node of the beam, -1: the last), "
                             f"got {checks.shown(self.index)}")
        object.__setattr__(self, "index", int(self.index))


class BeamPoint(Value):
    """The point at arc-length fraction ``fraction`` (0: start, 1: end) of beam ``beam``."""

    beam: str
    fraction: float

    def __post_init__(self):
        _check_beam_name(self.beam)
        f = checks.real("fraction", self.fraction)
        if not 0.0 <= f <= 1.0:
            raise BadInput(f"fraction must lie in [0, 1], got {checks.shown(self.fraction)}")
        object.__setattr__(self, "fraction", f)


class BodyPoint(Value):
    """The point of rigid body ``body`` at ``local`` (m) in the body's frame: from its centre of
    mass along the body's axes, which turn with it (default: the centre of mass itself)."""

    body: str
    local: tuple = (0.0, 0.0)

    def __post_init__(self):
        _check_name("body", "body", self.body)
        object.__setattr__(self, "local", checks.vector2("local", self.local))


class BodyRef(Value):
    """Rigid body ``body`` as an engine reports it: its frame ``[x, y, cos(angle), sin(angle)]``,
    the centre of mass (m) and the unit direction of the body's x axis, as a node reports its
    position and slope."""

    body: str

    def __post_init__(self):
        _check_name("body", "body", self.body)


def _check_beam_name(name) -> None:
    _check_name("beam", "beam", name)


def _check_name(field: str, part: str, name) -> None:
    if not isinstance(name, str) or not name:
        raise BadInput(f"{field} must be a {part}'s name (a non-empty string), got {checks.shown(name)}")


#: What a load or an output may act at.
PLACES = (NodeRef, BeamPoint, BodyPoint)
#: What a joint may join: a beam node or a point of a rigid body.
JOINABLE = (NodeRef, BodyPoint)
