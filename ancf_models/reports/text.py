"""Phrases that the reports and the example scripts print: observed orders and rates, parting times.

A measured number is printed only where it is a finding: an order or rate below
:data:`~ancf_models.accuracy.metrics.ORDER_FLOOR` (the differences did not shrink as a
convergent sequence's do) and a threshold never crossed are said in words, never
as a negative order, a NaN or ``None``.
"""
from __future__ import annotations

import math

from ..accuracy.metrics import ORDER_FLOOR


def order_text(order, name: str = "p") -> str:
    """An observed order or convergence rate as ``p=1.72``, or ``no order observed`` where there is
    none (NaN, None) or it is below :data:`~ancf_models.accuracy.metrics.ORDER_FLOOR`."""
    if order is None or not math.isfinite(order) or order < ORDER_FLOOR:
        return "no order observed"
    return f"{name}={order:.2f}"


def parting_text(parted: dict, t_end: float, what: str = "of the running peak") -> str:
    """The first times (s) a difference exceeded each threshold, ``parted``: fraction -> time or None
    (never within the run to ``t_end`` s), as ``1 % at t = 1.73 s; 5 % and 20 % not within 0-2 s``."""
    crossed = [f"{100 * f:g} % {what} at t = {t:.3g} s" for f, t in parted.items() if t is not None]
    never = [f"{100 * f:g} %" for f, t in parted.items() if t is None]
    if never:
        crossed.append(f"{' and '.join(never)} {what} not within 0-{t_end:g} s")
    return "; ".join(crossed)


def columns(head, rows, right=()) -> list:
    """``head`` and ``rows`` (lists of cells, as text) as lines of a fixed-width table whose columns
    each fit their widest cell, so that they line up whatever the unit (``rad/s``) or the case's
    name; the columns numbered in ``right`` are aligned right, the others left.  The head is
    followed by a rule; trailing spaces are cut."""
    widths = [max(len(str(cells[i])) for cells in [head, *rows]) for i in range(len(head))]

    def line(cells) -> str:
        return "  ".join(f"{cell:>{w}}" if i in right else f"{cell:<{w}}"
                        for i, (cell, w) in enumerate(zip(map(str, cells), widths))).rstrip()

    top = line(head)
    return [top, "-" * len(top)] + [line(cells) for cells in rows]
