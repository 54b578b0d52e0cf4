"""Every failure is loud: a SimulationError naming the engine, the time reached
and the cause; no result with NaN in it or from a shortened run; the same
inputs give bit-identical outputs; bad input is one line and status 2 from the
command line and a ValueError from the API; nothing is written half-way."""
import dataclasses
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import exudyn as exu

from ancf_models import Pendulum, SimulationError, SliderCrank, checks, make_model, simulate, stress
from ancf_models.cli import main
from ancf_models.engines import ENGINES
from ancf_models.engines import exudyn_engine
from ancf_models.engines.base import EngineRun
from ancf_models.problems.paper import paper_crank, paper_rod
from ancf_models.problems.fields import parse_assignment, with_fields
from ancf_models.studies.sweeps import Case, run_cases

STIFF = Pendulum(youngs_modulus=1e13)
#: Exudyn's own absolute Newton tolerance: with it Newton stalls on very stiff beams.
EXUDYN_OWN = {"newton_absolute_tolerance": 1e-10}


def engines():
    """Every engine that loads here (the reference engine may not yet)."""
    return list(stress.available_engines()[0])


def assert_loud(error: SimulationError, engine: str, before: float, *words):
    """The error names the engine, a time reached in [0, before] and a one-line cause with ``words``."""
    assert error.engine == engine and 0.0 <= error.time <= before, (error.engine, error.time)
    assert "\n" not in str(error) and str(error).startswith(f"{engine} engine failed at t = ")
    for word in words:
        assert word in error.cause, error.cause


# ---------------------------------------------------------------- failures of the Exudyn engine
def test_newton_failure_is_loud_and_silent_on_stdout(capfd):
    with pytest.raises(SimulationError) as info:
        simulate(STIFF, step=2.5e-4, newton_tolerance=1e-8, options=EXUDYN_OWN)
    assert_loud(info.value, "exudyn", 0.01, "SolverError")
    out = capfd.readouterr()
    assert out.out == "" and out.err == ""          # Exudyn's "DYNAMIC SOLVER FAILED" banner is switched off


def test_scaled_absolute_tolerance_is_the_remedy():
    # The same run with the engine's default (scaled) absolute tolerance runs to the end.
    result = simulate(STIFF, t_end=0.05, step=2.5e-4, newton_tolerance=1e-8)
    assert result.steps == 200 and result.times[-1] == pytest.approx(0.05)


def test_silent_step_shrinking_is_caught(monkeypatch):
    """Exudyn's adaptive step (switched off by the engine) shrinks the step when Newton
    stalls and reports success; the step count check turns that into an error."""
    returned = []
    solve = exu.MainSystem.SolveDynamic

    def adaptive(mbs, simulationSettings, *args, **kwargs):
        simulationSettings.timeIntegration.adaptiveStep = True
        returned.append(solve(mbs, simulationSettings, *args, **kwargs))
        return returned[-1]

    monkeypatch.setattr(exu.MainSystem, "SolveDynamic", adaptive)
    with pytest.raises(SimulationError) as info:
        simulate(Pendulum(), t_end=0.03, newton_tolerance=1e-10, options=EXUDYN_OWN)
    assert returned == [True]                          # Exudyn itself reported success
    assert_loud(info.value, "exudyn", 0.03, "cut short or step changed", "instead of 30")


def test_run_cut_short_is_caught(monkeypatch):
    build = exudyn_engine.build

    def stopping_build(*args, **kwargs):
        model = build(*args, **kwargs)
        model.mbs.SetPreStepUserFunction(lambda mbs, t: t < 0.05)   # False stops Exudyn quietly
        return model

    monkeypatch.setattr(exudyn_engine, "build", stopping_build)
    with pytest.raises(SimulationError) as info:
        simulate(Pendulum(), t_end=0.1)
    assert_loud(info.value, "exudyn", 0.06, "cut short")


def test_non_finite_state_with_reported_success():
    # RK44 is unstable far above its step limit (2.5e-5 s): NaN, while Exudyn reports success.
    with pytest.raises(SimulationError) as info:
        simulate(Pendulum(), t_end=0.05, step=1e-3, options={"solver": "RK44"})
    assert_loud(info.value, "exudyn", 0.05, "non-finite", "reported success")


