"""The work-precision benchmark's report (:mod:`ancf_models.studies.bench`):
``bench.json``, the CSV tables, the figures and the text summary."""
from __future__ import annotations

import csv
import os
from pathlib import Path

from ..accuracy import TABLE_COLUMNS
from ..engines import engine_profile, registered_engines
from ..metrics import ORDER_FLOOR
from ..problems.cases import BENCHMARK_NAMES
from ..settings import DEFAULT_STEP
from ..studies.bench.analyse import QUICK_VERDICT, exponent_text, scaling_text
from .files import save_figure, write_csv, write_json
from .text import order_text

#: Number format of the CSV tables.
CSV_FORMAT = "%.6g"
#: The columns of ``scaling.csv``.
SCALING_COLUMNS = ("engine", "elements", "t_end", "status", "solve_time", "time_per_simulated_second",
                   "steps", "newton_iterations")
#: Line style of the hand-written baseline in the work-precision figure (each engine's: its profile's).
BASELINE_STYLE = ":"
#: Per-output column prefix of the table -> the key of a run's dict of that quantity.
_PER_OUTPUT = {"error": "errors", "peak": "peaks", "reference_error": "reference_errors"}


def _table_cell(row: dict, column: str):
    """The value of ``column`` of the table for the run ``row`` (NaN or "" where it has none)."""
    prefix, _, output = column.partition(":")
    if output and prefix in _PER_OUTPUT:
        return row.get(_PER_OUTPUT[prefix], {}).get(output, float("nan"))
    return row.get(column, "")


def write_runs_csv(path, rows) -> None:
    """The runs (rows of a report's ``runs`` or ``baseline``) as CSV in the shipped table's format
    (:data:`ancf_models.accuracy.TABLE_COLUMNS`: times in s, errors and peaks in output units)."""
    write_csv(path, TABLE_COLUMNS, [[_table_cell(r, c) for c in TABLE_COLUMNS] for r in rows], fmt=CSV_FORMAT,
              name="--out")


def update_table(path, rows, engines) -> None:
    """Put the runs ``rows`` of ``engines`` into the table at ``path`` (the shipped table's
    format): the rows of those engines are replaced, those of any other engine kept, so that
    each engine's rows come from one run.  Rows are ordered by benchmark, then engine.

    Raises ValueError if rows of other engines would have to be kept from a table whose
    columns are not :data:`~ancf_models.accuracy.TABLE_COLUMNS`.
    """
    kept = []
    if os.path.isfile(path):
        with open(path, newline="") as fh:
            reader = csv.DictReader(fh)
            others = [r for r in reader if r["engine"] not in engines]
        if others and tuple(reader.fieldnames or ()) != tuple(TABLE_COLUMNS):
            raise ValueError(f"{os.fspath(path)}: its columns are not today's; measure every engine to rewrite "
                             f"it (bench --write-table without --engine)")
        kept = [[r[c] for c in TABLE_COLUMNS] for r in others]
    order = {name: i for i, name in enumerate((*BENCHMARK_NAMES, *registered_engines()))}
    cells = sorted([[_table_cell(r, c) for c in TABLE_COLUMNS] for r in rows if r["engine"] in engines] + kept,
                   key=lambda row: (order.get(row[0], len(order)), order.get(row[1], len(order))))
    write_csv(path, TABLE_COLUMNS, cells, fmt=CSV_FORMAT, name="--write-table")


def write_report(report: dict, out_dir) -> list:
    """Write ``bench.json`` (the whole report), ``work_precision.csv``, ``baseline.csv``,
    ``scaling.csv`` and the figures (:func:`plot_report`) to ``out_dir`` (made if missing);
    returns the paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [out_dir / "bench.json", out_dir / "work_precision.csv", out_dir / "baseline.csv",
             out_dir / "scaling.csv"]
    write_json(paths[0], report, allow_nan=True, name="--out")
    write_runs_csv(paths[1], report["runs"])
    write_runs_csv(paths[2], report["baseline"])
    write_csv(paths[3], SCALING_COLUMNS, [[r[c] for c in SCALING_COLUMNS] for r in report["scaling"]],
              fmt=CSV_FORMAT, name="--out")
    paths += plot_report(report, out_dir)
    return [str(p) for p in paths]


def _plot_work_precision(plt, name: str, entry: dict, rows: list):
    """One benchmark's figure: log error against log solve time, one panel per output, the families'
    legend beneath."""
    from .figures import legend_outside, tidy_log_axes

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


def _plot_scaling(plt, report: dict):
    """Solve time per simulated second against element count, one line per engine, the legend beneath."""
    from .figures import count_axis, legend_outside, tidy_log_axes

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
    """Work-precision figures ``work_precision_<benchmark>.png`` (one per benchmark) and
    ``scaling.png`` in ``out_dir``; returns their paths."""
    from .figures import plt

    out_dir = Path(out_dir)
    paths = []
    for name, entry in report["benchmarks"].items():
        rows = [r for r in report["runs"] + report["baseline"] if r["benchmark"] == name and r["status"] == "ok"]
        path = out_dir / f"work_precision_{name}.png"
        save_figure(_plot_work_precision(plt, name, entry, rows), path)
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


def _defaults_lines(report: dict) -> list:
    """The Exudyn solver settings against the defaults, and the recommendation (none from --quick,
    whose runs are too short to rank settings by time)."""
    defaults = report["defaults"]
    quick = report.get("plan", {}).get("quick")
    lines = [f"Exudyn solver settings against the defaults ({defaults['rule']}):"]
    for f in defaults["families"]:
        lines.append(f"  {f['family']:<40} time {f['time_ratio_at_default_step']:6.3f}  worst error "
                     f"{f['worst_error_ratio']:7.3f}  {'qualifies' if f['qualifies'] and not quick else ''}")
    lines.append(f"  recommended: {QUICK_VERDICT} (its runs are too short to rank settings)" if quick
                 else f"  recommended: {defaults['recommended']}")
    return lines


def format_summary(report: dict) -> str:
    """The targets, the untargeted ratios, the Exudyn settings against the defaults and the references'
    Richardson checks as text."""
    lines = [f"{'target':<46} {'value':>8} {'limit':>6}  result  detail"]
    for t in report["targets"]:
        verdict = {True: "pass", False: "FAIL", None: "n/a"}[t["passed"]]
        lines.append(f"{t['target']:<46} {t['value']:8.3f} {t['limit']:6.2f}  {verdict:<6}  {t['detail']}")
    lines.append("")
    lines += _untargeted_lines(report)
    lines += _defaults_lines(report)
    lines.append("")
    lines.append(f"references (Richardson from h, 2h, 4h): estimated relative error, observed order (none "
                 f"below {ORDER_FLOOR:g}: outside the asymptotic range, estimated with p = {ORDER_FLOOR:g})")
    for name, entry in report["benchmarks"].items():
        for engine, ref in entry["references"].items():
            parts = [f"{o} {v['estimated_relative_error']:.1e} ({order_text(v['observed_order'])})"
                     for o, v in ref["outputs"].items()]
            lines.append(f"  {name} {engine} h={ref['step']:.4g}: " + ", ".join(parts))
    lines += [f"note: {n}" for n in report["notes"]]
    return "\n".join(lines)
