"""Every failure is loud: a SimulationError naming the engine, the time reached and the
cause; no result with NaN in it or from a shortened run, whatever the engine; a failed
run on the command line is one line and status 1; nothing is written half-way.

(Each engine's own failures: tests/test_engine_contract.py and the engine's test file;
bad input: tests/test_bad_input.py.)
"""
import errno
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from ancf_models import Pendulum, SimulationError, SliderCrank, simulate
from ancf_models.engines.base import Engine, EngineRun
from ancf_models.errors import BadInput
from ancf_models.runtime.atomic import write_json
from ancf_models.studies.sweeps import Case, run_tolerant
from conftest import assert_loud, failing_writes
from messages import assert_names, numbers, raises


def test_failed_cli_run_is_one_line_status_1_and_writes_nothing(in_tmp):
    # eq. 46 at h = 5 ms: Newton fails just after the jump at t_c (measured by the stress study).
    proc = subprocess.run([sys.executable, "-m", "ancf_models", "run", "slider-crank", "--moment", "eq46",
                           "--step", "5e-3", "--sample", "1e-2", "--output", "s.csv"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 1 and proc.stdout == ""
    assert len(proc.stderr.splitlines()) == 1 and proc.stderr.startswith("error: "), proc.stderr
    assert_names(proc.stderr, "exudyn")                       # the engine, and the time just after t_c = 0.7 s
    assert any(0.7 < t < 1.0 for t in numbers(proc.stderr)), proc.stderr
    assert list(in_tmp.iterdir()) == []


def test_a_failed_case_in_a_sweep_is_data_not_a_crash():
    good = Case(Pendulum(), settings={"t_end": 0.01})
    bad = Case(SliderCrank(moment="eq46"), settings={"step": 5e-3, "sample": 1e-2})
    outcomes = run_tolerant([good, bad])
    assert outcomes[0].ok and not outcomes[1].ok
    assert 0.7 < outcomes[1].time < 1.0 and "SolverError" in outcomes[1].cause


# ---------------------------------------------------------------- the API's own guarantee, any engine
class FakeEngine(Engine):
    """An engine whose solver 'succeeds' with whatever ``BEHAVIOUR`` says."""

    name = "fake"
    reports_velocities = True
    BEHAVIOUR = "nan"

    def dynamic(self, mechanism, settings, nodes, velocities=False):
        times = settings.sample_times()
        rows = {ref: np.tile(mechanism.reference(ref), (len(times), 1)) for ref in nodes}
        rates = {ref: np.zeros((len(times), 4)) for ref in nodes} if velocities else None
        if self.BEHAVIOUR == "nan":
            next(iter(rows.values()))[3:, 1] = np.nan
        elif self.BEHAVIOUR == "inf velocity":
            next(iter(rates.values()))[5:, 0] = np.inf
        elif self.BEHAVIOUR == "short":
            times, rows = times[:-2], {ref: r[:-2] for ref, r in rows.items()}
        elif self.BEHAVIOUR == "missing node":
            rows.popitem()
        return EngineRun(times, rows, settings.steps, 0, 0.0, velocities=rates)

    def static(self, mechanism, settings, nodes):
        raise NotImplementedError

    def strain_energy(self, mechanism, coordinates, options=None):
        raise NotImplementedError

    def frequencies(self, mechanism, count=3, options=None):
        raise NotImplementedError


@pytest.fixture
def fake():
    """The FakeEngine class, which ``simulate`` takes as it is (no registration)."""
    return FakeEngine


@pytest.mark.parametrize("behaviour, words, before", [
    ("nan", ("non-finite coordinates",), 0.0031),       # named at the first bad sample, t = 3 ms
    ("inf velocity", ("non-finite velocities",), 0.0051),
    ("short", ("cut short",), 0.1),
    ("missing node", ("did not report",), 0.1),
])
def test_no_result_with_nan_or_from_a_shortened_run(fake, monkeypatch, behaviour, words, before):
    monkeypatch.setattr(fake, "BEHAVIOUR", behaviour)
    with pytest.raises(SimulationError) as info:
        simulate(Pendulum(), fake, t_end=0.1, velocities=True)
    assert_loud(info.value, "fake", before, *words)
    if behaviour == "nan":
        assert info.value.time == pytest.approx(0.003)


def test_velocities_need_an_engine_that_reports_them(fake, monkeypatch):
    monkeypatch.setattr(fake, "reports_velocities", False)
    with raises(BadInput, "velocities", "FakeEngine"):
        simulate(Pendulum(), fake, t_end=0.1, velocities=True)


# ---------------------------------------------------------------- nothing half-written
def test_a_failing_json_write_leaves_nothing(in_tmp, monkeypatch):
    failing_writes(monkeypatch)
    with raises(OSError, os.strerror(errno.ENOSPC)) as info:
        write_json(str(in_tmp / "stress.json"), {"a": 1})
    assert info.value.filename == str(in_tmp / "stress.json")     # named as the file, not its temporary
    assert list(in_tmp.iterdir()) == []


def test_a_failing_json_write_keeps_the_old_file(in_tmp, monkeypatch):
    write_json(str(in_tmp / "stress.json"), {"a": 1})
    failing_writes(monkeypatch)
    with pytest.raises(OSError):
        write_json(str(in_tmp / "stress.json"), {"a": 2})
    monkeypatch.undo()
    assert json.loads((in_tmp / "stress.json").read_text()) == {"a": 1}
    assert [p.name for p in in_tmp.iterdir()] == ["stress.json"]
