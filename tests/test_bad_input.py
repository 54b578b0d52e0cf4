"""Every bad input is rejected before any solver runs: ValueError from the API,
one line on stderr and exit status 2 from the command line."""
import math
import subprocess
import sys

import pytest

from ancf_models import Beam, Pendulum, SliderCrank, simulate
from ancf_models.cli import main
from ancf_models.problems.paper import paper_crank

BEAM_FIELDS = ["length", "area", "second_moment_of_area", "density", "youngs_modulus"]
NON_POSITIVE = [0.0, -1.0, math.nan, math.inf, -math.inf]


@pytest.mark.parametrize("field", BEAM_FIELDS)
@pytest.mark.parametrize("value", NON_POSITIVE)
def test_pendulum_rejects_non_positive_or_non_finite(field, value):
    with pytest.raises(ValueError, match=field):
        Pendulum(**{field: value})


@pytest.mark.parametrize("value", [0, -3, 2.5, math.nan, True, "10"])
def test_element_count_must_be_integer_at_least_one(value):
    with pytest.raises(ValueError, match="elements"):
        Pendulum(elements=value)
    with pytest.raises(ValueError, match="elements"):
        Beam(0.1, 1e-4, 1e-9, 1000.0, 1e9, value)


@pytest.mark.parametrize("field", ["moment_time_constant", "moment_cutoff"])
@pytest.mark.parametrize("value", NON_POSITIVE)
def test_slider_crank_time_parameters(field, value):
    with pytest.raises(ValueError, match=field):
        SliderCrank(**{field: value})


def test_unknown_moment_law_and_bad_beam():
    with pytest.raises(ValueError, match="moment"):
        SliderCrank(moment="eq47")
    with pytest.raises(ValueError, match="crank"):
        SliderCrank(crank=0.152)


@pytest.mark.parametrize("kwargs, name", [
    (dict(t_end=0.0), "t_end"), (dict(t_end=-1.0), "t_end"), (dict(t_end=math.nan), "t_end"),
    (dict(step=0.0), "step"), (dict(step=math.inf), "step"), (dict(step=2.0), "step"),
    (dict(step=3e-4), "step"),                     # does not divide t_end = 1 s
    (dict(sample=0.0), "sample"), (dict(sample=1.5e-3), "sample"), (dict(sample=5.0), "sample"),
    (dict(spectral_radius=1.5), "spectral_radius"), (dict(newton_tolerance=0.0), "newton_tolerance"),
    (dict(engine="ansys"), "engine"), (dict(outputs=["angel"]), "output"),
    (dict(options={"threads": 2}), "option"),
])
def test_simulate_rejects_bad_settings(kwargs, name):
    with pytest.raises(ValueError, match=name):
        simulate(Pendulum(), **kwargs)


def test_jump_must_fall_on_a_step():
    with pytest.raises(ValueError, match="jump"):
        simulate(SliderCrank(moment="eq46", moment_cutoff=0.7005), step=1e-3)


@pytest.mark.parametrize("argv, word", [
    (["run", "pendulm"], "model"),
    (["run", "pendulum", "--engine", "abaqus"], "engine"),
    (["run", "slider-crank", "--moment", "eq47"], "moment"),
    (["run", "pendulum", "--moment", "eq45"], "moment"),
    (["run", "pendulum", "--set", "length"], "NAME=VALUE"),
    (["run", "pendulum", "--set", "lenght=0.4"], "lenght"),
    (["run", "pendulum", "--set", "length=abc"], "number"),
    (["run", "pendulum", "--set", "length=nan"], "length"),
    (["run", "pendulum", "--set", "youngs_modulus=inf"], "youngs_modulus"),
    (["run", "pendulum", "--set", "elements=0"], "elements"),
    (["run", "slider-crank", "--set", "crank.density=-1"], "density"),
    (["run", "slider-crank", "--set", "rod.elements=2.5"], "elements"),
    (["run", "slider-crank", "--set", "crank.colour=1"], "crank.colour"),
    (["run", "pendulum", "--t-end", "0"], "t_end"),
    (["run", "pendulum", "--step", "2"], "step"),
    (["run", "pendulum", "--step", "-1e-3"], "step"),
    (["run", "pendulum", "--sample", "1.5e-3"], "sample"),
    (["run", "pendulum", "--output", "/no/such/folder/p.csv"], "folder"),
    (["run", "pendulum", "--t-end", "x"], "t-end"),
    (["fly", "pendulum"], "invalid choice"),
])
def test_cli_rejects_with_one_line_and_status_2(argv, word, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("error:") and word in err, err


def test_cli_process_prints_no_traceback():
    proc = subprocess.run([sys.executable, "-m", "ancf_models", "run", "pendulum", "--set", "area=-1"],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [proc.stderr.strip()] and "Traceback" not in proc.stderr
    assert "area" in proc.stderr
