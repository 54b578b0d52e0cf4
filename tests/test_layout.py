"""The package layout: no import cycles, the reference solver imports nothing from ancf_models
and only the reference engine uses it, the model imports no solver, no module
is over 500 lines, no module probes an object's attributes, every import inside a
function says why it is there, and a Mechanism holds only the types every engine knows."""
import ast
import io
import pathlib
import re
import sys
import tokenize

import pytest

from ancf_models import Constant, Mechanism, NodeRef, Pendulum, PointForce
from ancf_models.engines import ENGINES
from ancf_models.errors import BadInput
from ancf_models.model.laws import LAWS
from ancf_models.model.mechanism import JOINTS, LOADS
from ancf_models.model.outputs import OUTPUTS
from messages import raises

ROOT = pathlib.Path(__file__).resolve().parent.parent
PACKAGES = ("ancf_models", "reference_solver")
MAX_LINES = 500
#: What the model description must not import (it is solver-free).
SOLVERS = ("exudyn", "scipy.integrate", "reference_solver", "ancf_models.engines")


def _module_name(path: pathlib.Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


#: module name -> source file, for every module of PACKAGES
MODULES = {_module_name(p): p for package in PACKAGES for p in sorted((ROOT / package).rglob("*.py"))}


def _is_type_checking(node: ast.If) -> bool:
    return "TYPE_CHECKING" in (getattr(node.test, "id", None), getattr(node.test, "attr", None))


def _import_nodes(tree):
    """Every Import / ImportFrom of ``tree``, at module level or in functions and classes,
    except under ``if TYPE_CHECKING:`` (not run)."""
    stack = [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node
        elif isinstance(node, ast.If) and _is_type_checking(node):
            stack.extend(node.orelse)
        else:
            stack.extend(ast.iter_child_nodes(node))


def imports(module: str) -> list:
    """``(line, target, named)`` per name imported by ``module``, relative imports resolved:
    ``import X`` loads X; ``from X import Y`` loads X.Y if that is a module of PACKAGES,
    else X; ``named`` is X.Y (for a package outside, e.g. ``from scipy import integrate``)."""
    path = MODULES[module]
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    out = []
    for node in _import_nodes(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out.extend((node.lineno, alias.name, alias.name) for alias in node.names)
            continue
        base = node.module or ""
        if node.level:
            parts = package.split(".")
            anchor = ".".join(parts[:len(parts) - node.level + 1])
            base = f"{anchor}.{base}" if base else anchor
        for alias in node.names:
            named = f"{base}.{alias.name}"
            out.append((node.lineno, named if named in MODULES else base, named))
    return out


def import_edges(module: str) -> set:
    """The modules of PACKAGES that ``module`` imports (no edges to the parent packages
    Python also initialises, nor to itself)."""
    return {target for _, target, _ in imports(module) if target in MODULES} - {module}


def import_graph() -> dict:
    return {module: import_edges(module) for module in MODULES}


def cycles(graph: dict) -> list:
    """The strongly connected components of more than one module (Tarjan), each as one
    cycle through all of its members' edges found by DFS, e.g. ``[a, b, c, a]``."""
    index, low, on_stack, stack, components = {}, {}, set(), [], []

    def connect(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                connect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = set()
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.add(w)
                if w == v:
                    break
            if len(component) > 1:
                components.append(component)

    for v in sorted(graph):
        if v not in index:
            connect(v)
    return [_cycle_in(graph, component) for component in components]


def _cycle_in(graph: dict, component: set) -> list:
    """A cycle through the first (sorted) module of ``component``, found by breadth-first search."""
    start = min(component)
    previous, frontier = {start: None}, [start]
    while frontier:
        following = []
        for v in frontier:
            for w in sorted(graph[v] & component):
                if w == start:
                    path = [v]
                    while previous[path[-1]] is not None:
                        path.append(previous[path[-1]])
                    return [*reversed(path), start]
                if w not in previous:
                    previous[w] = v
                    following.append(w)
        frontier = following
    raise AssertionError(f"no cycle in the component {sorted(component)}")


def test_the_cycle_finder_finds_cycles():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a", "d"}, "d": set(), "e": {"e"}}
    assert cycles(graph) == [["a", "b", "c", "a"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_import_edges_resolve_relative_imports_to_modules():
    edges = import_edges("ancf_models.engines")              # from ..model import checks
    assert "ancf_models.model.checks" in edges and "ancf_models.model" not in edges
    assert "ancf_models.engines.exudyn_engine.build" in import_edges("ancf_models.engines.exudyn_engine.run")
    assert "ancf_models.engines.get_engine" not in MODULES
    assert "ancf_models.engines" in import_edges("ancf_models.accuracy.metrics")       # inside a function


def test_no_import_cycles():
    found = cycles(import_graph())
    assert not found, "import cycles:\n" + "\n".join(" -> ".join(c) for c in found)


def test_reference_solver_imports_nothing_from_ancf_models():
    # only itself, NumPy, SciPy and the standard library: it takes its own description (reference_solver.description)
    bad = [(module, line, named) for module in MODULES if module.split(".")[0] == "reference_solver"
           for line, target, named in imports(module)
           if target.split(".")[0] not in ("reference_solver", "numpy", "scipy") + tuple(sys.stdlib_module_names)]
    assert not bad, bad


def test_only_the_reference_engine_imports_the_reference_solver():
    # reference_solver stays an independent check of the other engines
    bad = [(module, line, named) for module in MODULES if module.split(".")[0] == "ancf_models"
           and not (module + ".").startswith("ancf_models.engines.reference_engine.")
           for line, target, named in imports(module) if target.split(".")[0] == "reference_solver"]
    assert not bad, bad


def test_the_model_imports_no_solver():
    bad = [(module, line, named) for module in MODULES if (module + ".").startswith("ancf_models.model.")
           for line, target, named in imports(module) for name in (target, named)
           if any(name == s or name.startswith(s + ".") for s in SOLVERS)]
    assert not bad, bad


#: Where the studies and reports live: they learn what they need of an engine from its profile.
ENGINE_FREE = ("ancf_models.studies", "ancf_models.reports")


def _docstrings(tree) -> set:
    """The ids of the docstring nodes of ``tree`` (module, classes, functions)."""
    kinds = (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)
    return {id(node.body[0].value) for node in ast.walk(tree) if isinstance(node, kinds) and node.body
            and isinstance(node.body[0], ast.Expr) and isinstance(node.body[0].value, ast.Constant)}


def engine_literals(source: str, names) -> list:
    """``(line, text)`` of every string literal of ``source`` outside docstrings (f-strings' literal
    parts included) that is one of the engine ``names`` or starts with one and a space ("exudyn GA")."""
    tree = ast.parse(source)
    skip = _docstrings(tree)
    return [(node.lineno, node.value) for node in ast.walk(tree)
            if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in skip
            and any(node.value == name or node.value.startswith(name + " ") for name in names)]


def test_the_literal_finder_finds_engine_names():
    source = 'def f():\n    """exudyn in a docstring"""\n    return "exudyn", f"{x} GA", "exudyn GA", "reference_x"\n'
    assert engine_literals(source, ENGINES) == [(3, "exudyn"), (3, "exudyn GA")]


def test_studies_and_reports_name_no_engine():
    """Engine knowledge lives in the engines' profiles (``ancf_models/engines/profiles.py``), not in a study."""
    found = [(module, line, text) for module, path in MODULES.items()
             if any(module == p or module.startswith(p + ".") for p in ENGINE_FREE)
             for line, text in engine_literals(path.read_text(), ENGINES)]
    assert not found, found


#: The engines' and their libraries' names as prose writes them ("Exudyn solver settings", "the FFR"):
#: each registered name capitalised and in capitals, and the libraries the engines run on.
ENGINE_WORDS = sorted({form for name in ENGINES for form in (name.capitalize(), name.upper())}
                      | {"Exudyn", "FFR", "reference_solver"})
#: ``(module, text)`` of literals of ENGINE_FREE that hold one of ENGINE_WORDS and are no engine knowledge.
#: "Reference" is also plain English ("Reference runs"): none is allowed yet, add one here with its reason.
ENGINE_WORDS_ALLOWED: set = set()


def engine_words(source: str, words) -> list:
    """``(line, text)`` of every string literal of ``source`` outside docstrings (f-strings' literal parts
    included) that holds one of ``words`` as a word ("Exudyn settings", "the FFR's modes")."""
    tree = ast.parse(source)
    skip = _docstrings(tree)
    pattern = re.compile(r"\b(?:" + "|".join(map(re.escape, words)) + r")\b")
    return sorted((node.lineno, node.value) for node in ast.walk(tree)
                  if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in skip
                  and pattern.search(node.value))


def test_the_word_finder_finds_engine_names_in_prose():
    source = ('def f():\n    """Exudyn in a docstring"""\n'
              '    return f"{x} Exudyn settings", "the FFR\'s modes", "FFRs", "exudyn", "Reference runs"\n')
    assert engine_words(source, ENGINE_WORDS) == [(3, " Exudyn settings"), (3, "Reference runs"),
                                                  (3, "the FFR's modes")]


def test_studies_and_reports_name_no_engine_in_prose():
    """How a report names an engine in prose is its profile's ``display_name``, not a literal of a study or report."""
    found = [(module, line, text) for module, path in MODULES.items()
             if any(module == p or module.startswith(p + ".") for p in ENGINE_FREE)
             for line, text in engine_words(path.read_text(), ENGINE_WORDS)
             if (module, text) not in ENGINE_WORDS_ALLOWED]
    assert not found, found


#: ``(module, attribute)`` of the literal getattr calls allowed, with the reason.
PROBING_ALLOWED = {
    # ProcessPoolExecutor has no public way to its worker processes and result queue, which
    # stop_pool must terminate and close; read where present (CPython's private attributes)
    ("ancf_models.runtime.pools", "_processes"),
    ("ancf_models.runtime.pools", "_result_queue"),
    ("ancf_models.runtime.pools", "_executor_manager_thread"),   # joined, so that the exit does not race it
}


def probing_calls(source: str) -> list:
    """``(line, attribute)`` of every ``hasattr(...)`` call of ``source`` and every ``getattr(x, "name", ...)``
    whose attribute is a string literal: an object says what it is by its type or a declared field, not by
    the attributes it happens to have (a ``getattr(x, f.name)`` over ``dataclasses.fields`` is no probing)."""
    out = []
    for node in ast.walk(ast.parse(source)):
        if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)):
            continue
        name = node.args[1] if len(node.args) > 1 else None
        literal = name.value if isinstance(name, ast.Constant) and isinstance(name.value, str) else None
        if node.func.id == "hasattr" or (node.func.id == "getattr" and literal is not None):
            out.append((node.lineno, literal))
    return sorted(out)


def test_the_probing_finder_finds_probing():
    source = ('def f(x, names):\n    if hasattr(x, "node"):\n        return getattr(x, "driven", False)\n'
              '    return [getattr(x, f.name) for f in fields(x)], getattr(x, names[0]), getattr(x, f"get_{x}")\n')
    assert probing_calls(source) == [(2, "node"), (3, "driven")]


def test_no_module_probes_attributes():
    found = [(module, line, attribute) for module, path in MODULES.items()
             for line, attribute in probing_calls(path.read_text()) if (module, attribute) not in PROBING_ALLOWED]
    assert not found, found


def function_imports(source: str) -> list:
    """``(line, code)`` of every import inside a function of ``source`` (not under ``if TYPE_CHECKING:``)
    with no comment on its lines or the line above saying why it is not at the top of the module."""
    commented = {token.start[0] for token in tokenize.generate_tokens(io.StringIO(source).readline)
                 if token.type == tokenize.COMMENT}
    lines = source.splitlines()
    out = []
    stack = [(ast.parse(source), False)]
    while stack:
        node, inside = stack.pop()
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            if inside and not commented & set(range(node.lineno - 1, node.end_lineno + 1)):
                out.append((node.lineno, lines[node.lineno - 1].strip()))
            continue
        if isinstance(node, ast.If) and _is_type_checking(node):
            stack.extend((child, inside) for child in node.orelse)
            continue
        inside = inside or isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))
        stack.extend((child, inside) for child in ast.iter_child_nodes(node))
    return sorted(out)


def test_the_import_finder_finds_imports_without_a_reason():
    source = ("import os\nfrom typing import TYPE_CHECKING\n\n\ndef f():\n    import json\n"
              "    import csv  # only here: a reason\n    # deferred: a reason\n    import math\n"
              "    if TYPE_CHECKING:\n        import re\n")
    assert function_imports(source) == [(6, "import json")]


def test_every_import_in_a_function_says_why():
    """An import belongs at the top of its module unless deferring it saves start-up time or breaks a cycle:
    then a comment says which (``# only here: ...``, ``# deferred: ...``, ``# cycle: ...``)."""
    found = [(module, line, code) for module, path in MODULES.items()
             for line, code in function_imports(path.read_text())]
    assert not found, found


def test_no_module_is_over_500_lines():
    long = {module: n for module, path in MODULES.items() if (n := len(path.read_text().splitlines())) > MAX_LINES}
    assert not long, f"modules over {MAX_LINES} lines: {long}"


# ---------------------------------------------------------------- what a Mechanism holds
@pytest.mark.parametrize("field, allowed", [("joints", JOINTS), ("loads", LOADS), ("outputs", OUTPUTS)])
def test_mechanism_rejects_objects_of_unknown_type(field, allowed):
    mech = Pendulum().mechanism()
    items = getattr(mech, field)
    with raises(BadInput, f"{field}[{len(items)}]", *(t.__name__ for t in allowed), "str"):
        Mechanism(**{**{f: getattr(mech, f) for f in ("beams", "joints", "loads", "gravity", "outputs")},
                     field: (*items, "pin")})


def test_mechanism_rejects_a_load_law_of_unknown_type():
    mech = Pendulum().mechanism()
    with raises(BadInput, "PointForce.law", *(t.__name__ for t in LAWS), "function"):
        Mechanism(beams=mech.beams, loads=(PointForce(NodeRef("beam", -1), (0.0, 1.0), lambda t: 1.0),))
    assert Mechanism(beams=mech.beams, loads=(PointForce(NodeRef("beam", -1), (0.0, 1.0), Constant(2.0)),))
