"""Property-based tests (Hypothesis): generated mechanisms (beams, rigid bodies, point masses) and
mutated mechanism files end in a one-line error with exit status 2 (bad input), a one-line
SimulationError with exit status 1, or a finite result (exit status 0); never a traceback, never a
hang.  Random ``accuracy=`` requests end in a one-line BadInput or AccuracyNotReached, a
SimulationError, or a result that met them.

The everyday tier tries a few dozen inputs, derandomized (the same ones on every run); the full
tier (``--full``) a few hundred, random.  Each test counts what it tried in :data:`COUNTS`; set
``ANCF_FUZZ_COUNTS=FILE`` to have the counts written as JSON when the session ends.
"""
import collections
import contextlib
import io
import json
import math
import os
import tempfile
import time
import tomllib
import traceback

import numpy as np
import pytest
from hypothesis import HealthCheck, given, note, settings
from hypothesis import strategies as st

from ancf_models import Pendulum, SimulationError, SliderCrank, simulate
from ancf_models.cli import main
from ancf_models.errors import BadInput
from ancf_models.model.input_limits import MAX_ELEMENTS
from ancf_models.model.mechanism_files import load_model, model_text, toml_lines
from ancf_models.problems.kane import SpinUpBeam
from messages import names

FOUR_BAR = os.path.join(os.path.dirname(__file__), os.pardir, "examples", "four_bar.toml")
ENGINES = ("exudyn", "reference", "ffr")
#: A run slower than this (s) counts as a hang.
HANG = 60.0
#: What the tests tried and found: inputs, exit statuses, tracebacks, hangs.
COUNTS = collections.Counter()

EVERYDAY = settings(max_examples=25, deadline=None, derandomize=True, database=None,
                    suppress_health_check=list(HealthCheck))
FULL = settings(max_examples=1000, deadline=None, database=None, suppress_health_check=list(HealthCheck))


def teardown_module():
    for kind in {key.split(":")[0] for key in COUNTS}:
        COUNTS[f"{kind}: tracebacks"] += 0
        COUNTS[f"{kind}: hangs"] += 0
    path = os.environ.get("ANCF_FUZZ_COUNTS")
    if path:
        with open(path, "w") as fh:
            json.dump(dict(COUNTS), fh, indent=1, sort_keys=True)


def _base_texts() -> list:
    with open(FOUR_BAR) as fh:
        four_bar = fh.read()
    return [four_bar, model_text(Pendulum()), model_text(SliderCrank(moment="eq46")), model_text(SpinUpBeam())]


BASES = _base_texts()


# ---------------------------------------------------------------- nasty values
def _deep(depth: int, inner) -> object:
    for _ in range(depth):
        inner = [inner]
    return inner


FLOATS = st.one_of(st.sampled_from([0.0, -0.0, -1.0, 1e-300, 1e300, 1.7976931348623157e308, math.nan, math.inf,
                                    -math.inf, 1e-12, 0.5, 2.5e-4, 1e15]),
                   st.floats(allow_nan=True, allow_infinity=True))
INTEGERS = st.sampled_from([0, -1, 1, 2, 3, -3, MAX_ELEMENTS + 1, 10**9, 2**63 - 1, -2**63, 2**64, 10**400])
STRINGS = st.one_of(st.sampled_from(["", "crank", "rod", "beam", "coupler", "Pin", "Clamp", "Piecewise", "SpinUp",
                                     "\u00e9\u4e2d\U0001f600", "a\x00b", "[[[", "{"]),
                    st.text(max_size=20), st.builds("x".__mul__, st.just(100_000)))
LAWS = st.one_of(
    st.fixed_dictionaries({"type": st.just("Constant"), "value": FLOATS}),
    st.fixed_dictionaries({"type": st.just("ExponentialRise"), "amplitude": FLOATS, "time_constant": FLOATS}),
    st.fixed_dictionaries({"type": st.just("SpinUp"), "final_rate": FLOATS, "duration": FLOATS}),
    st.fixed_dictionaries({"type": st.just("Piecewise"),
                           "pieces": st.lists(st.fixed_dictionaries({"type": st.sampled_from(
                               ["Constant", "Piecewise", "SpinUp", "Linear"]), "value": FLOATS}), max_size=3),
                           "breakpoints": st.lists(FLOATS, max_size=3)}))