def test_failed_cli_run_is_one_line_status_1_and_writes_nothing(in_tmp):
    # eq. 46 at h = 5 ms: Newton fails just after the jump at t_c (measured by the stress study).
    proc = subprocess.run([sys.executable, "-m", "ancf_models", "run", "slider-crank", "--moment", "eq46",
                           "--step", "5e-3", "--sample", "1e-2", "--output", "s.csv"], capture_output=True, text=True)
    assert proc.returncode == 1 and proc.stdout == ""
    assert len(proc.stderr.splitlines()) == 1 and proc.stderr.startswith("error: exudyn engine failed at t = 0.")
    assert list(in_tmp.iterdir()) == []


# ---------------------------------------------------------------- the API's own guarantee, any engine
class FakeEngine:
    """An engine whose solver 'succeeds' with whatever ``BEHAVIOUR`` says."""

    name = "fake"
    reports_velocities = True
    BEHAVIOUR = "nan"

    def dynamic(self, mechanism, settings, nodes, velocities=False):
        times = settings.sample_times()
        rows = {ref: np.tile(mechanism.reference(ref), (len(times), 1)) for ref in nodes}
        info = {"velocities": {ref: np.zeros((len(times), 4)) for ref in nodes}} if velocities else {}
        if self.BEHAVIOUR == "nan":
            next(iter(rows.values()))[3:, 1] = np.nan
        elif self.BEHAVIOUR == "inf velocity":
            next(iter(info["velocities"].values()))[5:, 0] = np.inf
        elif self.BEHAVIOUR == "short":
            times, rows = times[:-2], {ref: r[:-2] for ref, r in rows.items()}
        elif self.BEHAVIOUR == "missing node":
            rows.popitem()
        return EngineRun(times, rows, settings.steps, 0, 0.0, info)


@pytest.mark.parametrize("behaviour, words, before", [
    ("nan", ("non-finite coordinates",), 0.0031),       # named at the first bad sample, t = 3 ms
    ("inf velocity", ("non-finite velocities",), 0.0051),
    ("short", ("cut short",), 0.1),
    ("missing node", ("did not report",), 0.1),
])
def test_no_result_with_nan_or_from_a_shortened_run(monkeypatch, behaviour, words, before):
    monkeypatch.setitem(ENGINES, "fake", f"{__name__}:FakeEngine")
    monkeypatch.setattr(FakeEngine, "BEHAVIOUR", behaviour)
    with pytest.raises(SimulationError) as info:
        simulate(Pendulum(), "fake", t_end=0.1, velocities=True)
    assert_loud(info.value, "fake", before, *words)
    if behaviour == "nan":
        assert info.value.time == pytest.approx(0.003)


def test_velocities_need_an_engine_that_reports_them(monkeypatch):
    monkeypatch.setitem(ENGINES, "fake", f"{__name__}:FakeEngine")
    monkeypatch.delattr(FakeEngine, "reports_velocities")
    with pytest.raises(ValueError, match="velocities"):
        simulate(Pendulum(), "fake", t_end=0.1, velocities=True)


def test_a_failed_case_in_a_sweep_is_data_not_a_crash():
    good, bad = Case(Pendulum(), settings={"t_end": 0.01}), Case(SliderCrank(moment="eq46"), settings={"step": 5e-3, "sample": 1e-2})
    outcomes = stress.run_tolerant([good, bad])
    assert outcomes[0].ok and not outcomes[1].ok
    assert 0.7 < outcomes[1].time < 1.0 and "SolverError" in outcomes[1].cause


# ---------------------------------------------------------------- determinism
@pytest.mark.parametrize("engine", engines())
def test_same_inputs_give_bit_identical_outputs(engine):
    cases = [Case(SliderCrank(moment="eq46"), engine, {"t_end": 0.8, "sample": 0.01})] * 2
    here = [simulate(c.spec, c.engine, **c.settings) for c in cases]
    pooled = run_cases(cases)
    for other in here[1:] + pooled:
        assert stress._same(here[0], other)


