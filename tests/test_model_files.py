"""Mechanisms in files (ancf_models.model.mechanism_files): every part round-trips exactly, a file runs
from the command line with --set on its key paths, a bad file gets one line naming the key
path, and the example four-bar linkage runs alike on both ANCF engines."""
import math
import pathlib

import numpy as np
import pytest

from ancf_models import (
    AngularVelocity,
    AxialDisplacement,
    Beam,
    BeamPoint,
    BodyAngle,
    BodyPoint,
    ChordAngle,
    ChordDeflection,
    Clamp,
    ClampToBody,
    Constant,
    Coordinate,
    ExponentialRise,
    Linear,
    Mechanism,
    Moment,
    NodeRef,
    Pendulum,
    Piecewise,
    Pin,
    PinToGround,
    PlacedBeam,
    PointForce,
    PointMass,
    RigidBody,
    RigidMotion,
    Slider,
    SliderCrank,
    SlopeAngle,
    SpinUp,
    SpinUpBeam,
    SpringDamper,
    TransverseDeflection,
    load_model,
    read_model,
    save_model,
    simulate,
)
from ancf_models.cli import main
from ancf_models.errors import BadInput
from ancf_models.model.laws import LAWS, SpinUpRamp
from ancf_models.model.mechanism import JOINTS, LOADS
from ancf_models.model.mechanism_files import model_text
from ancf_models.model.outputs import OUTPUTS, Displacement
from ancf_models.problems.catalog import MODELS, STATIC_MODELS
from messages import assert_names, raises

tomllib = pytest.importorskip("tomllib")   # Python 3.11 and later

FOUR_BAR = pathlib.Path(__file__).resolve().parent.parent / "examples" / "four_bar.toml"
ROD = Beam(0.3, 1e-4, 8.3e-10, 7850.0, 2.1e11, 4)


def _double_pendulum() -> Mechanism:
    """The README's double pendulum."""
    return Mechanism(beams=(PlacedBeam("upper", ROD), PlacedBeam("lower", ROD, start=(0.3, 0.0))),
                     joints=(PinToGround(NodeRef("upper", 0)), Pin(NodeRef("upper", -1), NodeRef("lower", 0))),
                     gravity=(0.0, -9.81), outputs=(Coordinate("tip_y", NodeRef("lower", -1), axis=1),))