PLACES = st.fixed_dictionaries({"beam": STRINGS}, optional={"index": INTEGERS, "fraction": FLOATS})
VALUES = st.recursive(
    st.one_of(FLOATS, INTEGERS, STRINGS, st.booleans(), LAWS, PLACES,
              st.builds(_deep, st.sampled_from([3, 20, 400]), st.just(1.0))),
    lambda inner: st.one_of(st.lists(inner, max_size=4), st.dictionaries(STRINGS, inner, max_size=3)),
    max_leaves=6)


# ---------------------------------------------------------------- mutations
def _paths(data, prefix=()):
    """Every key path of ``data`` (tables and lists), the root included."""
    yield prefix
    if isinstance(data, dict):
        for key, value in data.items():
            yield from _paths(value, prefix + (key,))
    elif isinstance(data, list):
        for k, value in enumerate(data):
            yield from _paths(value, prefix + (k,))


@st.composite
def mutated_data(draw, data):
    """``data`` (a parsed file) with one to three changes: a value replaced, a key removed or added."""
    for _ in range(draw(st.integers(1, 3))):
        paths = [p for p in _paths(data) if p]
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        node = data
        for step in path[:-1]:
            node = node[step]
        action = draw(st.sampled_from(["replace", "replace", "remove", "add"]))
        if action == "replace":
            node[path[-1]] = draw(VALUES)
        elif action == "remove":
            del node[path[-1]]
        elif isinstance(node, dict):
            node[draw(STRINGS)] = draw(VALUES)
        else:
            node.append(draw(VALUES))
    return data


@st.composite
def mutated_text(draw, text):
    """``text`` with a slice cut, a line doubled, or random text inserted."""
    action = draw(st.sampled_from(["cut", "double", "insert", "truncate"]))
    lines = text.splitlines(keepends=True)
    if action == "cut":
        a = draw(st.integers(0, len(text)))
        return text[:a] + text[a + draw(st.integers(1, 40)):]
    if action == "double":
        k = draw(st.integers(0, len(lines) - 1))
        return "".join(lines[:k + 1] + lines[k:])
    if action == "insert":
        a = draw(st.integers(0, len(text)))
        return text[:a] + draw(st.one_of(st.text(max_size=10), st.sampled_from(["[" * 500, "{a=" * 300, "\x00",
                                                                                  "= nan", "]]", '"""']))) + text[a:]
    return text[:draw(st.integers(0, len(text)))]


def _as_text(data) -> str:
    try:
        return "\n".join(toml_lines(data)) + "\n"
    except (ValueError, RecursionError):       # a value TOML cannot hold: write something parseable
        return "x = 1\n"


FILES = st.one_of(
    st.sampled_from(BASES).flatmap(mutated_text),
    st.sampled_from(BASES).map(tomllib.loads).flatmap(mutated_data).map(_as_text))


# ---------------------------------------------------------------- the property
def _check_command(argv, folder, kind):
    """Run the command line in this process; assert the property; count what happened (under ``kind``)."""
    COUNTS[f"{kind}: inputs"] += 1
    out, err = io.StringIO(), io.StringIO()
    start = time.perf_counter()
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            status = main(argv)
    except BaseException:
        COUNTS[f"{kind}: tracebacks"] += 1
        note(traceback.format_exc())
        raise
    if time.perf_counter() - start > HANG:
        COUNTS[f"{kind}: hangs"] += 1
        pytest.fail(f"{argv} took {time.perf_counter() - start:.0f} s")
    COUNTS[f"{kind}: exit status {status}"] += 1
    lines = err.getvalue().strip().splitlines()
    note(f"status {status}: {err.getvalue()[:500]!r}")
    assert status in (0, 1, 2)
    if status:
        assert len(lines) == 1 and lines[0].startswith("error: ") and len(lines[0]) < 1000, lines
        if status == 1:
            assert any(names(lines[0], engine) for engine in ENGINES), lines     # the engine that failed
    else:
        data = np.loadtxt(os.path.join(folder, "out.csv"), delimiter=",", skiprows=1, ndmin=2)
        assert np.all(np.isfinite(data))


def _run_file(text, engine, step, kind="mutated files"):
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "m.toml")
        with open(path, "w", encoding="utf-8", errors="surrogatepass") as fh:
            fh.write(text)
        _check_command(["run", path, "--engine", engine, "--t-end", "0.01", "--step", step, "--sample", "0.005",
                        "--output", os.path.join(folder, "out.csv")], folder, kind)


