"""Engines from outside the package (``tests/plugin``: the reference engine as ``twin``, and
``refined``, the reference engine on a discretisation of its own, its option ``refinement``),
registered through the entry-point group ``ancf_models.engines``: they are found, run, and the
contract suite (tests/test_engine_contract.py, full tier), ``validate`` and ``bench --quick``
take them with no change to the package."""
import json
import subprocess
import sys

import numpy as np
import pytest

from ancf_models import Pendulum, simulate
from ancf_models.engines import ENGINES, engine_class, engine_profile, registered_engines
from ancf_models.errors import BadInput
from ancf_models.model.refine import refined
from ancf_models.problems.cases import CASE_NAMES
from conftest import PLUGIN_ENGINES
from messages import raises


def test_the_plugin_registers_through_the_entry_point_group(plugin):
    assert PLUGIN_ENGINES == ("refined", "twin") and registered_engines() == (*ENGINES, "refined", "twin")
    assert engine_class("twin").__module__ == "ancf_twin_engine"
    assert engine_profile("twin").reference_family == "twin GA"
    assert engine_class("refined").__module__ == "ancf_refined_engine"
    assert engine_profile("refined").reference_family == "refined GA"


def test_without_the_plugin_its_engine_is_unknown():
    assert "twin" not in registered_engines()
    with raises(BadInput, "engine", "twin", *ENGINES):
        engine_class("twin")


def test_the_plugin_engine_runs_as_the_engine_it_wraps(plugin):
    twin, reference = (simulate(Pendulum(), name, t_end=0.05) for name in ("twin", "reference"))
    assert twin.engine == "twin" and np.array_equal(twin["angle"], reference["angle"])


def test_the_refined_engine_runs_the_reference_engine_on_its_own_discretisation(plugin):
    spec = Pendulum(elements=4)
    own = simulate(spec, "refined", t_end=0.02)
    fine = simulate(refined(spec.mechanism(), 2), "reference", t_end=0.02)     # its default refinement, 2
    coarse = simulate(spec, "reference", t_end=0.02)
    assert own.info["refinement"] == 2 and np.array_equal(own["tip_deflection"], fine["tip_deflection"])
    assert not np.array_equal(own["tip_deflection"], coarse["tip_deflection"])
    at_one = simulate(spec, "refined", t_end=0.02, options={"refinement": 1})
    assert np.array_equal(at_one["tip_deflection"], coarse["tip_deflection"])
    with raises(BadInput, "refinement", 0):
        simulate(spec, "refined", t_end=0.02, options={"refinement": 0})


def test_the_refined_engine_refines_its_own_option_through_its_profile(plugin):
    profile = engine_profile("refined")
    assert profile.refine(Pendulum(), {}) == (Pendulum(), {"refinement": 4})
    assert profile.discretised(Pendulum(), 4, {"options": {"refinement": 3}, "step": 1e-3}) == (
        Pendulum(), {"options": {"refinement": 12}, "step": 1e-3})
    assert {f.name: f.options for f in profile.bench}["refined GA refinement=1"] == (("refinement", 1),)
    assert set(profile.tolerances) == set(CASE_NAMES)
    # the error estimate repeats the run on the finer discretisation its profile gives: refinement 4
    result = simulate(Pendulum(elements=2), "refined", t_end=0.02, estimate_error=True)
    assert result.errors["outputs"]["tip_deflection"]["mesh_part"] > 0


def test_the_command_line_takes_the_plugin_engine(plugin, tmp_path):
    out = tmp_path / "twin.csv"
    proc = subprocess.run([sys.executable, "-m", "ancf_models", "run", "pendulum", "--engine", "twin",
                           "--t-end", "0.01", "--output", str(out)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(out.with_suffix(".csv.json").read_text())["engine"] == "twin"


@pytest.mark.slow
def test_validate_takes_the_plugin_engine(plugin, tmp_path):
    proc = subprocess.run([sys.executable, "-m", "ancf_models", "validate", "--out", str(tmp_path)],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    rows = [line.split(",") for line in (tmp_path / "summary.csv").read_text().splitlines()[1:]]
    twin = [r for r in rows if r[1] == "twin"]
    assert {r[0] for r in twin} == set(CASE_NAMES)             # every named case, those with rigid parts too
    assert all(float(r[3]) == 0.0 and r[7] == "1" for r in twin)      # bit-identical to the reference engine
    own = [r for r in rows if r[1] == "refined"]                     # on its own discretisation: within its
    assert {r[0] for r in own} == set(CASE_NAMES) and all(r[7] == "1" for r in own)          # tolerances
    assert any(float(r[3]) > 0.0 for r in own)


@pytest.mark.slow
def _bench_quick(engine: str, folder) -> dict:
    """``bench --quick`` of the pendulum on ``engine`` and the reference engine, in a process of its own
    (as a user runs it): its report."""
    proc = subprocess.run([sys.executable, "-m", "ancf_models", "bench", "--quick", "--model", "pendulum",
                           "--engine", engine, "--engine", "reference", "--out", str(folder)],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    report = json.loads((folder / "bench.json").read_text())
    assert report["engines"] == [engine, "reference"]
    return report


@pytest.mark.slow   # a whole quick bench in a process of its own; the everyday tier runs the plugin by the CLI
def test_bench_quick_takes_the_plugin_engine(plugin, tmp_path):
    report = _bench_quick("twin", tmp_path)
    twin = [r for r in report["runs"] if r["engine"] == "twin"]
    assert [r["label"] for r in twin] == ["twin GA h=0.002", "twin GA h=0.001"]
    assert all(r["status"] == "ok" and r["max_relative_error"] > 0 for r in twin)
    # the reference engine's target against Exudyn is not measured without Exudyn
    assert [t["target"] for t in report["targets"]] == ["twin / reference at the same step",
                                                        "scaling exponent, reference"]
    assert [r["against"] for r in report["engines_same_step"]] == ["reference"]
    assert (tmp_path / "work_precision_pendulum.png").is_file()


@pytest.mark.slow
def test_bench_quick_takes_the_engine_with_its_own_discretisation(plugin, tmp_path):
    report = _bench_quick("refined", tmp_path)
    own = [r for r in report["runs"] if r["engine"] == "refined"]
    assert [r["label"] for r in own] == ["refined GA h=0.002", "refined GA h=0.001",
                                         "refined GA refinement=1 h=0.002", "refined GA finer x2 h=0.002"]
    assert all(r["status"] == "ok" for r in own)
    assert [r["options"] for r in own if r["family"] == "refined GA refinement=1"] == [{"refinement": 1}]
    assert [r["mesh"] for r in own] == [1, 1, 1, 2]          # the finer point: its refinement doubled, by its profile
