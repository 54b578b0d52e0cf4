"""Figures of results (matplotlib, no screen needed), and the style every figure of the package is drawn in.

:func:`plot_outputs` and :func:`plot_comparison` draw time histories.  The style: :data:`STYLE` (fonts of
at least :data:`SMALLEST_FONT` pt on figures at most :data:`WIDTH` in wide, their print size), applied by
:func:`styled`; :func:`curve_styles` and :func:`family_styles` (each engine in its profile's line style, a
colour and a marker of its own; every variant and benchmark family its own too); :func:`output_label`
(each output in words with its unit) and :func:`display_unit` (a unit whose values need no offset text);
:func:`tidy_log_axes`, :func:`count_axis` and :func:`legend_outside` keep log-axis labels apart, put integer
counts (elements, modes) on their own ticks and legends beneath the data instead of over it.
:func:`text_faults` checks a figure: no text over another, none out of the figure, none too small.
"""
from __future__ import annotations

import functools
import math
import pathlib
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import text as mtext  # noqa: E402
from matplotlib import ticker  # noqa: E402

from ..accuracy import metrics
from ..engines import engine_profile, registered_engines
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
        self._labelled: frozenset | None = None

    def set_locs(self, locs=None):
        """Decide once per drawing which minor ticks are labelled (not once per label: the axis's tick
        locations cost a locator call each)."""
        super().set_locs(locs)
        self._labelled = self._labelled_minors()

    def _labelled_minors(self) -> frozenset:
        """The minor tick locations in view that get a label."""
        axis = self.axis
        if not isinstance(axis, matplotlib.axis.Axis):   # formatting outside an axis: every tick
            return frozenset(self.locs)
        low, high = sorted(axis.get_view_interval())
        majors = [v for v in axis.get_majorticklocs() if low <= v <= high]
        minors = [v for v in axis.get_minorticklocs() if low <= v <= high and v > 0]
        if len(majors) >= 2:
            return frozenset()
        some = _SOME_MINORS[isinstance(axis, matplotlib.axis.XAxis)]
        chosen = [v for v in minors if any(math.isclose(_mantissa(v), m, rel_tol=1e-6) for m in some)]
        if len(minors) > _ALL_MINORS and len(majors) + len(chosen) >= 2:
            return frozenset(chosen)
        return frozenset(minors)

    def __call__(self, x, pos=None):
        labelled = self._labelled if self._labelled is not None else self._labelled_minors()
        if x <= 0 or x not in labelled:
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


# ================================================================ the package's figure style
#: The print width of a figure (in): a journal's full page width; every figure of the package is at most
#: this wide, so that its fonts print at their own size.
WIDTH = 7.0
#: The smallest font (pt) of any text of a figure, at print size.
SMALLEST_FONT = 8.0
#: The package's matplotlib settings, applied by :func:`styled`: fonts of 8 pt and more, no offset text
#: (values are shown in a unit that needs none, :func:`display_unit`), legends without frames.
STYLE: dict[str, Any] = {"font.size": 9.0, "axes.titlesize": 9.0, "axes.labelsize": 9.0, "xtick.labelsize": 8.0,
         "ytick.labelsize": 8.0, "legend.fontsize": 8.0, "legend.title_fontsize": 8.0, "figure.titlesize": 10.0,
         "lines.linewidth": 1.3, "lines.markersize": 4.5, "axes.formatter.useoffset": False,
         "axes.formatter.limits": (-4, 5), "legend.frameon": False, "grid.alpha": 0.3, "axes.axisbelow": True}
#: Colours that tell curves apart, also in grey and to the colour-blind (Okabe & Ito), in order: each
#: registered engine takes the one of its place among them (:func:`curve_styles`), then variants, families.
PALETTE = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#8C510A", "#882255",
           "#999933")
#: Markers, in the same order; their number is prime to the palette's, so that colour and marker together
#: tell up to 110 families apart (the first ten by colour alone).
MARKERS = ("o", "s", "^", "D", "v", "P", "X", "<", ">", "h", "*")
#: Colours of instants in time (the pictures of the motion, :mod:`.shapes`): in order of hue, neighbours
#: of different lightness (Tol's "muted" scheme, then black and grey).
TIME_COLOURS = ("#332288", "#88CCEE", "#44AA99", "#117733", "#999933", "#DDCC77", "#CC6677", "#882255",
                "#AA4499", "#000000", "#777777")
