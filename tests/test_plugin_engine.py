"""An engine from outside the package (``tests/plugin``: the reference engine as ``twin``),
registered through the entry-point group ``ancf_models.engines``: it is found, runs, and the
contract suite (tests/test_engine_contract.py, full tier), ``validate`` and ``bench --quick``
take it with no change to the package."""
import json
import subprocess
import sys

import numpy as np
import pytest

from ancf_models import Pendulum, simulate
from ancf_models.engines import ENGINES, engine_class, engine_profile, registered_engines
from ancf_models.errors import BadInput
from ancf_models.problems.cases import CASE_NAMES
from conftest import PLUGIN_ENGINES
from messages import raises


def test_the_plugin_registers_through_the_entry_point_group(plugin):
    assert PLUGIN_ENGINES == ("twin",) and registered_engines() == (*ENGINES, "twin")
    assert engine_class("twin").__module__ == "ancf_twin_engine"
    assert engine_profile("twin").reference_family == "twin GA"


def test_without_the_plugin_its_engine_is_unknown():
    assert "twin" not in registered_engines()
    with raises(BadInput, "engine", "twin", *ENGINES):
        engine_class("twin")


def test_the_plugin_engine_runs_as_the_engine_it_wraps(plugin):
    twin, reference = (simulate(Pendulum(), name, t_end=0.05) for name in ("twin", "reference"))
    assert twin.engine == "twin" and np.array_equal(twin["angle"], reference["angle"])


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


@pytest.mark.slow
def test_bench_quick_takes_the_plugin_engine(plugin, tmp_path):
    proc = subprocess.run([sys.executable, "-m", "ancf_models", "bench", "--quick", "--model", "pendulum",
                           "--engine", "twin", "--engine", "reference", "--out", str(tmp_path)],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    report = json.loads((tmp_path / "bench.json").read_text())
    assert report["engines"] == ["twin", "reference"]
    twin = [r for r in report["runs"] if r["engine"] == "twin"]
    assert [r["label"] for r in twin] == ["twin GA h=0.002", "twin GA h=0.001"]
    assert all(r["status"] == "ok" and r["max_relative_error"] > 0 for r in twin)
    # the reference engine's target against Exudyn is not measured without Exudyn
    assert [t["target"] for t in report["targets"]] == ["twin / reference at the same step",
                                                        "scaling exponent, reference"]
    assert [r["against"] for r in report["engines_same_step"]] == ["reference"]
    assert (tmp_path / "work_precision_pendulum.png").is_file()
