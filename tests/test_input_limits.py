"""Input limits checked at load (docs/limits.md, "Input limits"): every field's type, laws inside
laws, nesting depth, sizes; an engine's internal error is never reported as bad input; messages
quote at most a short part of a bad value; redundant joints are refused by every engine alike; a
chord whose ends are one node is bad input.  Each of these was a traceback, a hang or a
misreported error before (issue 22)."""
import time
import warnings

import numpy as np
import pytest

from ancf_models import (
    Beam,
    Clamp,
    Mechanism,
    NodeRef,
    Pendulum,
    Pin,
    PinToGround,
    PlacedBeam,
    RigidBody,
    SimulationError,
    SliderCrank,
    simulate,
)
from ancf_models.cli import main
from ancf_models.engines import ENGINES, get_engine
from ancf_models.errors import BadInput
from ancf_models.model.input_limits import MAX_ELEMENTS, MAX_FILE_BYTES, MAX_NESTING
from ancf_models.model.laws import Constant, Piecewise, SpinUp
from ancf_models.model.mechanism_files import model_text, parse_model
from ancf_models.model.outputs import ChordAngle, ChordDeflection
from conftest import STEEL
from messages import assert_names, raises

SLIDER_CRANK = model_text(SliderCrank(moment="eq46"))
LAW = ('law = { type = "Piecewise", pieces = [{ type = "ExponentialRise", amplitude = 0.01, time_constant = 0.167 }, '
       '{ type = "Constant", value = 0.0 }], breakpoints = [0.7] }')
assert LAW in SLIDER_CRANK


def _error(in_tmp, capsys, text, *extra, status=2) -> str:
    """Write ``text`` as m.toml, run it; the one line on stderr (exit status ``status``)."""
    (in_tmp / "m.toml").write_text(text)
    start = time.perf_counter()
    assert main(["run", "m.toml", "--t-end", "0.01", *extra]) == status
    assert time.perf_counter() - start < 20           # no hang (each took well under a second)
    out, err = capsys.readouterr()
    lines = err.splitlines()
    assert out == "" and len(lines) == 1 and lines[0].startswith("error: ") and len(lines[0]) < 400, err[:2000]
    return lines[0]


# ---------------------------------------------------------------- types
@pytest.mark.parametrize("old, path", [
    ('type = "PinToGround"', "joints[0].type"), ('type = "Moment"', "loads[0].type"),
    ('type = "ChordAngle"', "outputs[0].type"), ('law = { type = "Piecewise"', "loads[0].law.type")])
@pytest.mark.parametrize("value", ["[1, 2]", "{ a = 1 }"])
def test_a_list_or_table_where_a_type_name_belongs(in_tmp, capsys, old, path, value):
    text = SLIDER_CRANK.replace(old, old.replace('"PinToGround"', value).replace('"Moment"', value)
                                .replace('"ChordAngle"', value).replace('"Piecewise"', value), 1)
    assert_names(_error(in_tmp, capsys, text), "m.toml", path)


@pytest.mark.parametrize("inner", ['{ type = "Piecewise", pieces = [{ type = "Constant", value = 1.0 }], '
                                   'breakpoints = [] }', '{ type = "SpinUp", final_rate = 1.0, duration = 0.5 }'])
def test_a_law_inside_a_piecewise_is_refused(in_tmp, capsys, inner):
    text = SLIDER_CRANK.replace('{ type = "Constant", value = 0.0 }', inner)
    line = _error(in_tmp, capsys, text)
    assert_names(line, "m.toml", "loads[0].law", "Piecewise.pieces[1]")
    with raises(BadInput, "Piecewise.pieces[1]", "SpinUp"):
        Piecewise((Constant(1.0), SpinUp(1.0, 0.5)), (0.5,))


# ---------------------------------------------------------------- nesting
@pytest.mark.parametrize("value", ["[" * 1000 + "]" * 1000, "{ a = " * 400 + "1" + " }" * 400,
                                   '{ type = "Piecewise", breakpoints = [1.0], pieces = [' * 200 + "]" * 200])
