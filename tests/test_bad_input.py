"""Every bad input is rejected before any solver runs: a BadInput (a ValueError) from the API,
its message naming the parameter and the offending value (tests/messages.py: facts, not wording);
exit status 2, exactly one line on stderr, nothing on stdout and nothing written from the command
line.  (Engine options and load laws of every engine:
tests/test_engine_contract.py; objects of unknown type in a mechanism: tests/test_layout.py.)"""
import dataclasses
import math
import os
import subprocess
import sys

import pytest

from ancf_models import (
    Beam,
    BeamPoint,
    Mechanism,
    Pendulum,
    PlacedBeam,
    PointForce,
    SliderCrank,
    make_model,
    simulate,
)
from ancf_models.cli import main
from ancf_models.engines import ENGINES
from ancf_models.errors import BadInput
from ancf_models.problems.fields import parse_assignment, with_fields
from ancf_models.problems.paper import paper_crank, paper_rod
from ancf_models.runtime import path_checks
from ancf_models.settings import RunSettings
from messages import assert_names, raises

BEAM_FIELDS = ["length", "area", "second_moment_of_area", "density", "youngs_modulus"]
NAN, INF = math.nan, math.inf
NON_POSITIVE = [0.0, -1.0, NAN, INF, -INF]


# ---------------------------------------------------------------- the API
@pytest.mark.parametrize("field", BEAM_FIELDS)
@pytest.mark.parametrize("value", NON_POSITIVE)
def test_pendulum_rejects_non_positive_or_non_finite(field, value):
    with raises(BadInput, field, value):
        Pendulum(**{field: value})


@pytest.mark.parametrize("value", [0, -3, 2.5, NAN, True, "10"])
def test_element_count_must_be_integer_at_least_one(value):
    with raises(BadInput, "elements", value, 1):
        Pendulum(elements=value)
    with raises(BadInput, "elements", value, 1):
        Beam(0.1, 1e-4, 1e-9, 1000.0, 1e9, value)


@pytest.mark.parametrize("field", ["moment_time_constant", "moment_cutoff"])
@pytest.mark.parametrize("value", NON_POSITIVE)
def test_slider_crank_time_parameters(field, value):
    with raises(BadInput, field, value):
        SliderCrank(**{field: value})


def test_slider_crank_beams_must_be_beams():
    with raises(BadInput, "crank", 0.152, "Beam"):
        SliderCrank(crank=0.152)


def test_a_load_on_an_unknown_beam_is_rejected():
    beam = Beam(length=1.0, area=1e-4, second_moment_of_area=1e-9, density=7850.0, youngs_modulus=2.1e11, elements=3)
    with raises(BadInput, "bean", "beam"):             # the unknown name and the beams there are
        Mechanism(beams=(PlacedBeam("beam", beam),), loads=(PointForce(BeamPoint("bean", 0.5), (0.0, 1.0)),))


@pytest.mark.parametrize("kwargs, facts", [
    (dict(t_end=0.0), ["t_end", 0]), (dict(t_end=-1.0), ["t_end", -1]), (dict(t_end=NAN), ["t_end", NAN]),
    (dict(step=0.0), ["step", 0]), (dict(step=INF), ["step", INF]),
    (dict(step=2.0), ["step", 2, "t_end", 1]),                   # longer than t_end = 1 s
    (dict(step=3e-4), ["step", 3e-4, "t_end", 1]),               # does not divide t_end = 1 s
    (dict(sample=0.0), ["sample", 0]),
    (dict(spectral_radius=1.5), ["spectral_radius", 1.5, 0, 1]), (dict(newton_tolerance=0.0), ["newton_tolerance", 0]),
    (dict(outputs=["angel"]), ["output", "angel", "angle", "tip_deflection"]),
])
def test_simulate_rejects_bad_settings(kwargs, facts):
    with raises(BadInput, *facts):
        simulate(Pendulum(), **kwargs)


def test_a_sample_interval_at_the_bound_is_accepted_and_one_below_names_the_real_bound():
    """0.2 s / 2e-7 s is 1e6 intervals, the most (0.2 / 2e-7 rounds to 1000000.0000000001): allowed. Below
    the bound the message states the bound and the value, which differ."""
    settings = RunSettings(t_end=0.2, step=2e-7, sample=2e-7)
    assert settings.sample == 2e-7
    with raises(BadInput, "sample", 2e-7, 1e-7):
        RunSettings(t_end=0.2, step=1e-7, sample=1e-7)
    with raises(BadInput, "step", 2e-8, 1e-8):
        RunSettings(t_end=0.2, step=1e-8, sample=1e-3)


def test_accuracy_naming_an_output_that_outputs_leaves_out_is_refused():
    with raises(BadInput, "accuracy", "angle", "outputs", "tip_deflection"):
        simulate(Pendulum(), accuracy={"angle": 1e-3}, outputs=["tip_deflection"])
    with raises(BadInput, "accuracy", "x"):
        simulate(Pendulum(), accuracy={"angle": "x"})
    with raises(BadInput, "accuracy", "outputs"):     # found by tests/test_fuzz.py: was max() of nothing
        simulate(Pendulum(youngs_modulus=2e9, elements=2), t_end=0.01, accuracy=1.0, outputs=[])


