"""The spin-up beam of Kane, Ryan & Banerjee (1987) on every engine and variant.

    python examples/spin_up_beam.py [OUT_DIR] [ELEMENTS]

Draws ``spin_up_tip_deflection.png`` (the tip's deflection in the hub frame
against time, 0-20 s: both ANCF engines and the FFR with geometric
stiffening), ``spin_up_linear_ffr.png`` (the paper's linear FFR, which
diverges once the spin passes the first bending frequency, drawn up to just
before), ``spin_up_axial.png`` (the tip's axial displacement: the foreshortening,
and the centrifugal stretch that the FFR's axially rigid beams lack) and ``spin_up_shapes.png``
(the beam at eleven instants) into OUT_DIR (default ``spin_up/``), saying where,
and prints the differences that docs/spin-up.md quotes.
"""
import dataclasses
import os
import sys

from ancf_models import SimulationError, SpinUpBeam, simulate
from ancf_models.accuracy import metrics
from ancf_models.reports.figures import plot_comparison
from ancf_models.reports.shapes import draw_shapes
from ancf_models.studies.sweeps import Case, run_cases

#: (label, engine, options) of the curves, the reference engine first.
CURVES = (("reference", "reference", {}), ("exudyn", "exudyn", {}), ("ffr", "ffr", {}),
          ("ffr linear", "ffr", {"stiffening": "none"}))


def main(out_dir="spin_up", elements="10"):
    os.makedirs(out_dir, exist_ok=True)
    spec = SpinUpBeam(elements=int(elements))
    try:
        simulate(spec, "ffr", options={"stiffening": "none"})
        diverged = spec.default_t_end
    except SimulationError as error:
        diverged = error.time
        print(f"linear FFR: {error.cause} at t = {error.time:.3g} s")
    t_end = round(diverged - 0.2, 1)
    cases = [Case(spec, engine, {"options": options, "t_end": t_end if label == "ffr linear" else spec.default_t_end,
                                 "all_nodes": True}) for label, engine, options in CURVES]
    results = [dataclasses.replace(r, engine=label) for (label, _, _), r in zip(CURVES, run_cases(cases))]
    reference = results[0]
    for r in results[1:3]:
        print(f"{r.engine}: largest difference from the reference engine: " + ", ".join(
            f"{n} {metrics.max_difference(r[n], reference[n]):.3g} {r.units[n]} "
            f"({metrics.max_difference(r[n], reference[n]) / metrics.peak(reference[n]):.2%} of peak)"
            for n in r.outputs))
    linear = results[-1]
    shortened = dataclasses.replace(reference, times=linear.times,
                                    outputs={n: v[:len(linear.times)] for n, v in reference.outputs.items()})
    figures = {
        "spin_up_tip_deflection.png": (results[:3], f"spin-up beam, {spec.elements} elements: tip deflection in "
                                                    f"the hub frame", "tip_deflection"),
        "spin_up_linear_ffr.png": ([shortened, linear], f"spin-up beam: linear FFR, up to its divergence at "
                                                        f"{diverged:.3g} s", "tip_deflection"),
        "spin_up_axial.png": (results[:3], "spin-up beam: the tip's axial displacement", "tip_axial_displacement"),
    }
    for name, (curves, title, output) in figures.items():
        plot_comparison(curves, os.path.join(out_dir, name), title, names=[output])
        print(f"wrote {os.path.join(out_dir, name)}")
    # the beam at a few instants of the spin-up (reference engine, true scale)
    draw_shapes(spec.mechanism(), reference, os.path.join(out_dir, "spin_up_shapes.png"), instants=11,
                title="spin-up beam")
    print(f"wrote {os.path.join(out_dir, 'spin_up_shapes.png')}")


if __name__ == "__main__":
    main(*sys.argv[1:])
