"""The commands ``run`` (one simulation) and ``static`` (a static load path)."""
from __future__ import annotations

from ..api import simulate, solve_static
from ..engines import engine_name
from ..engines.simulation import check_static
from ..errors import BadInput
from ..model import checks
from ..model.specification import mechanism_of
from ..problems.catalog import MODELS, STATIC_MODELS
from ..problems.paper import MOMENT_LAWS
from ..runtime import path_checks, progress
from ..runtime.provenance import record_path
from ..settings import DEFAULT_SAMPLE, DEFAULT_STEP
from .arguments import (
    add_command,
    add_common,
    add_load_steps,
    check_output,
    defaults_text,
    engine_options,
    load_steps,
    model_file,
    specification,
)


def _run_file(args):
    """The mechanism file of ``run``: its own loads (no ``--moment``) and an end time."""
    if args.moment is not None:
        raise BadInput("--moment: a mechanism file has its own loads (change one with --set loads[0].law=...)")
    model = model_file(args)
    if args.t_end is None and model.default_t_end is None:
        raise BadInput(f"{args.model}: no end time: give --t-end T, or put t_end = T under [run] in the file")
    return model


def _run(args) -> int:
    spec = _run_file(args) if args.model.endswith(".toml") else specification(args, MODELS, args.moment)
    if args.output:
        check_output(args.output)
    if args.plot:
        path_checks.writable_file("--plot", args.plot)
    for name, path in (("--shapes", args.shapes), ("--animate", args.animate)):
        if path:
            path_checks.writable_file(name, path)
    checks.positive("--magnify", args.magnify)
    checks.positive("--speed", args.speed)
    pictures = bool(args.shapes or args.animate)
    given = [name for name, value in (("--step", args.step), ("--option", args.option)) if value]
    if args.accuracy is not None and given:
        raise BadInput(f"--accuracy chooses the step, the mesh and the solver settings; do not also give "
                       f"{' or '.join(given)}")
    with progress.ticking(f"running {args.model} on {engine_name(args.engine)}"):
        result = simulate(spec, engine=args.engine, t_end=args.t_end, step=args.step, sample=args.sample,
                          options=None if args.accuracy is not None else engine_options(args.option),
                          accuracy=args.accuracy, all_nodes=pictures, estimate_error=args.estimate_error)
    _write_or_summarise(result, args)
    if args.plot:
        from ..reports.figures import plot_outputs  # only here: matplotlib costs ~0.4 s of start-up
        plot_outputs(result, args.plot, title=f"{args.model} ({result.engine})")
        print(f"wrote {args.plot}")
    if pictures:
        from ..reports.shapes import animate, draw_shapes  # only here: matplotlib costs ~0.4 s of start-up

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
    """Print ``result``'s summary (its accuracy lines and flags; not with ``--quiet``), then write it
    to ``--output`` (with its record, saying where)."""
    if not args.quiet:
        print(result.summary())
    if args.output:
        result = result.with_run(command=["ancf-models", *args.argv])
        result.write_csv(args.output)
        print(f"wrote {args.output} and its record {record_path(args.output)}")


def _static(args) -> int:
    spec = model_file(args) if args.model.endswith(".toml") else specification(args, STATIC_MODELS)
    mechanism = mechanism_of(spec)
    check_static(mechanism)
    load_steps(args)
    outputs = [o.name for o in mechanism.outputs if not o.uses_velocities]
    if not outputs:
        raise BadInput(f"{args.model}: every output reads rates, which a static solve does not have")
    if args.output:
        check_output(args.output)
    with progress.ticking(f"solving {args.model} on {engine_name(args.engine)}"):
        result = solve_static(spec, engine=args.engine, load_steps=args.load_steps, outputs=outputs,
                              options=engine_options(args.option), estimate_error=args.estimate_error)
    left_out = [o.name for o in mechanism.outputs if o.uses_velocities]
    if left_out and not args.quiet:
        print(f"left out (they read rates, which a static solve does not have): {', '.join(left_out)}")
    _write_or_summarise(result, args)
    return 0


#: ``--option`` and ``--set`` help of ``run`` (models and mechanism files) and of ``static`` (the cantilever,
#: the roll-up and mechanism files).
_RUN_HELP = ("an engine option, e.g. stiffening=none, modes=5 or modes.rod=5 (engine ffr), reduced_integration=1 "
             "(engine exudyn)",
             "change a specification field, e.g. elements=20 or rod.youngs_modulus=1e8; in a mechanism file a key "
             "path, e.g. beams.rod.youngs_modulus=1e8")
_STATIC_HELP = ("an engine option, e.g. reduced_integration=1 (engine exudyn), modes=5 (engine ffr)",
                "change a field of the model, e.g. elements=20, load_parameter=5 (the cantilever's P L²/EI), "
                "turns=0.5 (the roll-up's end moment over 2 pi EI/L) or length=2; in a "
                "mechanism file a key path, e.g. beams.rod.youngs_modulus=1e8 or gravity=[0,-9.81]")


def add_commands(commands) -> None:
    """Add ``run`` and ``static`` to the subparsers ``commands``."""
    run = add_command(commands, "run", "simulate a model or a mechanism file, and write or summarise its outputs", _run)
    add_common(run, MODELS, _RUN_HELP)
    run.add_argument("--moment", help=f"slider-crank driving moment: {', '.join(MOMENT_LAWS)} (default eq45)")
    run.add_argument("--t-end", type=float, metavar="T", help="end time (s); default: the model's")
    run.add_argument("--step", type=float, metavar="H",
                     help=f"time step (s); default: the model's ({defaults_text('default_step', DEFAULT_STEP)}), "
                          f"or a mechanism file's [run] step, else {DEFAULT_STEP:g}")
    run.add_argument("--sample", type=float, metavar="DT",
                     help=f"sample interval (s); default: the model's "
                          f"({defaults_text('default_sample', DEFAULT_SAMPLE)}), or a mechanism file's [run] "
                          f"sample, else {DEFAULT_SAMPLE:g}")
    run.add_argument("--accuracy", type=float, metavar="FRACTION",
                     help="the largest error of every output as a fraction of its peak, e.g. 1e-2: chooses the "
                          "step and the mesh (on the paper's cases the cheapest setting measured within it "
                          "against their converged solutions, else refined by estimates); not with --step or "
                          "--option")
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
    static = add_command(commands, "static", "static equilibrium of the cantilever, the roll-up or a mechanism file: "
                                             "its gravity, forces and moments raised in equal load steps, the load "
                                             "path", _static)
    add_common(static, STATIC_MODELS, _STATIC_HELP)
    add_load_steps(static)
    static.add_argument("--estimate-error", action="store_true",
                        help="also solve with twice the load steps and on twice the elements (the FFR: twice the "
                             "modes) and estimate each output's largest error (in the summary and the CSV's record)")
