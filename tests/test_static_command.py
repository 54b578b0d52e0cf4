"""``ancf-models static NAME|FILE.toml``: the static equilibrium of any mechanism on the command line."""
import csv
import dataclasses
import json
import pathlib

import numpy as np
import pytest

from ancf_models import (
    AngularVelocity,
    Beam,
    BodyPoint,
    Clamp,
    ClampToBody,
    Displacement,
    Mechanism,
    NodeRef,
    PlacedBeam,
    RigidBody,
    load_model,
    save_model,
    solve_static,
)
from ancf_models.cli import main
from ancf_models.errors import BadInput
from ancf_models.model.laws import ExponentialRise
from messages import assert_names, raises

DATA = pathlib.Path(__file__).parent / "data"
#: Exudyn's mini example of ObjectANCFCable2D as a mechanism file.
EXUDYN_EXAMPLE = DATA / "exudyn_cable2d_gravity.toml"
#: The tip's x displacement (m) that the example states (its comment ``#ux=-0.5013058140308901``).
EXUDYN_TIP_X = -0.5013058140308901


def _read(path):
    with open(path) as fh:
        rows = list(csv.reader(fh))
    return rows[0], np.array(rows[1:], dtype=float)


_LOADED = """
gravity = [0.0, -9.81]
[beams.b]
length = 1.0
area = 1e-4
second_moment_of_area = 8.333333333333334e-10
density = 7850.0
youngs_modulus = 2.1e11
elements = 4
[[joints]]
type = "Clamp"
node = { beam = "b", index = 0 }
[[loads]]
type = "PointForce"
node = { beam = "b", index = -1 }
vector = [0.0, -0.5]
[[loads]]
type = "Moment"
node = { beam = "b", index = -1 }
law = { type = "Constant", value = 0.2 }
[[outputs]]
type = "Displacement"
name = "tip_y"
where = { beam = "b", index = -1 }
axis = 1
"""


@pytest.fixture
def loaded(in_tmp):
    """A steel cantilever (1 m, 10 mm square) under its weight, a tip force of 0.5 N down and a tip
    moment of 0.2 N m: small deflection, a mechanism file in the test's folder."""
    path = in_tmp / "loaded.toml"
    path.write_text(_LOADED)
    return path


def test_exudyn_example_on_the_command_line(in_tmp):
    """Exudyn's own static example, ``main/pythonDev/TestModels/MiniExamples/ObjectANCFCable2D.py``: a
    cable 2 m long (rho A = 78 kg/m, EA = 1e6 N, EI = 833.3 N m^2, 32 elements) under its own weight
    (g = 9.81 m/s^2), clamped at x = 0, solved by ``SolveStatic``; it states the tip's x displacement,
    ``ux = -0.5013058140308901`` m.  The same mechanism as a file (tests/data/exudyn_cable2d_gravity.toml),
    solved by ``static FILE.toml``, agrees with it to 1.76e-7 m (docs/static.md): the example leaves the
    root's slope length free (it fixes x, y and y'), a Clamp holds it.  Tolerance 3.5e-7 m."""
    assert main(["static", str(EXUDYN_EXAMPLE), "--load-steps", "1", "--output", "x.csv", "--quiet"]) == 0
    header, data = _read(in_tmp / "x.csv")
    assert header == ["load_factor", "tip_x_displacement", "tip_y_displacement"]
    assert data[-1, 1] == pytest.approx(EXUDYN_TIP_X, abs=3.5e-7)


#: The largest relative difference from Euler-Bernoulli's linear deflection along the load path at 4
#: elements, twice what was measured (exudyn 4.7e-5, reference 5.5e-4, ffr 5.6e-6).
_LINEAR_TOLERANCE = {"exudyn": 1e-4, "reference": 1.1e-3, "ffr": 1.2e-5}


@pytest.mark.parametrize("engine", ["exudyn", "reference", "ffr"])
def test_gravity_forces_and_moments_raised_along_the_load_path(loaded, engine):
    """Gravity, a tip force and a tip moment are raised together along the load path: at load factor
    f the tip's deflection is f times Euler-Bernoulli's, -P L^3/(3 EI) + M L^2/(2 EI) - q L^4/(8 EI)
    (a deflection of 0.6 % of the length)."""
    result = solve_static(load_model(loaded), engine=engine, load_steps=4)
    ei, q = 2.1e11 * 8.333333333333334e-10, 7850 * 1e-4 * 9.81
    linear = -0.5 / (3 * ei) + 0.2 / (2 * ei) - q / (8 * ei)
    assert np.allclose(result.times, [0.25, 0.5, 0.75, 1.0])
    assert np.allclose(result["tip_y"], result.times * linear, rtol=_LINEAR_TOLERANCE[engine], atol=0)


