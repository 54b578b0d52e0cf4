"""Time laws of loads and of driven motion, as data.

A law is evaluated with an ``ops`` namespace that supplies ``exp``, ``sin`` and
``cos``: NumPy (``numpy``) or ``math`` for the NumPy engines and plotting,
Exudyn's symbolic module for the Exudyn engine, so each formula is written
once and runs in C++ inside Exudyn.  Every smooth law gives its value and its
exact first and second time derivatives (``derivative`` 0, 1, 2), which driven
motion needs.  Laws that jump (eq. 46) or change their formula
(:class:`SpinUp`) are piecewise; engines integrate each smooth piece
separately and restart at the breakpoints, which keeps the time integration
second order.
"""
from __future__ import annotations

from typing import Sequence, Union

import numpy as np

from ..errors import BadInput
from . import checks
from .input_limits import MAX_BREAKPOINTS
from .values import Value


class Constant(Value):
    """A constant value (units of the load it scales)."""

    value: float = 1.0

    def __post_init__(self):
        object.__setattr__(self, "value", checks.real("value", self.value))

    def expression(self, t, ops, derivative: int = 0):
        """The law's value at time ``t`` (s), or its ``derivative``-th time derivative, built with ``ops``."""
        return (self.value if derivative == 0 else 0.0) + 0.0 * t


class ExponentialRise(Value):
    """``amplitude * (1 - exp(-t / time_constant))``; eq. 45 of the paper.

    ``time_constant`` in s; the result has the units of ``amplitude``.
    """

    amplitude: float
    time_constant: float

    def __post_init__(self):
        object.__setattr__(self, "amplitude", checks.real("amplitude", self.amplitude))
        object.__setattr__(self, "time_constant", checks.positive("time_constant", self.time_constant))

    def expression(self, t, ops, derivative: int = 0):
        """The law's value at time ``t`` (s), or its ``derivative``-th time derivative, built with ``ops``."""
        if derivative == 0:
            return self.amplitude * (1.0 - ops.exp(-t / self.time_constant))
        return -self.amplitude * (-1.0 / self.time_constant) ** derivative * ops.exp(-t / self.time_constant)


class Linear(Value):
    """``offset + rate * t``: e.g. an angle (rad) turning at a constant ``rate`` (rad/s)."""

    rate: float
    offset: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "rate", checks.real("rate", self.rate))
        object.__setattr__(self, "offset", checks.real("offset", self.offset))

    def expression(self, t, ops, derivative: int = 0):
        """The law's value at time ``t`` (s), or its ``derivative``-th time derivative, built with ``ops``."""
        return ((self.offset + self.rate * t) if derivative == 0 else
                (self.rate if derivative == 1 else 0.0) + 0.0 * t)


class SpinUpRamp(Value):
    """The first piece of :class:`SpinUp`: ``(W/T) [t^2/2 + (T/2 pi)^2 (cos(2 pi t/T) - 1)]``,
    whose rate rises smoothly from 0 to ``final_rate`` W (rad/s) over ``duration`` T (s)."""

    final_rate: float
    duration: float

    def __post_init__(self):
        object.__setattr__(self, "final_rate", checks.real("final_rate", self.final_rate))
        object.__setattr__(self, "duration", checks.positive("duration", self.duration))

    def expression(self, t, ops, derivative: int = 0):
        """The law's value at time ``t`` (s), or its ``derivative``-th time derivative, built with ``ops``."""
        w, period = self.final_rate / self.duration, self.duration
        k = 2.0 * np.pi / period
        if derivative == 0:
            return w * (0.5 * t * t + (ops.cos(k * t) - 1.0) / (k * k))
        if derivative == 1:
            return w * (t - ops.sin(k * t) / k)
        return w * (1.0 - ops.cos(k * t))


Smooth = Union[Constant, ExponentialRise, Linear, SpinUpRamp]
#: The smooth law types: the pieces a Piecewise may hold.
SMOOTH = (Constant, ExponentialRise, Linear, SpinUpRamp)