# ---------------------------------------------------------------- the command line and the API
@dataclasses.dataclass(frozen=True)
class Bad:
    """A bad input as the command line takes it (``argv``) and as the API does (``call``); both
    messages name each of ``facts`` (the parameter, the offending value, the allowed ones)."""

    argv: list
    call: object
    facts: tuple


def _run(**kwargs):
    return lambda: simulate(Pendulum(), **kwargs)


def _stress_out(path, named):
    """``--out path`` refused, the message naming ``--out`` and the folder ``named`` (the path or its folder)."""
    return Bad(["stress", "--quick", "--out", path], lambda: path_checks.output_folder("--out", path), ("--out", named))


def _stress_engine(name):
    from ancf_models.studies import stress

    return stress.run_studies(stress.QUICK, [name])


BAD_INPUTS = {
    # malformed --set: no "=", empty name or value, unknown names, non-numbers, NaN, inf
    "set without =": Bad(["run", "pendulum", "--set", "youngs_modulus"], lambda: parse_assignment("youngs_modulus"),
                         ("--set", "NAME=VALUE", "youngs_modulus")),
    "set empty name": Bad(["run", "pendulum", "--set", "=5"], lambda: parse_assignment("=5"),
                          ("--set", "NAME=VALUE", "=5")),
    "set empty value": Bad(["run", "pendulum", "--set", "density="], lambda: parse_assignment("density="),
                           ("--set", "NAME=VALUE", "density=")),
    "set unknown field": Bad(["run", "pendulum", "--set", "lenght=0.4"],
                             lambda: with_fields(Pendulum(), {"lenght": 0.4}), ("lenght", "length")),
    "set unknown beam field": Bad(["run", "slider-crank", "--set", "rod.lenght=0.3"],
                                  lambda: with_fields(SliderCrank(), {"rod.lenght": 0.3}),
                                  ("rod.lenght", "rod.length")),
    "set unknown beam": Bad(["run", "slider-crank", "--set", "piston.length=1"],
                            lambda: with_fields(SliderCrank(), {"piston.length": 1.0}),
                            ("piston.length", "rod.length")),
    "set a text field": Bad(["run", "slider-crank", "--set", "moment=46"],
                            lambda: with_fields(SliderCrank(), {"moment": 46.0}), ("moment", "moment_amplitude")),
    "set word": Bad(["run", "pendulum", "--set", "elements=ten"], lambda: Pendulum(elements="ten"),
                    ("elements", "ten")),
    "set decimal comma": Bad(["run", "pendulum", "--set", "length=0,4"], lambda: Pendulum(length="0,4"),
                             ("length", "0,4")),
    "set zero elements": Bad(["run", "pendulum", "--set", "elements=0"], lambda: Pendulum(elements=0),
                             ("elements", 0, 1)),
    "set fractional rod elements": Bad(["run", "slider-crank", "--set", "rod.elements=2.5"],
                                       lambda: dataclasses.replace(paper_rod(), elements=2.5), ("elements", 2.5, 1)),
    "set nan gravity": Bad(["run", "pendulum", "--set", "gravity=nan"], lambda: Pendulum(gravity=NAN),
                           ("gravity", NAN)),
    "set nan angle": Bad(["run", "pendulum", "--set", "initial_angle=nan"], lambda: Pendulum(initial_angle=NAN),
                         ("initial_angle", NAN)),
    "set inf angle": Bad(["run", "pendulum", "--set", "initial_angle=inf"], lambda: Pendulum(initial_angle=INF),
                         ("initial_angle", INF)),
    "set inf density": Bad(["run", "pendulum", "--set", "density=inf"], lambda: Pendulum(density=INF),
                           ("density", INF)),
    "set overflowing number": Bad(["run", "pendulum", "--set", "length=1e400"],
                                  lambda: Pendulum(length=float("1e400")), ("length", INF)),
    "set -inf rod E": Bad(["run", "slider-crank", "--set", "rod.youngs_modulus=-inf"],
                          lambda: dataclasses.replace(paper_rod(), youngs_modulus=-INF), ("youngs_modulus", -INF)),
    "set negative damping": Bad(["run", "slider-crank", "--set", "crank.stiffness_damping=-1"],
                                lambda: dataclasses.replace(paper_crank(), stiffness_damping=-1.0),
                                ("stiffness_damping", -1, 0)),
    "set nan moment": Bad(["run", "slider-crank", "--set", "moment_amplitude=nan"],
                          lambda: SliderCrank(moment_amplitude=NAN), ("moment_amplitude", NAN)),
    # sample interval and step
    "sample not a multiple of step": Bad(["run", "pendulum", "--step", "2e-3", "--sample", "3e-3"],
                                         _run(step=2e-3, sample=3e-3), ("sample", 3e-3, "step", 2e-3)),
    "sample beyond t_end": Bad(["run", "pendulum", "--t-end", "0.5", "--sample", "0.6"],
                               _run(t_end=0.5, sample=0.6), ("sample", 0.6, "t_end", 0.5)),
    "negative sample": Bad(["run", "pendulum", "--sample", "-1e-3"], _run(sample=-1e-3), ("sample", -1e-3)),
    "nan step": Bad(["run", "pendulum", "--step", "nan"], _run(step=NAN), ("step", NAN)),
    "negative step": Bad(["run", "pendulum", "--step", "-1e-3"], _run(step=-1e-3), ("step", -1e-3)),
    "inf end time": Bad(["run", "pendulum", "--t-end", "inf"], _run(t_end=INF), ("t_end", INF)),
    "jump between steps": Bad(["run", "slider-crank", "--moment", "eq46", "--set", "moment_cutoff=0.75025"],
                              lambda: simulate(SliderCrank(moment="eq46", moment_cutoff=0.75025)),
                              ("step", 1e-3, 0.75025)),          # the step and the time of the jump it misses
    # misspelt names
    "moment law eq.46": Bad(["run", "slider-crank", "--moment", "eq.46"], lambda: SliderCrank(moment="eq.46"),
                            ("moment", "eq.46", "eq45", "eq46")),
    "moment law in capitals": Bad(["run", "slider-crank", "--moment", "EQ45"], lambda: SliderCrank(moment="EQ45"),
                                  ("moment", "EQ45", "eq45", "eq46")),
    "engine capitalised": Bad(["run", "pendulum", "--engine", "Exudyn"], _run(engine="Exudyn"),
                              ("engine", "Exudyn", *ENGINES)),
    "engine misspelt": Bad(["run", "pendulum", "--engine", "referense"], _run(engine="referense"),
                           ("engine", "referense", *ENGINES)),
    "stress engine misspelt": Bad(["stress", "--quick", "--engine", "exudin"], lambda: _stress_engine("exudin"),
                                  ("engine", "exudin", *ENGINES)),
    "model misspelt": Bad(["run", "pendulun"], lambda: make_model("pendulun"),
                          ("model", "pendulun", "pendulum", "slider-crank")),
    "option misspelt": Bad(["run", "pendulum", "--option", "newton_residul=increment"],
                           _run(options={"newton_residul": "increment"}),
                           ("option", "newton_residul", "newton_residual")),
    # output folders of the stress command
    "out in a missing folder": _stress_out("/no/such/folder/stress", "/no/such/folder"),
    "out in a read-only folder": _stress_out("/proc/sys/stress", "/proc/sys"),
    "out is a file": _stress_out(os.path.abspath(__file__), os.path.abspath(__file__)),
}


