"""Time laws of loads, as data.

A law is evaluated with an ``ops`` namespace that supplies ``exp``: NumPy
(``numpy``) for the reference engine and plotting, Exudyn's symbolic module
for the Exudyn engine, so each formula is written once and runs in C++ inside
Exudyn.  Laws that jump (eq. 46) are :class:`Piecewise`; engines integrate
each smooth piece separately and restart at the breakpoints, which keeps the
time integration second order.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence, Union

import numpy as np

from . import checks


@dataclass(frozen=True)
class Constant:
    """A constant value (units of the load it scales)."""

    value: float = 1.0

    def __post_init__(self):
        object.__setattr__(self, "value", checks.real("value", self.value))

    def expression(self, t, ops):
        """The law's value at time ``t`` (s), built with ``ops``."""
        return self.value + 0.0 * t


@dataclass(frozen=True)
class ExponentialRise:
    """``amplitude * (1 - exp(-t / time_constant))``; eq. 45 of the paper.

    ``time_constant`` in s; the result has the units of ``amplitude``.
    """

    amplitude: float
    time_constant: float

    def __post_init__(self):
        object.__setattr__(self, "amplitude", checks.real("amplitude", self.amplitude))
        object.__setattr__(self, "time_constant", checks.positive("time_constant", self.time_constant))

    def expression(self, t, ops):
        """The law's value at time ``t`` (s), built with ``ops``."""
        return self.amplitude * (1.0 - ops.exp(-t / self.time_constant))


Smooth = Union[Constant, ExponentialRise]


@dataclass(frozen=True)
class Piecewise:
    """Smooth ``pieces`` switched at increasing ``breakpoints`` (s).

    Piece ``k`` holds on ``(breakpoints[k-1], breakpoints[k]]``: the value at a
    breakpoint belongs to the piece before it, as in eq. 46 (``t <= t_c``).
    """

    pieces: tuple
    breakpoints: tuple

    def __post_init__(self):
        object.__setattr__(self, "pieces", tuple(self.pieces))
        object.__setattr__(self, "breakpoints", tuple(
            checks.positive(f"breakpoints[{i}]", b) for i, b in enumerate(self.breakpoints)))
        if len(self.pieces) != len(self.breakpoints) + 1:
            raise ValueError("Piecewise needs exactly one more piece than breakpoints, "
                             f"got {len(self.pieces)} pieces and {len(self.breakpoints)} breakpoints")
        if any(b1 <= b0 for b0, b1 in zip(self.breakpoints, self.breakpoints[1:])):
            raise ValueError(f"breakpoints must increase strictly, got {self.breakpoints}")


Law = Union[Constant, ExponentialRise, Piecewise]
#: The law types, for type checks.
LAWS = (Constant, ExponentialRise, Piecewise)


def breakpoints(law: Law) -> tuple:
    """Times (s) at which ``law`` jumps."""
    return law.breakpoints if isinstance(law, Piecewise) else ()


def piece_at(law: Law, t: float) -> Smooth:
    """The smooth piece of ``law`` that holds at time ``t`` (s).

    For a segment ``(t0, t1]`` between breakpoints, call it with any time in
    the open interval, e.g. its midpoint.
    """
    if not isinstance(law, Piecewise):
        return law
    index = int(np.searchsorted(np.asarray(law.breakpoints), t, side="left"))
    return law.pieces[index]


def pieces_on(laws, t0: float, t1: float) -> tuple:
    """The smooth piece of each of ``laws`` on the segment ``(t0, t1)`` (s) between jumps."""
    return tuple(piece_at(law, 0.5 * (t0 + t1)) for law in laws)


def constant_laws(laws) -> tuple:
    """``laws`` if every one is Constant (a static solve needs that), else ValueError."""
    for law in laws:
        if not isinstance(law, Constant):
            raise ValueError(f"loads: a static solve needs Constant laws, got {law!r}")
    return tuple(laws)


def evaluate(law: Law, t):
    """The value of ``law`` at time(s) ``t`` (s) as NumPy, jumps included."""
    t = np.asarray(t, dtype=float)
    if not isinstance(law, Piecewise):
        return np.asarray(law.expression(t, np), dtype=float)
    index = np.searchsorted(np.asarray(law.breakpoints), t, side="left")
    values = [np.asarray(p.expression(t, np), dtype=float) * np.ones_like(t) for p in law.pieces]
    return np.choose(index, values)


def segments(t_start: float, t_end: float, jump_times: Sequence[float]) -> list[tuple[float, float]]:
    """Split ``[t_start, t_end]`` (s) at the jump times inside it."""
    cuts = sorted(t for t in set(jump_times) if t_start < t < t_end)
    edges = [t_start, *cuts, t_end]
    return list(zip(edges[:-1], edges[1:]))