def _every_part() -> Mechanism:
    """Every joint, load, law and output type, bodies and point masses, awkward floats and names that
    need quoting."""
    odd = Beam(0.1 + 0.2, math.pi / 7e4, 1e-300, 2770.0000000000005, 1e9 / 3, 3, stiffness_damping=2e-3)
    crank, arm = PlacedBeam("crank", odd), PlacedBeam("rod arm", ROD, start=(0.1 + 0.2, 0.0))
    hub, slide = PlacedBeam("hub-ü", ROD, start=(1.0, 1.0), angle=0.3), PlacedBeam('q"uote', ROD, start=(2.0, -1e-17))
    ramp = Piecewise((SpinUpRamp(0.5, 1.0), Linear(0.5, -0.25)), (1.0,))
    end = np.array((0.1 + 0.2 + 0.3, 0.0))   # the rod arm's end
    wheel = RigidBody("wheel", 2.5, 0.1 / 3, position=(-1.0, 0.5), angle=0.7)
    block = RigidBody("block", 0.2, 1e-5, position=tuple(end - 0.1 * np.array([math.cos(0.4), math.sin(0.4)])),
                      angle=0.4)
    hub_end = np.array([1.0, 1.0]) + 0.3 * np.array([math.cos(0.3), math.sin(0.3)])
    c, si = math.cos(-0.7), math.sin(-0.7)
    offset = hub_end - np.array(wheel.position)
    on_wheel = BodyPoint("wheel", (c * offset[0] - si * offset[1], si * offset[0] + c * offset[1]))
    return Mechanism(
        beams=(crank, arm, hub, slide), bodies=(wheel, block),
        point_masses=(PointMass(NodeRef("crank", -1), 0.125), PointMass(BeamPoint("hub-ü", 1 / 3), 1e-3)),
        joints=(PinToGround(NodeRef("crank", 0)), Pin(NodeRef("crank", -1), NodeRef("rod arm", 0)),
                Slider(NodeRef("rod arm", -1), direction=-0.0), Clamp(NodeRef("hub-ü", 0), angle=SpinUp(2.0, 1.5)),
                Slider(NodeRef('q"uote', 0), direction=0.25, position=ramp),
                Pin(BodyPoint("block", (0.1, 0.0)), NodeRef("rod arm", -1)),
                Clamp(BodyPoint("wheel", (0.1, 0.0)), angle=Linear(0.0)), ClampToBody(NodeRef("hub-ü", -1), on_wheel)),
        loads=(Moment(NodeRef("crank", 0), Piecewise((ExponentialRise(0.01, 0.167), Constant(0.0)), (0.7,))),
               Moment(BeamPoint("rod arm", 0.25), Linear(0.5, 0.1)),
               PointForce(BeamPoint("hub-ü", 1.0), (0.0, -1.5), SpinUp(1.0, 2.0)),
               PointForce(NodeRef('q"uote', -1), (1e-7, 3.0)),
               SpringDamper(NodeRef("rod arm", 2), NodeRef("hub-ü", -1), 1e3, 2.5),
               Moment(BodyPoint("block"), Constant(0.5)), PointForce(BodyPoint("wheel", (0.0, 0.2)), (1.0, 0.0))),
        gravity=(0.1, -9.80665),
        outputs=(ChordAngle("a", NodeRef("crank", 0), BeamPoint("crank", 1.0)),
                 TransverseDeflection("td", NodeRef("hub-ü", 0), BeamPoint("hub-ü", 0.7)),
                 AxialDisplacement("ax", NodeRef("hub-ü", 0), NodeRef("hub-ü", -1)),
                 SlopeAngle("sa", NodeRef('q"uote', 0)),
                 ChordDeflection("cd", NodeRef("rod arm", 0), NodeRef("rod arm", -1), BeamPoint("rod arm", 0.5),
                                 unit="mm"),
                 Coordinate("y", NodeRef('q"uote', -1), axis=1), Displacement("d", BeamPoint("crank", 0.3)),
                 BodyAngle("ba", "wheel"), AngularVelocity("w", "block"),
                 Coordinate("by", BodyPoint("block", (0.1, 0.0)), axis=1)))


MECHANISMS = {
    **{name: cls().mechanism() for name, cls in {**MODELS, **STATIC_MODELS}.items()},
    "slider-crank-eq46": SliderCrank(moment="eq46").mechanism(),
    "spin-up-beam-spinning": SpinUpBeam(spin_up_time=0.0).mechanism(),
    "double-pendulum": _double_pendulum(),
    "every-part": _every_part(),
    "free-beam-moving": Mechanism(beams=(PlacedBeam("b", ROD, angle=-2.5),), initial_motion=RigidMotion(
        angular_velocity=0.3, center=(0.1, 0.2), velocity=(1.0, -2.0))),
}


@pytest.mark.parametrize("name", list(MECHANISMS))
def test_every_mechanism_round_trips_exactly(name, tmp_path):
    mech = MECHANISMS[name]
    save_model(mech, tmp_path / "m.toml")
    back = load_model(tmp_path / "m.toml")
    assert back == mech
    assert model_text(back) == (tmp_path / "m.toml").read_text()


def test_the_round_trip_covers_every_type():
    mech = MECHANISMS["every-part"]
    laws = {type(law) for law in mech.laws()} | {type(p) for law in mech.laws()
                                                   if isinstance(law, Piecewise) for p in law.pieces}
    assert {type(j) for j in mech.joints} == set(JOINTS) and {type(ld) for ld in mech.loads} == set(LOADS)
    assert laws == set(LAWS) and {type(o) for o in mech.outputs} == set(OUTPUTS)
    assert mech.initial_motion is None and MECHANISMS["free-beam-moving"].initial_motion is not None
    assert mech.bodies and mech.point_masses and any(isinstance(j.node, BodyPoint) for j in mech.joints
                                                     if hasattr(j, "node"))


