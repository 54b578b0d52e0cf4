"""The figure helpers: log-axis labels that never collide, difference panels in the output's unit that name
a round-off difference instead of drawing it, legends beneath the data, counts on their own ticks; and every
kind of figure of the package drawn with no text over another or out of the figure (matplotlib's own text
extents, :func:`ancf_models.reports.figures.text_faults`), fonts of 8 pt and more at print width."""
import dataclasses
import json
import pathlib
import tempfile
import types

import numpy as np
import pytest

from ancf_models import Pendulum, simulate
from ancf_models.engines import engine_profile, registered_engines
from ancf_models.problems.cases import CASES as CASE_LIST
from ancf_models.reports import bench as bench_report
from ancf_models.reports import converge as converge_report
from ancf_models.reports import figures, shapes
from ancf_models.reports import stress as stress_report
from ancf_models.reports.figures import plt

CASES = {case.name: case for case in CASE_LIST}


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
    """A difference of 1e-14 rad is named as round-off, not drawn; one of 1e-6 rad is drawn, in µrad (the
    output's unit with the prefix that needs no offset); the outputs are named in words."""
    kept = []
    monkeypatch.setattr(figures, "save_figure", lambda fig, path: kept.append(fig))
    nudged = {name: values + np.where(np.arange(len(values)) % 2, 1e-14, -1e-14) for name, values in
              swing.outputs.items()}
    moved = {name: values + 1e-6 for name, values in swing.outputs.items()}
    figures.plot_comparison([swing, dataclasses.replace(swing, engine="twin", outputs=nudged),
                             dataclasses.replace(swing, engine="moved", outputs=moved)], "unused.png",
                            names=["angle"])
    top, bottom = kept[0].axes
    assert bottom.get_ylabel() == "difference from\nreference (µrad)"
    assert top.get_ylabel() == "angle of the pendulum (mrad)"     # it swings through tens of mrad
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


# ---------------------------------------------------------------- every kind of figure: no text over another
DATA = pathlib.Path(__file__).parent / "data"


@pytest.fixture
def faults(monkeypatch):
    """Every figure the report modules save goes through :func:`figures.text_faults` instead of to a file:
    file name -> its faults."""
    found: dict = {}

    def check(fig, path):
        found[pathlib.Path(path).name] = figures.text_faults(fig)
        plt.close(fig)

    for module in (figures, shapes, bench_report, stress_report, converge_report):
        monkeypatch.setattr(module, "save_figure", check)
    return found


def _twins(result, engines=("exudyn", "ffr"), scale=1e-5):
    """``result`` and copies of it named ``engines``, each output moved by ``scale`` times its peak (a
    wiggle, as an engine's difference is)."""
    wiggle = np.sin(40 * result.times)
    return [result] + [dataclasses.replace(result, engine=engine, outputs={
        name: values + (k + 1) * scale * np.max(np.abs(values)) * wiggle for name, values in result.outputs.items()})
        for k, engine in enumerate(engines)]


@pytest.fixture(scope="module")
def crank():
    return simulate(CASES["slider-crank-eq46"].spec, "reference", t_end=0.1, step=1e-3, all_nodes=True)


def test_time_plots_keep_their_texts_apart(faults, crank, swing):
    """The validation time plots (three outputs, differences of 1e-5 of peak) and ``run --plot``."""
    figures.plot_comparison(_twins(crank), "validation.png", title="slider-crank-eq46")
    figures.plot_comparison(_twins(swing, ("exudyn", "ffr", "ffr linear")), "fig5.png", title="Fig. 5",
                            names=["tip_deflection"])
    figures.plot_outputs(swing, "p.png", title="pendulum (reference)")
    assert faults == {"validation.png": [], "fig5.png": [], "p.png": []}


@pytest.mark.parametrize("name, t_end", [("slider-crank-eq46", 0.1), ("hub-beam", 0.3)] + [   # the rest: full tier
    pytest.param(n, t, marks=pytest.mark.slow)
    for n, t in (("slider-crank-eq45-slider-mass", 0.1), ("pendulum-tip-mass", 0.4), ("spin-up-beam", 2.0))])
def test_pictures_of_the_motion_keep_their_texts_apart(faults, name, t_end):
    """``run --shapes`` and the validation's shapes: every instant's time, the legend and the colour bar."""
    case = CASES[name]
    result = simulate(case.spec, "reference", t_end=t_end, all_nodes=True)
    shapes.draw_shapes(case.spec.mechanism(), result, "s.png", title=name)
    assert faults == {"s.png": []}


