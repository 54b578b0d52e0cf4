"""The command ``modes``: the natural frequencies and mode shapes of a model or a mechanism file."""
from __future__ import annotations

import numpy as np

from ..api import natural_frequencies
from ..engines import engine_name
from ..errors import BadInput
from ..model import checks
from ..problems.catalog import MODELS, STATIC_MODELS
from ..runtime import progress
from ..runtime.path_checks import writable_file
from ..runtime.provenance import record_path
from .arguments import (
    add_command,
    add_common,
    add_load_steps,
    check_output,
    engine_options,
    load_steps,
    model_file,
    specification,
)

#: Spin rates of a Campbell diagram: evenly from 0 to the one of ``--about spin=OMEGA``.
CAMPBELL_RATES = 7
#: At most this many modes are drawn by ``--plot``, one panel each.
PLOTTED_MODES = 4
#: Every named model: the modes of any of them (about its reference configuration, whatever its loads).
_NAMED = {**MODELS, **STATIC_MODELS}
_HELP = ("an engine option, e.g. reduced_integration=1 (engine exudyn), modes=10 (engine ffr: the modes of "
         "each beam it is built from)",
         "change a specification field, e.g. elements=20; in a mechanism file a key path, e.g. "
         "beams.rod.youngs_modulus=1e8")


def _about(text: str) -> tuple:
    """``(about, spin)`` of ``--about reference|static|spin=OMEGA`` (OMEGA in rad/s)."""
    name, sep, value = text.partition("=")
    if name == "spin":
        if not sep:
            raise BadInput("--about spin needs the spin rate: spin=OMEGA (rad/s), e.g. spin=6")
        try:
            return "spin", checks.real("--about spin", float(value))
        except ValueError:
            raise BadInput(f"--about spin=OMEGA: OMEGA must be a number (rad/s), got {checks.shown(value)}") from None
    checks.one_of("--about", text, ("reference", "static", "spin=OMEGA"))
    return text, None


def _modes(args) -> int:
    spec = model_file(args) if args.model.endswith(".toml") else specification(args, _NAMED)
    checks.integer_at_least("--count", args.count, 1)
    about, spin = _about(args.about)
    steps = load_steps(args)
    if args.campbell and about != "spin":
        raise BadInput("--campbell draws the frequencies against the spin rate: give --about spin=OMEGA, the "
                       "highest rate (rad/s)")
    for option, path in (("--plot", args.plot), ("--campbell", args.campbell)):
        if path:
            writable_file(option, path)
    if args.output:
        check_output(args.output)
    options = engine_options(args.option)
    with progress.ticking(f"natural modes of {args.model} on {engine_name(args.engine)}"):
        modes = natural_frequencies(spec, engine=args.engine, count=args.count, about=about, spin=spin,
                                    load_steps=steps, options=options)
        if args.campbell:
            rates = np.linspace(0.0, spin, CAMPBELL_RATES)
            hertz = [natural_frequencies(spec, engine=args.engine, count=args.count, about="spin", spin=float(rate),
                                         load_steps=steps, options=options).hertz for rate in rates[:-1]]
    if not args.quiet:
        print(modes.summary())
    if args.output:
        modes.with_run(command=["ancf-models", *args.argv]).write_csv(args.output)
        print(f"wrote {args.output} and its record {record_path(args.output)}")
    if args.plot or args.campbell:
        from ..reports.modes import draw_campbell, draw_modes  # only here: matplotlib costs ~0.4 s of start-up
    if args.plot:
        draw_modes(modes, args.plot, min(args.count, PLOTTED_MODES))
        print(f"wrote {args.plot}")
    if args.campbell:
        draw_campbell(rates, np.array(hertz + [modes.hertz]), args.campbell, modes.engine,
                      f"Campbell diagram of {args.model}, engine {modes.engine}")
        print(f"wrote {args.campbell}")
    return 0


def add_commands(commands) -> None:
    """Add ``modes`` to the subparsers ``commands``."""
    sub = add_command(commands, "modes", "natural frequencies (Hz and rad/s) and mode shapes of a model or a "
                                         "mechanism file, linearised about its reference configuration or its "
                                         "static equilibrium, joints kept", _modes)
    add_common(sub, _NAMED, _HELP, written="the modes (frequencies and shapes)",
               summary="the table of frequencies")
    sub.add_argument("--count", type=int, default=6, metavar="N", help="how many modes, the lowest (default 6)")
    sub.add_argument("--about", default="reference", metavar="reference|static|spin=OMEGA",
                     help="linearise about the reference configuration (undeformed, unloaded; the default), "
                          "the static equilibrium under the loads and gravity (solved as static does), or the "
                          "steady state spinning at OMEGA rad/s about the origin (frequencies in the spinning "
                          "frame; engine reference)")
    add_load_steps(sub)
    sub.add_argument("--plot", metavar="FILE.png",
                     help=f"draw the first modes (at most {PLOTTED_MODES}), each over the configuration "
                          f"linearised about")
    sub.add_argument("--campbell", metavar="FILE.png",
                     help=f"with --about spin=OMEGA: draw the frequencies at {CAMPBELL_RATES} spin rates from 0 to "
                          f"OMEGA against the spin rate (a Campbell diagram)")
