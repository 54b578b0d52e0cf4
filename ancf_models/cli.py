"""Command line: ``python -m ancf_models validate | run | static | stress | bench ...``.

Thin: each command parses its arguments, calls a study (:mod:`ancf_models.studies`)
or :func:`~ancf_models.simulate`, and hands the result to a report
(:mod:`ancf_models.reports`).  Bad input is reported as one line on stderr with
exit status 2; a failed simulation as one line with exit status 1; an interrupt
(Ctrl-C) as one line, "interrupted", with exit status 130; SIGTERM as "terminated", 143.
A file that cannot be written is bad input (status 2) when found before the simulation
(the output's folder missing or read-only, the output a folder), else one line naming the
file and the system's reason, with status 1 (a full disk, a folder made read-only meanwhile).
"""
from __future__ import annotations

import argparse
import dataclasses
import os
import re
import signal
import sys
import textwrap

from . import folders, interrupts, progress
from .api import simulate, solve_static
from .engines import DEFAULT_ENGINE, ENGINES, engine_name
from .errors import SimulationError
from .model import checks
from .model.specification import mechanism_of
from .problems.cases import BENCHMARK_NAMES, CASE_NAMES, CASES
from .problems.catalog import MODELS, STATIC_MODELS, make_model
from .problems.fields import parse_assignment, with_fields
from .problems.paper import MOMENT_LAWS, SliderCrank
from .settings import DEFAULT_SAMPLE, DEFAULT_STEP

#: The file in a sweeping command's --out folder recording its finished cases, until the command completes.
JOURNAL = "journal.pickle"
#: The installed command's name, which its usage line shows (``python -m ancf_models`` shows its own).
PROG = "ancf-models"
#: A negative number as a value (argparse's own pattern misses ``-1e-3``).
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|nan)$", re.IGNORECASE)


class _Formatter(argparse.HelpFormatter):
    """Help wrapped between words only: a name with hyphens (``hub-beam``) is never split at one."""

    def _split_lines(self, text, width):
        return textwrap.wrap(" ".join(text.split()), width, break_on_hyphens=False)

    def _fill_text(self, text, width, indent):
        return textwrap.fill(" ".join(text.split()), width, initial_indent=indent, subsequent_indent=indent,
                             break_on_hyphens=False)


class _Parser(argparse.ArgumentParser):
    """argparse that raises ValueError instead of exiting, so that errors share one path, that
    takes a negative number in any notation (``--step -1e-3``) as a value, not as an option, and
    that wraps its help between words (:class:`_Formatter`)."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", _Formatter)
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message):
        raise ValueError(message)


def _spec(args, registry, moment=None):
    checks.one_of("model", args.model, tuple(registry))
    engine_name(args.engine)
    assignments = dict(parse_assignment(text) for text in args.set)
    spec = make_model(args.model)
    if moment is not None:
        checks.one_of("--moment", moment, MOMENT_LAWS)
        if not isinstance(spec, SliderCrank):
            raise ValueError(f"--moment: model {args.model!r} has no driving moment")
        spec = dataclasses.replace(spec, moment=moment)
    return with_fields(spec, assignments)


def _option_value(text: str):
    """An option's value from the command line: true/false, an integer, a number, else the text."""
    lowered = text.lower()
    if lowered in ("true", "false"):
        return lowered == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def _options(texts) -> dict:
    """Engine options from ``--option NAME=VALUE`` texts; ``NAME.KEY=VALUE`` sets one entry of
    a dict-valued option (e.g. ``modes.rod=5``).  The engine checks names and values."""
    options: dict = {}
    for text in texts:
        name, sep, value = text.partition("=")
        name, value = name.strip(), value.strip()
        if not sep or not name or not value:
            raise ValueError(f"--option expects NAME=VALUE, got {checks.shown(text)}")
        key, dot, entry = name.partition(".")
        if dot:
            if not isinstance(options.setdefault(key, {}), dict):
                raise ValueError(f"--option {name}: {key} is already given a single value")
            options[key][entry] = _option_value(value)
        elif isinstance(options.get(key), dict):
            raise ValueError(f"--option {name}: {key} is already given per entry")
        else:
            options[key] = _option_value(value)
    return options


