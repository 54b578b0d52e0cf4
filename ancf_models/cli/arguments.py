"""What the commands share: the parser that raises ValueError, the model (a name or a mechanism file),
engine, option and output arguments, the ``--resume`` flag and the journal of a sweep's finished cases,
and the ``--scheduler`` option of a sweep on a dask cluster."""
from __future__ import annotations

import argparse
import dataclasses
import os
import re
import sys
import textwrap

from ..engines import DEFAULT_ENGINE, ENGINES, engine_name
from ..errors import BadInput
from ..model import checks
from ..model.bodies import RigidBody
from ..model.input_limits import MAX_LOAD_STEPS
from ..model.mechanism import Beam
from ..problems.catalog import MODELS, make_model
from ..problems.fields import parse_assignment, with_fields
from ..problems.paper import MOMENT_LAWS, SliderCrank
from ..runtime import cluster, path_checks
from ..runtime.journal import Journal
from ..runtime.provenance import record_path

#: The file in a sweeping command's --out folder recording its finished cases, until the command completes.
JOURNAL = "journal.pickle"
#: The installed command's name, which its usage line shows (``python -m ancf_models`` shows its own).
PROG = "ancf-models"
#: A negative number as a value (argparse's own pattern misses ``-1e-3``).
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|nan)$", re.IGNORECASE)


class Formatter(argparse.HelpFormatter):
    """Help wrapped between words only: a name with hyphens (``hub-beam``) is never split at one."""

    def _split_lines(self, text, width):
        return textwrap.wrap(" ".join(text.split()), width, break_on_hyphens=False)

    def _fill_text(self, text, width, indent):
        return textwrap.fill(" ".join(text.split()), width, initial_indent=indent, subsequent_indent=indent,
                             break_on_hyphens=False)


class Parser(argparse.ArgumentParser):
    """argparse that raises ValueError instead of exiting, so that errors share one path, that
    takes a negative number in any notation (``--step -1e-3``) as a value, not as an option, and
    that wraps its help between words (:class:`Formatter`)."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", Formatter)
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message):
        raise BadInput(message)


def specification(args, registry, moment=None):
    """The model ``args.model`` of ``registry`` (its ``--moment``, if given) with ``--set`` applied;
    an unknown name is refused naming the choices (and that a mechanism file NAME.toml is taken) and
    the nearest of them; a model of ``run`` given to ``static`` is refused saying so."""
    if args.model not in registry:
        elsewhere = (f" ({args.model!r} is a model of run: its loads are laws of time)"
                     if registry is not MODELS and args.model in MODELS else "")
        hint = elsewhere or checks.nearest(args.model, tuple(registry))
        raise BadInput(f"model must be one of {', '.join(repr(name) for name in registry)}, or a mechanism file "
                       f"NAME.toml, got {checks.shown(args.model)}{hint}")
    engine_name(args.engine)
    assignments = dict(parse_assignment(text) for text in args.set)
    spec = make_model(args.model)
    if moment is not None:
        checks.one_of("--moment", moment, MOMENT_LAWS)
        if not isinstance(spec, SliderCrank):
            raise BadInput(f"--moment: model {args.model!r} has no driving moment")
        spec = dataclasses.replace(spec, moment=moment)
    return with_fields(spec, assignments)


def option_value(text: str):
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


def engine_options(texts) -> dict:
    """Engine options from ``--option NAME=VALUE`` texts; ``NAME.KEY=VALUE`` sets one entry of
    a dict-valued option (e.g. ``modes.rod=5``).  The engine checks names and values."""
    options: dict = {}
    for text in texts:
        name, sep, value = text.partition("=")
        name, value = name.strip(), value.strip()
        if not sep or not name or not value:
            raise BadInput(f"--option expects NAME=VALUE, got {checks.shown(text)}")
        key, dot, entry = name.partition(".")
        if dot:
            if not isinstance(options.setdefault(key, {}), dict):
                raise BadInput(f"--option {name}: {key} is already given a single value")
            options[key][entry] = option_value(value)
        elif isinstance(options.get(key), dict):
            raise BadInput(f"--option {name}: {key} is already given per entry")
        else:
            options[key] = option_value(value)
    return options


def add_common(sub, models, helps, written: str = "the outputs",
               summary: str = "the outputs' values and the accuracy lines") -> None:
    """The model (a name of ``models`` or a mechanism file) and the ``--engine``, ``--option``, ``--set``,
    ``--output`` and ``--quiet`` arguments of ``run``, ``static`` and ``modes``; ``helps``: the help of
    ``--option`` and of ``--set``; ``written``: what ``--output`` writes; ``summary``: what ``--quiet``
    leaves unprinted."""
    sub.add_argument("model", help=f"one of: {', '.join(models)}, or a mechanism file NAME.toml")
    sub.add_argument("--engine", default=DEFAULT_ENGINE,
                     help=f"one of: {', '.join(ENGINES)} (default {DEFAULT_ENGINE}), or an engine another package "
                          f"registers")
    sub.add_argument("--option", action="append", default=[], metavar="NAME=VALUE", help=helps[0])
    sub.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help=helps[1])
    sub.add_argument("--output", metavar="FILE.csv",
                     help=f"write {written} to this CSV file (and the run's record to FILE.csv.json)")
    sub.add_argument("--quiet", action="store_true", help=f"print no summary ({summary}); only the files written")


def defaults_text(attribute: str, package_default: float) -> str:
    """``pendulum 0.001, ..., spin-up-beam 0.01`` : each model's default step or sample interval (s)."""
    return ", ".join(f"{name} {getattr(make_model(name), attribute) or package_default:g}" for name in MODELS)


