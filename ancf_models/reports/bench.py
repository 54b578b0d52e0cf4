"""The work-precision benchmark's report (:mod:`ancf_models.studies.bench`):
``bench.json``, the CSV tables, the figures and the text summary."""
from __future__ import annotations

import csv
import json
import os
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.lines import Line2D

from ..accuracy.metrics import ORDER_FLOOR
from ..accuracy.table import TABLE_COLUMNS, table_row
from ..engines import engine_profile, registered_engines
from ..errors import BadInput
from ..problems.cases import BENCHMARK_NAMES
from ..result import percent
from ..runtime.atomic import save_figure, write_csv, write_json, write_npz
from ..settings import DEFAULT_STEP
from ..studies.bench.analyse import QUICK_VERDICT, exponent_text, scaling_text
from ..studies.bench.physical import EVERY_ENGINE, EVERY_OUTPUT, THRESHOLDS
from .figures import (
    WIDTH,
    count_axis,
    curve_styles,
    family_styles,
    legend_outside,
    output_words,
    plt,
    styled,
    tidy_log_axes,
)
from .text import order_text

#: The columns of ``scaling.csv``.
SCALING_COLUMNS = ("engine", "elements", "t_end", "status", "solve_time", "time_per_simulated_second",
                   "steps", "newton_iterations")
#: The file beside ``bench.json`` that holds the runs' time histories (:func:`write_report`, :func:`read_report`).
HISTORIES = "histories.npz"
#: Line style of the hand-written baseline in the work-precision figure (each engine's: its profile's).
BASELINE_STYLE = ":"

def _cells(run: dict) -> list:
    """The cells of a report's run in the table's columns."""
    row = table_row(run)
    return [row[c] for c in TABLE_COLUMNS]


def write_runs_csv(path, rows) -> None:
    """The runs (rows of a report's ``runs`` or ``baseline``) as CSV in the shipped table's format
    (:data:`ancf_models.accuracy.table.TABLE_COLUMNS`: times in s, errors and peaks in output units)."""
    write_csv(path, TABLE_COLUMNS, [_cells(r) for r in rows], name="--out")


def update_table(path, rows, engines, benchmarks=BENCHMARK_NAMES) -> None:
    """Put the runs ``rows`` of ``engines`` on ``benchmarks`` into the table at ``path`` (the
    shipped table's format): the rows of those engines on those benchmarks are replaced, those of
    any other engine or benchmark kept, so that each (benchmark, engine)'s rows come from one run.
    Rows are ordered by benchmark, then engine.

    Raises ValueError if rows of other engines would have to be kept from a table whose
    columns are not :data:`~ancf_models.accuracy.table.TABLE_COLUMNS`.
    """
    kept = []
    if os.path.isfile(path):
        with open(path, newline="") as fh:
            reader = csv.DictReader(fh)
            others = [r for r in reader if r["engine"] not in engines or r["benchmark"] not in benchmarks]
        if others and tuple(reader.fieldnames or ()) != tuple(TABLE_COLUMNS):
            raise BadInput(f"{os.fspath(path)}: its columns are not today's; measure every engine to rewrite "
                             f"it (bench --write-table without --engine)")
        kept = [[r[c] for c in TABLE_COLUMNS] for r in others]
    order = {name: i for i, name in enumerate((*BENCHMARK_NAMES, *registered_engines()))}
    cells = sorted([_cells(r) for r in rows if r["engine"] in engines and r["benchmark"] in benchmarks] + kept,
                   key=lambda row: (order.get(row[0], len(order)), order.get(row[1], len(order))))
    write_csv(path, TABLE_COLUMNS, cells, name="--write-table")


def _write_histories(path, histories: dict) -> None:
    """The runs' time histories (case -> run label -> ``time`` and each output) as NPZ: arrays ``h0``,
    ``h1``, ... and ``index``, the JSON list of their ``[case, label, name]``."""
    keys = [(case, label, name) for case, runs in histories.items() for label, h in runs.items() for name in h]
    arrays = {f"h{i}": np.asarray(histories[c][label][name]) for i, (c, label, name) in enumerate(keys)}
    write_npz(path, {**arrays, "index": np.array(json.dumps(keys))}, name="--out")


