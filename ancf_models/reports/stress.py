"""The stress report (:mod:`ancf_models.studies.stress`): ``stress.json``, one figure per study, the envelope as text.

Everything here reads the report dict of
:func:`ancf_models.studies.stress.run_studies` and nothing else.
"""
from __future__ import annotations

import math
import os

import numpy as np

from ..engines import engine_profile
from ..runtime import path_checks
from ..runtime.atomic import write_json
from .figures import (
    WIDTH,
    count_axis,
    curve_styles,
    legend_outside,
    output_label,
    output_words,
    plt,
    save_figure,
    styled,
    tidy_log_axes,
)


def options_text(options: dict) -> str:
    """Engine ``options`` as ``name=value, ...`` (empty for the engine's defaults)."""
    return ", ".join(f"{k}={v}" for k, v in sorted((options or {}).items()))


# ================================================================ figure helpers
def _axes(ncols: int, title: str, height: float = 5.0):
    """A figure of ``ncols`` gridded panels side by side at the package's width, ``height`` inches tall, titled
    ``title``, laid out by matplotlib's constrained layout (room for legends outside the panels); returns
    ``(figure, axes)``."""
    fig, axes = plt.subplots(1, ncols, figsize=(WIDTH, height), squeeze=False, layout="constrained")
    fig.suptitle(title)
    for ax in axes[0]:
        ax.grid(True, which="both")
    return fig, axes[0]


def _failures(ax, xs, color) -> None:
    """Mark failed runs at ``xs`` with crosses along the top of ``ax``."""
    if xs:
        ax.plot(xs, [0.96] * len(xs), "x", color=color, ms=8, mew=2, transform=ax.get_xaxis_transform(), clip_on=False)


def _curve(ax, rows, x, y, label, style: dict) -> None:
    """Plot ``y`` against ``x`` of the rows that ran (and have a positive value) in ``style``
    (:func:`~.figures.curve_styles`); cross the failed ones."""
    good = [r for r in rows if r["ok"] and r.get(y)]
    line, = ax.plot([r[x] for r in good], [r[y] for r in good], label=label, **style)
    _failures(ax, [r[x] for r in rows if not r["ok"]], line.get_color())


def _rigid_axes(ax) -> None:
    """Label ``ax`` as a log-log plot of the difference from the rigid pendulum against E."""
    ax.set(xscale="log", yscale="log", xlabel="Young's modulus E (N/m²)",
           ylabel="max |angle − rigid pendulum's| (rad)")


def _linear_if_empty(ax) -> None:
    """Turn a log scale of ``ax`` linear where it has no positive data (every run failed, or none ran)."""
    limits = ax.dataLim
    for axis, low in (("x", limits.x0), ("y", limits.y0)):
        if getattr(ax, f"get_{axis}scale")() == "log" and not (math.isfinite(low) and low > 0):
            getattr(ax, f"set_{axis}scale")("linear")


def _finish(fig, axes, path) -> None:
    """Tidy the log axes, put the legends outside the panels (one beneath them all when every panel
    has the same lines, else one beneath each panel) and save ``fig`` to ``path``."""
    labelled = [ax for ax in axes if ax.get_legend_handles_labels()[1]]
    for ax in axes:
        _linear_if_empty(ax)
        tidy_log_axes(ax)
    if len({tuple(ax.get_legend_handles_labels()[1]) for ax in labelled}) <= 1:
        legend_outside(fig, labelled)
    else:
        for ax in labelled:
            ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=1)
    save_figure(fig, path)


# ================================================================ figures
@styled
def draw_step(report, path) -> None:
    """Error against step (s) of each integrator, one panel per model, with the tolerance; to ``path``."""
    study = report["studies"]["step"]
    fig, axes = _axes(len(study), "Error against the finest step of the same integrator\n(x: the run failed; "
                                  "dotted: the tolerance)", 6.0)
    styles = curve_styles([label for integrators in study.values() for label in integrators])
    for ax, (model, integrators) in zip(axes, study.items()):
        for label, entry in integrators.items():
            rows = [dict(r, error=r["errors"] and r["errors"][entry["primary_output"]]) for r in entry["runs"]
                    if not r["finest"]]
            _curve(ax, rows, "step", "error", label, styles[label])
            ax.axhline(entry["tolerance"], color="k", lw=0.8, ls=":")
        ax.set(xscale="log", yscale="log", xlabel="step (s)", title=model,
               ylabel=f"max |error| of the {output_words(entry['primary_output'])}")
    _finish(fig, axes, path)