# ---------------------------------------------------------------- bad input: CLI and API
@dataclasses.dataclass(frozen=True)
class Bad:
    """A bad input as the command line takes it (``argv``) and as the API does (``call``)."""

    argv: list
    call: object
    word: str


def _run(**kwargs):
    return lambda: simulate(Pendulum(), **kwargs)


def _stress_out(path):
    return Bad(["stress", "--quick", "--out", path], lambda: checks.output_folder("--out", path), "--out")


NAN, INF = math.nan, math.inf
BAD_INPUTS = {
    # malformed --set: no "=", empty name or value, unknown names, non-numbers, NaN, inf
    "set without =": Bad(["run", "pendulum", "--set", "youngs_modulus"], lambda: parse_assignment("youngs_modulus"),
                         "NAME=VALUE"),
    "set empty name": Bad(["run", "pendulum", "--set", "=5"], lambda: parse_assignment("=5"), "NAME=VALUE"),
    "set empty value": Bad(["run", "pendulum", "--set", "density="], lambda: parse_assignment("density="), "NAME=VALUE"),
    "set unknown field": Bad(["run", "pendulum", "--set", "lenght=0.4"],
                             lambda: with_fields(Pendulum(), {"lenght": 0.4}), "lenght"),
    "set unknown beam field": Bad(["run", "slider-crank", "--set", "rod.lenght=0.3"],
                                  lambda: with_fields(SliderCrank(), {"rod.lenght": 0.3}), "rod.lenght"),
    "set unknown beam": Bad(["run", "slider-crank", "--set", "piston.length=1"],
                            lambda: with_fields(SliderCrank(), {"piston.length": 1.0}), "piston.length"),
    "set a text field": Bad(["run", "slider-crank", "--set", "moment=46"],
                            lambda: with_fields(SliderCrank(), {"moment": 46.0}), "moment"),
    "set word": Bad(["run", "pendulum", "--set", "elements=ten"], lambda: Pendulum(elements="ten"), "elements"),
    "set decimal comma": Bad(["run", "pendulum", "--set", "length=0,4"], lambda: Pendulum(length="0,4"), "length"),
    "set nan gravity": Bad(["run", "pendulum", "--set", "gravity=nan"], lambda: Pendulum(gravity=NAN), "gravity"),
    "set nan angle": Bad(["run", "pendulum", "--set", "initial_angle=nan"], lambda: Pendulum(initial_angle=NAN),
                         "initial_angle"),
    "set inf angle": Bad(["run", "pendulum", "--set", "initial_angle=inf"], lambda: Pendulum(initial_angle=INF),
                         "initial_angle"),
    "set inf density": Bad(["run", "pendulum", "--set", "density=inf"], lambda: Pendulum(density=INF), "density"),
    "set overflowing number": Bad(["run", "pendulum", "--set", "length=1e400"],
                                  lambda: Pendulum(length=float("1e400")), "length"),
    "set -inf rod E": Bad(["run", "slider-crank", "--set", "rod.youngs_modulus=-inf"],
                          lambda: dataclasses.replace(paper_rod(), youngs_modulus=-INF), "youngs_modulus"),
    "set negative damping": Bad(["run", "slider-crank", "--set", "crank.stiffness_damping=-1"],
                                lambda: dataclasses.replace(paper_crank(), stiffness_damping=-1.0), "stiffness_damping"),
    "set nan moment": Bad(["run", "slider-crank", "--set", "moment_amplitude=nan"],
                          lambda: SliderCrank(moment_amplitude=NAN), "moment_amplitude"),
    # sample interval and step
    "sample not a multiple of step": Bad(["run", "pendulum", "--step", "2e-3", "--sample", "3e-3"],
                                         _run(step=2e-3, sample=3e-3), "multiple"),
    "sample beyond t_end": Bad(["run", "pendulum", "--t-end", "0.5", "--sample", "0.6"],
                               _run(t_end=0.5, sample=0.6), "sample"),
    "negative sample": Bad(["run", "pendulum", "--sample", "-1e-3"], _run(sample=-1e-3), "sample"),
    "nan step": Bad(["run", "pendulum", "--step", "nan"], _run(step=NAN), "step"),
    "inf end time": Bad(["run", "pendulum", "--t-end", "inf"], _run(t_end=INF), "t_end"),
    "jump between steps": Bad(["run", "slider-crank", "--moment", "eq46", "--set", "moment_cutoff=0.75025"],
                              lambda: simulate(SliderCrank(moment="eq46", moment_cutoff=0.75025)), "jump"),
    # misspelt names
    "moment law eq.46": Bad(["run", "slider-crank", "--moment", "eq.46"], lambda: SliderCrank(moment="eq.46"), "moment"),
    "moment law in capitals": Bad(["run", "slider-crank", "--moment", "EQ45"], lambda: SliderCrank(moment="EQ45"),
                                  "moment"),
    "engine capitalised": Bad(["run", "pendulum", "--engine", "Exudyn"], _run(engine="Exudyn"), "engine"),
    "engine misspelt": Bad(["run", "pendulum", "--engine", "referense"], _run(engine="referense"), "engine"),
    "stress engine misspelt": Bad(["stress", "--quick", "--engine", "exudin"],
                                  lambda: stress.run_studies(stress.QUICK, ["exudin"]), "engine"),
    "model misspelt": Bad(["run", "pendulun"], lambda: make_model("pendulun"), "model"),
    "option misspelt": Bad(["run", "pendulum", "--set", "newton_residual=1"],
                           _run(options={"newton_residul": "increment"}), "newton_resid"),
    # output folders of the stress command
    "out in a missing folder": _stress_out("/no/such/folder/stress"),
    "out in a read-only folder": _stress_out("/proc/sys/stress"),
    "out is a file": _stress_out(os.path.abspath(__file__)),
}