def read_report(path) -> dict:
    """A ``bench.json`` written by :func:`write_report`, with the runs' ``histories`` when the file
    :data:`HISTORIES` is beside it (so that :func:`ancf_models.studies.bench.reanalyse` compares them
    with the converged solutions shipped now); ValueError if it is missing."""
    if not os.path.isfile(path):
        raise BadInput(f"--from: no file {os.fspath(path)!r}")
    report = json.loads(Path(path).read_text())
    saved = Path(path).with_name(HISTORIES)
    if saved.is_file():
        with np.load(saved) as data:
            histories: dict = {}
            for i, (case, label, name) in enumerate(json.loads(str(data["index"]))):
                histories.setdefault(case, {}).setdefault(label, {})[name] = data[f"h{i}"]
        report["histories"] = histories
    return report


def write_report(report: dict, out_dir) -> list:
    """Write ``bench.json`` (the whole report but the runs' time histories), :data:`HISTORIES` (those),
    ``work_precision.csv``, ``baseline.csv``, ``scaling.csv`` and the figures (:func:`plot_report`) to
    ``out_dir`` (made if missing); returns the paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [out_dir / "bench.json", out_dir / "work_precision.csv", out_dir / "baseline.csv",
             out_dir / "scaling.csv"]
    write_json(paths[0], {k: v for k, v in report.items() if k != "histories"}, allow_nan=True, name="--out")
    if report.get("histories"):
        _write_histories(out_dir / HISTORIES, report["histories"])
        paths.append(out_dir / HISTORIES)
    write_runs_csv(paths[1], report["runs"])
    write_runs_csv(paths[2], report["baseline"])
    write_csv(paths[3], SCALING_COLUMNS, [[r[c] for c in SCALING_COLUMNS] for r in report["scaling"]],
              name="--out")
    paths += plot_report(report, out_dir)
    return [str(p) for p in paths]


def _panels(plt, count: int, entries: int, height: float = 2.9):
    """A figure of ``count`` panels (two side by side, as many rows as needed) at the package's width, with
    room beneath for a legend of ``entries`` entries in two columns, constrained layout; returns
    ``(figure, the used axes)``, the spare one removed."""
    columns = min(2, count)
    rows = -(-count // columns)
    fig, axes = plt.subplots(rows, columns, figsize=(WIDTH, 0.8 + height * rows + 0.17 * -(-entries // 2)),
                             squeeze=False, layout="constrained")
    for ax in axes.ravel()[count:]:
        ax.remove()
    return fig, list(axes.ravel()[:count])


def _family_styles(rows) -> dict:
    """Family -> its style (:func:`~.figures.family_styles`): the baseline's rows (which carry the package's
    interleaved times) dotted, every other family in its engine's line style; a colour and marker each."""
    return family_styles([(r["family"], None if "package_solve_time" in r else r["engine"]) for r in rows],
                         BASELINE_STYLE)


