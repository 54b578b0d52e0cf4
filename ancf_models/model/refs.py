"""Places on a mechanism: a node of a beam, or a point along a beam."""
from __future__ import annotations

from . import checks
from .values import Value


class NodeRef(Value):
    """Node ``index`` of beam ``beam``; negative indices count from the end (-1: last)."""

    beam: str
    index: int


class BeamPoint(Value):
    """The point at arc-length fraction ``fraction`` (0: start, 1: end) of beam ``beam``."""

    beam: str
    fraction: float

    def __post_init__(self):
        f = checks.real("fraction", self.fraction)
        if not 0.0 <= f <= 1.0:
            raise ValueError(f"fraction must lie in [0, 1], got {self.fraction!r}")
        object.__setattr__(self, "fraction", f)


#: What a load or an output may act at.
PLACES = (NodeRef, BeamPoint)