def _model_file(args):
    """The mechanism file ``args.model`` (``*.toml``) with ``--set`` applied to its key paths."""
    engine_name(args.engine)
    if not os.path.isfile(args.model):
        raise ValueError(f"model: no file {checks.shown(args.model, checks.PATH_SHOWN)}")
    if args.moment is not None:
        raise ValueError("--moment: a mechanism file has its own loads (change one with --set loads[0].law=...)")
    from .model.files import read_model

    try:
        model = read_model(args.model, args.set)
    except OSError as error:
        raise ValueError(f"model: cannot read {checks.shown(args.model, checks.PATH_SHOWN)}: "
                         f"{error.strerror or error}") from None
    if args.t_end is None and model.default_t_end is None:
        raise ValueError(f"{args.model}: no end time: give --t-end T, or put t_end = T under [run] in the file")
    return model


def _check_output(path) -> None:
    """ValueError unless the CSV ``path`` and its record (``path.json``) can be written."""
    from .provenance import record_path

    for file in (path, record_path(path)):
        folders.writable_file("--output", file)


def _run(args) -> int:
    spec = _model_file(args) if args.model.endswith(".toml") else _spec(args, MODELS, args.moment)
    if args.output:
        _check_output(args.output)
    if args.plot:
        folders.writable_file("--plot", args.plot)
    for name, path in (("--shapes", args.shapes), ("--animate", args.animate)):
        if path:
            folders.writable_file(name, path)
    checks.positive("--magnify", args.magnify)
    checks.positive("--speed", args.speed)
    pictures = bool(args.shapes or args.animate)
    with progress.ticking(f"running {args.model} on {engine_name(args.engine)}"):
        result = simulate(spec, engine=args.engine, t_end=args.t_end, step=args.step, sample=args.sample,
                          options=_options(args.option), all_nodes=pictures, estimate_error=args.estimate_error)
    _write_or_summarise(result, args)
    if args.plot:
        from .reports.figures import plot_outputs
        plot_outputs(result, args.plot, title=f"{args.model} ({result.engine})")
        print(f"wrote {args.plot}")
    if pictures:
        from .reports.shapes import animate, draw_shapes

        mechanism = mechanism_of(spec)
        if args.shapes:
            draw_shapes(mechanism, result, args.shapes, magnify=args.magnify, title=args.model)
            print(f"wrote {args.shapes}")
        if args.animate:
            with progress.ticking(f"writing {args.animate}"):
                frames = animate(mechanism, result, args.animate, speed=args.speed, magnify=args.magnify,
                                 title=args.model)
            print(f"wrote {args.animate} ({frames} frames)")
    return 0


def _write_or_summarise(result, args) -> None:
    """Write ``result`` to ``--output`` (with its record, saying where), else print its summary."""
    if args.output:
        result = result.with_run(command=["ancf-models", *args.argv])
        result.write_csv(args.output)
        from .provenance import record_path

        print(f"wrote {args.output} and its record {record_path(args.output)}")
    else:
        print(result.summary())


def _static(args) -> int:
    spec = _spec(args, STATIC_MODELS)
    if args.output:
        _check_output(args.output)
    with progress.ticking(f"solving {args.model} on {engine_name(args.engine)}"):
        result = solve_static(spec, engine=args.engine, load_steps=args.load_steps, options=_options(args.option))
    _write_or_summarise(result, args)
    return 0


def _journal(args):
    """The journal of finished cases in ``args.out`` (read back with ``--resume``, else started afresh)."""
    from .studies.journal import Journal

    journal = Journal(os.path.join(args.out, JOURNAL), resume=args.resume)
    if args.resume:
        if not journal.found:
            print(f"--resume: no unfinished run in {args.out}/ (no {JOURNAL}): running every case",
                  file=sys.stderr)
        else:
            print(f"--resume: {len(journal.done)} finished case(s) in {args.out}/{JOURNAL} are not run again"
                  + (f" ({journal.dropped} bytes of a torn last record dropped)" if journal.dropped else ""),
                  file=sys.stderr)
    return journal