def test_summary_of_a_static_run(loaded, capsys):
    """A file's load path is summarised with units; without a converged solution its accuracy is not
    estimated, and the summary names ``static --estimate-error``, never ``run --estimate-error``."""
    assert main(["static", str(loaded), "--engine", "reference", "--load-steps", "2"]) == 0
    out = capsys.readouterr().out
    assert_names(out, "load_factor", "tip_y", "m", "not estimated", "static --estimate-error")
    assert "run --estimate-error" not in out


def test_named_case_has_its_accuracy(capsys):
    """The cantilever under a tip force is a named case: its errors against the converged solution."""
    assert main(["static", "cantilever", "--engine", "reference", "--load-steps", "5"]) == 0
    assert_names(capsys.readouterr().out, "converged solution", "cantilever-k10", "tip_y_displacement")


def test_estimate_error_on_a_static_run(loaded, capsys):
    """``static --estimate-error`` estimates each output's error from the load path solved with twice
    the load steps and on twice the elements, in the summary and the record."""
    assert main(["static", str(loaded), "--engine", "reference", "--load-steps", "2", "--estimate-error",
                 "--output", "e.csv"]) == 0
    assert_names(capsys.readouterr().out, "estimated", "twice the load steps", "tip_y", "load-step part")
    record = json.loads(pathlib.Path("e.csv.json").read_text())
    assert record["estimate_error"] is True
    error = record["errors"]["outputs"]["tip_y"]
    assert 0 < error["error"] < 1e-4 * 5.9e-3 * 10 and error["mesh_part"] > error["time_part"]


def test_output_writes_csv_and_record(loaded):
    """``static FILE.toml --output`` writes the load path and its record (command, file's mechanism,
    load stepping, engine)."""
    assert main(["static", str(loaded), "--engine", "ffr", "--load-steps", "3", "--set", "gravity=[0.0,0.0]",
                 "--output", "s.csv", "--quiet"]) == 0
    header, data = _read("s.csv")
    assert header == ["load_factor", "tip_y"] and data.shape == (3, 2)
    record = json.loads(pathlib.Path("s.csv.json").read_text())
    assert record["function"] == "solve_static" and record["engine"] == "ffr"
    assert record["command"][:2] == ["ancf-models", "static"] and record["settings"]["fields"]["load_steps"] == 3
    assert record["specification"]["type"] == "ModelFile"


def test_bad_input(loaded, capsys):
    """Unknown models name the nearest and that a file is taken; a model of ``run``, a load law of time,
    a driven joint and a bad ``--load-steps`` are refused naming what is wrong, exit status 2."""
    cases = [(["cantilevr"], ["cantilever", "NAME.toml"]),
             (["pendulum"], ["pendulum", "run"]),
             (["missing.toml"], ["missing.toml"]),
             (["cantilever", "--load-steps", "0"], ["--load-steps", 0, "1"]),
             ([str(loaded), "--set", "loads[1].law={type='ExponentialRise',amplitude=0.2,time_constant=0.1}"],
              ["loads[1].law", "Constant"]),
             ([str(loaded), "--set", "joints[0].angle={type='Constant',value=0.0}"], ["joints[0].angle"])]
    for argv, facts in cases:
        assert main(["static", *argv]) == 2, argv
        assert_names(capsys.readouterr().err, *facts)
    mech = load_model(loaded)
    rising = dataclasses.replace(mech, loads=(mech.loads[0], dataclasses.replace(mech.loads[1],
                                                                                  law=ExponentialRise(0.2, 0.1))))
    with raises(BadInput, "loads[1].law"):
        solve_static(rising)


def test_outputs_that_read_rates_are_left_out(in_tmp, capsys):
    """A file's outputs that read rates (an AngularVelocity) have no value in a static solve: the command
    leaves them out and says so, and reports the others."""
    beam = Beam(length=1.0, area=1e-4, second_moment_of_area=8.333e-10, density=7850.0, youngs_modulus=2.1e11,
                elements=2)
    save_model(Mechanism(beams=(PlacedBeam("b", beam),), bodies=(RigidBody("tip", 0.5, 1e-4, position=(1.0, 0.0)),),
                         joints=(Clamp(NodeRef("b", 0)), ClampToBody(NodeRef("b", -1), BodyPoint("tip"))),
                         gravity=(0.0, -9.81),
                         outputs=(Displacement("tip_y", NodeRef("b", -1), axis=1), AngularVelocity("tip_rate", "tip"))),
               "body.toml")
    assert main(["static", "body.toml", "--load-steps", "2", "--output", "b.csv"]) == 0
    assert_names(capsys.readouterr().out, "left out", "tip_rate")
    header, _ = _read("b.csv")
    assert header == ["load_factor", "tip_y"]
