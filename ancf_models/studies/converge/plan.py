"""The ladders of the ``converge`` study: which runs make a converged solution.

A :class:`Ladder` names mesh factors (every beam's elements multiplied by each)
and steps (halving).  The runs of one engine are the step ladder on the finest
mesh, the mesh ladder at the finest step, and one run more for the cross term
(the second-finest mesh at the second-finest step): see
:mod:`.analyse`.  A static case has no step ladder.
"""
from __future__ import annotations

import dataclasses

from ...model.mechanism import Mechanism
from ...model.refs import NodeRef
from ...model.values import Value


class Ladder(Value):
    """Mesh factors (increasing, each twice the last) and steps (s, decreasing, each half the
    last; empty for a static case) of a converged solution; ``newton_tolerance`` of its runs."""

    meshes: tuple
    steps: tuple = ()
    newton_tolerance: float = 1e-8

    def __post_init__(self):
        meshes, steps = tuple(int(m) for m in self.meshes), tuple(float(h) for h in self.steps)
        if len(meshes) < 2 or any(b != 2 * a for a, b in zip(meshes, meshes[1:])) or meshes[0] < 1:
            raise ValueError(f"meshes must be at least two factors >= 1, each twice the last, got {self.meshes!r}")
        if steps and (len(steps) < 2 or any(abs(b - a / 2) > 1e-12 * a for a, b in zip(steps, steps[1:]))):
            raise ValueError(f"steps must be at least two, each half the last, got {self.steps!r}")
        object.__setattr__(self, "meshes", meshes)
        object.__setattr__(self, "steps", steps)

    @property
    def static(self) -> bool:
        """Whether the ladder has no steps (a static solve)."""
        return not self.steps

    def settings(self) -> list:
        """``(mesh factor, step)`` of every run, each once: the step ladder on the finest mesh,
        the mesh ladder at the finest step and the cross run (step None when static)."""
        if self.static:
            return [(m, None) for m in self.meshes]
        finest_mesh, finest_step = self.meshes[-1], self.steps[-1]
        runs = [(finest_mesh, h) for h in self.steps] + [(m, finest_step) for m in self.meshes[:-1]]
        runs.append((self.meshes[-2], self.steps[-2]))
        return list(dict.fromkeys(runs))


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
        changes = {f.name: _refine(getattr(item, f.name), factor) for f in dataclasses.fields(item)}
        changed = {k: v for k, v in changes.items() if v is not getattr(item, k)}
        return dataclasses.replace(item, **changed) if changed else item
    return item


def refined(mechanism: Mechanism, factor: int) -> Mechanism:
    """``mechanism`` with every beam's elements multiplied by ``factor`` (>= 1); joints, loads
    and outputs at the same points (node indices scaled; ``-1`` stays the last node)."""
    if factor == 1:
        return mechanism
    beams = tuple(dataclasses.replace(p, beam=dataclasses.replace(p.beam, elements=p.beam.elements * factor))
                  for p in mechanism.beams)
    rest = {name: _refine(getattr(mechanism, name), factor) for name in ("joints", "loads", "outputs")}
    return dataclasses.replace(mechanism, beams=beams, **rest)