def _validate(args) -> int:
    from .reports.validation import format_accuracy, format_table, write_outputs
    from .studies import validate

    folders.output_folder("--out", args.out)
    journal = _journal(args)
    engines = validate.engines()
    print(f"running {len(CASES)} benchmarks on {len(engines)} engines ({', '.join(engines)}) ...", file=sys.stderr)
    with progress.sweep_lines() as report:
        runs = validate.measure(progress=report, journal=journal, names=engines)
    rows = validate.analyse(runs)
    write_outputs(args.out, runs, rows)
    journal.remove()
    passed = all(r.passed for r in rows)
    print(format_table(rows, validate.not_compared(runs)))
    print(format_accuracy(validate.accuracy(runs)))
    print(f"figures and data in {args.out}/; {'all within tolerance' if passed else 'TOLERANCE EXCEEDED'}")
    return 0 if passed else 1


def _stress(args) -> int:
    from .reports.stress import format_envelope, write_report
    from .studies import stress

    folders.output_folder("--out", args.out)
    for name in args.engine or ():
        engine_name(name)
    journal = _journal(args)
    with progress.sweep_lines() as shown:
        report = stress.run_studies(stress.QUICK if args.quick else stress.FULL, args.engine, progress=shown,
                                    journal=journal)
    write_report(report, args.out)
    journal.remove()
    print(format_envelope(report))
    print(f"data and figures in {args.out}/ ({report['wall_s']:g} s)")
    return 0


def _bench(args) -> int:
    from .accuracy import TABLE
    from .engines import available_engines
    from .reports.bench import format_summary, read_report, update_table, write_report
    from .studies import bench

    models = tuple(args.model) if args.model else BENCHMARK_NAMES
    for name in models:
        checks.one_of("--model", name, BENCHMARK_NAMES)
    engines = tuple(args.engine) if args.engine else available_engines()
    for name in engines:
        engine_name(name)
    if args.write_table and (args.quick or set(models) != set(BENCHMARK_NAMES)):
        raise ValueError("--write-table needs the full benchmark of every model (no --quick, no --model)")
    folders.output_folder("--out", args.out)
    journal = None
    if args.from_report:
        report = bench.reanalyse(read_report(args.from_report))
        if args.write_table and (report["plan"]["quick"] or set(report["benchmarks"]) != set(BENCHMARK_NAMES)):
            raise ValueError(f"--write-table needs the full benchmark of every model; {args.from_report} is not one")
    else:
        plan = bench.QUICK if args.quick else bench.FULL
        print(f"bench: {len(models)} benchmark(s) on {', '.join(engines)} ({'quick' if args.quick else 'full'})",
              file=sys.stderr)
        journal = _journal(args)
        line = progress.StatusLine()
        try:
            report = bench.run_bench(plan, models, engines, progress=line.show, journal=journal)
        finally:
            line.close()
    paths = write_report(report, args.out)
    if journal is not None:
        journal.remove()
    if args.write_table:
        update_table(TABLE, report["runs"], engines)
        paths.append(str(TABLE))
    print(format_summary(report))
    print(f"{len(paths)} files in {args.out}/ (measured in {report['elapsed']:.0f} s)")
    return 0


#: ``--option`` and ``--set`` help of ``run`` (models and mechanism files) and of ``static`` (the cantilever).
_RUN_HELP = ("an engine option, e.g. stiffening=none, modes=5 or modes.rod=5 (engine ffr), reduced_integration=1 "
             "(engine exudyn)",
             "change a specification field, e.g. elements=20 or rod.youngs_modulus=1e8; in a mechanism file a key "
             "path, e.g. beams.rod.youngs_modulus=1e8")
_STATIC_HELP = ("an engine option, e.g. reduced_integration=1 (engine exudyn), modes=5 (engine ffr)",
                "change a field of the cantilever, e.g. elements=20, load_parameter=5 (P L²/EI) or length=2")