#: Each output of the package's cases (and the shipped model files) in words, for axis labels
#: (:func:`output_label`); any other output is named by its name with spaces for underscores.
OUTPUT_WORDS = {
    "angle": "angle of the pendulum", "tip_deflection": "tip deflection",
    "tip_axial_displacement": "tip axial displacement", "tip_x_displacement": "tip displacement in x",
    "tip_y_displacement": "tip displacement in y", "crank_angle": "crank angle", "crank_rate": "crank angular velocity",
    "slider_x": "slider position x", "rod_midpoint_deflection": "rod mid-point deflection", "hub_angle": "hub angle",
    "hub_rate": "hub angular velocity", "rocker_angle": "rocker angle", "coupler_midpoint_x": "coupler mid-point x",
    "coupler_midpoint_y": "coupler mid-point y", "coupler_deflection": "coupler mid-point deflection",
}
#: Units :func:`display_unit` may show with a prefix, and the prefixes (with their factors).
_PREFIXED = ("m", "rad", "rad/s", "N", "J")
_PREFIXES = ((1e3, "m"), (1e6, "µ"), (1e9, "n"))


def styled(draw):
    """Decorate a function drawing a figure so that it draws in the package's :data:`STYLE`."""
    @functools.wraps(draw)
    def in_style(*args, **kwargs):
        with plt.rc_context(STYLE):
            return draw(*args, **kwargs)
    return in_style


def output_words(name: str) -> str:
    """Output ``name`` in words (:data:`OUTPUT_WORDS`)."""
    return OUTPUT_WORDS.get(name, name.replace("_", " "))


def display_unit(unit: str, values) -> tuple:
    """``(factor, unit)`` to show ``values`` (in ``unit``) in: the unit with the SI prefix that puts their
    largest magnitude at 0.1 or more (``m`` -> ``mm``, ``µm``; ``rad`` -> ``mrad``), the unit itself for
    values of 0.1 or more and for other units."""
    largest = float(np.nanmax(np.abs(values))) if np.size(values) else 0.0
    if unit not in _PREFIXED or not math.isfinite(largest) or largest == 0.0 or largest >= 0.1:
        return 1.0, unit
    for factor, prefix in _PREFIXES:
        if largest * factor >= 0.1:
            return factor, prefix + unit
    return _PREFIXES[-1][0], _PREFIXES[-1][1] + unit


def output_label(name: str, unit: str) -> str:
    """An axis label of output ``name`` in ``unit``: its words and the unit, ``rod mid-point deflection (mm)``."""
    return f"{output_words(name)} ({unit})" if unit else output_words(name)


def engine_of(label: str):
    """The registered engine a curve ``label`` names (``exudyn``; ``ffr linear``, ``ffr, h = 0.001 s``: ``ffr``),
    or None."""
    return next((e for e in registered_engines() if label == e or label.startswith((e + " ", e + ","))), None)


def curve_styles(labels) -> dict:
    """Label -> matplotlib keywords (``color``, ``ls``, ``marker``) of each of the curves ``labels``: an
    engine's curve in its profile's line style and the colour and marker of its place among the registered
    engines; another (a variant, ``ffr linear``: its engine's line style) in the next free colour and marker."""
    engines = list(registered_engines())
    styles, extra = {}, len(engines)
    for label in dict.fromkeys(labels):
        engine = engine_of(label)
        if label in engines:
            k = engines.index(label)
        else:
            k, extra = extra, extra + 1
        style = engine_profile(engine).line_style if engine else STYLES[k % len(STYLES)]
        styles[label] = {"color": PALETTE[k % len(PALETTE)], "ls": style, "marker": MARKERS[k % len(MARKERS)]}
    return styles


def family_styles(families, other: str = ":") -> dict:
    """``(family, engine)`` pairs -> per family the keywords of :func:`curve_styles` (``engine`` None: ``other``):
    every family its own colour and marker, in its engine's line style."""
    return {family: {"color": PALETTE[k % len(PALETTE)], "marker": MARKERS[k % len(MARKERS)],
                     "ls": engine_profile(engine).line_style if engine else other}
            for k, (family, engine) in enumerate(dict.fromkeys(families))}