def test_the_animation_keeps_its_texts_apart(monkeypatch, crank):
    """``run --animate``: its first frame, beams named, the title a file's name rather than its path."""
    import matplotlib.animation

    seen = []

    class FirstFrame:
        def __init__(self, fig, draw, frames, blit):
            self.fig, self.draw, self.frames = fig, draw, frames

        def save(self, path, writer):
            self.draw(self.frames[0])
            seen.append((self.fig.axes[0].get_title(), figures.text_faults(self.fig)))
            pathlib.Path(path).write_bytes(b"")

    monkeypatch.setattr(shapes, "FuncAnimation", FirstFrame)
    monkeypatch.chdir(pathlib.Path(__file__).parent.parent)
    with tempfile.TemporaryDirectory() as folder:
        shapes.animate(CASES["slider-crank-eq46"].spec.mechanism(), crank, pathlib.Path(folder) / "m.gif",
                       title="examples/slider_crank.toml")
    assert seen == [("slider crank (reference)", [])]


@pytest.mark.slow   # three figures of a saved report; the everyday tier checks validation's, the time plots'
def test_bench_figures_keep_their_texts_apart(faults):
    """``bench``'s work-precision figures and scaling.png, from a quick run's report."""
    report = json.loads((DATA / "bench_quick.json").read_text())
    bench_report.plot_report(report, ".")
    assert faults == {"work_precision_pendulum.png": [], "work_precision_physical_pendulum.png": [],
                      "scaling.png": []}


@pytest.mark.slow   # seven figures of a saved report (the everyday tier: validation's, the time plots', the shapes')
def test_stress_figures_keep_their_texts_apart(faults):
    """``stress``'s figures, from a quick run's report (its series thinned)."""
    report = json.loads((DATA / "stress_quick.json").read_text())
    for name, draw in stress_report.FIGURES.items():
        draw(report, name)
    assert faults == {name: [] for name in stress_report.FIGURES}


def test_the_converge_figure_keeps_its_texts_apart(faults):
    times = np.linspace(0.0, 1.0, 101)

    def limit(engine, values):
        return types.SimpleNamespace(engine=engine, times=times, values=values, bar=1e-6 + 1e-5 * times, peak=1.0)

    report = types.SimpleNamespace(
        limits={output: {"reference": limit("reference", np.sin(times)),
                         "exudyn": limit("exudyn", np.sin(times) + 1e-6 * times)} for output in ("crank_angle", "slider_x")},
        units={"crank_angle": "rad", "slider_x": "m"}, exact=None,
        case=types.SimpleNamespace(name="slider-crank-eq46", static=False))
    converge_report.draw("converge.png", report)
    assert faults == {"converge.png": []}


def test_the_check_finds_what_it_looks_for():
    """Overlapping texts, a text out of the figure, a small font and a figure wider than print."""
    fig, ax = plt.subplots(figsize=(8, 3))
    ax.set_ylabel("a label far taller than its panel " * 3)
    ax.text(0.5, 0.5, "here", transform=ax.transAxes, fontsize=6)
    ax.text(0.5, 0.5, "and here", transform=ax.transAxes)
    found = figures.text_faults(fig)
    plt.close(fig)
    assert any("wide" in f for f in found) and any("leaves the figure" in f for f in found)
    assert "'here' is 6 pt" in found and "'here' overlaps 'and here'" in found


def test_outputs_are_labelled_in_words_with_a_unit_that_needs_no_offset():
    assert figures.output_label("rod_midpoint_deflection", "mm") == "rod mid-point deflection (mm)"
    assert figures.output_words("coupler_midpoint_x") == "coupler mid-point x"
    assert figures.output_words("some_new_output") == "some new output"
    assert figures.display_unit("m", [5e-4, -2e-4]) == (1e3, "mm")
    assert figures.display_unit("rad", [4e-6]) == (1e6, "µrad")
    assert figures.display_unit("m", [0.45]) == (1.0, "m")
    assert figures.display_unit("N/m²", [1e-5]) == (1.0, "N/m²")


def test_every_engine_and_family_is_drawn_apart():
    """Engines in their profiles' line styles, each with a colour and marker of its own; variants and
    families too."""
    engines = list(registered_engines())
    styles = figures.curve_styles(engines + [f"{engines[-1]} linear"])
    assert [styles[e]["ls"] for e in engines] == [engine_profile(e).line_style for e in engines]
    assert len({(s["color"], s["marker"]) for s in styles.values()}) == len(styles)
    assert len({s["color"] for s in styles.values()}) == len(styles)
    families = [(f.name, e) for e in engines for f in engine_profile(e).bench] + [("hand-written baseline", None)]
    drawn = figures.family_styles(families)
    assert len({(s["color"], s["marker"]) for s in drawn.values()}) == len(families)
