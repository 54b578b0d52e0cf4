"""Where a converged solution's error bar comes from: the time part and the mesh part, apart.

    python benchmarks/bar_sources.py [CASE ...] [--meshes 1,2,4] [--out bar_sources.csv]

For each converge case (default: the pendulum and the slider-crank with eq. 46), on the reference
engine (the paper's element):

- the time part: generalized-alpha at the ladder's steps on the case's own mesh, against DOP853 at
  a relative tolerance of 1e-9 on the same mesh (its own error measured by the difference to
  1e-7): the largest error of each output over its peak, and the observed order of the halvings;
- the mesh part with no time error: DOP853 at 1e-7 on the mesh factors given, the differences of
  successive meshes and their observed orders.

So it shows, per case and output, whether the step or the mesh limits its ladder and at what order
each converges (docs/accuracy.md "What limits a bar").  The DOP853 runs on fine meshes are long
(explicit: its steps shrink like the elements squared; the eq. 46 case at mesh x4 takes about
10 minutes of one core).  Writes one row per (case, output) as CSV and prints them.
"""
import argparse
import math
import sys

import numpy as np

from ancf_models import simulate
from ancf_models.engines import engine_profile
from ancf_models.problems.ladders import converge_case
from ancf_models.runtime.atomic import write_csv

ENGINE = "reference"


def _histories(spec, case, **kwargs) -> dict:
    """The outputs of one reference run of ``spec`` over the case's span."""
    run = simulate(spec, ENGINE, t_end=case.t_end, sample=case.sample, **kwargs)
    return {name: np.asarray(run[name]) for name in run.outputs}, run.solve_time


def _adaptive(rtol: float) -> dict:
    return {"options": engine_profile(ENGINE).adaptive(rtol)}


def _orders(differences) -> list:
    return [math.log2(a / b) if a > 0 and b > 0 else math.nan for a, b in zip(differences, differences[1:])]


def sources(name: str, meshes) -> list:
    """The rows of case ``name``: per output, the time part and the mesh part (see the module)."""
    case = converge_case(name)
    spec = case.specification()
    truth, truth_time = _histories(spec, case, **_adaptive(1e-9))
    check, _ = _histories(spec, case, **_adaptive(1e-7))
    steps = case.ladder.steps
    alpha = [_histories(spec, case, step=h, newton_tolerance=case.ladder.newton_tolerance) for h in steps]
    profile = engine_profile(ENGINE)
    mesh_runs = []
    for factor in meshes:
        model, kwargs = profile.discretised(spec, factor, _adaptive(1e-7))
        mesh_runs.append(_histories(model, case, **kwargs))
    rows = []
    for output, exact in truth.items():
        peak = float(np.abs(exact).max())
        time_errors = [float(np.abs(run[output] - exact).max()) for run, _ in alpha]
        mesh_differences = [float(np.abs(b[output] - a[output]).max())
                            for (a, _), (b, _) in zip(mesh_runs, mesh_runs[1:])]
        rows.append({"case": name, "output": output, "peak": peak,
                     "dop853_error": float(np.abs(check[output] - exact).max()) / peak,
                     "dop853_time_s": truth_time,
                     "steps": " ".join(f"{h:g}" for h in steps),
                     "alpha_errors": " ".join(f"{e / peak:.3g}" for e in time_errors),
                     "alpha_orders": " ".join(f"{p:.2f}" for p in _orders(time_errors)),
                     "alpha_time_s": " ".join(f"{t:.1f}" for _, t in alpha),
                     "meshes": " ".join(f"x{m}" for m in meshes),
                     "mesh_differences": " ".join(f"{d / peak:.3g}" for d in mesh_differences),
                     "mesh_orders": " ".join(f"{p:.2f}" for p in _orders(mesh_differences)),
                     "mesh_time_s": " ".join(f"{t:.1f}" for _, t in mesh_runs)})
    return rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("case", nargs="*", default=["pendulum", "slider-crank-eq46"])
    parser.add_argument("--meshes", default="1,2,4", help="mesh factors of the mesh part (default 1,2,4)")
    parser.add_argument("--out", default="bar_sources.csv")
    args = parser.parse_args(argv)
    meshes = [int(m) for m in args.meshes.split(",")]
    rows = [row for name in args.case for row in sources(name, meshes)]
    write_csv(args.out, list(rows[0]), [list(r.values()) for r in rows])
    for r in rows:
        print(f"{r['case']} {r['output']}: DOP853 at 1e-7 off by {r['dop853_error']:.2g} of peak; "
              f"generalized-alpha at {r['steps']} s off by {r['alpha_errors']} (orders {r['alpha_orders']}); "
              f"mesh {r['meshes']} differences {r['mesh_differences']} (orders {r['mesh_orders']})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
