"""The command ``modes``: the natural frequencies and mode shapes of a model or a mechanism file."""
from __future__ import annotations

from ..api import natural_frequencies
from ..engines import engine_name
from ..errors import BadInput
from ..model import checks
from ..problems.catalog import MODELS, STATIC_MODELS
from ..runtime import progress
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
    if args.output:
        check_output(args.output)
    with progress.ticking(f"natural modes of {args.model} on {engine_name(args.engine)}"):
        modes = natural_frequencies(spec, engine=args.engine, count=args.count, about=about, spin=spin,
                                    load_steps=steps, options=engine_options(args.option))
    if not args.quiet:
        print(modes.summary())
    if args.output:
        modes.with_run(command=["ancf-models", *args.argv]).write_csv(args.output)
        print(f"wrote {args.output} and its record {record_path(args.output)}")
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