@EVERYDAY
@given(FILES, st.sampled_from(ENGINES), st.sampled_from(["1e-3", "5e-4"]))
def test_mutated_files_end_well(text, engine, step):
    _run_file(text, engine, step)


@pytest.mark.slow
@FULL
@given(FILES, st.sampled_from(ENGINES), st.sampled_from(["1e-3", "5e-4"]))
def test_mutated_files_end_well_long(text, engine, step):
    _run_file(text, engine, step)


# ---------------------------------------------------------------- generated mechanisms
NICE = st.floats(1e-3, 1e3)


def mostly(nice, nasty):
    """``nice`` about 19 times in 20, else ``nasty``."""
    return st.integers(0, 19).flatmap(lambda k: nasty if k == 0 else nice)


BEAMS = st.fixed_dictionaries({
    "length": mostly(st.floats(0.05, 2.0), FLOATS), "area": mostly(st.floats(1e-6, 1e-2), FLOATS),
    "second_moment_of_area": mostly(st.floats(1e-12, 1e-6), FLOATS),
    "density": mostly(st.floats(100.0, 1e4), FLOATS), "youngs_modulus": mostly(st.floats(1e5, 1e15), FLOATS),
    "elements": mostly(st.integers(1, 4), INTEGERS)})
NICE_LAWS = st.one_of(
    st.fixed_dictionaries({"type": st.just("Constant"), "value": NICE}),
    st.fixed_dictionaries({"type": st.just("ExponentialRise"), "amplitude": NICE, "time_constant": NICE}),
    st.fixed_dictionaries({"type": st.just("Linear"), "rate": NICE}),
    st.fixed_dictionaries({"type": st.just("Piecewise"), "pieces": st.just([{"type": "Constant", "value": 1.0},
                                                                            {"type": "Constant", "value": 0.0}]),
                           "breakpoints": st.sampled_from([[0.005], [0.0025], [0.0051]])}))
JOINT_TYPES = st.sampled_from(["PinToGround", "Clamp", "Slider", "Pin"])
OUTPUT_TYPES = st.sampled_from(["ChordAngle", "ChordDeflection", "Coordinate", "SlopeAngle", "TransverseDeflection",
                                "AxialDisplacement", "Displacement"])