def _plot_work_precision(plt, name: str, entry: dict, rows: list):
    """One benchmark's figure: log error against log solve time, one panel per output, each family in a
    colour and marker of its own, each engine's finest-step solution's estimated error a grey line in its
    line style; the legend beneath."""
    outputs = list(entry["units"])
    families = _family_styles(rows)
    fig, axes = _panels(plt, len(outputs), len(families) + len(entry["references"]))
    for ax, output in zip(axes, outputs):
        for family, style in families.items():
            points = sorted((r["solve_time"], r["errors"][output]) for r in rows if r["family"] == family)
            ax.loglog([p[0] for p in points], [p[1] for p in points], **style, label=family)
        for engine, ref in entry["references"].items():
            ax.axhline(ref["outputs"][output]["estimated_error"], color="0.45", lw=1.0,
                       ls=engine_profile(engine).line_style)
        ax.set_xlabel("solve time (s)")
        ax.set_ylabel(f"max |error| ({entry['units'][output]})")
        ax.set_title(output_words(output))
        ax.grid(True, which="both")
        tidy_log_axes(ax)
    lines = [Line2D([], [], color="0.45", lw=1.0, ls=engine_profile(engine).line_style,
                    label=f"{engine}: error of its finest step (estimated)") for engine in entry["references"]]
    legend_outside(fig, axes, handles=[h for ax in axes[:1] for h in ax.get_legend_handles_labels()[0]] + lines)
    fig.suptitle(f"{name}, 0–{entry['t_end']:g} s: error against the finest step of each engine, by solve time")
    return fig


def _relative_physical(row: dict, output: str) -> float:
    """A run's physical error of ``output`` over the converged peak (:data:`EVERY_OUTPUT`: the largest)."""
    if output == EVERY_OUTPUT:
        return row["max_physical_relative_error"]
    return row["physical_errors"][output] / row["converged_peaks"][output]


#: The colour of the engines' cheapest fronts (told apart by their engines' line styles).
_FRONT_COLOUR = "black"
#: How the thresholds of the physical work-precision figure are drawn: dark, dashed, labelled.
_THRESHOLD: dict[str, Any] = dict(color="0.2", lw=1.0, ls=(0, (5, 3)))


def _plot_physical(plt, name: str, entry: dict, rows: list, fronts: dict):
    """One benchmark's work-precision against the physical error: per output (and every output at
    once) log relative error against log solve time, a colour and marker per family, each engine's
    cheapest front as a dark line in its engine's line style (no family's colour, so that a front is never
    taken for a family) and the front over every engine ringed in black; the
    thresholds (:data:`THRESHOLDS`) dashed and inside the panels; the legend beneath."""
    panels = [*entry["converged"]["peaks"], EVERY_OUTPUT]
    engines = list(dict.fromkeys(r["engine"] for r in rows))
    engine_styles = curve_styles(engines)
    families = _family_styles(rows)
    fig, axes = _panels(plt, len(panels), len(families) + len(engines) + 3)
    for ax, output in zip(axes, panels):
        by_label = {r["label"]: r for r in rows}   # labels are unique over every engine
        for r in rows:
            style = families[r["family"]]
            ax.loglog(r["solve_time"], _relative_physical(r, output), style["marker"], ms=4, alpha=0.7,
                      color=style["color"], ls="none")
        for engine in engines:
            on = [by_label[label] for label in fronts[output][engine]]
            ax.loglog([r["solve_time"] for r in on], [_relative_physical(r, output) for r in on],
                      ls=engine_styles[engine]["ls"], color=_FRONT_COLOUR, lw=1.6,
                      drawstyle="steps-post", label=f"{engine}: cheapest front")
        best = [by_label[label] for label in fronts[output][EVERY_ENGINE]]
        ax.loglog([r["solve_time"] for r in best], [_relative_physical(r, output) for r in best], "o", ms=9,
                  mfc="none", mec="black", label="cheapest front of every engine")
        bars = entry["converged"]["bars"]
        bar = max(bars[o] / entry["converged"]["peaks"][o] for o in bars) if output == EVERY_OUTPUT else \
            bars[output] / entry["converged"]["peaks"][output]
        ax.axhline(bar, color="0.6", lw=2.0, label="error bar of the converged solution")
        for x in THRESHOLDS:
            ax.axhline(x, **_THRESHOLD)
        low, high = ax.get_ylim()
        ax.set_ylim(min(low, min(THRESHOLDS) / 3), max(high, 3 * max(THRESHOLDS)))   # the thresholds inside
        ax.set_title(output_words(output))
        ax.set_xlabel("solve time (s)")
        ax.set_ylabel("max |error| / peak\n(against the converged solution)")
        ax.grid(True, which="both")
        tidy_log_axes(ax)
    handles = [Line2D([], [], marker=style["marker"], ls="none", color=style["color"], label=family)
               for family, style in families.items()]
    handles += axes[0].get_legend_handles_labels()[0]
    handles.append(Line2D([], [], **_THRESHOLD, label=" and ".join(f"{100 * x:g} %" for x in THRESHOLDS) + " of peak"))
    legend_outside(fig, axes, handles=handles)
    fig.suptitle(f"{name}, 0–{entry['t_end']:g} s: error against the converged solution, by solve time")
    return fig


