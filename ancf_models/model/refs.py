"""Places on a mechanism: a node of a beam, or a point along a beam."""
from __future__ import annotations

import numbers

from . import checks
from .values import Value


class NodeRef(Value):
    """Node ``index`` of beam ``beam``; negative indices count from the end (-1: last)."""

    beam: str
    index: int

    def __post_init__(self):
        _check_beam_name(self.beam)
        if isinstance(self.index, bool) or not isinstance(self.index, numbers.Integral):
            raise ValueError(f"index must be an integer (a node of the beam, -1: the last), "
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
            raise ValueError(f"fraction must lie in [0, 1], got {checks.shown(self.fraction)}")
        object.__setattr__(self, "fraction", f)


def _check_beam_name(name) -> None:
    if not isinstance(name, str) or not name:
        raise ValueError(f"beam must be a beam's name (a non-empty string), got {checks.shown(name)}")


#: What a load or an output may act at.
PLACES = (NodeRef, BeamPoint)
