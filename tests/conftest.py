"""Shared fixtures and helpers of the test suite."""
import contextlib
import errno
import importlib
import os
import pathlib
import signal
import sys

import numpy as np
import pytest

from ancf_models import Beam, Clamp, Coordinate, Mechanism, NodeRef, PlacedBeam
from ancf_models.accuracy import metrics
from ancf_models.engines import ENGINES, engine_status, registered_engines
from ancf_models.errors import SimulationError
from ancf_models.studies.sweeps import Case, run_cases
from messages import assert_names

#: A folder holding an engine from outside the package (``ancf_twin_engine``, the reference engine
#: under the name ``twin``) and the metadata that registers it in the entry-point group
#: ``ancf_models.engines``: on ``sys.path``, it is installed as far as the package can tell.
PLUGIN = pathlib.Path(__file__).resolve().parent / "plugin"

def pytest_addoption(parser):
    parser.addoption("--full", action="store_true",
                     help="the full tier: also run the tests marked slow (long studies, repeated stress tests)")


def _slow(item) -> bool:
    """Marked slow, or ``slow_on(engine, ...)`` and run on one of those engines (the ``engine`` fixture)."""
    on = item.get_closest_marker("slow_on")
    engine = getattr(item, "callspec", None) and item.callspec.params.get("engine")
    return item.get_closest_marker("slow") is not None or (on is not None and engine in on.args)


def pytest_collection_modifyitems(config, items):
    """The everyday tier (no --full) deselects the tests marked slow (or slow_on their engine)."""
    if config.getoption("--full"):
        return
    slow = [item for item in items if _slow(item)]
    if slow:
        config.hook.pytest_deselected(items=slow)
        items[:] = [item for item in items if not _slow(item)]


@contextlib.contextmanager
def plugin_on_path():
    """The test plugin's folder on ``sys.path`` (inherited by forked pool workers) and on
    ``PYTHONPATH`` (for child processes) while the block runs."""
    saved_path, saved_env = list(sys.path), os.environ.get("PYTHONPATH")
    sys.path.insert(0, str(PLUGIN))
    os.environ["PYTHONPATH"] = os.pathsep.join([str(PLUGIN)] + ([saved_env] if saved_env else []))
    importlib.invalidate_caches()
    try:
        yield PLUGIN
    finally:
        sys.path[:] = saved_path
        if saved_env is None:
            os.environ.pop("PYTHONPATH", None)
        else:
            os.environ["PYTHONPATH"] = saved_env
        importlib.invalidate_caches()


@pytest.fixture
def child_tmp(tmp_path, monkeypatch):
    """The test runs in ``tmp_path``; children get ``tmp_path/tmp`` as their TMPDIR."""
    monkeypatch.chdir(tmp_path)
    folder = tmp_path / "tmp"
    folder.mkdir()
    monkeypatch.setenv("TMPDIR", str(folder))
    return folder


@pytest.fixture(autouse=True)
def _sigint_as_from_a_terminal():
    """Every test runs as if the suite were started from a terminal: Ctrl-C raises KeyboardInterrupt,
    also where the suite was started with SIGINT ignored (a background job of a non-interactive
    shell, nohup), which the package rightly leaves ignored."""
    previous = signal.getsignal(signal.SIGINT)
    if previous is signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


@pytest.fixture
def plugin():
    """The test plugin's engines registered (through the entry-point group) for the test."""
    with plugin_on_path() as path:
        yield path


with plugin_on_path():
    #: Every registered engine with the test plugin installed: the package's, then the plugin's.
    WITH_PLUGIN = registered_engines()
#: The test plugin's engines.
PLUGIN_ENGINES = tuple(name for name in WITH_PLUGIN if name not in ENGINES)


@pytest.fixture(params=[pytest.param(name, marks=pytest.mark.slow) if name in PLUGIN_ENGINES else name
                        for name in WITH_PLUGIN])
def engine(request):
    """The name of each registered engine, the test plugin's in the full tier (skipped where it does
    not load): the contract suites (tests/test_engine_contract.py, tests/test_rigid_contract.py) run
    on every engine."""
    with plugin_on_path() if request.param in PLUGIN_ENGINES else contextlib.nullcontext():
        why = engine_status([request.param])[request.param]
        if why is not None:
            pytest.skip(f"the {request.param} engine does not load here: {why}")
        yield request.param