def _scaling_label(engine: str, rows: list, fits: dict) -> str:
    """A scaling line's legend entry: the engine, its exponent, and its modes where they stay the same at
    every element count (a modal engine: its cost follows its modes, not the elements)."""
    modes = {r.get("modes") for r in rows}
    fixed = f", {modes.pop()} modes at every count" if len(modes) == 1 and next(iter(modes)) else ""
    return f"{engine} (exponent {exponent_text(fits.get('all'))}{fixed})"


def _plot_scaling(plt, report: dict):
    """Solve time per simulated second against element count, one line per engine (a modal engine's label
    saying its modes), the legend beneath; the title says whether the run is ``--quick``."""
    fig, ax = plt.subplots(figsize=(WIDTH, 4.6), layout="constrained")
    styles = curve_styles(list(report["scaling_fit"]))
    for engine, fits in report["scaling_fit"].items():
        rows = [r for r in report["scaling"] if r["engine"] == engine and r["status"] == "ok"]
        ax.loglog([r["elements"] for r in rows], [r["time_per_simulated_second"] for r in rows], **styles[engine],
                  ms=6, label=_scaling_label(engine, rows, fits))
    ax.set_xlabel("elements of the pendulum's beam")
    ax.set_ylabel("solve time per simulated second (s)")
    span = report["scaling"][0]["t_end"] if report["scaling"] else 0.0
    quick = report.get("plan", {}).get("quick")
    ax.set_title(f"pendulum, h = {DEFAULT_STEP:g} s, 0–{span:g} s per run"
                 + ("\na --quick run: its timings check the machinery only" if quick else ""))
    ax.grid(True, which="both")
    count_axis(ax, [r["elements"] for r in report["scaling"]])
    tidy_log_axes(ax)
    legend_outside(fig, [ax])
    return fig


@styled
def plot_report(report: dict, out_dir) -> list:
    """Work-precision figures ``work_precision_<benchmark>.png`` (self-convergence errors, one per
    benchmark), ``work_precision_physical_<benchmark>.png`` (physical errors, one per benchmark with a
    converged solution) and ``scaling.png`` in ``out_dir``, in the package's style; returns their paths."""
    out_dir = Path(out_dir)
    paths = []
    for name, entry in report["benchmarks"].items():
        rows = [r for r in report["runs"] + report["baseline"] if r["benchmark"] == name and r["status"] == "ok"]
        path = out_dir / f"work_precision_{name}.png"
        save_figure(_plot_work_precision(plt, name, entry, [r for r in rows if r["errors"]]), path)
        paths.append(path)
        if name in report.get("fronts", {}):
            path = out_dir / f"work_precision_physical_{name}.png"
            physical = [r for r in report["runs"] if r["benchmark"] == name and r["status"] == "ok"
                        and r.get("physical_errors")]
            save_figure(_plot_physical(plt, name, entry, physical, report["fronts"][name]), path)
            paths.append(path)
    if report["scaling"]:
        path = out_dir / "scaling.png"
        save_figure(_plot_scaling(plt, report), path)
        paths.append(path)
    return paths


