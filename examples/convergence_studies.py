"""Mesh convergence of the engines' difference, the cantilever against the
elastica, and where the formulations part at large deformation.

    python examples/convergence_studies.py [OUT_DIR]

Writes PNG figures to OUT_DIR (default ``convergence/``), says where, and prints
the numbers docs/validation.md quotes.
"""
import os
import sys

from ancf_models.accuracy.metrics import fitted_rate
from ancf_models.reports.figures import (
    WIDTH,
    count_axis,
    curve_styles,
    legend_outside,
    output_label,
    output_words,
    plt,
    styled,
    tidy_log_axes,
)
from ancf_models.reports.text import order_text, parting_text
from ancf_models.runtime.atomic import save_figure
from ancf_models.studies.formulations import (
    COMPARED,
    cantilever_study,
    parting_study,
    pendulum_mesh_study,
    rod_mesh_study,
)


def _mesh_axes(ax, counts, ylabel, title):
    """Label a log-log panel of a quantity against element ``counts``."""
    ax.set_xlabel("elements")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, which="both")
    count_axis(ax, counts)
    tidy_log_axes(ax)
    legend_outside(ax.figure, [ax])


@styled
def mesh_figure(data, outputs, title, path):
    fig, ax = plt.subplots(figsize=(WIDTH, 4.2), layout="constrained")
    for k, name in enumerate(outputs):
        relative = data[name] / data[name + "_peak"]
        rate = order_text(fitted_rate(data["elements"], data[name]), "rate")
        ax.loglog(data["elements"], relative, "-", label=f"{output_words(name)} ({rate})", marker="osD^v"[k % 5])
        print(f"{title}: {name}: max|exudyn - reference| / peak = "
              + ", ".join(f"{n}: {r:.2e}" for n, r in zip(data["elements"], relative)) + f"; {rate}")
    _mesh_axes(ax, data["elements"], f"max |{' − '.join(COMPARED)}| / peak", title)
    save_figure(fig, path)
    print(f"wrote {path}")


@styled
def cantilever_figure(data, path):
    fig, ax = plt.subplots(figsize=(WIDTH, 4.2), layout="constrained")
    styles = curve_styles(COMPARED)
    for engine in COMPARED:
        worst = data[engine].max(axis=1)
        ax.loglog(data["elements"], worst, label=engine, **styles[engine])
        steps = ", ".join(f"{a}->{b}: {order_text(fitted_rate([a, b], [ea, eb]), 'rate')}"
                          for a, b, ea, eb in zip(data["elements"], data["elements"][1:], worst, worst[1:]))
        print(f"cantilever {engine}: worst tip error / L over PL^2/EI = 1..10: "
              + ", ".join(f"{n}: {e:.2e}" for n, e in zip(data["elements"], worst)) + f"; {steps}")
    _mesh_axes(ax, data["elements"], "max tip error / L (PL²/EI ≤ 10)", "cantilever against the elastica")
    save_figure(fig, path)
    print(f"wrote {path}")


@styled
def parting_figure(data, path):
    name = "rod_midpoint_deflection"
    ex, ref = data["exudyn"], data["reference"]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(WIDTH, 5.4), sharex=True, gridspec_kw={"height_ratios": [3, 2]},
                                      layout="constrained")
    styles = curve_styles([ex.engine, ref.engine])
    top.plot(ex.times, 1e3 * ex[name], label=f"{ex.engine} (axial strain |r'| − 1, curvature)", lw=1.1,
             **{**styles[ex.engine], "marker": None})
    top.plot(ref.times, 1e3 * ref[name], label=f"{ref.engine} (eq. 14, linear strains in the chord frame)", lw=1.1,
             **{**styles[ref.engine], "marker": None})
    top.set_ylabel(output_label(name, "mm"))
    bottom.plot(ex.times, 1e3 * data["difference"], "k", lw=0.8, label=f"|{ex.engine} − {ref.engine}|")
    bottom.set_ylabel("|difference| (mm)")
    bottom.set_xlabel("time (s)")
    for ax in (top, bottom):
        ax.grid(True)
    fig.suptitle("slider-crank, eq. 45: the formulations at large deformation")
    legend_outside(fig, [top, bottom])
    save_figure(fig, path)
    late = ex.times > 1.3
    print(f"eq. 45: peak |mid-point deflection| {abs(ref[name]).max():.3e} m; largest difference "
          f"before 1.3 s {data['difference'][~late].max():.2e} m, after {data['difference'][late].max():.2e} m; "
          f"the difference first exceeds {parting_text(data['parted_at'], ex.times[-1])}")
    print(f"wrote {path}")


def main(out_dir="convergence"):
    os.makedirs(out_dir, exist_ok=True)
    mesh_figure(pendulum_mesh_study(), ("angle", "tip_deflection"), "pendulum",
                os.path.join(out_dir, "pendulum_mesh.png"))
    mesh_figure(rod_mesh_study(), ("crank_angle", "slider_x", "rod_midpoint_deflection"),
                "slider-crank eq. 46, rod mesh", os.path.join(out_dir, "rod_mesh.png"))
    cantilever_figure(cantilever_study(), os.path.join(out_dir, "cantilever_mesh.png"))
    parting_figure(parting_study(), os.path.join(out_dir, "eq45_parting.png"))


if __name__ == "__main__":
    main(*sys.argv[1:])
