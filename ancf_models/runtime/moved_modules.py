"""Modules that moved when the package was laid out by concern, still importable by their old
names with a :class:`DeprecationWarning` naming the new place.

``import ancf_models.estimate`` (or ``from ancf_models import estimate``) gives a stand-in module
whose attributes are those of the new module (:data:`MOVED`), plus the few names that moved to a
third module on their own (``ancf_models.estimate.statement`` is now in :mod:`ancf_models.result`).
The stand-ins are made by an import hook (:class:`MovedFinder`) that :mod:`ancf_models` installs;
nothing in the package imports an old name.
"""
from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import sys
import types
import warnings

#: Old module -> (new module, {name: module it moved to on its own}).  An old name that its package now
#: gives to something else is not here: ``studies/converge/limit.py`` is ``richardson.py``, and
#: ``ancf_models.studies.converge.limit`` is its function ``limit`` (a stand-in module imported under
#: that name would replace the function in the package).
MOVED: dict[str, tuple[str, dict[str, str]]] = {
    "ancf_models.adaptive": ("ancf_models.accuracy.adaptive", {}),
    "ancf_models.estimate": ("ancf_models.accuracy.estimate",
                             dict.fromkeys(("statement", "FLAG_RELATIVE", "HOW_TO_ESTIMATE"), "ancf_models.result")),
    "ancf_models.converged": ("ancf_models.accuracy.converged", {}),
    "ancf_models.metrics": ("ancf_models.accuracy.metrics", {}),
    "ancf_models.progress": ("ancf_models.runtime.progress", {}),
    "ancf_models.interrupts": ("ancf_models.runtime.interrupts", {}),
    "ancf_models.folders": ("ancf_models.runtime.path_checks", {}),
    "ancf_models.provenance": ("ancf_models.runtime.provenance", {}),
    "ancf_models.cli_accuracy": ("ancf_models.cli.accuracy", {}),
    "ancf_models.studies.pools": ("ancf_models.runtime.pools", {}),
    "ancf_models.studies.journal": ("ancf_models.runtime.journal", {}),
    "ancf_models.reports.files": ("ancf_models.runtime.atomic", {}),
    "ancf_models.studies.convergence": ("ancf_models.studies.formulations", {}),
    "ancf_models.studies.honesty": ("ancf_models.studies.estimate_honesty", {}),
    "ancf_models.studies.bench.one": ("ancf_models.studies.bench.process_run", {}),
    "ancf_models.reports.converged_values": ("ancf_models.reports.converged", {}),
    "ancf_models.model.limits": ("ancf_models.model.input_limits", {}),
    "ancf_models.model.files": ("ancf_models.model.mechanism_files", {}),
    "ancf_models.model.toml_text": ("ancf_models.model.toml_writer", {}),
    "ancf_models.engines.profiles": ("ancf_models.engines.profile", {}),
}
#: Names of ``ancf_models.engines.profiles`` that became each engine's ``PROFILE``.
ENGINE_PROFILES = {"EXUDYN": "ancf_models.engines.exudyn_engine.profile",
                   "REFERENCE": "ancf_models.engines.reference_engine.profile",
                   "FFR": "ancf_models.engines.ffr_engine.profile"}


def warn_moved(old: str, new: str, stacklevel: int = 3) -> None:
    """The DeprecationWarning of a name that moved from ``old`` to ``new``."""
    warnings.warn(f"{old} moved to {new}; import it from there (the old name will be removed)",
                  DeprecationWarning, stacklevel=stacklevel)


class _Moved(types.ModuleType):
    """The stand-in of a moved module: its attributes are looked up where they went."""

    def __init__(self, old: str):
        super().__init__(old)
        self.__moved_to__, self.__moved_names__ = MOVED[old]

    def __getattr__(self, name: str):
        if name.startswith("__"):
            raise AttributeError(name)
        if self.__name__ == "ancf_models.engines.profiles" and name in ENGINE_PROFILES:
            return importlib.import_module(ENGINE_PROFILES[name]).PROFILE
        where = self.__moved_names__.get(name, self.__moved_to__)
        return getattr(importlib.import_module(where), name)

    def __dir__(self):
        return sorted(set(dir(importlib.import_module(self.__moved_to__))) | set(self.__moved_names__))


class MovedFinder(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Finds the old names of :data:`MOVED` (only those: every other import is left to Python)."""

    def find_spec(self, fullname, path=None, target=None):
        if fullname not in MOVED:
            return None
        return importlib.machinery.ModuleSpec(fullname, self)

    def create_module(self, spec):
        warn_moved(spec.name, MOVED[spec.name][0], stacklevel=6)
        return _Moved(spec.name)

    def exec_module(self, module):
        """Nothing to run: the stand-in forwards every attribute."""


def install() -> None:
    """Put :class:`MovedFinder` on ``sys.meta_path`` (once)."""
    if not any(isinstance(finder, MovedFinder) for finder in sys.meta_path):
        sys.meta_path.append(MovedFinder())
