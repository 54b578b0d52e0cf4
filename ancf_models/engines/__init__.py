"""Engines, imported lazily so that one engine never loads another's dependencies."""
from __future__ import annotations

import importlib

from .. import checks

#: Engine name -> "module:class"; the module is imported only when used.
ENGINES = {
    "exudyn": "ancf_models.engines.exudyn_engine:ExudynEngine",
    "reference": "ancf_models.engines.reference_engine:ReferenceEngine",
}


def get_engine(name: str):
    """A new instance of the engine called ``name``."""
    checks.one_of("engine", name, tuple(ENGINES))
    module, cls = ENGINES[name].split(":")
    return getattr(importlib.import_module(module), cls)()