@st.composite
def mechanisms(draw):
    """A chain of one to three beams (as mechanism-file data), pinned end to start, with joints,
    loads and outputs drawn at random (places on the chain's nodes and points, mostly)."""
    count = draw(st.integers(1, 3))
    names = [f"b{k}" for k in range(count)]
    beams, start = {}, [0.0, 0.0]
    for name in names:
        beam = draw(BEAMS)
        angle = draw(st.floats(-math.pi, math.pi))
        beams[name] = {"start": list(start), "angle": angle, **beam}
        length = beam["length"] if isinstance(beam["length"], float) and math.isfinite(beam["length"]) else 1.0
        start = [start[0] + length * math.cos(angle), start[1] + length * math.sin(angle)]
    node = st.builds(lambda b, i: {"beam": b, "index": i}, st.sampled_from(names), st.integers(-2, 3))
    place = st.one_of(node, st.builds(lambda b, f: {"beam": b, "fraction": f}, st.sampled_from(names),
                                      st.floats(0.0, 1.0)))
    joints = [{"type": draw(st.sampled_from(["PinToGround", "Clamp", "Slider"])),
               "node": {"beam": names[0], "index": 0}}]
    joints += [{"type": "Pin", "node_a": {"beam": a, "index": -1}, "node_b": {"beam": b, "index": 0}}
               for a, b in zip(names, names[1:])]
    for _ in range(draw(st.sampled_from([0, 0, 0, 1, 2]))):
        kind = draw(JOINT_TYPES)
        joints.append({"type": kind, **({"node_a": draw(node), "node_b": draw(node)} if kind == "Pin"
                                        else {"node": draw(node)})})
    ends = [({"beam": name, "index": 0}, beams[name]["start"]) for name in names] + [
        ({"beam": names[-1], "index": -1}, start)]
    bodies = {}
    for k in range(draw(st.sampled_from([0, 0, 1, 2]))):
        body, joint_list = draw(rigid_body(f"r{k}", ends))
        bodies[f"r{k}"] = body
        joints += joint_list
    body_place = st.builds(lambda b, x, y: {"body": b, "local": [x, y]}, st.sampled_from(sorted(bodies) or ["r0"]),
                           st.floats(-0.1, 0.1), st.floats(-0.1, 0.1))
    masses = [{"where": draw(place), "mass": draw(mostly(st.floats(1e-3, 1.0), FLOATS))}
              for _ in range(draw(st.sampled_from([0, 0, 1, 2])))]
    loads = []
    for _ in range(draw(st.integers(0, 2))):
        kind = draw(st.sampled_from(["Moment", "PointForce", "SpringDamper"]))
        if kind == "SpringDamper":
            loads.append({"type": kind, "node_a": draw(node), "node_b": draw(node), "stiffness": draw(NICE)})
        else:
            loads.append({"type": kind, "node": draw(place), "law": draw(mostly(NICE_LAWS, LAWS)),
                          **({"vector": [draw(NICE), draw(NICE)]} if kind == "PointForce" else {})})
    outputs = []
    for k in range(draw(st.integers(1, 3))):
        kind = draw(OUTPUT_TYPES)
        fields = {"ChordAngle": ("start", "end"), "ChordDeflection": ("start", "end", "point"),
                  "Coordinate": ("where",), "Displacement": ("where",), "SlopeAngle": ("node",),
                  "TransverseDeflection": ("base", "tip"), "AxialDisplacement": ("base", "tip")}[kind]
        outputs.append({"type": kind, "name": f"o{k}",
                        **{f: draw(node if f in ("node", "base") else place) for f in fields}})
    for k, name in enumerate(sorted(bodies)[:draw(st.integers(0, len(bodies)))]):
        outputs.append({"type": draw(st.sampled_from(["BodyAngle", "AngularVelocity"])), "name": f"body{k}",
                        "body": name})
    if bodies and draw(st.booleans()):
        outputs.append({"type": "Coordinate", "name": "body_y", "where": draw(body_place), "axis": 1})
        loads.append({"type": "Moment", "node": draw(body_place), "law": draw(mostly(NICE_LAWS, LAWS))})
    return {"gravity": [0.0, draw(st.sampled_from([0.0, -9.81]))], "beams": beams, "joints": joints,
            "loads": loads, "outputs": outputs, **({"bodies": bodies} if bodies else {}),
            **({"point_masses": masses} if masses else {})}


@st.composite
def rigid_body(draw, name, ends):
    """``(body table, joints)``: a rigid body ``name`` (as mechanism-file data) near one of the chain's
    ends ``ends`` (``(node, position)``), with zero to two joints: to that node (a Pin, a ClampToBody: the
    body's point there, mostly), to ground (PinToGround, Clamp, Slider), or repeating another."""
    node, (x, y) = draw(st.sampled_from(ends))
    dx, dy = draw(mostly(st.tuples(st.floats(-0.1, 0.1), st.floats(-0.1, 0.1)), st.tuples(FLOATS, FLOATS)))
    angle = draw(st.floats(-math.pi, math.pi))
    body = {"mass": draw(mostly(st.floats(1e-2, 10.0), FLOATS)), "inertia": draw(mostly(st.floats(1e-4, 1.0), FLOATS)),
            "position": [x + dx, y + dy], "angle": angle}
    if not all(isinstance(v, float) and math.isfinite(v) for v in (dx, dy)):
        dx, dy = 0.0, 0.0
    c, s = math.cos(angle), math.sin(angle)
    there = {"body": name, "local": [-(c * dx + s * dy), s * dx - c * dy]}    # the body's point at the node
    there = draw(mostly(st.just(there), st.builds(lambda a, b: {"body": name, "local": [a, b]}, FLOATS, FLOATS)))
    choices = {"Pin": {"node_a": there, "node_b": node}, "ClampToBody": {"node": node, "point": there},
               "PinToGround": {"node": there}, "Clamp": {"node": {"body": name}},
               "Slider": {"node": {"body": name}, "direction": draw(st.floats(-math.pi, math.pi))}}
    kinds = draw(st.lists(st.sampled_from(sorted(choices)), max_size=2))
    return body, [{"type": kind, **choices[kind]} for kind in kinds]