def marked(style: dict, samples: int, k: int = 0, of: int = 1, marks: int = 9) -> dict:
    """``style`` (:func:`curve_styles`) with about ``marks`` markers on a curve of ``samples`` samples, the
    ``k``-th of ``of`` curves' markers offset from the others' so that coinciding curves show each one's."""
    spacing = max(1, samples // marks)
    return {**style, "markevery": (min(samples - 1, (k * spacing) // max(1, of) + spacing // (2 * max(1, of))),
                                   spacing), "ms": 4.5}


def legend_outside(fig, axes, title: str | None = None, handles=None, **kwargs):
    """One legend for the distinct labelled lines of ``axes`` (or the artists ``handles``), beneath the panels
    of ``fig`` (which must use the constrained layout), in as many columns as the figure's width holds;
    returns it, or None if nothing is labelled."""
    found: dict = {}
    for handle in handles or ():
        found.setdefault(handle.get_label(), handle)
    for ax in np.ravel(axes) if handles is None else ():
        for handle, label in zip(*ax.get_legend_handles_labels()):
            found.setdefault(label, handle)
    if not found:
        return None
    size = plt.rcParams["legend.fontsize"]
    size = size if isinstance(size, (int, float)) else SMALLEST_FONT
    column = 0.7 + 0.0068 * size * max(len(label) for label in found)   # inches
    columns = max(1, min(len(found), int(fig.get_figwidth() / column)))
    return fig.legend(list(found.values()), list(found), loc="outside lower center", title=title, ncols=columns,
                      **kwargs)


def caption(results) -> str:
    """What a time plot of ``results`` shows: step, span and engines (``h = 0.00025 s, 0-2 s; engines: ...``)."""
    first = results[0]
    steps = {r.step for r in results}
    step = (f"h = {first.step:g} s" if first.step else "adaptive steps") if len(steps) == 1 else \
        "h = " + ", ".join(f"{r.step:g}" if r.step else "adaptive" for r in results) + " s"
    span = f"{first.times[0]:g}–{first.times[-1]:g} s" if first.step else f"{first.time_label} " \
        f"{first.times[0]:g}–{first.times[-1]:g}"
    return f"{step}, {span}; engines: " + ", ".join(r.engine for r in results)


def title_of(title: str) -> str:
    """A figure title from a model as given: a model file's path (``examples/four_bar.toml``) by its name."""
    return pathlib.PurePath(title).stem.replace("_", " ") if title.endswith(".toml") else title


@styled
def plot_outputs(results, path, title: str = "") -> None:
    """Draw every output of ``results`` (a Result or a list of them, one line
    each, labelled by engine) against time, one panel per output, to ``path``; a legend (beneath) only
    for several results, the title saying the step, span and engines (:func:`caption`)."""
    results = results if isinstance(results, (list, tuple)) else [results]
    names = list(results[0].outputs)
    fig, axes = plt.subplots(len(names), 1, figsize=(WIDTH, 1.0 + 1.9 * len(names)), sharex=True, squeeze=False,
                             layout="constrained")
    styles = curve_styles([r.engine for r in results])
    for ax, name in zip(axes[:, 0], names):
        factor, unit = display_unit(results[0].units[name], results[0][name])
        for k, r in enumerate(results):
            ax.plot(r.times, factor * r.outputs[name], label=r.engine,
                    **(marked(styles[r.engine], len(r.times), k, len(results)) if len(results) > 1 else
                       {"color": styles[r.engine]["color"], "ls": styles[r.engine]["ls"]}))
        ax.set_ylabel(output_label(name, unit))
        ax.grid(True)
    if len(results) > 1:
        legend_outside(fig, axes)
    axes[-1, 0].set_xlabel(f"{results[0].time_label} (s)" if results[0].step else results[0].time_label)
    fig.suptitle(f"{title_of(title)}\n{caption(results)}" if title else caption(results))
    save_figure(fig, path)


def _difference_panel(ax, results, name: str, styles: dict) -> None:
    """Each result's difference from the first (the reference) in output ``name`` on ``ax``, in a unit
    that shows it without an offset (:func:`display_unit`); a difference within :data:`ROUND_OFF` of the
    reference's peak is named in the panel instead of drawn."""
    reference = results[0]
    unit = reference.units[name]
    peak = metrics.peak(reference[name])
    differences = [r[name] - reference[name] for r in results[1:]]
    factor, shown = display_unit(unit, np.concatenate([np.ravel(d) for d in differences]) if differences else [])
    small = []
    for k, (r, difference) in enumerate(zip(results[1:], differences), start=1):
        largest = float(np.max(np.abs(difference)))
        if largest <= ROUND_OFF * peak:
            small.append(f"{r.engine} − {reference.engine}: within round-off (max {largest:.1e} {unit})")
            continue
        ax.plot(r.times, factor * difference, lw=0.9, label=f"{r.engine} − {reference.engine}",
                **marked(styles[r.engine], len(r.times), k, len(results)))
    if small:
        ax.text(0.02, 0.95, "\n".join(small), transform=ax.transAxes, va="top", fontsize=SMALLEST_FONT)
    ax.set_ylabel(f"difference from\n{reference.engine} ({shown})")
    if not ax.lines:
        ax.set_yticks([])   # nothing drawn: no scale to read


@styled
def plot_comparison(results, path, title: str = "", names=None) -> None:
    """Outputs ``names`` (default: all) of ``results`` (Results on the same sample times,
    the first the reference) on the same axes, one line per engine (each in its style, :func:`curve_styles`,
    markers apart), and beneath, each other result's difference from the first (a difference at round-off,
    :data:`ROUND_OFF`, is named instead of drawn); one output beside the other for two, one beneath the other
    for more; the title says the step, span and engines (:func:`caption`), the legend is beneath; to ``path``."""
    reference = results[0]
    names = list(reference.outputs) if names is None else list(names)
    columns = 2 if len(names) == 2 else 1
    rows = -(-len(names) // columns)
    fig, axes = plt.subplots(2 * rows, columns, figsize=(WIDTH, 1.2 + 3.1 * rows), sharex=True, squeeze=False,
                             gridspec_kw={"height_ratios": [3, 2] * rows}, layout="constrained")
    styles = curve_styles([r.engine for r in results])
    for n, name in enumerate(names):
        top, bottom = axes[2 * (n // columns), n % columns], axes[2 * (n // columns) + 1, n % columns]
        factor, unit = display_unit(reference.units[name], reference[name])
        for k, r in enumerate(results):
            top.plot(r.times, factor * r[name], label=r.engine, lw=2.4 if k == 0 else 1.1, zorder=3 - 0.1 * k,
                     **marked(styles[r.engine], len(r.times), k, len(results)))
        top.set_ylabel(output_label(name, unit))
        _difference_panel(bottom, results, name, styles)
        for ax in (top, bottom):
            ax.grid(True)
    for ax in axes[-1]:
        ax.set_xlabel(f"{reference.time_label} (s)" if reference.step else reference.time_label)
    legend_outside(fig, axes[0])
    fig.suptitle(f"{title_of(title)}\n{caption(results)}" if title else caption(results))
    save_figure(fig, path)


# ================================================================ the check of every figure's texts
def drawn_texts(fig) -> list:
    """Every visible, non-empty text of ``fig`` as drawn (tick labels of the ticks in view, axis labels,
    offset texts, titles, legend texts, annotations), after drawing it: ``(text, extent)`` pairs, each
    extent matplotlib's own (:meth:`~matplotlib.text.Text.get_window_extent`, display pixels; an
    annotation's without its arrow)."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    ticks: set = set()
    texts: list = []
    for ax in fig.axes:
        for axis in ax._axis_map.values():
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                ticks.update((id(tick.label1), id(tick.label2)))
            for tick in axis._update_ticks():   # the ticks in view: those drawn
                texts += [t for t in (tick.label1, tick.label2) if t.get_visible()]
    texts += [t for t in fig.findobj(mtext.Text) if id(t) not in ticks and _shown(t)]
    return [(t, text_extent(t, renderer)) for t in dict.fromkeys(texts) if t.get_text().strip()]


def text_extent(text, renderer):
    """The window extent (display pixels) of ``text``'s own letters: an annotation's without its arrow."""
    if isinstance(text, mtext.Annotation):
        text.update_positions(renderer)
    return mtext.Text.get_window_extent(text, renderer)


def _shown(text) -> bool:
    """Whether ``text``, its axes and any legend holding it are visible."""
    if not text.get_visible() or (text.axes is not None and not text.axes.get_visible()):
        return False
    legends = list(text.figure.legends) + [ax.get_legend() for ax in text.figure.axes if ax.get_legend()]
    return all(lg.get_visible() for lg in legends if text in lg.get_texts() + [lg.get_title()])


def text_faults(fig, tolerance: float = 1.0) -> list:
    """What is wrong with the texts of ``fig`` (:func:`drawn_texts`): each text that leaves the figure,
    each pair of texts that overlap (by more than ``tolerance`` pixels), each font below
    :data:`SMALLEST_FONT` and a figure wider than :data:`WIDTH`; empty when nothing is."""
    faults = []
    if fig.get_figwidth() > WIDTH + 0.01:
        faults.append(f"the figure is {fig.get_figwidth():.2f} in wide, over {WIDTH:g} in")
    drawn = drawn_texts(fig)
    inside = fig.bbox.padded(tolerance)
    for text, box in drawn:
        if not (inside.x0 <= box.x0 and box.x1 <= inside.x1 and inside.y0 <= box.y0 and box.y1 <= inside.y1):
            faults.append(f"{text.get_text()!r} leaves the figure")
        if text.get_fontsize() < SMALLEST_FONT - 1e-9:
            faults.append(f"{text.get_text()!r} is {text.get_fontsize():g} pt")
    for i, (a, box_a) in enumerate(drawn):
        for b, box_b in drawn[i + 1:]:
            if box_a.padded(-tolerance / 2).overlaps(box_b.padded(-tolerance / 2)):
                faults.append(f"{a.get_text()!r} overlaps {b.get_text()!r}")
    return faults
