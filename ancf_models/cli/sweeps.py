"""The sweeping commands ``validate``, ``stress`` and ``bench``: many runs, a table, figures and data
in an ``--out`` folder, resumable (``--resume``), on a local process pool or a dask cluster (``--scheduler``)."""
from __future__ import annotations

import sys

from ..accuracy.table import TABLE
from ..engines import available_engines, engine_name
from ..errors import BadInput
from ..model import checks
from ..problems.cases import BENCHMARK_NAMES, CASE_NAMES, CASES
from ..runtime import path_checks, progress
from .arguments import add_command, add_resume, add_scheduler, journal_of, scheduler


def _validate(args) -> int:
    # only here: matplotlib costs ~0.4 s of start-up
    from ..reports.validation import format_accuracy, format_table, write_outputs
    from ..studies import validate  # deferred: a study loads only for its command

    path_checks.output_folder("--out", args.out)
    engines = validate.engines()
    with scheduler(args) as executor:
        journal = journal_of(args)
        print(f"running {len(CASES)} benchmarks on {len(engines)} engines ({', '.join(engines)}) ...",
              file=sys.stderr)
        with progress.sweep_lines() as report:
            runs = validate.measure(executor=executor, progress=report, journal=journal, names=engines)
    rows = validate.analyse(runs)
    write_outputs(args.out, runs, rows)
    journal.remove()
    passed = all(r.passed for r in rows)
    print(format_table(rows, validate.not_compared(runs, engines)))
    print(format_accuracy(validate.accuracy(runs)))
    print(f"figures and data in {args.out}/; {'all within tolerance' if passed else 'TOLERANCE EXCEEDED'}")
    return 0 if passed else 1


def _stress(args) -> int:
    from ..reports.stress import format_envelope, write_report  # only here: matplotlib costs ~0.4 s of start-up
    from ..studies import stress  # deferred: a study loads only for its command

    path_checks.output_folder("--out", args.out)
    for name in args.engine or ():
        engine_name(name)
    with scheduler(args) as executor:
        journal = journal_of(args)
        with progress.sweep_lines() as shown:
            report = stress.run_studies(stress.QUICK if args.quick else stress.FULL, args.engine, executor,
                                        progress=shown, journal=journal)
    write_report(report, args.out)
    journal.remove()
    print(format_envelope(report))
    print(f"data and figures in {args.out}/ ({report['wall_s']:g} s)")
    return 0


def _bench(args) -> int:
    # only here: matplotlib costs ~0.4 s of start-up
    from ..reports.bench import format_summary, read_report, update_table, write_report
    from ..studies import bench  # deferred: a study loads only for its command

    models = tuple(args.model) if args.model else BENCHMARK_NAMES
    for name in models:
        checks.one_of("--model", name, BENCHMARK_NAMES)
    engines = tuple(args.engine) if args.engine else available_engines()
    for name in engines:
        engine_name(name)
    if args.write_table and args.quick:
        raise BadInput("--write-table needs the full benchmark (no --quick)")
    if args.from_report and args.scheduler:
        raise BadInput("--scheduler: --from measures nothing (it re-analyses a bench.json); leave one out")
    path_checks.output_folder("--out", args.out)
    journal = None
    if args.from_report:
        report = bench.reanalyse(read_report(args.from_report))
        if args.write_table and report["plan"]["quick"]:
            raise BadInput(f"--write-table needs the full benchmark; {args.from_report} is a quick one")
        models = tuple(report["benchmarks"])
    else:
        plan = bench.QUICK if args.quick else bench.FULL
        with scheduler(args) as executor:   # the untimed references; the timed runs stay here, one at a time
            print(f"bench: {len(models)} benchmark(s) on {', '.join(engines)} ({'quick' if args.quick else 'full'})",
                  file=sys.stderr)
            journal = journal_of(args)
            line = progress.StatusLine()
            try:
                report = bench.run_bench(plan, models, engines, executor, progress=line.show, journal=journal)
            finally:
                line.close()
    paths = write_report(report, args.out)
    if journal is not None:
        journal.remove()
    if args.write_table:
        update_table(TABLE, report["runs"], engines, models)
        paths.append(str(TABLE))
    print(format_summary(report))
    print(f"{len(paths)} files in {args.out}/ (measured in {report['elapsed']:.0f} s)")
    return 0


def add_commands(commands) -> None:
    """Add ``validate``, ``stress`` and ``bench`` to the subparsers ``commands``."""
    check = add_command(commands, "validate", f"every engine against the reference engine on the {len(CASES)} named "
                                           f"cases ({', '.join(CASE_NAMES)}): a table of the differences against "
                                           f"the tolerances, figures and CSV data", _validate)
    check.add_argument("--out", default="validation", metavar="DIR",
                       help="folder for figures and CSV data (default validation/)")
    add_resume(check)
    add_scheduler(check)
    stress = add_command(commands, "stress", "where each engine stops working: steps, meshes, stiffness, long runs, "
                                          "energy; JSON and figures", _stress)
    stress.add_argument("--out", default="stress", metavar="DIR",
                        help="folder for stress.json and the figures (default stress/)")
    stress.add_argument("--quick", action="store_true", help="tiny ladders (seconds): checks the machinery only")
    stress.add_argument("--engine", action="append", metavar="NAME",
                        help="only this engine (repeatable; default: every one that loads)")
    add_resume(stress)
    add_scheduler(stress)
    bench = add_command(commands, "bench", "work-precision benchmark: run time against error of every engine and "
                                        "setting", _bench)
    bench.add_argument("--model", action="append", default=None, metavar="NAME",
                       help=f"benchmark to run (repeatable): {', '.join(BENCHMARK_NAMES)} (default all)")
    bench.add_argument("--engine", action="append", default=None, metavar="NAME",
                       help="engine to run (repeatable; default every available one)")
    bench.add_argument("--quick", action="store_true", help="short spans, few settings: checks the machinery only")
    bench.add_argument("--out", default="bench", metavar="DIR",
                       help="folder for bench.json, CSV tables, figures (default bench/)")
    bench.add_argument("--write-table", action="store_true",
                       help="also put the runs into the shipped table work_precision.csv (a full run, not --quick; "
                            "the rows of the models and engines run are replaced, the others kept)")
    bench.add_argument("--from", dest="from_report", metavar="BENCH.JSON",
                       help="measure nothing: re-analyse a bench.json of an earlier run, write its tables and figures")
    add_resume(bench)
    add_scheduler(bench)
