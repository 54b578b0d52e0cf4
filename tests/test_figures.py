"""The figure helpers: log-axis labels that never collide, difference panels in the output's unit that name
a round-off difference instead of drawing it, legends beneath the data, counts on their own ticks."""
import dataclasses

import numpy as np
import pytest

from ancf_models import Pendulum, simulate
from ancf_models.reports import figures
from ancf_models.reports.figures import plt


def _labels(fig, axis):
    """The window extents of the visible, non-empty tick labels (major and minor) of ``axis``."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    ticks = axis.get_major_ticks() + axis.get_minor_ticks()
    low, high = sorted(axis.get_view_interval())
    return [t.label1.get_window_extent(renderer) for t in ticks
            if t.label1.get_visible() and t.label1.get_text() and low <= t.get_loc() <= high]


def _overlapping(boxes) -> bool:
    return any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1:])


@pytest.mark.parametrize("tidy", [False, True], ids=["matplotlib's labels", "tidied"])
def test_log_axis_labels_never_collide(tidy):
    """A decade-wide log x axis in a narrow panel (stress/step.png's): matplotlib's own minor labels run into
    each other; tidied, none does and at least two labels remain on each axis."""
    fig, ax = plt.subplots(figsize=(3.2, 3.0))
    ax.loglog([5e-3, 1e-2, 5e-2], [1.3e-5, 5e-5, 1.1e-4], "o-")
    if tidy:
        figures.tidy_log_axes(ax)
    x, y = _labels(fig, ax.xaxis), _labels(fig, ax.yaxis)
    plt.close(fig)
    assert _overlapping(x) != tidy
    if tidy:
        assert not _overlapping(y) and len(x) >= 2 and len(y) >= 2


def test_counts_get_their_own_ticks():
    fig, ax = plt.subplots()
    ax.loglog([2, 5, 10, 20, 40], [1e-1, 4e-2, 1e-2, 2e-3, 4e-4])
    figures.count_axis(ax, [2, 5, 10, 20, 40])
    fig.canvas.draw()
    labels = [t.get_text() for t in ax.get_xticklabels(minor=False)] + [
        t.get_text() for t in ax.get_xticklabels(minor=True) if t.get_text()]
    plt.close(fig)
    assert labels == ["2", "5", "10", "20", "40"]


@pytest.fixture(scope="module")
def swing():
    return simulate(Pendulum(elements=2), "reference", t_end=0.05)


def test_difference_panel_has_units_and_names_round_off(swing, monkeypatch):
    """A difference of 1e-14 rad is named as round-off, not drawn; one of 1e-6 rad is drawn; the panel's unit
    is the output's."""
    kept = []
    monkeypatch.setattr(figures, "save_figure", lambda fig, path: kept.append(fig))
    nudged = {name: values + np.where(np.arange(len(values)) % 2, 1e-14, -1e-14) for name, values in
              swing.outputs.items()}
    moved = {name: values + 1e-6 for name, values in swing.outputs.items()}
    figures.plot_comparison([swing, dataclasses.replace(swing, engine="twin", outputs=nudged),
                             dataclasses.replace(swing, engine="moved", outputs=moved)], "unused.png",
                            names=["angle"])
    top, bottom = kept[0].axes
    assert bottom.get_ylabel() == "difference from reference (rad)" and top.get_ylabel() == "angle (rad)"
    assert [line.get_label() for line in bottom.lines] == ["moved − reference"]
    assert [t.get_text() for t in bottom.texts] == ["twin − reference: within round-off (max 1.0e-14 rad)"]
    plt.close(kept[0])


def test_legend_goes_beneath_the_panels():
    fig, axes = plt.subplots(1, 2, figsize=(8, 3), layout="constrained")
    for k, ax in enumerate(axes):
        ax.plot([0, 1], [0, 1], label="same")
        ax.plot([0, 1], [1, 0], label=f"panel {k}")
    legend = figures.legend_outside(fig, axes)
    fig.canvas.draw()
    box, panels = legend.get_window_extent(), [ax.get_window_extent() for ax in axes]
    plt.close(fig)
    assert [t.get_text() for t in legend.get_texts()] == ["same", "panel 0", "panel 1"]
    assert all(box.y1 <= panel.y0 for panel in panels)          # wholly below the data