class Piecewise(Value):
    """Smooth ``pieces`` switched at increasing ``breakpoints`` (s).

    Piece ``k`` holds on ``(breakpoints[k-1], breakpoints[k]]``: the value at a
    breakpoint belongs to the piece before it, as in eq. 46 (``t <= t_c``).  Each piece is
    one of the smooth laws (:data:`SMOOTH`); a Piecewise or a SpinUp inside a Piecewise is
    refused (write its pieces into the outer one).  At most :data:`~.limits.MAX_BREAKPOINTS`
    breakpoints.
    """

    pieces: tuple
    breakpoints: tuple

    def __post_init__(self):
        for name in ("pieces", "breakpoints"):
            value = getattr(self, name)
            if not isinstance(value, (tuple, list)):
                raise BadInput(f"Piecewise.{name} must be a list, got {checks.shown(value)}")
        if len(self.breakpoints) > MAX_BREAKPOINTS:
            raise BadInput(f"Piecewise.breakpoints: at most {MAX_BREAKPOINTS}, got {len(self.breakpoints)}")
        for k, piece in enumerate(self.pieces):
            if not isinstance(piece, SMOOTH):
                raise BadInput(f"Piecewise.pieces[{k}] must be a smooth law ("
                                 f"{', '.join(t.__name__ for t in SMOOTH)}), got {type(piece).__name__}: a "
                                 f"Piecewise or SpinUp inside a Piecewise is not supported; put its pieces "
                                 f"into the outer one")
        object.__setattr__(self, "pieces", tuple(self.pieces))
        object.__setattr__(self, "breakpoints", tuple(
            checks.positive(f"breakpoints[{i}]", b) for i, b in enumerate(self.breakpoints)))
        if len(self.pieces) != len(self.breakpoints) + 1:
            raise BadInput("Piecewise needs exactly one more piece than breakpoints, "
                             f"got {len(self.pieces)} pieces and {len(self.breakpoints)} breakpoints")
        if any(b1 <= b0 for b0, b1 in zip(self.breakpoints, self.breakpoints[1:])):
            raise BadInput(f"breakpoints must increase strictly, got {self.breakpoints}")


class SpinUp(Value):
    """The spin-up law of Kane, Ryan & Banerjee (1987), an angle (rad):
    ``theta(t) = (W/T) [t^2/2 + (T/2 pi)^2 (cos(2 pi t/T) - 1)]`` for t < T and
    ``W (t - T/2)`` after: the rate rises smoothly from 0 to ``final_rate`` W (rad/s)
    over ``duration`` T (s), its acceleration back to 0 at T.  ``duration`` 0: spinning
    at W from the start, ``theta = W t``.
    """

    final_rate: float
    duration: float

    def __post_init__(self):
        object.__setattr__(self, "final_rate", checks.real("final_rate", self.final_rate))
        object.__setattr__(self, "duration", checks.non_negative("duration", self.duration))

    def as_piecewise(self):
        """The law as smooth pieces: :class:`SpinUpRamp` then :class:`Linear` (or Linear alone)."""
        after = Linear(self.final_rate, -0.5 * self.final_rate * self.duration)
        if self.duration == 0.0:
            return after
        return Piecewise((SpinUpRamp(self.final_rate, self.duration), after), (self.duration,))


Law = Union[Constant, ExponentialRise, Linear, SpinUpRamp, Piecewise, SpinUp]
#: The law types, for type checks.
LAWS = (Constant, ExponentialRise, Linear, SpinUpRamp, Piecewise, SpinUp)


def _pieces(law: Law) -> Smooth | Piecewise:
    """``law`` with any :class:`SpinUp` expanded into its pieces."""
    return law.as_piecewise() if isinstance(law, SpinUp) else law


def breakpoints(law: Law) -> tuple:
    """Times (s) at which ``law`` jumps or changes its formula."""
    law = _pieces(law)
    return law.breakpoints if isinstance(law, Piecewise) else ()


def piece_at(law: Law, t: float) -> Smooth:
    """The smooth piece of ``law`` that holds at time ``t`` (s).

    For a segment ``(t0, t1]`` between breakpoints, call it with any time in
    the open interval, e.g. its midpoint.
    """
    pieces = _pieces(law)
    if not isinstance(pieces, Piecewise):
        return pieces
    index = int(np.searchsorted(np.asarray(pieces.breakpoints), t, side="left"))
    return pieces.pieces[index]


def pieces_on(laws, t0: float, t1: float) -> tuple:
    """The smooth piece of each of ``laws`` on the segment ``(t0, t1)`` (s) between jumps."""
    return tuple(piece_at(law, 0.5 * (t0 + t1)) for law in laws)


def constant_laws(laws) -> tuple:
    """``laws`` if every one is Constant (a static solve needs that), else ValueError."""
    for law in laws:
        if not isinstance(law, Constant):
            raise BadInput(f"loads: a static solve needs Constant laws, got {law!r}")
    return tuple(laws)


def evaluate(law: Law, t, derivative: int = 0):
    """The value of ``law`` (or its ``derivative``-th time derivative) at time(s) ``t`` (s)
    as NumPy, jumps included."""
    t = np.asarray(t, dtype=float)
    pieces = _pieces(law)
    if not isinstance(pieces, Piecewise):
        return np.asarray(pieces.expression(t, np, derivative), dtype=float) * np.ones_like(t)
    index = np.searchsorted(np.asarray(pieces.breakpoints), t, side="left")
    values = [np.asarray(p.expression(t, np, derivative), dtype=float) * np.ones_like(t) for p in pieces.pieces]
    return np.choose(index, values)


def segments(t_start: float, t_end: float, jump_times: Sequence[float]) -> list[tuple[float, float]]:
    """Split ``[t_start, t_end]`` (s) at the jump times inside it."""
    cuts = sorted(t for t in set(jump_times) if t_start < t < t_end)
    edges = [t_start, *cuts, t_end]
    return list(zip(edges[:-1], edges[1:]))
