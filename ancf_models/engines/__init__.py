"""Engines, imported lazily so that one engine never loads another's dependencies.

Each engine of this package is a package here implementing
:class:`~ancf_models.engines.base.Engine`, registered by one line in :data:`ENGINES`.
An engine from another package registers through the entry-point group
:data:`ENTRY_POINT_GROUP` (``name = "module:Class"`` in its distribution's metadata).
Wherever the package takes an engine it takes a registered name or an :class:`Engine`
subclass itself, as :func:`scipy.integrate.solve_ivp` takes a solver class.  What the
studies need to know of an engine is its profile (:func:`engine_profile`).
"""
from __future__ import annotations

import importlib

from ..errors import BadInput
from ..model import checks
from .base import Engine, EngineRun
from .profile import EngineProfile

#: Engine name -> "module:class" of this package's engines; the module is imported only when used.
ENGINES = {
    "exudyn": "ancf_models.engines.exudyn_engine:ExudynEngine",
    "reference": "ancf_models.engines.reference_engine:ReferenceEngine",
    "ffr": "ancf_models.engines.ffr_engine:FFREngine",
}
#: The entry-point group through which engines from other packages register.
ENTRY_POINT_GROUP = "ancf_models.engines"
#: The engine of a run that names none (``simulate``, ``run``).
DEFAULT_ENGINE = "exudyn"
#: The engine every other is validated against: the paper's own element (eq. 14).
REFERENCE_ENGINE = "reference"

__all__ = ["DEFAULT_ENGINE", "ENGINES", "ENTRY_POINT_GROUP", "REFERENCE_ENGINE", "Engine", "EngineProfile",
           "EngineRun", "available_engines", "engine_class", "engine_name", "engine_profile", "engine_status",
           "get_engine", "registered_engines"]


def _entry_points() -> dict:
    """The engines registered by other packages: name -> entry point (read from the installed metadata)."""
    from importlib.metadata import entry_points  # only here: reading the metadata costs start-up time

    return {point.name: point for point in entry_points(group=ENTRY_POINT_GROUP)}


def registered_engines() -> tuple[str, ...]:
    """The names of every registered engine: this package's, then those of the entry-point group
    (sorted); ValueError if an entry point takes the name of one of this package's engines."""
    others = _entry_points()
    taken = sorted(set(others) & set(ENGINES))
    if taken:
        raise BadInput(f"entry point group {ENTRY_POINT_GROUP}: {', '.join(taken)} is the name of one of "
                         f"this package's engines")
    return (*ENGINES, *sorted(others))


def engine_class(engine: str | type[Engine]) -> type[Engine]:
    """The :class:`Engine` subclass ``engine`` (a registered name, or the class itself).

    ValueError for an unknown name or a class that is not an Engine; an engine whose module
    cannot be imported here raises its ImportError.
    """
    if isinstance(engine, type):
        if not issubclass(engine, Engine) or not engine.name:
            raise BadInput(f"engine must be a registered name or an Engine subclass with a name, "
                             f"got {engine.__name__}")
        return engine
    if engine in ENGINES:
        module, name = ENGINES[engine].split(":")
        cls = getattr(importlib.import_module(module), name)
    else:
        points = _entry_points()
        if not isinstance(engine, str) or engine not in points:
            checks.one_of("engine", engine, registered_engines())
        cls = points[engine].load()
        if not (isinstance(cls, type) and issubclass(cls, Engine)):
            raise BadInput(f"engine {engine!r}: entry point {points[engine].value} is not an Engine subclass")
    if cls.name != engine:
        raise BadInput(f"engine {engine!r}: its class {cls.__name__} is named {cls.name!r}")
    return cls


def get_engine(engine: str | type[Engine]) -> Engine:
    """A new instance of ``engine`` (a registered name or an Engine subclass)."""
    return engine_class(engine)()


def engine_name(engine: str | type[Engine]) -> str:
    """The name of ``engine`` (a registered name, checked, or an Engine subclass)."""
    return engine_class(engine).name


def engine_profile(engine: str | type[Engine]) -> EngineProfile:
    """The :class:`~.profile.EngineProfile` of ``engine``; ValueError naming what is missing when it
    has none (a study never falls back on another engine's settings)."""
    cls = engine_class(engine)
    if not isinstance(cls.profile, EngineProfile):
        raise BadInput(f"engine {cls.name!r} has no profile: {cls.__name__}.profile must be an EngineProfile "
                         f"(its bench families, stress integrators, validation tolerances and line style; "
                         f"docs/architecture.md, 'Adding an engine'), got {cls.profile!r}")
    return cls.profile


def engine_status(names=None) -> dict:
    """For each of ``names`` (default: every registered engine): None if it loads here,
    else why not (its ImportError as one line)."""
    status: dict[str, str | None] = {}
    for name in registered_engines() if names is None else names:
        try:
            engine_class(name)
        except ImportError as error:
            status[name] = f"{type(error).__name__}: {error}"
        else:
            status[name] = None
    return status


def available_engines(names=None) -> tuple[str, ...]:
    """The engines among ``names`` (default: every registered one) that load here."""
    return tuple(name for name, why in engine_status(names).items() if why is None)
