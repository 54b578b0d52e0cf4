"""The house: a small top level, packages on declared floors that import only downwards, each
engine's knowledge inside its own package, and no traceback read to tell bad input from a failure.

The floors (docs/architecture.md, "The floors") are :data:`FLOORS`; a module may import its own
package and the floors below it, never one above (imports under ``if TYPE_CHECKING:`` are not
run and do not count)."""
import ast
import importlib
import sys
import types

import pytest
from test_layout import MODULES, ROOT, import_graph

from ancf_models.engines import ENGINES, engine_class
from ancf_models.runtime.moved_modules import MOVED

#: The floors of ``ancf_models``, bottom first: the top-level module or package each module
#: belongs to.  ``""`` is the package's ``__init__`` (the public API), the top.
FLOORS = ("errors", "data", "runtime", "model", "settings", "problems", "result", "engines", "accuracy", "api",
          "studies", "reports", "cli", "__main__", "")
#: The most modules at the top of ``ancf_models`` (``__init__`` and ``__main__`` included).
MAX_TOP_LEVEL = 8


def floor(module: str) -> str | None:
    """The floor of a module of ``ancf_models`` (None for ``reference_solver``'s)."""
    parts = module.split(".")
    if parts[0] != "ancf_models":
        return None
    return parts[1] if len(parts) > 1 else ""


def upward_imports(graph: dict) -> list:
    """``(module, imported)`` for every import of a module on a higher floor than its importer's."""
    return sorted((module, target) for module, targets in graph.items() if floor(module) is not None
                  for target in targets if floor(target) is not None
                  and FLOORS.index(floor(target)) > FLOORS.index(floor(module)))


def test_every_module_is_on_a_declared_floor():
    unknown = sorted({floor(m) for m in MODULES if floor(m) is not None} - set(FLOORS))
    assert not unknown, f"packages or top-level modules on no floor: {unknown} (add them to FLOORS, in order)"


def test_the_upward_finder_finds_an_upward_import():
    graph = {"ancf_models.model.x": {"ancf_models.api"}, "ancf_models.api": {"ancf_models.model.x"}}
    assert upward_imports(graph) == [("ancf_models.model.x", "ancf_models.api")]


def test_no_module_imports_a_floor_above_its_own():
    found = upward_imports(import_graph())
    assert not found, "imports of a floor above:\n" + "\n".join(f"{a} -> {b}" for a, b in found)


def test_the_top_level_is_a_few_modules():
    top = sorted(p.name for p in (ROOT / "ancf_models").glob("*.py"))
    assert len(top) <= MAX_TOP_LEVEL, top
    assert {"__init__.py", "__main__.py", "api.py", "result.py", "settings.py", "errors.py"} <= set(top)


def test_no_traceback_is_read():
    """Bad input is told from an engine's failure by its type (BadInput), not by reading bytecode."""
    found = [(module, node.lineno) for module, path in MODULES.items()
             for node in ast.walk(ast.parse(path.read_text()))
             if isinstance(node, ast.Attribute) and node.attr in ("tb_lasti", "tb_frame", "co_code")]
    assert not found, found


@pytest.mark.parametrize("name", list(ENGINES))
def test_each_engine_keeps_its_profile_in_its_own_package(name):
    cls = engine_class(name)
    package = cls.__module__.rsplit(".", 1)[0] if cls.__module__.count(".") > 2 else cls.__module__
    profile_module = importlib.import_module(f"{package}.profile")
    assert cls.profile is profile_module.PROFILE
    assert not (ROOT / "ancf_models" / "engines" / "profiles.py").exists()


@pytest.mark.parametrize("old", sorted(MOVED))
def test_a_moved_module_still_imports_by_its_old_name_with_a_warning(old):
    new, _ = MOVED[old]
    sys.modules.pop(old, None)
    with pytest.warns(DeprecationWarning, match=new.replace(".", r"\.")):
        stand_in = importlib.import_module(old)
    public = [name for name in vars(importlib.import_module(new)) if not name.startswith("_")][:5]
    assert public and all(getattr(stand_in, name) is getattr(importlib.import_module(new), name) for name in public)


@pytest.mark.parametrize("old", sorted(MOVED))
def test_no_old_name_replaces_what_its_package_holds_now(old):
    """Importing a stand-in sets it as an attribute of its package: none may take the name of a function or
    class the package defines now."""
    parent, _, child = old.rpartition(".")
    now = vars(importlib.import_module(parent)).get(child)
    assert now is None or isinstance(now, types.ModuleType), (old, now)


def test_names_that_moved_on_their_own_are_found_where_they_went():
    from ancf_models import result
    from ancf_models.engines.exudyn_engine.profile import PROFILE

    with pytest.warns(DeprecationWarning):
        from ancf_models import estimate
        from ancf_models.accuracy import limits_of
        from ancf_models.engines.profiles import EXUDYN
    assert estimate.statement is result.statement and EXUDYN is PROFILE
    assert limits_of is importlib.import_module("ancf_models.accuracy.table").requested_bounds
