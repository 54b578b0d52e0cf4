"""The commands ``run`` (one simulation) and ``static`` (a static load path)."""
from __future__ import annotations

import dataclasses
import os
import re

from ..api import simulate, solve_static
from ..engines import engine_name
from ..engines.simulation import check_static
from ..errors import BadInput
from ..model import checks
from ..model.bodies import RigidBody
from ..model.input_limits import MAX_LOAD_STEPS
from ..model.mechanism import Beam
from ..model.specification import mechanism_of
from ..problems.catalog import MODELS, STATIC_MODELS
from ..problems.paper import MOMENT_LAWS
from ..runtime import path_checks, progress
from ..runtime.provenance import record_path
from ..settings import DEFAULT_SAMPLE, DEFAULT_STEP
from .arguments import add_command, add_common, defaults_text, engine_options, specification


def _model_file(args):
    """The mechanism file ``args.model`` (``*.toml``) with ``--set`` applied to its key paths."""
    engine_name(args.engine)
    if not os.path.isfile(args.model):
        raise BadInput(f"model: no file {checks.shown(args.model, checks.PATH_SHOWN)}")
    from ..model.mechanism_files import TOP_KEYS, read_model  # deferred: only a .toml model needs it (tomllib)

    for text in args.set:
        key = re.split(r"[.\[=]", text.strip(), maxsplit=1)[0].strip()
        if "=" in text and key and key not in TOP_KEYS:
            raise BadInput(f"{checks.cut(args.model, checks.PATH_SHOWN)}: --set {checks.cut(key)}: not a key of "
                           f"a mechanism file{_key_hint(args.model, key)}")
    try:
        model = read_model(args.model, args.set)
    except OSError as error:
        raise BadInput(f"model: cannot read {checks.shown(args.model, checks.PATH_SHOWN)}: "
                         f"{error.strerror or error}") from None
    return model


def _run_file(args):
    """The mechanism file of ``run``: its own loads (no ``--moment``) and an end time."""
    if args.moment is not None:
        raise BadInput("--moment: a mechanism file has its own loads (change one with --set loads[0].law=...)")
    model = _model_file(args)
    if args.t_end is None and model.default_t_end is None:
        raise BadInput(f"{args.model}: no end time: give --t-end T, or put t_end = T under [run] in the file")
    return model


def _key_hint(path, key: str) -> str:
    """What ``--set KEY=...`` on the mechanism file ``path`` may mean where ``KEY`` is no top-level key of
    a file: a beam's or a body's field as its key path ``beams.NAME.KEY`` (naming the file's beams),
    ``run.KEY``, else the nearest top-level key."""
    from ..model.mechanism_files import RUN_KEYS, TOP_KEYS, read_model  # deferred: the TOML reader only for a file

    try:
        mechanism = read_model(path).model
    except (ValueError, OSError):      # the file's own fault is reported when it is read
        mechanism = None

    def named(kind: str) -> str:
        if mechanism is None:
            return ""
        names = [part.name for part in (mechanism.beams if kind == "beams" else mechanism.bodies)]
        return f" ({kind}: {checks.cut(', '.join(names))})" if names else ""

    if key in ("start", "angle", *(f.name for f in dataclasses.fields(Beam))):
        return f"; a beam's {key} is set as beams.NAME.{key}{named('beams')}"
    if key in (f.name for f in dataclasses.fields(RigidBody)):
        return f"; a body's {key} is set as bodies.NAME.{key}{named('bodies')}"
    if key in RUN_KEYS:
        return f"; the run's {key} is set as run.{key}"
    return checks.nearest(key, TOP_KEYS) + f"; the keys are {', '.join(TOP_KEYS)}"


def _check_output(path) -> None:
    """ValueError unless the CSV ``path`` and its record (``path.json``) can be written."""

    for file in (path, record_path(path)):
        path_checks.writable_file("--output", file)


def _run(args) -> int:
    spec = _run_file(args) if args.model.endswith(".toml") else specification(args, MODELS, args.moment)
    if args.output:
        _check_output(args.output)
    if args.plot:
        path_checks.writable_file("--plot", args.plot)
    for name, path in (("--shapes", args.shapes), ("--animate", args.animate)):
        if path:
            path_checks.writable_file(name, path)
    checks.positive("--magnify", args.magnify)
    checks.positive("--speed", args.speed)
    pictures = bool(args.shapes or args.animate)
    with progress.ticking(f"running {args.model} on {engine_name(args.engine)}"):
        result = simulate(spec, engine=args.engine, t_end=args.t_end, step=args.step, sample=args.sample,
                          options=engine_options(args.option), all_nodes=pictures, estimate_error=args.estimate_error)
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
    spec = _model_file(args) if args.model.endswith(".toml") else specification(args, STATIC_MODELS)
    mechanism = mechanism_of(spec)
    check_static(mechanism)
    if checks.integer_at_least("--load-steps", args.load_steps, 1) > MAX_LOAD_STEPS:
        raise BadInput(f"--load-steps must be at most {MAX_LOAD_STEPS}, got {args.load_steps}")
    outputs = [o.name for o in mechanism.outputs if not o.uses_velocities]
    if not outputs:
        raise BadInput(f"{args.model}: every output reads rates, which a static solve does not have")
    if args.output:
        _check_output(args.output)
    with progress.ticking(f"solving {args.model} on {engine_name(args.engine)}"):
        result = solve_static(spec, engine=args.engine, load_steps=args.load_steps, outputs=outputs,
                              options=engine_options(args.option), estimate_error=args.estimate_error)
    left_out = [o.name for o in mechanism.outputs if o.uses_velocities]
    if left_out and not args.quiet:
        print(f"left out (they read rates, which a static solve does not have): {', '.join(left_out)}")
    _write_or_summarise(result, args)
    return 0


#: ``--option`` and ``--set`` help of ``run`` (models and mechanism files) and of ``static`` (the cantilever).
_RUN_HELP = ("an engine option, e.g. stiffening=none, modes=5 or modes.rod=5 (engine ffr), reduced_integration=1 "
             "(engine exudyn)",
             "change a specification field, e.g. elements=20 or rod.youngs_modulus=1e8; in a mechanism file a key "
             "path, e.g. beams.rod.youngs_modulus=1e8")
_STATIC_HELP = ("an engine option, e.g. reduced_integration=1 (engine exudyn), modes=5 (engine ffr)",
                "change a field of the cantilever, e.g. elements=20, load_parameter=5 (P L²/EI) or length=2; in a "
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
    static = add_command(commands, "static", "static equilibrium of the cantilever or a mechanism file: its gravity, "
                                          "forces and moments raised in equal load steps, the load path", _static)
    add_common(static, STATIC_MODELS, _STATIC_HELP)
    static.add_argument("--load-steps", type=int, default=10, metavar="N", help="equal load increments (default 10)")
    static.add_argument("--estimate-error", action="store_true",
                        help="also solve with twice the load steps and on twice the elements (the FFR: twice the "
                             "modes) and estimate each output's largest error (in the summary and the CSV's record)")
