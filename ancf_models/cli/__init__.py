"""Command line: ``python -m ancf_models validate | run | static | modes | stress | bench ...``.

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
import signal
import sys

from ..errors import SimulationError
from ..model import checks
from ..runtime import interrupts
from ..runtime.provenance import versions
from . import accuracy, modes, run, sweeps
from .arguments import PROG, Parser


class _Version(argparse.Action):
    """``--version``: print the package's version (and Exudyn's, NumPy's, SciPy's) and exit."""

    def __init__(self, option_strings, dest, **kwargs):
        super().__init__(option_strings, dest, nargs=0, help="print the versions and exit")

    def __call__(self, parser, namespace, values, option_string=None):
        found = versions()
        print(f"ancf-models {found.pop('ancf-models') or 'unknown (not installed)'} ("
              + ", ".join(f"{name} {v or 'not installed'}" for name, v in found.items()) + ")")
        parser.exit(0)


def parser(prog: str = PROG) -> argparse.ArgumentParser:
    """The command-line parser; ``prog`` is the name its usage lines show."""
    top = Parser(prog=prog, description="Flexible-beam models in the absolute nodal coordinate formulation "
                                         "(ANCF): the benchmarks of Escalona, Hussien & Shabana (1998) and any "
                                         "planar mechanism of beams, on three engines: Exudyn's ANCFCable2D "
                                         "(exudyn), the paper's own element in NumPy (reference) and the floating "
                                         "frame of reference formulation (ffr).")
    top.add_argument("--version", action=_Version)
    commands = top.add_subparsers(dest="command", required=True, parser_class=Parser)
    for group in (run, modes, sweeps, accuracy):
        group.add_commands(commands)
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
