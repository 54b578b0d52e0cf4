"""The work-precision benchmark's report (:mod:`ancf_models.studies.bench`):
``bench.json``, the CSV tables, the figures and the text summary."""
from __future__ import annotations

import csv
import json
import os
from pathlib import Path

import numpy as np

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
from .figures import count_axis, legend_outside, plt, tidy_log_axes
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


def update_table(path, rows, engines) -> None:
    """Put the runs ``rows`` of ``engines`` into the table at ``path`` (the shipped table's
    format): the rows of those engines are replaced, those of any other engine kept, so that
    each engine's rows come from one run.  Rows are ordered by benchmark, then engine.

    Raises ValueError if rows of other engines would have to be kept from a table whose
    columns are not :data:`~ancf_models.accuracy.table.TABLE_COLUMNS`.
    """
    kept = []
    if os.path.isfile(path):
        with open(path, newline="") as fh:
            reader = csv.DictReader(fh)
            others = [r for r in reader if r["engine"] not in engines]
        if others and tuple(reader.fieldnames or ()) != tuple(TABLE_COLUMNS):
            raise BadInput(f"{os.fspath(path)}: its columns are not today's; measure every engine to rewrite "
                             f"it (bench --write-table without --engine)")
        kept = [[r[c] for c in TABLE_COLUMNS] for r in others]
    order = {name: i for i, name in enumerate((*BENCHMARK_NAMES, *registered_engines()))}
    cells = sorted([_cells(r) for r in rows if r["engine"] in engines] + kept,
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


def _plot_work_precision(plt, name: str, entry: dict, rows: list):
    """One benchmark's figure: log error against log solve time, one panel per output, the families'
    legend beneath."""
    outputs = list(entry["units"])
    fig, axes = plt.subplots(1, len(outputs), figsize=(5.2 * len(outputs), 5.4), squeeze=False, layout="constrained")
    families = {r["family"]: BASELINE_STYLE if "package_solve_time" in r else engine_profile(r["engine"]).line_style
                for r in rows}   # the baseline's rows carry the package's interleaved times
    cycle = [plt.cm.tab20(i) for i in range(20)]
    for ax, output in zip(axes[0], outputs):
        for k, (family, style) in enumerate(families.items()):
            points = sorted((r["solve_time"], r["errors"][output]) for r in rows if r["family"] == family)
            ax.loglog([p[0] for p in points], [p[1] for p in points], style, marker="o", ms=3,
                      color=cycle[k % len(cycle)], label=family)
        for engine, ref in entry["references"].items():
            ax.axhline(ref["outputs"][output]["estimated_error"], color="grey", lw=0.8,
                       ls=engine_profile(engine).line_style)
        ax.set_xlabel("solve time (s)")
        ax.set_ylabel(f"max |error| of {output} ({entry['units'][output]})")
        ax.grid(True, which="both", alpha=0.3)
        tidy_log_axes(ax)
    legend_outside(fig, axes)
    fig.suptitle(f"{name}, 0-{entry['t_end']:g} s: work-precision (grey: estimated error of each engine's "
                 "reference, in its line style)")
    return fig


def _relative_physical(row: dict, output: str) -> float:
    """A run's physical error of ``output`` over the converged peak (:data:`EVERY_OUTPUT`: the largest)."""
    if output == EVERY_OUTPUT:
        return row["max_physical_relative_error"]
    return row["physical_errors"][output] / row["converged_peaks"][output]


def _plot_physical(plt, name: str, entry: dict, rows: list, fronts: dict):
    """One benchmark's work-precision against the physical error: per output (and every output at
    once) log relative error against log solve time, a marker per family, each engine's cheapest
    front as a line in its colour and the front over every engine ringed in black."""
    panels = [*entry["converged"]["peaks"], EVERY_OUTPUT]
    fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 5.4), squeeze=False)
    engines = list(dict.fromkeys(r["engine"] for r in rows))
    colour = {e: plt.cm.tab10(i % 10) for i, e in enumerate(engines)}
    families = list(dict.fromkeys(r["family"] for r in rows))
    marker = {f: "os^vD<>phX*P"[i % 12] for i, f in enumerate(families)}
    for ax, output in zip(axes[0], panels):
        by_label = {r["label"]: r for r in rows}   # labels are unique over every engine
        for r in rows:
            ax.loglog(r["solve_time"], _relative_physical(r, output), marker[r["family"]], ms=3.5, alpha=0.55,
                      color=colour[r["engine"]], ls="none")
        for engine in engines:
            on = [by_label[label] for label in fronts[output][engine]]
            ax.loglog([r["solve_time"] for r in on], [_relative_physical(r, output) for r in on],
                      engine_profile(engine).line_style, color=colour[engine], lw=1.6, drawstyle="steps-post",
                      label=f"{engine}: cheapest front")
        best = [by_label[label] for label in fronts[output][EVERY_ENGINE]]
        ax.loglog([r["solve_time"] for r in best], [_relative_physical(r, output) for r in best], "o", ms=9,
                  mfc="none", mec="black", label="cheapest front of every engine")
        bars = entry["converged"]["bars"]
        bar = max(bars[o] / entry["converged"]["peaks"][o] for o in bars) if output == EVERY_OUTPUT else \
            bars[output] / entry["converged"]["peaks"][output]
        ax.axhline(bar, color="grey", lw=1.0, label="converged solution's error bar")
        for x in THRESHOLDS:
            ax.axhline(x, color="grey", lw=0.6, ls=":")
        ax.set_title(output)
        ax.set_xlabel("solve time (s)")
        ax.set_ylabel("max |error| / peak against the converged solution")
        ax.grid(True, which="both", alpha=0.3)
    handles = [plt.Line2D([], [], marker=marker[f], ls="none", color="grey", label=f) for f in families]
    fig.legend(handles=handles + axes[0, 0].get_legend_handles_labels()[0], fontsize=6, loc="lower center",
               ncol=6, frameon=False)
    fig.suptitle(f"{name}, 0-{entry['t_end']:g} s: work-precision against the converged solution "
                 f"(dotted: {', '.join(f'{100 * x:g} %' for x in THRESHOLDS)} of peak)")
    fig.tight_layout(rect=(0, 0.16, 1, 1))
    return fig


def _plot_scaling(plt, report: dict):
    """Solve time per simulated second against element count, one line per engine, the legend beneath."""
    fig, ax = plt.subplots(figsize=(6, 5.0), layout="constrained")
    for engine, fits in report["scaling_fit"].items():
        rows = [r for r in report["scaling"] if r["engine"] == engine and r["status"] == "ok"]
        ax.loglog([r["elements"] for r in rows], [r["time_per_simulated_second"] for r in rows], "o-",
                  label=f"{engine} (exponent {exponent_text(fits.get('all'))})")
    ax.set_xlabel("elements")
    ax.set_ylabel("solve time per simulated second (s)")
    ax.set_title(f"pendulum, h = {DEFAULT_STEP:g} s")
    ax.grid(True, which="both", alpha=0.3)
    count_axis(ax, [r["elements"] for r in report["scaling"]])
    tidy_log_axes(ax)
    legend_outside(fig, [ax])
    return fig


def plot_report(report: dict, out_dir) -> list:
    """Work-precision figures ``work_precision_<benchmark>.png`` (self-convergence errors, one per
    benchmark), ``work_precision_physical_<benchmark>.png`` (physical errors, one per benchmark with a
    converged solution) and ``scaling.png`` in ``out_dir``; returns their paths."""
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