def test_a_specification_is_saved_as_its_mechanism_with_its_run_settings(tmp_path):
    save_model(SpinUpBeam(), tmp_path / "s.toml")
    model = read_model(tmp_path / "s.toml")
    assert model.model == SpinUpBeam().mechanism()
    assert (model.default_t_end, model.default_step, model.default_sample) == (20.0, 1e-2, 1e-2)
    save_model(Pendulum(), tmp_path / "p.toml", t_end=0.5)
    data = tomllib.loads((tmp_path / "p.toml").read_text())
    assert data["run"] == {"t_end": 0.5} and data["beams"]["beam"]["length"] == 0.4
    assert data["joints"] == [{"type": "PinToGround", "node": {"beam": "beam", "index": 0}}]
    assert load_model(tmp_path / "p.toml") == Pendulum().mechanism()


def test_the_documented_layout_reads():
    from ancf_models.model import mechanism_files as files

    block = files.__doc__.split("::\n\n", 1)[1].split("\n\nEvery joint")[0]
    text = "\n".join(line[4:] for line in block.splitlines()).replace(",\n            {", ", {")
    model = files.parse_model(text.replace("   # (on one line)", ""))
    assert model.default_t_end == 1.0 and model.model.initial_motion == RigidMotion(6.0)
    assert model.model.loads[0].law == Piecewise((Constant(1.0), Constant(0.0)), (0.7,))


def test_set_changes_the_file_by_key_path(tmp_path):
    save_model(SliderCrank(moment="eq46"), tmp_path / "s.toml")
    model = read_model(tmp_path / "s.toml", ["beams.rod.youngs_modulus=1e8", "gravity=[0, -1.62]",
                                             "joints[2].direction=0.5", "loads[0].law.pieces[0].amplitude=0.02",
                                             "run.t_end=0.5", "beams.crank.elements=5", "outputs[-1].name=mid"])
    mech = model.mechanism()
    assert mech.beam("rod").beam.youngs_modulus == 1e8 and mech.beam("crank").beam.elements == 5
    assert mech.gravity == (0.0, -1.62) and mech.joints[2].direction == 0.5 and model.default_t_end == 0.5
    assert mech.loads[0].law.pieces[0].amplitude == 0.02 and mech.outputs[-1].name == "mid"


def test_a_file_runs_from_the_command_line(in_tmp, capsys):
    save_model(Pendulum(), in_tmp / "p.toml", t_end=0.05)
    assert main(["run", "p.toml", "--engine", "reference", "--set", "beams.beam.elements=4",
                 "--output", "p.csv"]) == 0
    rows = (in_tmp / "p.csv").read_text().splitlines()
    assert rows[0] == "time,angle,tip_deflection" and len(rows) == 52
    assert main(["run", "p.toml", "--t-end", "0.01"]) == 0
    assert "time 0 .. 0.01 s, 11 samples" in capsys.readouterr().out


# ---------------------------------------------------------------- bad files
def _base() -> str:
    """The slider-crank's file (eq. 46), which the bad files change."""
    return model_text(SliderCrank(moment="eq46"))


