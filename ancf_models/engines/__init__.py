"""Engines, imported lazily so that one engine never loads another's dependencies.

Each engine is a package here implementing :class:`~ancf_models.engines.base.Engine`
and registered by one line in :data:`ENGINES`.
"""
from __future__ import annotations

import importlib

from ..model import checks

#: Engine name -> "module:class"; the module is imported only when used.
ENGINES = {
    "exudyn": "ancf_models.engines.exudyn_engine:ExudynEngine",
    "reference": "ancf_models.engines.reference_engine:ReferenceEngine",
    "ffr": "ancf_models.engines.ffr_engine:FFREngine",
}


def get_engine(name: str):
    """A new instance of the engine called ``name``."""
    checks.one_of("engine", name, tuple(ENGINES))
    module, cls = ENGINES[name].split(":")
    return getattr(importlib.import_module(module), cls)()


def engine_status(names=None) -> dict:
    """For each of ``names`` (default: every registered engine): None if it loads here,
    else why not (its ImportError as one line)."""
    status = {}
    for name in names or ENGINES:
        try:
            get_engine(name)
        except ImportError as error:
            status[name] = f"{type(error).__name__}: {error}"
        else:
            status[name] = None
    return status


def available_engines(names=None) -> tuple:
    """The engines among ``names`` (default: every registered one) that load here."""
    return tuple(name for name, why in engine_status(names).items() if why is None)