def _common(sub, models, helps) -> None:
    """The model and the ``--engine``, ``--option``, ``--set`` and ``--output`` arguments of ``run`` and
    ``static``; ``helps``: the help of ``--option`` and of ``--set``."""
    sub.add_argument("model", help=f"one of: {', '.join(models)}" + (", or a mechanism file NAME.toml"
                                                                       if models is MODELS else ""))
    sub.add_argument("--engine", default=DEFAULT_ENGINE,
                     help=f"one of: {', '.join(ENGINES)} (default {DEFAULT_ENGINE}), or an engine another package "
                          f"registers")
    sub.add_argument("--option", action="append", default=[], metavar="NAME=VALUE", help=helps[0])
    sub.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help=helps[1])
    sub.add_argument("--output", metavar="FILE.csv",
                     help="write the outputs to this CSV file (and the run's record to FILE.csv.json)")


def _defaults_text(attribute: str, package_default: float) -> str:
    """``pendulum 0.001, ..., spin-up-beam 0.01`` : each model's default step or sample interval (s)."""
    return ", ".join(f"{name} {getattr(make_model(name), attribute) or package_default:g}" for name in MODELS)


def _resume(sub) -> None:
    """The ``--resume`` flag of a sweeping command."""
    sub.add_argument("--resume", action="store_true",
                     help=f"continue an interrupted run in the same --out folder: the cases it finished "
                          f"(recorded in {JOURNAL} there) are not run again")


class _Version(argparse.Action):
    """``--version``: print the package's version (and Exudyn's, NumPy's, SciPy's) and exit."""

    def __init__(self, option_strings, dest, **kwargs):
        super().__init__(option_strings, dest, nargs=0, help="print the versions and exit")

    def __call__(self, parser, namespace, values, option_string=None):
        from .provenance import versions

        found = versions()
        print(f"ancf-models {found.pop('ancf-models') or 'unknown (not installed)'} ("
              + ", ".join(f"{name} {v or 'not installed'}" for name, v in found.items()) + ")")
        parser.exit(0)


def _command(commands, name: str, summary: str, handler):
    """A subcommand ``name`` whose one-line ``summary`` is both its entry in the top-level help and the
    description of its own ``--help``."""
    sub = commands.add_parser(name, help=summary, description=summary[0].upper() + summary[1:] + ".")
    sub.set_defaults(handler=handler)
    return sub