@styled
def draw_jump(report, path) -> None:
    """Slider x error (m) before and after the eq. 46 jump against step (s), one colour per
    integrator and one line style per side of the jump; to ``path``."""
    fig, axes = _axes(1, "Slider-crank eq. 46: slider position error before and after the jump at t_c", 5.4)
    sides = (("before", "-"), ("after", ":"))
    styles = curve_styles(report["studies"]["jump"])
    for label, entry in report["studies"]["jump"].items():
        for side, line in sides:
            _curve(axes[0], entry["runs"], "step", f"slider_x_{side}", label if side == "before" else None,
                   {**styles[label], "ls": line})
    axes[0].set(xscale="log", yscale="log", xlabel="step (s)",
                ylabel=f"max |error| of the {output_label('slider_x', 'm')}")
    for side, line in sides:   # the key to the line styles
        axes[0].plot([], [], ls=line, color="k", label=f"{side} t_c (all integrators)")
    _finish(fig, axes, path)


@styled
def draw_elements(report, path) -> None:
    """Angle difference from the finest mesh (rad) and solver time (s) against elements; to ``path``."""
    study = report["studies"]["elements"]
    counts = sorted({r["elements"] for entry in study.values() for r in entry["runs"]})
    fig, axes = _axes(2, f"Pendulum with {counts[0]} to {counts[-1]} elements at the default step", 4.2)
    styles = curve_styles(study)
    for engine, entry in study.items():
        _curve(axes[0], entry["runs"], "elements", "angle_difference_to_finest", engine, styles[engine])
        _curve(axes[1], entry["runs"], "elements", "solve_s", engine, styles[engine])
    axes[0].set(xscale="log", yscale="log", xlabel="elements",
                ylabel=f"max |angle − angle on {counts[-1]} elements| (rad)")
    axes[1].set(xscale="log", yscale="log", xlabel="elements", ylabel="solver time (s)")
    for ax in axes:
        count_axis(ax, counts)
    _finish(fig, axes, path)


@styled
def draw_stiffness(report, path) -> None:
    """Difference from the rigid pendulum (rad) against Young's modulus (N/m^2): per engine and
    step (left), per setting of the engines' profiles' ``stiff_settings`` (right); to ``path``."""
    rows = [r for runs in report["studies"]["stiff_settings"].values() for r in runs]
    engines = dict.fromkeys(r["engine"] for r in rows)
    shown = ", ".join(engine_profile(e).shown_name(e) for e in engines) or "engine"
    fig, axes = _axes(2, f"Pendulum against the rigid pendulum:\nYoung's modulus (left), {shown} settings (right)",
                      6.4)
    labels = [f"{engine} h = {h} s" for engine, steps in report["studies"]["stiffness"].items() for h in steps]
    styles = curve_styles(labels)
    for engine, steps in report["studies"]["stiffness"].items():
        for h, entry in steps.items():
            _curve(axes[0], entry["runs"], "youngs_modulus", "rigid_error", f"{engine}, h = {h} s",
                   styles[f"{engine} h = {h} s"])
    _rigid_axes(axes[0])
    settings = list(dict.fromkeys(r["settings"] for r in rows))
    styles = curve_styles(settings)
    for label in settings:
        _curve(axes[1], [r for r in rows if r["settings"] == label], "youngs_modulus", "rigid_error", label,
               styles[label])
    _rigid_axes(axes[1])
    _finish(fig, axes, path)


@styled
def draw_energy(report, path) -> None:
    """Relative energy error of the undamped pendulum against time (s), per engine and rho_inf; to ``path``."""
    fig, axes = _axes(1, "Undamped pendulum: energy error (kinetic + strain + gravity) / max kinetic energy", 4.6)
    labels = {(engine, rho): f"{engine} rho_inf = {rho}" for engine, radii in report["studies"]["energy"].items()
              for rho in radii}
    styles = curve_styles(labels.values())
    for engine, radii in report["studies"]["energy"].items():
        for rho, row in radii.items():
            if row["ok"]:
                series = row["relative_energy_error"]
                options = options_text(row.get("options"))
                axes[0].plot(series["time"], series["value"], **{**styles[labels[engine, rho]], "marker": None},
                             label=f"{engine}{f' ({options})' if options else ''}, rho_inf = {rho}")
    axes[0].set(xlabel="time (s)", ylabel="(E(t) − E(0)) / max kinetic energy")
    _finish(fig, axes, path)


