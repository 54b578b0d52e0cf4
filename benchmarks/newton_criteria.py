"""The Exudyn engine's Newton criteria on the paper's cases (docs/limits.md, "Newton's criterion").

    python benchmarks/newton_criteria.py [--repeats N]

For the pendulum and the slider-crank (eq. 45, eq. 46) at the default step: Newton iterations
and Jacobian evaluations per step, the solver's time (the minimum over ``--repeats`` runs, the
settings interleaved so that they share the machine's load) relative to Exudyn's own criterion,
and the largest difference of the main angle (rad) from Newton converged to 1e-10 at the same
step (the increment criterion, the Jacobian at every step).
"""
import argparse
import sys

import numpy as np

from ancf_models import Pendulum, SliderCrank, simulate

CASES = {"pendulum": (Pendulum(), "angle"), "slider-crank eq45": (SliderCrank(moment="eq45"), "crank_angle"),
         "slider-crank eq46": (SliderCrank(moment="eq46"), "crank_angle")}
INCREMENT_STEP = {"newton_residual": "increment", "jacobian_update": "step"}
SETTINGS = {"increment, Jacobian every step (default before)": INCREMENT_STEP,
            "increment, Jacobian kept": {"newton_residual": "increment", "jacobian_update": "contraction"},
            "Exudyn's own (force, contraction)": {"newton_residual": "force", "jacobian_update": "contraction"},
            "auto (default)": {}}
OWN = "Exudyn's own (force, contraction)"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args(argv)
    print("| case | settings | iterations/step | Jacobians/step | time / Exudyn's own | Newton error (rad) |")
    print("|---|---|---|---|---|---|")
    for case, (spec, output) in CASES.items():
        tight = simulate(spec, newton_tolerance=1e-10, options=INCREMENT_STEP)[output]
        best, runs = {}, {}
        for _ in range(args.repeats):
            for name, options in SETTINGS.items():
                result = simulate(spec, options=options)
                runs[name] = result
                best[name] = min(best.get(name, np.inf), result.solve_time)
        for name, result in runs.items():
            print(f"| {case} | {name} | {result.newton_iterations / result.steps:.2f} | "
                  f"{result.info['jacobians'] / result.steps:.3f} | {best[name] / best[OWN]:.2f} | "
                  f"{np.abs(result[output] - tight).max():.1e} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