def _untargeted_lines(report: dict) -> list:
    """The ratios measured without a target: the engines timed against another at the same step
    (interleaved) and the scaling exponents, where the engine's profile sets no target on them."""
    lines = []
    kinds = {engine: {t.kind for t in engine_profile(engine).timing.targets} for engine in report["engines"]}
    for engine in report["engines"]:
        pairs = [r for r in report.get("engines_same_step", []) if f"{engine}_ratio" in r]
        if pairs and "same_step" not in kinds[engine]:
            against = pairs[0]["against"]
            lines.append(f"{engine} / {against} solve time at the same step (h = {pairs[0]['step']:g} s, no target): "
                         + ", ".join(f"{r['benchmark']} {r[f'{engine}_ratio']:.2f}" + (
                             f" ({1e3 * r[f'{engine}_time_per_step']:.3g} / "
                             f"{1e3 * r[f'{against}_time_per_step']:.3g} ms per step)"
                             if f"{engine}_time_per_step" in r else "") for r in pairs))
            # and against every other engine timed beside it (the FFR against the reference engine)
            for other in sorted({k[:-len("_solve_time")] for r in pairs for k in r if k.endswith("_solve_time")}
                                - {engine, against}):
                lines.append(f"{engine} / {other} solve time at the same step (no target): " + ", ".join(
                    f"{r['benchmark']} {r[f'{engine}_solve_time'] / r[f'{other}_solve_time']:.2f}"
                    for r in pairs if f"{other}_solve_time" in r))
    for engine, fits in report["scaling_fit"].items():
        if "scaling" not in kinds.get(engine, ()):
            lines.append(f"scaling exponent, {engine} (no target): {scaling_text(fits)}")
    return lines + [""] if lines else lines


#: The columns of the floor's lines in the summary (:func:`floor_lines`).
FLOOR_COLUMNS = ("benchmark", "engine", "unknowns", "floor flops/step", "(residual / matrix / solve)",
                 "floor µs/step", "measured µs/step", "measured/floor")


def floor_lines(report: dict) -> list:
    """Each engine's floor beside its measured time per step on each benchmark (the rows of
    ``engines_same_step`` that carry one, :mod:`ancf_models.studies.bench.floor`): the unknowns
    of its iteration matrix, the flops of one step in all and by part, the floor's time at the
    dense rate measured beside it, the measured solve time per step and their ratio; none for a
    report without floors."""
    rows = [(r, engine) for r in report.get("engines_same_step", []) for engine in report["engines"]
            if f"{engine}_floor" in r]
    if not rows:
        return []
    rates = sorted({f"{r['rate'] / 1e9:.3g}" for r, _ in rows}, key=float)
    span = rates[0] if len(rates) == 1 else f"{rates[0]}-{rates[-1]}"
    widths = (18, 10, 8, 16, 28, 13, 16, 14)

    def line(cells) -> str:
        return ("  " + " ".join(f"{c:<{w}}" for c, w in zip(cells, widths))).rstrip()

    lines = [f"the floor: the arithmetic of one step by the engine's formulation (docs/performance.md), at the "
             f"dense rate measured beside it ({span} Gflop/s), beside the "
             f"measured solve time per step (h = {rows[0][0]['step']:g} s):", line(FLOOR_COLUMNS)]
    for r, engine in rows:
        floor = r[f"{engine}_floor"]
        parts = " / ".join(f"{floor['flops'][p]:.0f}" for p in ("residual", "iteration_matrix", "solve"))
        cells = (r["benchmark"], engine, str(floor["unknowns"]), f"{floor['total']:.0f}", f"({parts})",
                 f"{1e6 * r[f'{engine}_floor_time_per_step']:.3g}", f"{1e6 * r[f'{engine}_time_per_step']:.3g}",
                 f"{r[f'{engine}_measured_over_floor']:.3g}")
        lines.append(line(cells))
    return lines + [""]


def _setting_text(setting: dict) -> str:
    """A run's setting in a line: its label, mesh and solve time."""
    mesh = f"{setting['elements']} elements" + (f", {setting['modes']} modes" if setting.get("modes") else "")
    return f"{setting['label']} ({mesh}; {setting['solve_time']:.3g} s)"