@styled
def draw_long(report, path) -> None:
    """Crank revolutions (with the dead centres, where the finest steps found them) and rod mid-point
    deflection (m) of the long slider-crank against time (s); to ``path``."""
    study = report["studies"]["long_slider_crank"]
    revolutions = max((r["revolutions"] for e in study["engines"].values() for r in e["runs"] if r["ok"]), default=0)
    fig, axes = _axes(2, f"Slider-crank, eq. 45: {revolutions:.2g} crank revolutions", 4.4)
    dots = False
    styles = curve_styles([f"{engine} h = {row['step']:g}" for engine, entry in study["engines"].items()
                           for row in entry["runs"]])
    for engine, entry in study["engines"].items():
        for row in entry["runs"]:
            if row["ok"]:
                angle, deflection = row["series"]["crank_angle"], row["series"]["rod_midpoint_deflection"]
                label = f"{engine}, h = {row['step']:g} s"
                style = {**styles[f"{engine} h = {row['step']:g}"], "marker": None}
                axes[0].plot(angle["time"], np.array(angle["value"]) / (2 * math.pi), label=label, **style)
                axes[1].plot(deflection["time"], 1e3 * np.asarray(deflection["value"]), lw=0.8, label=label, **style)
        dead = entry.get("dead_centres") or []
        if dead:   # none where the finest step failed
            axes[0].plot([d["time"] for d in dead], [d["k"] / 2 for d in dead], "k.", ms=4)
            dots = True
    if dots:
        fig.suptitle(f"{fig.get_suptitle()} (dots: dead centres)")
    axes[0].set(xlabel="time (s)", ylabel="crank revolutions")
    axes[1].set(xlabel="time (s)", ylabel=output_label("rod_midpoint_deflection", "mm"))
    _finish(fig, axes, path)


@styled
def draw_initial_angle(report, path) -> None:
    """Difference from the rigid pendulum (rad) against the initial angle (rad), per engine; to ``path``."""
    fig, axes = _axes(1, "Pendulum released at an angle: difference from the rigid pendulum", 4.4)
    engines = [engine for engine in report["studies"]["initial_angle"] if engine != "engine_difference"]
    styles = curve_styles(engines)
    for engine in engines:
        _curve(axes[0], report["studies"]["initial_angle"][engine], "initial_angle", "rigid_error", engine,
               styles[engine])
    axes[0].set(yscale="log", xlabel="initial angle (rad)", ylabel="max |angle − rigid pendulum's| (rad)")
    _finish(fig, axes, path)


#: Figure file name -> drawing function ``draw(report, path)``.
FIGURES = {"step.png": draw_step, "jump.png": draw_jump, "elements.png": draw_elements,
           "stiffness.png": draw_stiffness, "energy.png": draw_energy, "slider_crank_long.png": draw_long,
           "initial_angle.png": draw_initial_angle}


def write_report(report: dict, out_dir: str) -> list:
    """Write the figures and ``stress.json`` into ``out_dir`` (made if missing); returns the paths."""
    folder = path_checks.output_folder("--out", out_dir)
    os.makedirs(folder, exist_ok=True)
    paths = []
    for name, draw in FIGURES.items():
        paths.append(os.path.join(folder, name))
        draw(report, paths[-1])
    paths.append(os.path.join(folder, "stress.json"))
    write_json(paths[-1], report)
    return paths


# ================================================================ text
def _g(value, unit: str = "") -> str:
    """``value`` to three significant digits with ``unit``, or ``-`` for None."""
    return "-" if value is None else f"{value:.3g}{unit}"


def _step_lines(st) -> list:
    """The step study: per model and integrator the largest step that runs, its error, the largest accurate step."""
    lines = ["largest step that runs (error there) / largest step within tolerance:"]
    for model, integrators in st["step"].items():
        for label, e in integrators.items():
            lines.append(f"  {model:<18} {label:<36} {_g(e['largest_step_that_runs'], ' s'):>8} "
                         f"({e['primary_output']} {_g(e['error_there'])}) / {_g(e['largest_accurate_step'], ' s')}")
    return lines


