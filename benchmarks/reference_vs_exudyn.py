"""Solver wall time of the reference engine against Exudyn, same models, same steps, same run.

Usage: ``python benchmarks/reference_vs_exudyn.py [--repeat N] [--steps 1e-3 2.5e-4]``.
Prints, per model and step, the best ``solve_time`` (s) of N runs of each
engine, their ratio, and the Newton iterations per step.  Times are the
solver's own (``Result.solve_time``), model building excluded.
"""
from __future__ import annotations

import argparse

import ancf_models as am
from ancf_models.scenarios import Pendulum, SliderCrank

MODELS = {"pendulum": Pendulum(), "slider-crank eq46": SliderCrank(moment="eq46")}


def best_run(spec, engine, step, repeat):
    """The run with the smallest solve time of ``repeat`` runs."""
    runs = [am.simulate(spec, engine=engine, step=step) for _ in range(repeat)]
    return min(runs, key=lambda r: r.solve_time)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--steps", type=float, nargs="+", default=[1e-3, 2.5e-4])
    args = parser.parse_args(argv)
    print(f"{'model':20s} {'step':>8s} {'exudyn s':>9s} {'ref s':>9s} {'ratio':>6s} {'it/step exu':>11s} {'ref':>5s}")
    for name, spec in MODELS.items():
        for step in args.steps:
            exu = best_run(spec, "exudyn", step, args.repeat)
            ref = best_run(spec, "reference", step, args.repeat)
            print(f"{name:20s} {step:8.2g} {exu.solve_time:9.4f} {ref.solve_time:9.4f} "
                  f"{ref.solve_time / exu.solve_time:6.2f} {exu.newton_iterations / exu.steps:11.2f} "
                  f"{ref.newton_iterations / ref.steps:5.2f}")


if __name__ == "__main__":
    main()
