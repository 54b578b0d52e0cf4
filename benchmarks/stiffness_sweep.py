"""Young's modulus from 1e5 to 1e15 N/m^2 at the default step on every engine (docs/limits.md).

    python benchmarks/stiffness_sweep.py [--engine NAME ...] [--option NAME=VALUE ...] [--step H] [--json FILE]

The pendulum, the slider-crank (eq. 45, crank and rod both at E) and the four-bar of
``examples/four_bar.toml`` (every beam at E) run for each decade of E.  Each run is
compared with the rigid-body limit of the same mechanism (:mod:`ancf_models.problems.rigid`,
integrated independently) and with the reference engine at the same E: the largest
difference over time of the main angle (the pendulum's angle, the crank angle).  A run
that fails is shown as the time it reached.  Prints one table per model; ``--json``
also writes every number.
"""
import argparse
import dataclasses
import json
import os
import sys

import numpy as np

from ancf_models import Pendulum, SliderCrank
from ancf_models.model.mechanism_files import read_model
from ancf_models.problems.rigid import rigid_outputs
from ancf_models.studies.sweeps import Case, run_tolerant

MODULI = [10.0 ** k for k in range(5, 16)]
HERE = os.path.dirname(os.path.abspath(__file__))
FOUR_BAR = os.path.join(HERE, os.pardir, "examples", "four_bar.toml")
#: model name -> (specification at E, the output compared)
MODELS = {
    "pendulum": (lambda e: Pendulum(youngs_modulus=e), "angle"),
    "slider-crank": (lambda e: SliderCrank(crank=dataclasses.replace(SliderCrank().crank, youngs_modulus=e),
                                           rod=dataclasses.replace(SliderCrank().rod, youngs_modulus=e)),
                     "crank_angle"),
    "four-bar": (lambda e: read_model(FOUR_BAR, [f"beams.{b}.youngs_modulus={e!r}" for b in ("crank", "coupler",
                                                                                              "rocker")]),
                 "crank_angle"),
}


def _option(text):
    name, _, value = text.partition("=")
    if value.lower() in ("true", "false"):
        return name, value.lower() == "true"
    for kind in (int, float):
        try:
            return name, kind(value)
        except ValueError:
            pass
    return name, value


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--engine", action="append", default=None)
    parser.add_argument("--option", action="append", default=[], help="an option of the first engine named")
    parser.add_argument("--step", type=float, default=None)
    parser.add_argument("--model", action="append", default=None)
    parser.add_argument("--json")
    args = parser.parse_args(argv)
    engines = args.engine or ["exudyn", "reference", "ffr"]
    options = dict(_option(text) for text in args.option)
    models = args.model or list(MODELS)
    cases, keys = [], []
    for model in models:
        make, _ = MODELS[model]
        for e in MODULI:
            for k, engine in enumerate(dict.fromkeys(engines + ["reference"])):
                settings = {"step": args.step} if args.step else {}
                if k == 0 and options:
                    settings["options"] = options
                cases.append(Case(make(e), engine, settings, label=f"{model} E={e:g} {engine}"))
                keys.append((model, e, engine))
    outcomes = dict(zip(keys, run_tolerant(cases, progress=lambda d, n, c: print(f"[{d}/{n}] {c.label}",
                                                                                    file=sys.stderr))))
    record = []
    for model in models:
        make, output = MODELS[model]
        print(f"\n{model}: largest difference of {output} (rad) over time; 'fails t' where a run failed")
        print("| E (N/m^2) | rigid final | " + " | ".join(f"{e} final | {e} - rigid | {e} - reference"
                                                         for e in engines) + " |")
        for e in MODULI:
            ref = outcomes[model, e, "reference"]
            times = None
            for engine in engines:
                if outcomes[model, e, engine].ok:
                    times = outcomes[model, e, engine].result.times
                    break
            if times is None:
                times = np.linspace(0.0, make(e).default_t_end, 11)
            rigid = rigid_outputs(make(e).mechanism(), times)[output]
            cells = [f"{e:.0e}", f"{rigid[-1]:.4f}"]
            for engine in engines:
                outcome = outcomes[model, e, engine]
                row = {"model": model, "E": e, "engine": engine, "ok": outcome.ok}
                if outcome.ok:
                    values = outcome.result[output]
                    row.update(final=float(values[-1]), rigid=float(np.abs(values - rigid).max()),
                               newton=outcome.result.newton_iterations)
                    versus = (f"{np.abs(values - ref.result[output]).max():.1e}" if ref.ok else "-")
                    cells += [f"{values[-1]:.4f}", f"{row['rigid']:.1e}", versus]
                else:
                    row.update(time=outcome.time, cause=outcome.cause)
                    cells += [f"fails {outcome.time:.3g}", "", ""]
                record.append(row)
            print("| " + " | ".join(cells) + " |")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(record, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
