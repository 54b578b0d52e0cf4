"""Richardson extrapolation of time histories, in the step and in the mesh, with error bars.

A ladder is a list of histories of one output on one sample grid, from the
coarsest setting to the finest, each refined by ``ratio`` (the step halved, or
the elements doubled).  With ``u_k`` the history of level k and
``d_k = max |u_k+1 - u_k|`` over time, the observed order of a ladder of three
or more levels is ``p = log_ratio(d_k-1 / d_k)`` of its last two differences.
The finest history is corrected by Richardson's ``(u_fine - u_next) / (ratio^p
- 1)`` and its error bar is, per sample, a safety factor times the envelope
(moving maximum over :func:`window` samples) of that correction: Roache's grid
convergence index.  The ladder is in its asymptotic range when its last two
observed orders agree within :data:`ORDER_SPREAD`; the order used is then the
last one, else the smallest one observed, kept within ``[MIN_ORDER, formal
order]`` so that a ladder that converges faster than its method promises (a
lucky cancellation) is not trusted for it and one that converges slower gets
a wider bar; the safety factor is :data:`SAFETY_ASYMPTOTIC` in the asymptotic
range and :data:`SAFETY` otherwise.
"""
from __future__ import annotations

import math

import numpy as np

from ...accuracy import metrics
from ...errors import BadInput
from ...model.values import Value

#: Safety factor of the error bar where the ladder's observed orders agree (Roache's 1.25).
SAFETY_ASYMPTOTIC = 1.25
#: Safety factor where they do not, or only one order is observed (Roache's 3 for two grids).
SAFETY = 3.0
#: Two observed orders agree (the ladder is asymptotic) when they differ by at most this.
ORDER_SPREAD = 0.25
#: The smallest order an error bar is computed with (a slower ladder gets this one's bar).
MIN_ORDER = 0.5


class Direction(Value):
    """What one ladder observed of one output.

    kind: ``"step"`` or ``"mesh"``; ratio: the refinement between levels;
    differences: ``max |u_k+1 - u_k|`` per pair of levels, coarse to fine
    (output units); orders: the observed orders of successive pairs;
    order: the order used (observed, kept within [MIN_ORDER, formal]);
    asymptotic: whether the last two observed orders agree within ORDER_SPREAD;
    safety: the safety factor of the bar.
    """

    kind: str
    ratio: float
    differences: tuple
    orders: tuple
    order: float
    asymptotic: bool
    safety: float


def moving_max(values, half_width: int) -> np.ndarray:
    """The largest of ``values`` within ``half_width`` samples of each sample."""
    values = np.asarray(values, dtype=float)
    if half_width <= 0 or len(values) < 2:
        return values.copy()
    padded = np.pad(values, half_width, mode="edge")
    windows = np.lib.stride_tricks.sliding_window_view(padded, 2 * half_width + 1)
    return windows.max(axis=1)


def window(times, values, fraction: float = 0.05) -> int:
    """Half-width (samples) of the envelope of an error history: half the period of the
    dominant oscillation of ``values`` (an error that is a phase shift passes through zero
    twice a period), at least one sample and at most ``fraction`` of the run."""
    times = np.asarray(times, dtype=float)
    n = len(times)
    if n < 8 or not np.any(np.asarray(values) != np.mean(values)):
        return 1
    dt = (times[-1] - times[0]) / (n - 1)
    omega = metrics.dominant_frequency(times, values)
    half_period = math.pi / omega / dt if omega > 0 else n
    return int(max(1, min(round(half_period), round(fraction * n))))


def observed_orders(differences, ratio: float) -> tuple:
    """Observed orders ``log_ratio(d_k / d_k+1)`` of successive differences (nan where a
    difference is zero)."""
    out = []
    for a, b in zip(differences, differences[1:]):
        out.append(math.log(a / b) / math.log(ratio) if a > 0 and b > 0 else float("nan"))
    return tuple(out)


def extrapolate(levels, ratio: float, formal_order: float, half_width: int, kind: str, assumed_order=None):
    """Richardson extrapolation of a ladder ``levels`` (histories, coarse to fine).

    Returns ``(correction, bar, direction)``: the per-sample correction to add to the
    finest history, its error bar per sample (>= 0, output units) and the
    :class:`Direction` of ``kind`` (``"step"`` or ``"mesh"``).  With two levels the order
    cannot be observed: ``assumed_order`` (default the formal order) is used with :data:`SAFETY`.
    """
    levels = [np.asarray(u, dtype=float) for u in levels]
    if len(levels) < 2:
        raise BadInput(f"a ladder needs at least 2 levels, got {len(levels)}")
    differences = tuple(float(np.abs(b - a).max()) for a, b in zip(levels, levels[1:]))
    orders = observed_orders(differences, ratio)
    finite = [p for p in orders if math.isfinite(p)]
    asymptotic = len(finite) >= 2 and abs(finite[-1] - finite[-2]) <= ORDER_SPREAD
    if finite:   # outside the asymptotic range, the slowest convergence seen is the one to trust
        order = min(max(finite[-1] if asymptotic else min(finite), MIN_ORDER), formal_order)
    else:
        order = formal_order if assumed_order is None else assumed_order
    safety = SAFETY_ASYMPTOTIC if asymptotic else SAFETY
    step = levels[-1] - levels[-2]
    correction = step / (ratio ** order - 1.0)
    bar = safety * moving_max(np.abs(correction), half_width)
    return correction, bar, Direction(kind=kind, ratio=ratio, differences=differences, orders=orders,
                                      order=order, asymptotic=asymptotic, safety=safety)


def tolerance_bar(levels, half_width: int):
    """The error bar of a time ladder in the relative tolerance of an error-controlled integrator
    (``levels``: histories, each at a tenth of the last's tolerance, coarse to fine).

    Returns ``(bar, direction)``: no extrapolation (an adaptive integrator's error is not a power
    of its tolerance); the finest history's bar per sample is the envelope of its difference to the
    next-coarser one, which is that run's error to within the finest's own: with errors in
    proportion to the tolerances, nine times the finest's (observed "orders" are decades of error
    per decade of tolerance, 1 in proportion).  The :class:`Direction`'s kind is ``"tolerance"``,
    ratio 10, order the last observed one (1, in proportion, where none is), safety 1."""
    levels = [np.asarray(u, dtype=float) for u in levels]
    if len(levels) < 2:
        raise BadInput(f"a ladder needs at least 2 levels, got {len(levels)}")
    differences = tuple(float(np.abs(b - a).max()) for a, b in zip(levels, levels[1:]))
    orders = observed_orders(differences, 10.0)
    bar = moving_max(np.abs(levels[-1] - levels[-2]), half_width)
    asymptotic = len(orders) >= 2 and all(math.isfinite(p) for p in orders[-2:]) and \
        abs(orders[-1] - orders[-2]) <= ORDER_SPREAD
    return bar, Direction(kind="tolerance", ratio=10.0, differences=differences, orders=orders,
                          order=orders[-1] if orders and math.isfinite(orders[-1]) else 1.0, asymptotic=asymptotic,
                          safety=1.0)