def add_resume(sub) -> None:
    """The ``--resume`` flag of a sweeping command."""
    sub.add_argument("--resume", action="store_true",
                     help=f"continue an interrupted run in the same --out folder: the cases it finished "
                          f"(recorded in {JOURNAL} there) are not run again")


def journal_of(args):
    """The journal of finished cases in ``args.out`` (read back with ``--resume``, else started afresh)."""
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


def add_scheduler(sub) -> None:
    """The ``--scheduler`` option of a sweeping command (:func:`scheduler`)."""
    sub.add_argument("--scheduler", metavar="ADDRESS",
                     help=f"run the cases on the dask.distributed scheduler at this address (e.g. "
                          f"tcp://10.0.0.5:8786; its workers need ancf-models installed), or "
                          f"'{cluster.LOCAL}' for a dask cluster of one worker process per core on this machine, "
                          f"started for the command; default: a process pool on this machine. Needs the "
                          f"dask extra ({cluster.INSTALL})")


def scheduler(args):
    """A context yielding the executor of a sweeping command's cases: None (the package's own local pool)
    without ``--scheduler``, else a dask client's (:func:`ancf_models.runtime.cluster.executor`), closed,
    and its local cluster with it, when the block is left."""
    return cluster.executor("--scheduler", args.scheduler)


def add_command(commands, name: str, summary: str, handler):
    """A subcommand ``name`` whose one-line ``summary`` is both its entry in the top-level help and the
    description of its own ``--help``."""
    sub = commands.add_parser(name, help=summary, description=summary[0].upper() + summary[1:] + ".")
    sub.set_defaults(handler=handler)
    return sub


def model_file(args):
    """The mechanism file ``args.model`` (``*.toml``) with ``--set`` applied to its key paths."""
    engine_name(args.engine)
    if not os.path.isfile(args.model):
        raise BadInput(f"model: no file {checks.shown(args.model, checks.PATH_SHOWN)}")
    from ..model.mechanism_files import TOP_KEYS, read_model  # deferred: only a .toml model needs it (tomllib)

    for text in args.set:
        key = re.split(r"[.\[=]", text.strip(), maxsplit=1)[0].strip()
        if "=" in text and key and key not in TOP_KEYS:
            raise BadInput(f"{checks.cut(args.model, checks.PATH_SHOWN)}: --set {checks.cut(key)}: not a key of "
                           f"a mechanism file{key_hint(args.model, key)}")
    try:
        model = read_model(args.model, args.set)
    except OSError as error:
        raise BadInput(f"model: cannot read {checks.shown(args.model, checks.PATH_SHOWN)}: "
                         f"{error.strerror or error}") from None
    return model


def key_hint(path, key: str) -> str:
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


def check_output(path) -> None:
    """ValueError unless the CSV ``path`` and its record (``path.json``) can be written."""
    for file in (path, record_path(path)):
        path_checks.writable_file("--output", file)


def add_load_steps(sub) -> None:
    """The ``--load-steps`` argument of a command that solves a static load path."""
    sub.add_argument("--load-steps", type=int, default=10, metavar="N",
                     help="equal load increments of the static solve (default 10)")


def load_steps(args) -> int:
    """``--load-steps``, checked (1 to the input limit) before anything runs."""
    if checks.integer_at_least("--load-steps", args.load_steps, 1) > MAX_LOAD_STEPS:
        raise BadInput(f"--load-steps must be at most {MAX_LOAD_STEPS}, got {args.load_steps}")
    return args.load_steps