def _physical_lines(report: dict) -> list:
    """What each engine's default is worth and the cheapest setting reaching each fraction of peak,
    against the converged solutions."""
    if not report.get("defaults_worth") and not report.get("cheapest"):
        return []
    lines = ["physical errors (against the converged solution; bar: its largest error bar), in % of the output's "
             "peak:", "  the defaults:"]
    for d in report.get("defaults_worth", []):
        lines.append(f"    {d['benchmark']} {_setting_text(d)}: " + ", ".join(
            f"{o} {percent(e['relative'])} (bar {percent(e['bar_relative'])}; self-convergence "
            f"{percent(e['self_convergence'])})" for o, e in d["outputs"].items()))
    lines.append("  the cheapest setting within " + " / ".join(f"{100 * x:g} %" for x in THRESHOLDS)
                 + " of peak (error + bar), per engine:")
    for c in report.get("cheapest", []):
        found = _setting_text(c["setting"]) if c["setting"] else "none measured"
        share = f"{100 * c['threshold']:g} %"
        lines.append(f"    {c['benchmark']} {c['output']:<24} {share:>6} {c['engine']:<10} {found}")
    return lines + [""]
def _defaults_lines(report: dict) -> list:
    """The default engine's solver settings against its defaults, and the recommendation (none from
    --quick, whose runs are too short to rank settings by time)."""
    defaults = report["defaults"]
    quick = report.get("plan", {}).get("quick")
    shown = engine_profile(defaults["engine"]).shown_name(defaults["engine"])
    lines = [f"{shown} solver settings against the defaults ({defaults['rule']}):"]
    for f in defaults["families"]:
        lines.append(f"  {f['family']:<40} time {f['time_ratio_at_default_step']:6.3f}  worst error "
                     f"{f['worst_error_ratio']:7.3f}  {'qualifies' if f['qualifies'] and not quick else ''}")
    lines.append(f"  recommended: {QUICK_VERDICT} (its runs are too short to rank settings)" if quick
                 else f"  recommended: {defaults['recommended']}")
    return lines


#: What a scaling exponent is, said under the targets.
SCALING_NOTE = ("scaling exponent: p in 'solve time per simulated second ~ elements^p', fitted over the pendulum's "
                "element counts:\n  1 means the cost grows in proportion to the elements (the limit), 0 that it does "
                "not grow (as in --quick's short runs, where the fixed cost of a run dominates)")


def format_summary(report: dict) -> str:
    """The targets, the untargeted ratios, the default engine's settings against its defaults and the
    references' Richardson checks as text."""
    lines = [f"{'target':<46} {'value':>8} {'limit':>6}  result  detail"]
    for t in report["targets"]:
        verdict = {True: "pass", False: "FAIL", None: "n/a"}[t["passed"]]
        lines.append(f"{t['target']:<46} {t['value']:8.3f} {t['limit']:6.2f}  {verdict:<6}  {t['detail']}")
    if any("scaling" in t["target"] for t in report["targets"]) or report.get("scaling_fit"):
        lines.append(SCALING_NOTE)
    lines.append("")
    lines += _untargeted_lines(report)
    lines += floor_lines(report)
    lines += _physical_lines(report)
    lines += _defaults_lines(report)
    lines.append("")
    lines.append(f"references (Richardson from h, 2h, 4h): estimated error in % of the output's peak, observed "
                 f"order (none below {ORDER_FLOOR:g}: outside the asymptotic range, estimated with "
                 f"p = {ORDER_FLOOR:g})")
    for name, entry in report["benchmarks"].items():
        for engine, ref in entry["references"].items():
            parts = [f"{o} {percent(v['estimated_relative_error'])} ({order_text(v['observed_order'])})"
                     for o, v in ref["outputs"].items()]
            lines.append(f"  {name} {engine} h={ref['step']:.4g}: " + ", ".join(parts))
    lines += [f"note: {n}" for n in report["notes"]]
    return "\n".join(lines)
