"""The floating frame of reference formulation against ANCF: modes, stiffening, large deformation.

    python examples/ffr_studies.py [OUT_DIR] [STEP]

Runs the pendulum with 2 to 20 modes (geometric stiffening and the paper's
linear FFR) and the slider-crank with eq. 45 over 0-2 s on every engine,
prints the differences from the reference engine (the paper's ANCF element)
that docs/ffr.md quotes, and draws ``ffr_modes.png`` (the differences against
the number of modes) and ``ffr_eq45_parting.png`` (each engine's difference from
the reference engine over the running peak, with the parting thresholds; the
histories themselves are ``paper_figures.py``'s Fig. 9) into OUT_DIR (default
``ffr/``), saying where.  STEP defaults to 2.5e-4 s, the step of ``validate``.
"""
import os
import sys

import numpy as np

from ancf_models.accuracy import metrics
from ancf_models.problems.paper import Pendulum, SliderCrank
from ancf_models.reports.figures import WIDTH, count_axis, curve_styles, legend_outside, plt, styled, tidy_log_axes
from ancf_models.reports.text import parting_text
from ancf_models.runtime.atomic import save_figure
from ancf_models.studies.sweeps import Case, run_cases

MODES = (2, 5, 10, 20)
VARIANTS = ("geometric", "none")
PARTING = (0.01, 0.05, 0.2)


def modes_study(step):
    """Largest angle and tip-deflection differences of the FFR pendulum from the reference engine."""
    cases = [Case(Pendulum(), "reference", {"step": step})]
    cases += [Case(Pendulum(), "ffr", {"step": step, "options": {"modes": m, "stiffening": v}})
              for v in VARIANTS for m in MODES]
    reference, *runs = run_cases(cases)
    peak = metrics.peak(reference["tip_deflection"])
    table = {}
    for k, r in enumerate(runs):
        variant, modes = VARIANTS[k // len(MODES)], MODES[k % len(MODES)]
        table[variant, modes] = (metrics.max_difference(r["angle"], reference["angle"]),
                                 metrics.max_difference(r["tip_deflection"], reference["tip_deflection"]) / peak)
        print(f"pendulum, FFR {variant:<9} {modes:2d} modes: angle {table[variant, modes][0]:.2e} rad, "
              f"tip deflection {100 * table[variant, modes][1]:.2f} % of peak")
    return table


@styled
def modes_figure(table, path):
    fig, axes = plt.subplots(1, 2, figsize=(WIDTH, 3.8), layout="constrained")
    styles = curve_styles([f"ffr stiffening={variant}" for variant in VARIANTS])
    for variant in VARIANTS:
        for ax, k in zip(axes, (0, 1)):
            ax.semilogy(MODES, [table[variant, m][k] for m in MODES], label=f"FFR, stiffening={variant}",
                        **styles[f"ffr stiffening={variant}"])
    axes[0].set_ylabel("max |angle − ANCF| (rad)")
    axes[1].set_ylabel("max |tip deflection − ANCF| / peak")
    for ax in axes:
        ax.set_xlabel("modes")
        ax.grid(True, which="both")
        count_axis(ax, MODES)
        tidy_log_axes(ax)
    legend_outside(fig, axes)
    fig.suptitle("pendulum, 0–1 s: FFR against the ANCF reference engine")
    save_figure(fig, path)
    print(f"wrote {path}")


@styled
def parting_study(step, path):
    """eq. 45 over 0-2 s on every engine: where each parts from the reference engine; the figure draws
    each difference over the reference's running peak against time, with the thresholds."""
    spec, name = SliderCrank(moment="eq45"), "rod_midpoint_deflection"
    curves = (("reference", {}), ("exudyn", {}), ("ffr", {}), ("ffr", {"stiffening": "none"}))
    results = run_cases([Case(spec, engine, {"step": step, "t_end": 2.0, "options": o}) for engine, o in curves])
    reference = results[0]
    running_peak = np.maximum(np.maximum.accumulate(np.abs(reference[name])), 1e-12)
    fig, ax = plt.subplots(figsize=(WIDTH, 4.6), layout="constrained")
    styles = curve_styles([engine + (" linear" if options else "") for engine, options in curves])
    for (engine, options), r in zip(curves[1:], results[1:]):
        parted = {f: metrics.parting_time(reference.times, r[name], reference[name], f, scale=reference[name],
                                          after=0.05) for f in PARTING}
        label = engine + (" linear" if options else "")
        print(f"eq. 45, {label:<10}: mid-point deflection parts from the reference engine by "
              + parting_text(parted, reference.times[-1]))
        ax.semilogy(r.times, np.abs(r[name] - reference[name]) / running_peak, lw=0.9, label=label,
                    **{**styles[label], "marker": None})
        crossed = [t for t in parted.values() if t is not None]
        ax.plot(crossed, [f for f, t in parted.items() if t is not None], styles[label]["marker"],
                color=styles[label]["color"], ms=5)
    for fraction in PARTING:
        ax.axhline(fraction, color="k", lw=0.6, ls=":")
    ax.set_ylim(1e-6, 2.0)
    ax.set(xlabel="time (s)", ylabel="|difference| / running peak of the reference")
    ax.set_title("slider-crank, eq. 45: rod mid-point deflection, difference from the reference engine\n"
                 f"(dotted: {', '.join(f'{100 * f:g} %' for f in PARTING)}; markers: where each is first crossed)")
    ax.grid(True, which="both")
    tidy_log_axes(ax)
    legend_outside(fig, [ax])
    save_figure(fig, path)
    print(f"wrote {path}")


def main(out_dir="ffr", step="2.5e-4"):
    os.makedirs(out_dir, exist_ok=True)
    modes_figure(modes_study(float(step)), os.path.join(out_dir, "ffr_modes.png"))
    parting_study(float(step), os.path.join(out_dir, "ffr_eq45_parting.png"))


if __name__ == "__main__":
    main(*sys.argv[1:])
