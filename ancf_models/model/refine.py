"""Refined meshes of a mechanism: every element cut into equal parts, the joints, loads and
outputs at the same points (the ladders of ``converge``, error estimates)."""
from __future__ import annotations

import dataclasses

from .mechanism import Mechanism
from .refs import NodeRef
from .values import Value


def _refined_ref(ref: NodeRef, factor: int) -> NodeRef:
    """Node ``ref`` of a beam whose every element is cut into ``factor``: the same point."""
    if ref.index >= 0:
        return NodeRef(ref.beam, ref.index * factor)
    return NodeRef(ref.beam, (ref.index + 1) * factor - 1)


def _refine(item, factor: int):
    """``item`` (any part of a mechanism description) with node indices moved to the refined mesh."""
    if isinstance(item, NodeRef):
        return _refined_ref(item, factor)
    if isinstance(item, tuple):
        return tuple(_refine(x, factor) for x in item)
    if isinstance(item, Value):
        changes = {f.name: _refine(getattr(item, f.name), factor)
                   for f in dataclasses.fields(item)}  # type: ignore[arg-type]
        changed = {k: v for k, v in changes.items() if v is not getattr(item, k)}
        return dataclasses.replace(item, **changed) if changed else item  # type: ignore[type-var]
    return item


def refined(mechanism: Mechanism, factor: int) -> Mechanism:
    """``mechanism`` with every beam's elements multiplied by ``factor`` (>= 1); joints, loads, point masses
    and outputs at the same points (node indices scaled; ``-1`` stays the last node)."""
    if factor == 1:
        return mechanism
    beams = tuple(dataclasses.replace(p, beam=p.beam.meshed(p.beam.elements * factor))
                  for p in mechanism.beams)
    rest = {name: _refine(getattr(mechanism, name), factor) for name in ("joints", "loads", "outputs", "point_masses")}
    return dataclasses.replace(mechanism, beams=beams, **rest)
