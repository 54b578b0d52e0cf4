"""Figures of results (matplotlib, no screen needed), and the helpers every figure of the package uses.

:func:`plot_outputs` and :func:`plot_comparison` draw time histories; :func:`tidy_log_axes`,
:func:`count_axis` and :func:`legend_outside` keep log-axis labels apart, put integer
counts (elements, modes) on their own ticks and legends beneath the data instead of over it.
"""
from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import ticker  # noqa: E402

from ..accuracy import metrics
from ..runtime.atomic import save_figure

#: A difference at most this fraction of the reference's peak magnitude is round-off: the
#: difference panel says so instead of drawing it (drawn, it is a barcode of the last digits).
ROUND_OFF = 1e-10
#: Line styles of the curves of a comparison, in order (the reference first).
STYLES = ("-", "--", ":", "-.")


class _SparseMinorLabels(ticker.LogFormatterSciNotation):
    """Minor-tick labels of a log axis only where they cannot collide: none when the axis shows two
    major ticks or more; else every one where at most :data:`_ALL_MINORS` minor ticks show; else only
    those at the :data:`_SOME_MINORS` multiples of a power of ten (at 2 and 5 on an x axis, whose labels
    stand side by side; at 2, 3 and 5 on a y axis), unless that leaves fewer than two labels in view
    (an axis narrower than those multiples: then every one)."""

    def __init__(self):
        super().__init__(labelOnlyBase=False, minor_thresholds=(math.inf, math.inf))

    def __call__(self, x, pos=None):
        low, high = sorted(self.axis.get_view_interval())
        majors = [v for v in self.axis.get_majorticklocs() if low <= v <= high]
        minors = [v for v in self.axis.get_minorticklocs() if low <= v <= high]
        if x <= 0 or len(majors) >= 2:
            return ""
        some = _SOME_MINORS[isinstance(self.axis, matplotlib.axis.XAxis)]
        chosen = [v for v in minors if any(math.isclose(_mantissa(v), m, rel_tol=1e-6) for m in some)]
        if len(minors) > _ALL_MINORS and len(majors) + len(chosen) >= 2 and x not in chosen:
            return ""
        return super().__call__(x, pos)


#: At most this many minor ticks in view are all labelled.
_ALL_MINORS = 3
#: Else the multiples labelled: on a y axis (False), on an x axis (True).
_SOME_MINORS = {False: (2.0, 3.0, 5.0), True: (2.0, 5.0)}


def _mantissa(x: float) -> float:
    """``x`` over the power of ten below it (1 <= mantissa < 10)."""
    return x / 10.0 ** math.floor(math.log10(x) + 1e-9)


def tidy_log_axes(ax) -> None:
    """Label the minor ticks of ``ax``'s log axes sparsely (:class:`_SparseMinorLabels`), so that labels
    such as 3×10⁻² and 4×10⁻² never run into each other."""
    for axis, scale in ((ax.xaxis, ax.get_xscale()), (ax.yaxis, ax.get_yscale())):
        if scale == "log":
            axis.set_minor_formatter(_SparseMinorLabels())


def count_axis(ax, counts, axis: str = "x") -> None:
    """Put ticks labelled as plain integers at ``counts`` (e.g. element or mode counts) on ``ax``'s
    ``axis``, and no other labels there."""
    target = ax.xaxis if axis == "x" else ax.yaxis
    values = sorted({int(c) for c in counts})
    target.set_major_locator(ticker.FixedLocator(values))
    target.set_major_formatter(ticker.FixedFormatter([str(v) for v in values]))
    target.set_minor_locator(ticker.NullLocator())


def legend_outside(fig, axes, title: str | None = None, **kwargs):
    """One legend for the distinct labelled lines of ``axes``, beneath the panels of ``fig`` (which must
    use the constrained layout), in as many columns as the figure's width holds; returns it, or None if
    nothing is labelled."""
    handles: dict = {}
    for ax in np.ravel(axes):
        for handle, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, handle)
    if not handles:
        return None
    column = 0.6 + 0.062 * max(len(label) for label in handles)   # inches, at font size 7
    columns = max(1, min(len(handles), int(fig.get_figwidth() / column)))
    return fig.legend(list(handles.values()), list(handles), loc="outside lower center", fontsize=7,
                      title=title, title_fontsize=7, ncols=columns, frameon=False, **kwargs)


def plot_outputs(results, path, title: str = "") -> None:
    """Draw every output of ``results`` (a Result or a list of them, one line
    each, labelled by engine) against time, one panel per output, to ``path``."""
    results = results if isinstance(results, (list, tuple)) else [results]
    names = list(results[0].outputs)
    fig, axes = plt.subplots(len(names), 1, figsize=(7, 2.4 * len(names)), sharex=True, squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        for r in results:
            ax.plot(r.times, r.outputs[name], label=r.engine)
        ax.set_ylabel(f"{name} ({results[0].units[name]})")
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend()
    axes[-1, 0].set_xlabel(f"{results[0].time_label} (s)" if results[0].step else results[0].time_label)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, path)


def _difference_panel(ax, results, name: str, unit: str) -> None:
    """Each result's difference from the first (the reference) in output ``name`` on ``ax``; a difference
    within :data:`ROUND_OFF` of the reference's peak is named in the panel instead of drawn."""
    reference = results[0]
    peak = metrics.peak(reference[name])
    small = []
    for k, r in enumerate(results[1:], start=1):
        difference = r[name] - reference[name]
        label = f"{r.engine} − {reference.engine}"
        largest = float(np.max(np.abs(difference)))
        if largest <= ROUND_OFF * peak:
            small.append(f"{label}: within round-off (max {largest:.1e} {unit})")
            continue
        ax.plot(r.times, difference, STYLES[k % len(STYLES)], color=f"C{k % 10}", lw=0.8, label=label)
    if small:
        ax.text(0.02, 0.95, "\n".join(small), transform=ax.transAxes, fontsize=7, va="top")
    ax.set_ylabel(f"difference from {reference.engine} ({unit})")
    if ax.lines:
        ax.legend(fontsize=7)
    else:
        ax.set_yticks([])   # nothing drawn: no scale to read


def plot_comparison(results, path, title: str = "", names=None) -> None:
    """Outputs ``names`` (default: all) of ``results`` (Results on the same sample times,
    the first the reference) on the same axes, one line per engine, and beneath, each
    other result's difference from the first, in the output's unit (a difference at round-off,
    :data:`ROUND_OFF`, is named instead of drawn); one column per output, to ``path``."""
    reference = results[0]
    names = list(reference.outputs) if names is None else list(names)
    fig, axes = plt.subplots(2, len(names), figsize=(4.6 * len(names) + 1.0, 5.2), sharex=True, squeeze=False,
                             gridspec_kw={"height_ratios": [2, 1]})
    for col, name in enumerate(names):
        top, bottom = axes[0, col], axes[1, col]
        unit = reference.units[name]
        for k, r in enumerate(results):
            top.plot(r.times, r[name], STYLES[k % len(STYLES)], color=f"C{k % 10}", label=r.engine)
        top.set_ylabel(f"{name} ({unit})")
        top.legend(fontsize=7)
        _difference_panel(bottom, results, name, unit)
        bottom.set_xlabel("time (s)")
        for ax in (top, bottom):
            ax.grid(True, alpha=0.3)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, path)
