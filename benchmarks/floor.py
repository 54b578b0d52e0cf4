"""The floor beside every time (docs/performance.md, "The floor of a step").

    python benchmarks/floor.py [--repeats N]

For the paper's cases (the pendulum, the slider-crank with eq. 45 and eq. 46) and the four-bar of
``examples/four_bar.toml``, every engine with the package's defaults (h = 1 ms, the case's span):
the flops one step needs by the engine's formulation (:mod:`ancf_models.studies.bench.floor`), by
part, its time at this machine's dense rate, the measured solve time per step (the least over
``--repeats`` runs, the engines interleaved so that they share the machine's load) and their ratio;
then the rate's range over the rounds and what one small NumPy call costs here.
"""
import argparse
import pathlib
import time

import numpy as np

from ancf_models import simulate
from ancf_models.model.mechanism_files import read_model
from ancf_models.problems.cases import case as named_case
from ancf_models.studies.bench.floor import attainable_rate, floor_time, step_floor

ENGINES = ("exudyn", "reference", "ffr")
FOUR_BAR = pathlib.Path(__file__).resolve().parents[1] / "examples" / "four_bar.toml"
CASES = {**{shown: (named_case(name).spec, named_case(name).t_end) for shown, name in (
    ("pendulum", "pendulum"), ("slider-crank eq45", "slider-crank-eq45"), ("slider-crank eq46", "slider-crank-eq46"))},
    "four-bar": (read_model(FOUR_BAR).model, 1.0)}


def call_cost(repeats: int = 20000) -> dict:
    """Seconds per call of three small NumPy operations (15 entries): a matrix-vector product,
    an in-place multiply and a fancy-indexed gather, the least of three rounds."""
    a, x, out, index = np.ones((15, 15)), np.ones(15), np.empty(15), np.arange(15)[::-1].copy()
    calls = {"dot 15x15 @ 15": lambda: np.dot(a, x, out=out), "multiply 15, out=": lambda: np.multiply(x, x, out=out),
             "take 15": lambda: x[index]}
    cost = {}
    for name, call in calls.items():
        best = float("inf")
        for _ in range(3):
            start = time.perf_counter()
            for _ in range(repeats):
                call()
            best = min(best, (time.perf_counter() - start) / repeats)
        cost[name] = best
    return cost


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args(argv)
    rates, rows = [], []
    for case, (spec, t_end) in CASES.items():
        best, floors = {}, {}
        for _ in range(args.repeats):
            for engine in ENGINES:
                result = simulate(spec, engine, t_end=t_end)
                best[engine] = min(best.get(engine, float("inf")), result.solve_time / result.steps)
                floors[engine] = step_floor(result)
            rates.append(attainable_rate())
        rows += [(case, engine, floors[engine], best[engine]) for engine in ENGINES]
    rate = float(np.median(rates))
    print(f"dense rate (64 x 64 products): median {rate / 1e9:.3g} Gflop/s, range {min(rates) / 1e9:.3g}-"
          f"{max(rates) / 1e9:.3g} over {len(rates)} rounds; the floor's times at the median")
    print("| case | engine | unknowns (solver) | residual | iteration matrix | solve | flops/step | floor µs/step "
          "| measured µs/step | measured / floor | residuals, matrices, factorisations per step |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for case, engine, found, measured in rows:
        floor = floor_time(found["total"], rate)
        per = found["per_step"]
        print(f"| {case} | {engine} | {found['unknowns']} ({found['solver']}) | "
              + " | ".join(f"{found['flops'][p]:,.0f}" for p in ("residual", "iteration_matrix", "solve"))
              + f" | {found['total']:,.0f} | {1e6 * floor:.2f} | {1e6 * measured:.1f} | {measured / floor:,.0f} | "
              f"{per['residuals']:.2f}, {per['matrices'] + per['turns']:.2f}, {per['factorisations']:.2f} |")
    print("NumPy per call: " + ", ".join(f"{name} {1e6 * s:.2f} µs" for name, s in call_cost().items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