def test_deep_nesting_is_refused_before_the_toml_reader(in_tmp, capsys, value):
    line = _error(in_tmp, capsys, SLIDER_CRANK.replace("[run]", f"x = {value}\n\n[run]"))
    assert_names(line, "m.toml", MAX_NESTING)


def test_brackets_in_strings_and_comments_do_not_nest():
    name = "x" + "[" * (2 * MAX_NESTING)
    text = SLIDER_CRANK.replace('name = "slider_x"', f'name = "{name}"  # {"{" * (2 * MAX_NESTING)}')
    assert parse_model(text).model.outputs[1].name == name


# ---------------------------------------------------------------- sizes
@pytest.mark.parametrize("elements", [1_000_000_000, 2**63 - 1, 1_000_000, MAX_ELEMENTS + 1])
def test_too_many_elements_is_bad_input_at_once(in_tmp, capsys, elements):
    line = _error(in_tmp, capsys, SLIDER_CRANK.replace("elements = 8", f"elements = {elements}"))
    assert_names(line, "m.toml", "beams.rod", "elements", MAX_ELEMENTS, elements)


def test_too_many_elements_in_all_is_bad_input():
    beam = Beam(length=1.0, elements=MAX_ELEMENTS // 2 + 1, **STEEL)
    with raises(BadInput, "elements", MAX_ELEMENTS, 2 * (MAX_ELEMENTS // 2 + 1)):
        Mechanism(beams=(PlacedBeam("a", beam), PlacedBeam("b", beam)))


@pytest.mark.parametrize("step", ["1e-300", "1e-9"])
def test_too_many_steps_is_bad_input_at_once(in_tmp, capsys, step):
    assert_names(_error(in_tmp, capsys, SLIDER_CRANK, "--t-end", "10", "--step", step), "step", float(step))


def test_a_huge_file_is_refused_before_it_is_parsed(in_tmp, capsys):
    text = SLIDER_CRANK.replace("[run]", f"x = [{'1.0, ' * (MAX_FILE_BYTES // 5)}]\n\n[run]")
    assert_names(_error(in_tmp, capsys, text), "m.toml", MAX_FILE_BYTES)


def test_a_long_bad_value_is_quoted_in_part(in_tmp, capsys):
    name = "x" * 500_000
    line = _error(in_tmp, capsys, SLIDER_CRANK.replace('name = "slider_x"', f'name = "{name}"'))
    assert "outputs[1]" in line and "xxx..." in line                 # _error: the line is < 400 characters


# ---------------------------------------------------------------- internal errors
def test_an_engines_internal_error_is_a_failed_simulation_not_bad_input(in_tmp, capsys, monkeypatch):
    engine = get_engine("reference")

    def broken(*args, **kwargs):
        return np.zeros(3).reshape(2, 2)          # NumPy's ValueError, as from a shape mismatch

    monkeypatch.setattr(type(engine), "dynamic", broken)
    with raises(SimulationError, "reference", "internal", "ValueError", "reshape") as info:
        simulate(Pendulum(), "reference", t_end=0.01)
    assert not isinstance(info.value, BadInput) and info.value.engine == "reference"
    assert main(["run", "pendulum", "--engine", "reference", "--t-end", "0.01"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert_names(err, "reference", "internal", "ValueError")


def test_the_packages_own_value_errors_stay_bad_input():
    with raises(BadInput, "reduced_integration", 5):
        simulate(Pendulum(), t_end=0.01, options={"reduced_integration": 5})


# ---------------------------------------------------------------- redundant joints, chords
BEAM = Beam(length=0.4, elements=2, **STEEL)
TWO = (PlacedBeam("a", BEAM), PlacedBeam("b", BEAM, start=(0.4, 0.0)))
PIN = Pin(NodeRef("a", -1), NodeRef("b", 0))


@pytest.mark.parametrize("joints, named", [
    ((PinToGround(NodeRef("a", 0)), PIN, PIN), ("joints[2]", "Pin", "a[-1]", "b[0]", "joints[1]")),
    ((PinToGround(NodeRef("a", 0)), Clamp(NodeRef("a", 0))), ("joints[1]", "Clamp", "a[0]")),
    ((Clamp(NodeRef("a", 0)), PIN, PinToGround(NodeRef("a", -1)), PinToGround(NodeRef("b", 0))),
     ("joints[3]", "PinToGround", "b[0]")),
])
@pytest.mark.parametrize("engine", list(ENGINES))
def test_redundant_joints_are_refused_alike_by_every_engine(joints, named, engine):
    with raises(BadInput, "redundant", *named):
        simulate(Mechanism(beams=TWO, joints=joints), engine, t_end=0.01)


def test_a_chord_whose_ends_are_one_node_is_bad_input(in_tmp, capsys):
    text = SLIDER_CRANK.replace('start = { beam = "rod", index = 0 }\nend = { beam = "rod", index = -1 }',
                                'start = { beam = "rod", index = 0 }\nend = { beam = "crank", index = -1 }')
    line = _error(in_tmp, capsys, text)
    assert_names(line, "m.toml", "outputs[2]", "ChordDeflection", "start", "end")
    with raises(BadInput, "ChordDeflection", "start", "end"):
        Mechanism(beams=TWO, outputs=(ChordDeflection("d", NodeRef("a", 1), NodeRef("a", 1), NodeRef("a", 0)),))


# ---------------------------------------------------------------- places relative to the mechanism's lengths
def _rod_at(x: float, bodies=()) -> Mechanism:
    """A 0.3 m rod of 3 elements starting at (x, 0), its chord angle an output."""
    return Mechanism(beams=(PlacedBeam("rod", Beam(0.3, elements=3, **STEEL), start=(x, 0.0)),), bodies=bodies,
                     outputs=(ChordAngle("angle", NodeRef("rod", 0), NodeRef("rod", -1)),))


def test_a_rod_far_from_the_origin_is_refused_for_its_round_off_not_as_one_place():
    """0.3 m at x = 1e12 m: doubles there are 1.2e-4 m apart, far above 1e-8 of its 0.1 m elements."""
    with raises(BadInput, "beams.rod.start", 1e12, 1e-8, 0.1) as error:
        _rod_at(1e12)
    assert "one place" not in str(error.value)
    with raises(BadInput, "bodies.far.position", 1e12):
        _rod_at(0.0, bodies=(RigidBody("far", 1.0, 1.0, position=(1e12, 0.0)),))
    _rod_at(1e5)    # doubles 1.5e-11 m apart: accepted


def test_a_beam_whose_element_matrices_overflow_is_refused_by_name():
    """Found by the fuzz test's long tier (overflow warnings in the nodes' positions and in the engines'
    element matrices): the entries of eq. 8 and A2 that grow with a power of the element's length l
    must be finite and nonzero, and a beam breaking that is refused naming the product and l, before
    any node is placed."""
    unit = {"area": 1.0, "second_moment_of_area": 1.0, "density": 1.0, "youngs_modulus": 1.0}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with raises(BadInput, "density * area * l^3", "l = length / elements", "inf"):
            Beam(1.7976931348623157e308, elements=3, **unit)
        with raises(BadInput, "density * area * l^3", "0.0"):   # below the smallest double
            Beam(1e-200, elements=1, **unit)
        with raises(BadInput, "youngs_modulus * second_moment_of_area / l^3"):
            Beam(1e-105, elements=1, **{**unit, "density": 1e300})
        with raises(BadInput, "youngs_modulus * area / l"):
            Beam(1e-3, elements=1, **{**unit, "youngs_modulus": 1e306})
    Beam(1e100, elements=1, **unit)   # l^3 = 1e300: accepted


def test_places_are_one_place_relative_to_the_mechanism_s_length_not_its_coordinates():
    """At x = 1e5 m a pin's places 1e-7 m apart (1e-12 of the coordinates) do not coincide: 3.3e-7 of the rod."""
    other = PlacedBeam("other", Beam(0.3, elements=3, **STEEL), start=(1e5 + 0.3 + 1e-7, 0.0))
    with raises(BadInput, "joints[0]", "coincide"):
        Mechanism(beams=(_rod_at(1e5).beams[0], other), joints=(Pin(NodeRef("rod", -1), NodeRef("other", 0)),))