#: (text replaced once in the slider-crank's file, its replacement, the facts its message names after the
#: file's name: the key path first, then the offending value and the allowed ones; tests/messages.py)
BAD_FILES = [
    ('"rod", index = -1', '"rodd", index = -1', ("joints[2].node.beam", "rodd", "crank", "rod")),
    ("gravity = ", "gravty = ", ("gravty", "gravity", "run", "beams")),
    ("direction = 0.0", "directon = 0.0", ("joints[2].directon", "Slider", "node", "direction")),
    ("length = 0.152", 'length = "long"', ("beams.crank.length", "long", "number")),
    ("area = 7.854e-05\n", "", ("beams.crank.area", "Beam", "area")),
    ('"Slider"', '"Hinge"', ("joints[2].type", "Hinge", "PinToGround", "Clamp", "Pin", "Slider")),
    ('"Moment"', '"Torque"', ("loads[0].type", "Torque", "Moment", "PointForce")),
    ('"ExponentialRise"', '"Exp"', ("loads[0].law.pieces[0].type", "Exp", "Constant", "ExponentialRise")),
    ('"Coordinate"', '"Position"', ("outputs[1].type", "Position", "ChordAngle", "Coordinate")),
    ("[[loads]]", "[[loads]", ("TOML", "]]")),                   # and the line and column: below
    ("density = 2770.0", "density = -2770.0", ("beams.crank", "density", -2770, 0)),
    ('"rod", index = 0', '"rod", index = 9', ("joints[1].node_b.index", 9, "rod")),
    ("[0.152, 0.0]", "[0.15, 0.0]", ("joints[1]", "crank", "rod")),
    ("elements = 3", "elements = 2.5", ("beams.crank.elements", 2.5, "integer")),
    ('"crank", index = -1', '"crank", fraction = 1.0', ("joints[1].node_a", "beam", "index")),
    ('"slider_x"', '"crank_angle"', ("outputs[1].name", "crank_angle")),
    ('type = "PinToGround"\n', "", ("joints[0]", "type", "PinToGround", "Clamp")),
    ("t_end = 2.0", "t_end = -2.0", ("run.t_end", -2, 0)),
    ("law = {", "law = 0.01 # {", ("loads[0].law", 0.01, "table")),
    ("fraction = 0.5", "fraction = 1.5", ("outputs[2].point", "fraction", 1.5, 0, 1)),
    ("[0.7]", "[0.7, 0.5]", ("loads[0].law", "Piecewise")),
    ("[0.0, -0.0]", "[0.0]", ("gravity", "[0.0]")),
    ("[run]\nt_end = 2.0\n", "", ("--t-end", "t_end", "[run]")),
]


def _one_error_line(capsys, argv) -> str:
    """Run the command line; it must fail with exit status 2 and one line on stderr, nothing on stdout."""
    assert main(argv) == 2
    out, err = capsys.readouterr()
    lines = err.splitlines()
    assert out == "" and len(lines) == 1 and lines[0].startswith("error: "), err
    return lines[0]


@pytest.mark.parametrize("old, new, facts", BAD_FILES, ids=[b[2][0] for b in BAD_FILES])
def test_a_bad_file_gets_one_line_naming_the_key_path(old, new, facts, in_tmp, capsys):
    text = _base()
    assert old in text
    (in_tmp / "m.toml").write_text(text.replace(old, new, 1))
    line = _one_error_line(capsys, ["run", "m.toml", "--output", "x.csv"])
    assert_names(line, "m.toml", *facts)
    if facts[0] == "TOML":                               # a syntax error names its line
        assert_names(line, "line", text.splitlines().index(old) + 1)
    assert sorted(p.name for p in in_tmp.iterdir()) == ["m.toml"]


@pytest.mark.parametrize("extra, facts", [
    (["--set", "joints[7].direction=1"], ("--set", "joints[7].direction", 3)),     # joints has 3 entries
    (["--set", "gravity.x=1"], ("--set", "gravity.x", "table")),
    (["--set", "beams.rod.youngs_modulus=stiff"], ("beams.rod.youngs_modulus", "stiff", "number")),
    (["--set", "beams.rod.youngs_modulus"], ("--set", "KEY.PATH=VALUE", "beams.rod.youngs_modulus")),
    (["--set", "beams.rdo.length=1"], ("--set", "beams.rdo.length", "rdo", "crank", "rod")),
    (["--set", "joints[x].node=1"], ("--set", "joints[x].node", "[N]", "[x]")),
    (["--moment", "eq45"], ("--moment", "loads")),
])
def test_a_bad_set_or_option_on_a_file_gets_one_line(extra, facts, in_tmp, capsys):
    (in_tmp / "m.toml").write_text(_base())
    assert_names(_one_error_line(capsys, ["run", "m.toml", *extra]), *facts)


def test_a_missing_file_gets_one_line(in_tmp, capsys):
    assert_names(_one_error_line(capsys, ["run", "none.toml"]), "model", "none.toml")


def test_saving_into_a_missing_folder_is_bad_input(tmp_path):
    with raises(BadInput, tmp_path / "no"):
        save_model(Pendulum(), tmp_path / "no" / "p.toml")