def parser(prog: str = PROG) -> argparse.ArgumentParser:
    """The command-line parser; ``prog`` is the name its usage lines show."""
    top = _Parser(prog=prog, description="Flexible-beam models in the absolute nodal coordinate formulation "
                                         "(ANCF): the benchmarks of Escalona, Hussien & Shabana (1998) and any "
                                         "planar mechanism of beams, on three engines: Exudyn's ANCFCable2D "
                                         "(exudyn), the paper's own element in NumPy (reference) and the floating "
                                         "frame of reference formulation (ffr).")
    top.add_argument("--version", action=_Version)
    commands = top.add_subparsers(dest="command", required=True, parser_class=_Parser)
    run = _command(commands, "run", "simulate a model or a mechanism file, and write or summarise its outputs", _run)
    _common(run, MODELS, _RUN_HELP)
    run.add_argument("--moment", help=f"slider-crank driving moment: {', '.join(MOMENT_LAWS)} (default eq45)")
    run.add_argument("--t-end", type=float, metavar="T", help="end time (s); default: the model's")
    run.add_argument("--step", type=float, metavar="H",
                     help=f"time step (s); default: the model's ({_defaults_text('default_step', DEFAULT_STEP)}), "
                          f"or a mechanism file's [run] step, else {DEFAULT_STEP:g}")
    run.add_argument("--sample", type=float, metavar="DT",
                     help=f"sample interval (s); default: the model's "
                          f"({_defaults_text('default_sample', DEFAULT_SAMPLE)}), or a mechanism file's [run] "
                          f"sample, else {DEFAULT_SAMPLE:g}")
    run.add_argument("--plot", metavar="FILE.png", help="draw the outputs against time to this PNG file")
    run.add_argument("--estimate-error", action="store_true",
                     help="also run at half the step and on twice the elements (the FFR: twice the modes) and "
                          "estimate each output's largest error (in the summary and the CSV's record)")
    run.add_argument("--shapes", metavar="FILE.png",
                     help="draw the mechanism at several instants (the beams' curves of eq. 2, the rigid bodies "
                          "and point masses, coloured by time)")
    run.add_argument("--animate", metavar="FILE.gif", help="write an animation of the motion (GIF)")
    run.add_argument("--magnify", type=float, default=1.0, metavar="K",
                     help="magnify the elastic deformation (relative to each beam's chord) in --shapes and "
                          "--animate, e.g. 20 (default 1)")
    run.add_argument("--speed", type=float, default=1.0,
                     help="simulated seconds per second of playback of --animate (default 1)")
    static = _command(commands, "static", "static equilibrium of the cantilever under a tip force, raised in equal "
                                          "load steps: the load path", _static)
    _common(static, STATIC_MODELS, _STATIC_HELP)
    static.add_argument("--load-steps", type=int, default=10, metavar="N", help="equal load increments (default 10)")
    check = _command(commands, "validate", f"every engine against the reference engine on the {len(CASES)} named "
                                           f"cases ({', '.join(CASE_NAMES)}): a table of the differences against "
                                           f"the tolerances, figures and CSV data", _validate)
    check.add_argument("--out", default="validation", metavar="DIR",
                       help="folder for figures and CSV data (default validation/)")
    _resume(check)
    stress = _command(commands, "stress", "where each engine stops working: steps, meshes, stiffness, long runs, "
                                          "energy; JSON and figures", _stress)
    stress.add_argument("--out", default="stress", metavar="DIR",
                        help="folder for stress.json and the figures (default stress/)")
    stress.add_argument("--quick", action="store_true", help="tiny ladders (seconds): checks the machinery only")
    stress.add_argument("--engine", action="append", metavar="NAME",
                        help="only this engine (repeatable; default: every one that loads)")
    _resume(stress)
    bench = _command(commands, "bench", "work-precision benchmark: run time against error of every engine and "
                                        "setting", _bench)
    bench.add_argument("--model", action="append", default=None, metavar="NAME",
                       help=f"benchmark to run (repeatable): {', '.join(BENCHMARK_NAMES)} (default all)")
    bench.add_argument("--engine", action="append", default=None, metavar="NAME",
                       help="engine to run (repeatable; default every available one)")
    bench.add_argument("--quick", action="store_true", help="short spans, few settings: checks the machinery only")
    bench.add_argument("--out", default="bench", metavar="DIR",
                       help="folder for bench.json, CSV tables, figures (default bench/)")
    bench.add_argument("--write-table", action="store_true",
                       help="also put the runs into the shipped table work_precision.csv (a full run of every "
                            "model; the rows of the engines run are replaced, the others kept)")
    bench.add_argument("--from", dest="from_report", metavar="BENCH.JSON",
                       help="measure nothing: re-analyse a bench.json of an earlier run, write its tables and figures")
    _resume(bench)
    from .cli_accuracy import add_commands

    add_commands(commands)
    return top


def main(argv=None, prog: str = PROG) -> int:
    """Run the command line on ``argv`` (default: ``sys.argv[1:]``), its usage lines naming ``prog``;
    returns the exit status (130 after an interrupt, Ctrl-C)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        with interrupts.raise_on_terminate():
            args = parser(prog).parse_args(argv)
            args.argv = argv
            return args.handler(args)
    except KeyboardInterrupt as stop:
        signum = stop.signum if isinstance(stop, interrupts.Interrupted) else signal.SIGINT
        print("terminated" if signum == signal.SIGTERM else "interrupted", file=sys.stderr)
        return 128 + signum
    except ValueError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    except SimulationError as error:
        print(f"error: {error}", file=sys.stderr)
        return 1
    except OSError as error:    # a file that could not be written while the command ran
        print(f"error: {_file_error(error)}", file=sys.stderr)
        return 1


def _file_error(error: OSError) -> str:
    """An OSError as one line: the file it names, then the system's reason."""
    reason = error.strerror or str(error) or type(error).__name__
    return f"{checks.shown(error.filename, checks.PATH_SHOWN)}: {reason}" if error.filename else reason
