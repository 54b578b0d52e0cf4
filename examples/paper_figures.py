"""Reproduce the analogues of the paper's Figures 4, 5 and 7-10: ANCF against FFR.

    python examples/paper_figures.py [OUT_DIR] [STEP]

As in the paper, each figure shows the absolute nodal coordinate formulation
(the reference engine, the paper's own element of eq. 14, and Exudyn's
ANCFCable2D) and the floating frame of reference formulation (the FFR
engine with the paper's modes: geometric stiffening, and linear as in the
paper), with their differences from the reference engine beneath.
"""
import dataclasses
import os
import sys

from ancf_models.problems.paper import Pendulum, SliderCrank
from ancf_models.reports.figures import plot_comparison
from ancf_models.reports.shapes import draw_shapes
from ancf_models.studies.sweeps import Case, run_cases

#: The default step (s), that of ``validate``.
STEP = 2.5e-4
#: (label, engine, options): the curves of every figure, the reference first.
CURVES = (("reference", "reference", {}), ("exudyn", "exudyn", {}), ("ffr", "ffr", {}),
          ("ffr linear", "ffr", {"stiffening": "none"}))
FIGURES = [  # (file, spec index, output, title)
    ("fig4_pendulum_angle.png", 0, "angle", "Fig. 4: angular orientation of the pendulum"),
    ("fig5_pendulum_tip_deflection.png", 0, "tip_deflection", "Fig. 5: transverse deformation of the tip"),
    ("fig7_slider_eq45.png", 1, "slider_x", "Fig. 7: slider position, moment eq. 45"),
    ("fig8_slider_eq46.png", 2, "slider_x", "Fig. 8: slider position, moment eq. 46"),
    ("fig9_rod_midpoint_eq45.png", 1, "rod_midpoint_deflection", "Fig. 9: rod mid-point deformation, eq. 45"),
    ("fig10_rod_midpoint_eq46.png", 2, "rod_midpoint_deflection", "Fig. 10: rod mid-point deformation, eq. 46"),
]


def main(out_dir: str = "paper_figures", step: str = str(STEP)) -> None:
    os.makedirs(out_dir, exist_ok=True)
    specs = [Pendulum(), SliderCrank(moment="eq45"), SliderCrank(moment="eq46")]
    cases = [Case(spec, engine, dict(step=float(step), options=options, all_nodes=True))
             for spec in specs for _, engine, options in CURVES]
    results = run_cases(cases, progress=lambda done, total, case: print(f"{done}/{total} runs done"))
    labelled = [dataclasses.replace(r, engine=CURVES[k % len(CURVES)][0]) for k, r in enumerate(results)]
    for name, index, output, title in FIGURES:
        curves = labelled[len(CURVES) * index:len(CURVES) * (index + 1)]
        plot_comparison(curves, os.path.join(out_dir, name), title, names=[output])
        print(f"wrote {os.path.join(out_dir, name)}")
    # the slider-crank at large deformation (eq. 45), as a picture would show it: ANCF and FFR
    for k, (label, _, _) in enumerate(CURVES[:3:2]):
        name = f"slider_crank_eq45_configurations_{label}.png"
        draw_shapes(specs[1].mechanism(), labelled[len(CURVES) + 2 * k], os.path.join(out_dir, name),
                    title="slider-crank, eq. 45")
        print(f"wrote {os.path.join(out_dir, name)}")


if __name__ == "__main__":
    main(*sys.argv[1:])