def _generated(data, engine):
    for part in ("bodies", "point_masses"):
        COUNTS[f"generated mechanisms: with {part}"] += bool(data.get(part))
    text = _as_text(data)
    _run_file(text, engine, "1e-3", "generated mechanisms")
    try:                                    # the same mechanism through the Python API
        mechanism = load_model_text(text)
    except ValueError:
        return
    COUNTS["generated mechanisms, Python API: inputs"] += 1
    start = time.perf_counter()
    try:
        result = simulate(mechanism, engine, t_end=0.01, sample=5e-3)
    except (BadInput, SimulationError) as error:          # any other ValueError is a bug, not bad input
        COUNTS[f"generated mechanisms, Python API: {type(error).__name__}"] += 1
        assert "\n" not in str(error)
        return
    except BaseException:
        COUNTS["generated mechanisms, Python API: tracebacks"] += 1
        raise
    finally:
        if time.perf_counter() - start > HANG:
            COUNTS["generated mechanisms, Python API: hangs"] += 1
            pytest.fail(f"simulate took {time.perf_counter() - start:.0f} s")
    COUNTS["generated mechanisms, Python API: finite result"] += 1
    assert all(np.all(np.isfinite(v)) for v in result.outputs.values())


def load_model_text(text):
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "m.toml")
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(text)
        return load_model(path)


@EVERYDAY
@given(mechanisms(), st.sampled_from(ENGINES))
def test_generated_mechanisms_end_well(data, engine):
    _generated(data, engine)


@pytest.mark.slow
@FULL
@given(mechanisms(), st.sampled_from(ENGINES))
def test_generated_mechanisms_end_well_long(data, engine):
    _generated(data, engine)


# ---------------------------------------------------------------- accuracy= values
ACCURACY_OUTPUTS = st.sampled_from(["angle", "tip_deflection", "slider_x", ""])
ACCURACIES = st.integers(0, 2).flatmap(lambda k: st.one_of(
    FLOATS, st.booleans(), STRINGS, st.lists(FLOATS, max_size=2),
    st.dictionaries(ACCURACY_OUTPUTS, st.one_of(FLOATS, st.floats(1e-3, 1.0), STRINGS, st.booleans()), max_size=2))
    if k else st.one_of(st.floats(0.05, 1.0), st.builds(lambda e: {"angle": e}, st.floats(1e-3, 1e-1))))
#: Fewer examples than the other properties: a request that is met runs its error estimate.
ACCURACY_EVERYDAY = settings(EVERYDAY, max_examples=8)


def _accuracy(accuracy, outputs, engine):
    """``simulate(accuracy=...)`` on a pendulum no table holds: a one-line BadInput or
    AccuracyNotReached (both ValueErrors), a SimulationError, or a finite result that says it met the request."""
    COUNTS["accuracy: inputs"] += 1
    try:
        result = simulate(Pendulum(elements=2, youngs_modulus=2e9), engine, t_end=0.01, sample=5e-3,
                          accuracy=accuracy, outputs=outputs)
    except (ValueError, SimulationError) as error:    # BadInput, or AccuracyNotReached: a ValueError too
        COUNTS[f"accuracy: {type(error).__name__}"] += 1
        assert "\n" not in str(error) and (not isinstance(error, ValueError) or isinstance(error, BadInput)
                                           or type(error).__name__ == "AccuracyNotReached"), repr(error)
        return
    except BaseException:
        COUNTS["accuracy: tracebacks"] += 1
        raise
    COUNTS["accuracy: met"] += 1
    assert result.info["accuracy"]["met"] and all(np.all(np.isfinite(v)) for v in result.outputs.values())


@ACCURACY_EVERYDAY
@given(ACCURACIES, st.one_of(st.none(), st.lists(ACCURACY_OUTPUTS, max_size=2)), st.sampled_from(ENGINES))
def test_accuracy_values_end_well(accuracy, outputs, engine):
    _accuracy(accuracy, outputs, engine)


@pytest.mark.slow
@settings(FULL, max_examples=200)
@given(ACCURACIES, st.one_of(st.none(), st.lists(ACCURACY_OUTPUTS, max_size=2)), st.sampled_from(ENGINES))
def test_accuracy_values_end_well_long(accuracy, outputs, engine):
    _accuracy(accuracy, outputs, engine)