def _mesh_and_stiffness_lines(st) -> list:
    """The elements and stiffness studies: what runs, what fails and the rigid error at the stiffest."""
    lines = []
    for engine, e in st["elements"].items():
        failed = [r["elements"] for r in e["runs"] if not r["ok"]]
        meshes: dict[str, list] = {}
        for r in e["runs"]:
            meshes.setdefault(options_text(r.get("options")), []).append(str(r["elements"]))
        options = [f"{text} ({', '.join(n)})" for text, n in meshes.items() if text]
        lines.append(f"elements, {engine}: up to {e['most_elements_that_run']} run"
                     + (f"; failed: {failed}" if failed else "")
                     + (f"; options (elements): {', '.join(options)}" if options else ""))
    for engine, steps in st["stiffness"].items():
        for h, e in steps.items():
            failed = [f"{r['youngs_modulus']:g} (t = {r['time_reached']:.3g} s)" for r in e["runs"] if not r["ok"]]
            stiffest = [r for r in e["runs"] if r["ok"] and r["youngs_modulus"] == e["stiffest_that_runs"]]
            lines.append(f"stiffness, {engine}, h = {h} s: E = {_g(e['softest_that_runs'])} .. "
                         f"{_g(e['stiffest_that_runs'])} run" + (f", rigid error at the stiffest "
                         f"{_g(stiffest[0]['rigid_error'])} rad" if stiffest else "")
                         + (f"; failed: {', '.join(failed)}" if failed else ""))
    return lines


def _energy_lines(report) -> list:
    """The energy study: each run's drift or failure, and the engines it could not measure."""
    lines = []
    for engine, radii in report["studies"]["energy"].items():
        for rho, row in radii.items():
            options = options_text(row.get("options"))
            lines.append(f"energy, {engine}{f' ({options}: its conservative options)' if options else ''}, "
                         f"rho_inf {rho}, {row['t_end']:g} s: "
                         + (f"drift {_g(row['drift'])} of max kinetic energy" if row["ok"]
                            else f"FAILED at t = {row['time_reached']:.3g} s: {row['cause']}"))
    for engine in report["engines_without_velocities"]:
        lines.append(f"energy, {engine}: not measured (the engine reports no nodal velocities)")
    return lines


def _slider_crank_lines(st) -> list:
    """The long slider-crank (revolutions, when the steps part) and the dead-centre starts."""
    lines = []
    long = st["long_slider_crank"]
    for engine, e in long["engines"].items():
        revs = ", ".join(f"h = {r['step']:g}: " + (f"{r['revolutions']:.3g} rev" if r["ok"] else
                                                       f"failed at t = {r['time_reached']:.3g} s") for r in e["runs"])
        threshold = f"(> {long['parted_threshold_rad']:g} rad)"
        parted = ("steps not compared (a run failed)" if not e["steps_compared"]
                  else f"steps do not part {threshold} within the run" if e["steps_part_at"] is None
                  else f"steps part {threshold} at t = {_g(e['steps_part_at'], ' s')}")
        lines.append(f"slider-crank eq. 45, {engine}: {revs}; {parted}")
    for engine, rows in st["dead_centre_starts"].items():
        lines.append(f"start at the dead centre, {engine}: crank angle / M0 = "
                     + ", ".join(f"{_g(r.get('angle_per_moment'))} (M0 {r['moment_amplitude']:g})" for r in rows))
    return lines


def _angle_and_determinism_lines(st) -> list:
    """The initial-angle study (runs, largest rigid difference) and the determinism check."""
    lines = []
    for engine, rows in st["initial_angle"].items():
        if engine != "engine_difference":
            worst = max((r for r in rows if r["ok"]), key=lambda r: r["rigid_error"], default=None)
            lines.append(f"initial angle, {engine}: {sum(r['ok'] for r in rows)}/{len(rows)} run, largest rigid "
                         f"difference {_g(worst and worst['rigid_error'])} rad")
    for engine, models in st["determinism"].items():
        same = all(m.get("pool_runs_identical") and m.get("identical_to_this_process") for m in models.values())
        lines.append(f"determinism, {engine}: {'bit-identical' if same else 'DIFFERENT'} over {', '.join(models)}")
    return lines


def format_envelope(report: dict) -> str:
    """The measured stability envelope as text: one line per finding."""
    st = report["studies"]
    lines = (_step_lines(st) + _mesh_and_stiffness_lines(st) + _energy_lines(report) + _slider_crank_lines(st)
             + _angle_and_determinism_lines(st))
    if report["skipped_engines"]:
        lines.append(f"skipped engines: {report['skipped_engines']}")
    return "\n".join(lines)