# ---------------------------------------------------------------- the example four-bar linkage
#: Largest differences between the two ANCF engines over 0.5 s at h = 1e-3 s, about twice those
#: measured (1.25e-3 rad, 6.2e-4 rad, 1.0e-4 m, 1.7e-4 m, 1.9e-4 m: 1.3 % of the deflection's peak).
FOUR_BAR_BOUNDS = {"crank_angle": 2.5e-3, "rocker_angle": 1.3e-3, "coupler_midpoint_x": 2e-4,
                   "coupler_midpoint_y": 3.5e-4, "coupler_deflection": 4e-4}


@pytest.fixture(scope="module")
def four_bar_runs():
    """The example four-bar's mechanism and its runs over 0.5 s on both ANCF engines."""
    model = read_model(FOUR_BAR)
    return model.mechanism(), {engine: simulate(model, engine=engine, t_end=0.5, step=1e-3, sample=0.01,
                                                velocities=True) for engine in ("exudyn", "reference")}


def test_modes_in_a_beam_table_load_with_a_deprecation_warning_and_run_as_the_ffr_option():
    from ancf_models.model.mechanism_files import parse_model

    text = pathlib.Path(FOUR_BAR).read_text().replace("elements = 2\n", "elements = 2\nmodes = 3\n", 1)
    with pytest.warns(DeprecationWarning, match=r"Beam.modes is deprecated.*options=\{'modes'"):
        model = parse_model(text)
    assert model.model == read_model(FOUR_BAR).model          # not part of the mechanism
    assert "modes = 3" in model_text(model)                     # and kept in the file it is saved to
    old = simulate(model, "ffr", t_end=0.01)
    new = simulate(read_model(FOUR_BAR), "ffr", t_end=0.01, options={"modes": {"crank": 3}})
    assert old.info["modes"] == new.info["modes"] == {"crank": 3, "coupler": 8, "rocker": 8}
    assert all(np.array_equal(old[k], new[k]) for k in old.outputs)


def test_the_four_bar_file_round_trips_and_is_consistent():
    model = read_model(FOUR_BAR)
    assert model.default_t_end == 1.0 and len(model.model.beams) == 3 and len(model.model.joints) == 4
    assert read_model(FOUR_BAR).model == load_model(FOUR_BAR)


@pytest.mark.parametrize("engine", ["exudyn", "reference"])
def test_the_four_bar_pins_hold(four_bar_runs, engine):
    mech, runs = four_bar_runs
    q = {ref: values[:, :2] for ref, values in runs[engine].coordinates.items()}
    for joint in mech.joints:
        if isinstance(joint, Pin):
            gap = q[mech.node(joint.node_a)] - q[mech.node(joint.node_b)]
        else:
            gap = q[mech.node(joint.node)] - mech.reference(joint.node)[:2]
        assert np.abs(gap).max() < 1e-12, joint
    assert runs[engine]["crank_angle"][-1] > runs[engine]["crank_angle"][0] + 3.0   # the crank turns


def test_the_four_bar_engines_agree(four_bar_runs):
    _, runs = four_bar_runs
    for name, bound in FOUR_BAR_BOUNDS.items():
        assert np.abs(runs["exudyn"][name] - runs["reference"][name]).max() < bound, name


RIGID_CRANK = FOUR_BAR.parent / "rigid_crank.toml"


def test_the_rigid_crank_example_runs_alike_on_both_ancf_engines():
    model = read_model(RIGID_CRANK)
    assert len(model.model.bodies) == 2 and len(model.model.point_masses) == 1 and model.default_t_end == 1.0
    runs = {engine: simulate(model, engine=engine, sample=0.01) for engine in ("exudyn", "reference")}
    angle = runs["exudyn"]["crank_angle"]
    assert angle.min() < -2.0 and angle[-1] > 1.0              # down past the vertical, back up past the horizontal
    # measured 4.0e-3 rad (0.19 % of peak), 0.066 rad/s (0.6 %), 4.2e-4 m, 2.5e-4 m (1.0 %)
    for name, bound in {"crank_angle": 8e-3, "crank_rate": 0.13, "slider_x": 8.5e-4,
                        "rod_midpoint_deflection": 5e-4}.items():
        assert np.abs(runs["exudyn"][name] - runs["reference"][name]).max() < bound, name
