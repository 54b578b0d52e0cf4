"""The command line's accuracy commands: ``converge`` (converged solutions) and ``score`` (a time
history of any code against them).  :func:`add_commands` adds them to the parser of
:mod:`ancf_models.cli`, which handles their errors as it does every command's."""
from __future__ import annotations

import os
import time

from ..accuracy.converged import DATA, load
from ..accuracy.converged import names as shipped
from ..errors import BadInput, nearest
from ..model import checks
from ..problems.ladders import CONVERGE_NAMES, converge_case
from ..runtime import path_checks
from ..runtime.journal import Journal
from ..runtime.progress import sweep_lines
from ..runtime.provenance import read_record, record_path
from .arguments import add_scheduler, scheduler


def _converge(args) -> int:
    from ..reports.converge import draw, format_table, write_solution  # only here: matplotlib costs ~0.4 s of start-up
    from ..studies.converge import continuum_engines, converge  # deferred: a study loads only for its command
    from ..studies.converge.record import record  # deferred: a study loads only for its command

    names = tuple(args.case) or CONVERGE_NAMES
    for name in names:
        converge_case(name)
    engines = tuple(args.engine) if args.engine else continuum_engines()
    if args.write and args.quick:
        raise BadInput("--write ships the converged solutions: not with --quick")
    path_checks.output_folder("--out", args.out)
    with scheduler(args) as executor:
        journal = Journal(os.path.join(args.out, "journal.pickle"), resume=args.resume)
        start = time.perf_counter()
        for name in names:
            with sweep_lines() as progress:
                report = converge(name, engines, quick=args.quick, executor=executor, progress=progress,
                                  journal=journal)
            print(format_table(report))
            draw(os.path.join(args.out, f"{name}.png"), report)
            if args.write:
                paths = write_solution(DATA, name, report.solution, report.units, record(report), report.time_label)
                print(f"wrote {', '.join(paths)}")
    journal.remove()
    print(f"figures in {args.out}/ ({time.perf_counter() - start:.0f} s)")
    return 0


def _recorded_case(path) -> tuple:
    """``(case, why)``: the case named by the record of the CSV ``path`` (``path.json``, written by
    ``run --output``), the case whose converged solution its run's problem has; None and why where
    there is no record, it cannot be read, it does not describe the CSV, or it names none."""
    shown = checks.shown(record_path(path), checks.PATH_SHOWN)
    try:
        found = read_record(path)
    except FileNotFoundError:
        return None, f"there is no record {shown} to name the case"
    except OSError as error:
        return None, f"the record {shown} cannot be read ({error.strerror or error})"
    except BadInput as error:
        return None, str(error)
    case = found.get("case") or (found.get("errors") or {}).get("case")
    if not isinstance(case, str):
        return None, (f"the record {shown} names no case with a shipped converged solution (its run was of "
                      f"another problem)")
    return case, ""


def _case_of(path, given: str | None) -> tuple:
    """``(case, note)``: the case to score the CSV ``path`` against, ``--case`` (``given``) or its
    record's, and a note where ``--case`` is followed though the record beside the CSV does not
    confirm it (names no case, or does not describe the CSV); BadInput where neither names one, or
    ``--case`` contradicts the record's."""
    recorded, why = _recorded_case(path)
    if given is None:
        if recorded is None:
            raise BadInput(f"--case: not given, and {why}; give --case NAME")
        return recorded, ""
    if recorded is not None and recorded != given:
        raise BadInput(f"--case {checks.shown(given)}: the record {checks.shown(record_path(path), checks.PATH_SHOWN)} "
                       f"says the run was of the case {recorded!r}; give --case {recorded} or leave --case out")
    confirmed = recorded is not None or not os.path.exists(record_path(path))   # a CSV of any code has none
    return given, "" if confirmed else f"note: --case {given} as given ({why})"


def _score(args) -> int:
    from ..reports.score import format_score, header_of, read_history  # deferred: a report loads only for its command

    case, note = _case_of(args.file, args.case)
    solution = load(case)
    columns = header_of(args.file)[1:]
    scored = [n for n in columns if n in solution.values]
    if not scored:
        raise BadInput(f"{args.file}: no column names an output of {solution.name} "
                       f"({', '.join(solution.values)}); its columns after the time: "
                       f"{checks.shown(', '.join(columns)) if columns else 'none'}")
    times, outputs = read_history(args.file, keep=set(scored))
    print(format_score(args.file, solution, solution.errors(times, outputs),
                       [n for n in columns if n not in solution.values]))
    if note:
        print(note)
    return 0


def _converged(args) -> int:
    from ..reports.converged import values_table  # deferred: a report loads only for its command

    chosen = tuple(args.case) or shipped()
    unknown = [name for name in chosen if name not in shipped()]
    if unknown:
        raise BadInput(f"case: no converged solution is shipped for {', '.join(unknown)}"
                       f"{nearest(unknown[0], shipped())}; shipped: {', '.join(shipped())}")
    for name in chosen:
        solution = load(name)
        print(f"{name}: value ± error bar\n\n{values_table(solution)}\n")
    return 0


def add_commands(commands) -> None:
    """Add ``converge``, ``converged`` and ``score`` to the subparsers ``commands``."""
    converge = commands.add_parser(
        "converge", help="converge cases in step and mesh on the ANCF engines: converged histories with error bars")
    converge.add_argument("case", nargs="*", metavar="CASE",
                          help=f"cases (default all): {', '.join(CONVERGE_NAMES)}")
    converge.add_argument("--engine", action="append", default=None, metavar="NAME",
                          help="engine (repeatable; default every engine converged to the continuum)")
    converge.add_argument("--quick", action="store_true", help="tiny ladders: checks the machinery only")
    converge.add_argument("--write", action="store_true",
                          help="write the converged solutions into the package (ancf_models/data/converged/)")
    converge.add_argument("--out", default="converge", help="folder for the figures (default converge/)")
    converge.add_argument("--resume", action="store_true",
                          help="continue an interrupted run in the same --out folder without repeating its runs")
    add_scheduler(converge)
    converge.set_defaults(handler=_converge)
    values = commands.add_parser(
        "converged", help="the shipped converged solutions' numbers: peaks, their times and values at fixed "
                          "instants, with error bars")
    values.add_argument("case", nargs="*", metavar="CASE",
                        help=f"cases (default every shipped one: {', '.join(shipped()) or 'none yet'})")
    values.set_defaults(handler=_converged)
    score = commands.add_parser(
        "score", help="a time history of any code (CSV) against a case's converged solution: largest errors")
    score.add_argument("file", metavar="FILE.csv",
                       help="CSV with a header row: time first, then columns named as the case's outputs")
    score.add_argument("--case",
                       help=f"the case (one with a shipped converged solution: {', '.join(shipped()) or 'none yet'}); "
                            f"default: the case named by the CSV's record (FILE.csv.json, written by run --output)")
    score.set_defaults(handler=_score)
