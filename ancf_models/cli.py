"""Command line: ``python -m ancf_models validate | run | static | stress | bench ...``.

Bad input is reported as one line on stderr with exit status 2; a failed
simulation as one line with exit status 1.
"""
from __future__ import annotations

import argparse
import dataclasses
import importlib
import sys
import time

from . import checks
from .api import simulate, solve_static
from .errors import SimulationError
from .engines import ENGINES
from .scenarios import MODELS, MOMENT_LAWS, STATIC_MODELS, make_model
from .specs import parse_assignment, with_fields


#: Modules that add further sub-commands: each has ``register(subparsers)``,
#: which adds its parser with ``set_defaults(handler=...)``; a handler takes the
#: parsed arguments and returns the exit status, raising ValueError for bad input.
COMMAND_MODULES = ("ancf_models.stress", "ancf_models.benchmark")


class _Parser(argparse.ArgumentParser):
    """argparse that raises ValueError instead of exiting, so that errors share one path."""

    def error(self, message):
        raise ValueError(message)


def _spec(args, registry):
    checks.one_of("model", args.model, tuple(registry))
    checks.one_of("engine", args.engine, tuple(ENGINES))
    assignments = dict(parse_assignment(text) for text in args.set)
    spec = make_model(args.model)
    if getattr(args, "moment", None) is not None:
        checks.one_of("--moment", args.moment, MOMENT_LAWS)
        if "moment" not in spec.__dataclass_fields__:
            raise ValueError(f"--moment: model {args.model!r} has no driving moment")
        spec = dataclasses.replace(spec, moment=args.moment)
    return with_fields(spec, assignments)


def _run(args) -> int:
    spec = _spec(args, MODELS)
    if args.output:
        checks.writable_file("--output", args.output)
    if args.plot:
        checks.writable_file("--plot", args.plot)
    result = simulate(spec, engine=args.engine, t_end=args.t_end, step=args.step, sample=args.sample)
    if args.output:
        result.write_csv(args.output)
    else:
        print(result.summary())
    if args.plot:
        from .plotting import plot_outputs
        plot_outputs(result, args.plot, title=f"{args.model} ({result.engine})")
    return 0


def _static(args) -> int:
    spec = _spec(args, STATIC_MODELS)
    if args.output:
        checks.writable_file("--output", args.output)
    result = solve_static(spec, engine=args.engine, load_steps=args.load_steps)
    if args.output:
        result.write_csv(args.output)
    else:
        print(result.summary())
    return 0


def _validate(args) -> int:
    from .validation import format_table, validate

    checks.output_folder("--out", args.out)
    start = time.perf_counter()

    def progress(done, total, case):
        print(f"[{done}/{total}] {case.label} done ({time.perf_counter() - start:.1f} s)", file=sys.stderr)

    print("running 3 benchmarks on 2 engines ...", file=sys.stderr)
    rows, passed = validate(args.out, progress=progress)
    print(format_table(rows))
    print(f"figures and data in {args.out}/; {'all within tolerance' if passed else 'TOLERANCE EXCEEDED'}")
    return 0 if passed else 1


def _common(sub, models) -> None:
    sub.add_argument("model", help=f"one of: {', '.join(models)}")
    sub.add_argument("--engine", default="exudyn", help=f"one of: {', '.join(ENGINES)} (default exudyn)")
    sub.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                     help="change a specification field, e.g. elements=20 or rod.youngs_modulus=1e8")
    sub.add_argument("--output", help="write the outputs to this CSV file")


def parser() -> argparse.ArgumentParser:
    """The command-line parser."""
    top = _Parser(prog="python -m ancf_models",
                  description="ANCF flexible-beam benchmarks in Exudyn, cross-checked by a NumPy reference engine.")
    commands = top.add_subparsers(dest="command", required=True, parser_class=_Parser)
    run = commands.add_parser("run", help="simulate a benchmark and write or summarise its outputs")
    _common(run, MODELS)
    run.add_argument("--moment", help=f"slider-crank driving moment: {', '.join(MOMENT_LAWS)} (default eq45)")
    run.add_argument("--t-end", type=float, help="end time (s); default: the model's")
    run.add_argument("--step", type=float, help="time step (s)")
    run.add_argument("--sample", type=float, help="sample interval (s), default 1e-3")
    run.add_argument("--plot", help="draw the outputs to this PNG file")
    run.set_defaults(handler=_run)
    static = commands.add_parser("static", help="static equilibrium with load stepping, the load path")
    _common(static, STATIC_MODELS)
    static.add_argument("--load-steps", type=int, default=10, help="equal load increments (default 10)")
    static.set_defaults(handler=_static)
    check = commands.add_parser("validate", help="both engines on the paper's benchmarks: differences, figures")
    check.add_argument("--out", default="validation", help="folder for figures and CSV data (default validation/)")
    check.set_defaults(handler=_validate)
    for module in COMMAND_MODULES:
        importlib.import_module(module).register(commands)
    return top


def main(argv=None) -> int:
    """Run the command line; returns the exit status."""
    try:
        args = parser().parse_args(argv)
        return args.handler(args)
    except ValueError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    except SimulationError as error:
        print(f"error: {error}", file=sys.stderr)
        return 1