def assert_cli_rejects(argv, word, capsys):
    """Exit status 2 and exactly one line on stderr, naming ``word``; nothing on stdout."""
    assert main(argv) == 2
    out = capsys.readouterr()
    assert out.out == "" and out.err.count("\n") == 1 and out.err.startswith("error:") and word in out.err, out.err


def test_the_table_is_large_enough():
    assert len(BAD_INPUTS) >= 25


@pytest.mark.parametrize("bad", BAD_INPUTS.values(), ids=BAD_INPUTS.keys())
def test_bad_input_is_rejected_by_cli_and_api(bad, capsys, in_tmp):
    assert_cli_rejects(bad.argv, bad.word, capsys)
    with pytest.raises(ValueError, match=bad.word.replace(".", r"\.")):
        bad.call()
    assert list(in_tmp.iterdir()) == []                 # rejected before anything was written


def test_csv_in_a_read_only_folder_is_rejected(capsys):
    assert_cli_rejects(["run", "pendulum", "--output", "/proc/sys/p.csv"], "not writable", capsys)


def test_stress_bad_input_in_a_process_is_one_line():
    proc = subprocess.run([sys.executable, "-m", "ancf_models", "stress", "--out", "/no/such/folder/x"],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and proc.stdout == "" and len(proc.stderr.splitlines()) == 1


# ---------------------------------------------------------------- nothing half-written
def test_a_failing_json_write_leaves_nothing(in_tmp, monkeypatch):
    def broken(data, fh, **kwargs):
        fh.write('{"half": ')
        raise OSError("disk full")

    monkeypatch.setattr(json, "dump", broken)
    with pytest.raises(OSError, match="disk full"):
        stress.write_json(str(in_tmp / "stress.json"), {"a": 1})
    assert list(in_tmp.iterdir()) == []


def test_a_failing_json_write_keeps_the_old_file(in_tmp, monkeypatch):
    stress.write_json(str(in_tmp / "stress.json"), {"a": 1})
    monkeypatch.setattr(json, "dump", lambda *a, **k: (_ for _ in ()).throw(OSError("disk full")))
    with pytest.raises(OSError):
        stress.write_json(str(in_tmp / "stress.json"), {"a": 2})
    monkeypatch.undo()
    assert json.loads((in_tmp / "stress.json").read_text()) == {"a": 1}
    assert [p.name for p in in_tmp.iterdir()] == ["stress.json"]
