"""Reproduce the analogues of the paper's Figures 4, 5 and 7-10 with both engines.

    python examples/paper_figures.py [OUT_DIR]

Each figure shows the Exudyn engine and the reference engine (the paper's own
element) on the same axes, with their difference beneath.  The paper compares
the ANCF with the floating frame of reference formulation; here the two
curves are two ANCF implementations with different strain measures.
"""
import os
import sys

from ancf_models.reports.figures import plot_comparison
from ancf_models.problems.paper import Pendulum, SliderCrank
from ancf_models.studies.sweeps import Case, run_cases

STEP = 2.5e-4
FIGURES = [  # (file, case index, output, title)
    ("fig4_pendulum_angle.png", 0, "angle", "Fig. 4: angular orientation of the pendulum"),
    ("fig5_pendulum_tip_deflection.png", 0, "tip_deflection", "Fig. 5: transverse deformation of the tip"),
    ("fig7_slider_eq45.png", 1, "slider_x", "Fig. 7: slider position, moment eq. 45"),
    ("fig8_slider_eq46.png", 2, "slider_x", "Fig. 8: slider position, moment eq. 46"),
    ("fig9_rod_midpoint_eq45.png", 1, "rod_midpoint_deflection", "Fig. 9: rod mid-point deformation, eq. 45"),
    ("fig10_rod_midpoint_eq46.png", 2, "rod_midpoint_deflection", "Fig. 10: rod mid-point deformation, eq. 46"),
]


def main(out_dir: str = "paper_figures") -> None:
    os.makedirs(out_dir, exist_ok=True)
    specs = [Pendulum(), SliderCrank(moment="eq45"), SliderCrank(moment="eq46")]
    cases = [Case(spec, engine, dict(step=STEP)) for spec in specs for engine in ("exudyn", "reference")]
    results = run_cases(cases, progress=lambda done, total, case: print(f"{done}/{total} runs done"))
    for name, index, output, title in FIGURES:
        exudyn_result, reference_result = results[2 * index], results[2 * index + 1]
        plot_comparison(exudyn_result, reference_result, os.path.join(out_dir, name), title, names=[output])
        print(f"wrote {os.path.join(out_dir, name)}")


if __name__ == "__main__":
    main(*sys.argv[1:])