#: A steel section (1 cm square), for the small test mechanisms.
STEEL = dict(area=1e-4, second_moment_of_area=1e-4**2 / 12, density=7850.0, youngs_modulus=2.1e11)


@pytest.fixture
def in_tmp(tmp_path, monkeypatch):
    """Run the test inside an empty temporary folder."""
    monkeypatch.chdir(tmp_path)
    return tmp_path


def assert_loud(error: SimulationError, engine: str, before: float, *words):
    """The error names the engine, a time reached in [0, before] and a one-line cause with ``words``."""
    assert error.engine == engine and 0.0 <= error.time <= before, (error.engine, error.time)
    assert "\n" not in str(error), str(error)
    assert_names(error, engine, error.time)                   # the message states the engine and the time
    for word in words:
        assert word in error.cause, error.cause


def clamped_beam(beam: Beam, loads=(), beams=(), joints=()) -> Mechanism:
    """``beam`` clamped at the origin along +x with ``loads`` (plus further ``beams`` and
    ``joints``), reporting its tip's y coordinate as ``tip_y``."""
    return Mechanism(beams=(PlacedBeam("beam", beam), *beams), joints=(Clamp(NodeRef("beam", 0)), *joints),
                     loads=tuple(loads), outputs=(Coordinate("tip_y", NodeRef("beam", -1), 1),))


def node_table(mechanism: Mechanism, vector) -> dict:
    """Per-node rows (one sample) of a flat coordinate vector in the order of ``mechanism.all_nodes()``."""
    vector = np.asarray(vector, dtype=float)
    return {ref: vector[None, 4 * i:4 * i + 4] for i, ref in enumerate(mechanism.all_nodes())}


def reference_vector(mechanism: Mechanism) -> np.ndarray:
    """The reference coordinates of every node of ``mechanism``, flat, in node order."""
    return np.concatenate([mechanism.reference(ref) for ref in mechanism.all_nodes()])


#: A free beam at an angle (three elements), for the energy checks.
FREE_BEAM = Mechanism(beams=(PlacedBeam("b", Beam(0.4, 0.0018, 1.215e-8, 5540.0, 1e9, 3), angle=0.3),))


def free_beam_strained(size: float = 1e-5, seed: int = 3) -> dict:
    """FREE_BEAM's nodes moved from the reference by ``size`` times random normal numbers (one sample)."""
    return node_table(FREE_BEAM, reference_vector(FREE_BEAM) + size * np.random.default_rng(seed).standard_normal(16))


def elastica_errors(result) -> np.ndarray:
    """Largest tip error over length per load step of a Cantilever load path against the elastica."""
    from ancf_models.problems.elastica import tip_displacement

    exact = np.array([tip_displacement(k) for k in result.times])
    return np.maximum(np.abs(-result["tip_x_displacement"] - exact[:, 0]),
                      np.abs(-result["tip_y_displacement"] - exact[:, 1]))


def step_orders(engine, spec, steps, t_end, outputs) -> dict:
    """Observed orders of ``outputs`` over ``steps`` (halving), each output's runs in a process
    pool, the longest run (the finest step) first."""
    results = run_cases([Case(spec, engine, dict(t_end=t_end, step=h, sample=1e-2, newton_tolerance=1e-8))
                         for h in reversed(steps)])[::-1]
    return {output: metrics.successive_orders(results, output) for output in outputs}


def failing_writes(monkeypatch, error_number: int = errno.ENOSPC, after: int = 0) -> None:
    """Make the atomic writer's writes (:mod:`ancf_models.runtime.atomic`) fail with ``error_number``
    (default: a full disk) from the ``after``-th on, each having written half its text first."""
    from ancf_models.runtime import atomic as files

    real_open, count = open, [0]

    class Failing:
        def __init__(self, path, *args, **kwargs):
            self.fh = real_open(path, *args, **kwargs)

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.fh.close()

        def write(self, text):
            count[0] += 1
            if count[0] <= after:
                return self.fh.write(text)
            self.fh.write(text[:len(text) // 2])
            raise OSError(error_number, os.strerror(error_number))

    monkeypatch.setattr(files, "open", Failing, raising=False)