def assert_cli_rejects(argv, facts, capsys):
    """Exit status 2 and exactly one line on stderr, naming each of ``facts``; nothing on stdout."""
    assert main(argv) == 2
    out = capsys.readouterr()
    assert out.out == "" and out.err.count("\n") == 1 and out.err.startswith("error:"), out.err
    assert_names(out.err, *facts)


def test_the_table_is_large_enough():
    assert len(BAD_INPUTS) >= 25


@pytest.mark.parametrize("bad", BAD_INPUTS.values(), ids=BAD_INPUTS.keys())
def test_bad_input_is_rejected_by_cli_and_api(bad, capsys, in_tmp):
    assert_cli_rejects(bad.argv, bad.facts, capsys)
    with raises(BadInput, *bad.facts):
        bad.call()
    assert list(in_tmp.iterdir()) == []                 # rejected before anything was written


# ---------------------------------------------------------------- the command line only
@pytest.mark.parametrize("argv, facts", [
    (["run", "pendulum", "--moment", "eq45"], ["--moment", "pendulum"]),    # the pendulum has no moment law
    (["run", "pendulum", "--output", "/no/such/folder/p.csv"], ["--output", "/no/such/folder"]),
    (["run", "pendulum", "--output", "/proc/sys/p.csv"], ["--output", "/proc/sys"]),
    (["run", "pendulum", "--t-end", "x"], ["--t-end", "x"]),
    (["fly", "pendulum"], ["command", "fly", "run", "static"]),
])
def test_cli_rejects_with_one_line_and_status_2(argv, facts, capsys, in_tmp):
    assert_cli_rejects(argv, facts, capsys)
    assert list(in_tmp.iterdir()) == []


@pytest.mark.parametrize("argv, facts", [(["run", "pendulum", "--set", "area=-1"], ["area", -1, 0]),
                                         pytest.param(["stress", "--out", "/no/such/folder/x"],
                                                      ["--out", "/no/such/folder"], marks=pytest.mark.slow)])
def test_bad_input_in_a_process_is_one_line_without_traceback(argv, facts):
    proc = subprocess.run([sys.executable, "-m", "ancf_models", *argv], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and proc.stdout == ""
    assert len(proc.stderr.splitlines()) == 1 and "Traceback" not in proc.stderr
    assert_names(proc.stderr, *facts)
