"""Solver wall time of the reference engine against Exudyn, same models, same steps, same run.

Usage: ``python benchmarks/reference_vs_exudyn.py [--repeat N] [--steps 1e-3 2.5e-4]``.
Runs the two engines alternately, N times each per model and step, and prints
the best and the median ``solve_time`` (s) of each, the ratio of the best
times (the target of issue 3: at most 2) and the Newton iterations per step.
Times are the solvers' own (``Result.solve_time``), model building excluded.
The machine may be shared: compare the two engines only within one run.
"""
from __future__ import annotations

import argparse
import statistics

import ancf_models as am
from ancf_models.scenarios import Pendulum, SliderCrank

#: Model name -> (specification, end time in s).
MODELS = {"pendulum": (Pendulum(), 1.0), "slider-crank eq46": (SliderCrank(moment="eq46"), 2.0),
          "slider-crank eq45": (SliderCrank(moment="eq45"), 1.2)}
ENGINES = ("exudyn", "reference")


def timed_runs(spec, t_end, step, repeat):
    """``{engine: [Result, ...]}``, the engines run alternately ``repeat`` times each."""
    runs = {engine: [] for engine in ENGINES}
    for _ in range(repeat):
        for engine in ENGINES:
            runs[engine].append(am.simulate(spec, engine=engine, step=step, t_end=t_end))
    return runs


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--steps", type=float, nargs="+", default=[1e-3, 2.5e-4])
    parser.add_argument("--models", nargs="+", default=list(MODELS), choices=list(MODELS))
    args = parser.parse_args(argv)
    print(f"{'model':18s} {'step':>7s} {'exudyn s':>9s} {'(median)':>9s} {'ref s':>8s} {'(median)':>9s} "
          f"{'ratio':>6s} {'it/step exu':>11s} {'ref':>5s}")
    for name in args.models:
        spec, t_end = MODELS[name]
        for step in args.steps:
            runs = timed_runs(spec, t_end, step, args.repeat)
            best = {e: min(r.solve_time for r in runs[e]) for e in ENGINES}
            median = {e: statistics.median(r.solve_time for r in runs[e]) for e in ENGINES}
            its = {e: runs[e][0].newton_iterations / runs[e][0].steps for e in ENGINES}
            print(f"{name:18s} {step:7.2g} {best['exudyn']:9.4f} {median['exudyn']:9.4f} "
                  f"{best['reference']:8.4f} {median['reference']:9.4f} "
                  f"{best['reference'] / best['exudyn']:6.2f} {its['exudyn']:11.2f} {its['reference']:5.2f}")


if __name__ == "__main__":
    main()
