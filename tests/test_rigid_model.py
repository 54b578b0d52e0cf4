"""Rigid bodies and point masses in the mechanism description: places on a body, the checks
(one line naming what is wrong, before any solver runs), the initial motion of a body, files
and ``--set`` on them."""
import math
from pathlib import Path

import numpy as np
import pytest

from ancf_models import (
    AngularVelocity,
    Beam,
    BeamPoint,
    BodyAngle,
    BodyPoint,
    BodyRef,
    Clamp,
    ClampToBody,
    Constant,
    Coordinate,
    Linear,
    Mechanism,
    Moment,
    NodeRef,
    Pin,
    PinToGround,
    PlacedBeam,
    PointForce,
    PointMass,
    RigidBody,
    RigidMotion,
    SpringDamper,
    simulate,
    solve_static,
)
from ancf_models.cli import main
from ancf_models.errors import BadInput
from ancf_models.model.mechanism_files import model_text, parse_model
from conftest import STEEL
from messages import assert_names, names, raises

ROD = PlacedBeam("rod", Beam(0.3, elements=3, **STEEL))
HUB = RigidBody("hub", 2.0, 0.01, position=(-0.1, 0.0))


def _hub_and_rod(**changes) -> Mechanism:
    """A hub pinned to ground at its centre, the rod clamped to its rim at (0, 0)."""
    parts = dict(beams=(ROD,), bodies=(HUB,),
                 joints=(PinToGround(BodyPoint("hub")), ClampToBody(NodeRef("rod", 0), BodyPoint("hub", (0.1, 0.0)))),
                 outputs=(BodyAngle("hub_angle", "hub"), AngularVelocity("hub_rate", "hub"),
                          Coordinate("rim_y", BodyPoint("hub", (0.0, 0.1)), axis=1)))
    return Mechanism(**{**parts, **changes})


def test_a_body_point_is_placed_by_the_body_frame():
    body = RigidBody("b", 1.0, 0.5, position=(1.0, 2.0), angle=math.pi / 2)
    mech = Mechanism(beams=(ROD,), bodies=(body,))
    assert np.allclose(mech.position(BodyPoint("b", (0.3, 0.1))), [0.9, 2.3])
    assert np.allclose(mech.reference_state(BodyRef("b")), [1.0, 2.0, 0.0, 1.0])
    assert body.radius == pytest.approx(math.sqrt(0.5))        # its radius of gyration
    assert mech.all_states()[-1] == BodyRef("b") and BodyRef("b") not in mech.all_nodes()


def test_outputs_of_a_body_read_its_frame_and_its_rate():
    mech = _hub_and_rod()
    angle = np.array([0.0, 3.0, 5.5])   # past pi: unwrapped
    frame = np.stack([np.full(3, -0.1), np.zeros(3), np.cos(angle), np.sin(angle)], axis=1)
    rate = 2.0 * np.stack([np.zeros(3), np.zeros(3), -np.sin(angle), np.cos(angle)], axis=1)
    q, v = {BodyRef("hub"): frame}, {BodyRef("hub"): rate}
    outputs = {o.name: o for o in mech.outputs}
    assert [o.nodes(mech) for o in mech.outputs] == [[BodyRef("hub")]] * 3
    assert np.allclose(outputs["hub_angle"].evaluate(mech, q), angle)
    assert np.allclose(outputs["hub_rate"].evaluate(mech, q, v), 2.0)
    assert np.allclose(outputs["rim_y"].evaluate(mech, q), 0.1 * np.cos(angle))


def test_the_initial_motion_moves_bodies_too():
    mech = _hub_and_rod(initial_motion=RigidMotion(3.0, center=(-0.1, 0.0)))
    v = mech.initial_velocities()
    assert np.allclose(v[BodyRef("hub")], [0.0, 0.0, 0.0, 3.0])           # turning at 3 rad/s about its centre
    assert np.allclose(v[NodeRef("rod", 3)], [0.0, 1.2, 0.0, 3.0])       # the tip 0.4 m from it
    with raises(BadInput, "initial motion", "joints[0]", "PinToGround"):
        _hub_and_rod(initial_motion=RigidMotion(3.0))                   # about a point off the pin
    driven = _hub_and_rod(joints=(Clamp(BodyPoint("hub"), angle=Linear(3.0)),
                                  ClampToBody(NodeRef("rod", 0), BodyPoint("hub", (0.1, 0.0)))),
                          initial_motion=RigidMotion(3.0, center=(-0.1, 0.0)))
    assert driven.laws() == (Linear(3.0),)


#: Bad rigid input and the facts its one-line message names: the parameter, the offending value, the
#: allowed ones (tests/messages.py).
BAD = [
    (lambda: RigidBody("hub", 0.0, 0.01), ("hub.mass", 0.0)),
    (lambda: RigidBody("hub", 2.0, -1.0), ("hub.inertia", -1.0, 0)),
    (lambda: RigidBody("hub", 2.0, math.nan), ("hub.inertia", math.nan)),
    (lambda: RigidBody("", 2.0, 1.0), ("name", "''", 1, 100)),
    (lambda: PointMass(NodeRef("rod", -1), 0.0), ("PointMass.mass", 0.0)),
    (lambda: PointMass(BodyPoint("hub"), 1.0), ("PointMass.where", "NodeRef", "BeamPoint", "BodyPoint")),
    (lambda: _hub_and_rod(joints=(PinToGround(BodyPoint("hb")),)), ("body", "hb", "hub")),
    (lambda: _hub_and_rod(joints=(Pin(BodyPoint("hub", (0.1, 0.0)), BodyPoint("hub")),)), ("joints[0]", "Pin", "hub")),
    (lambda: _hub_and_rod(joints=(ClampToBody(NodeRef("rod", 0), BodyPoint("hub")),)),
     ("NodeRef", "rod", "BodyPoint", "hub", "(0.0, 0.0)", "(-0.1, 0.0)")),     # the two places and where they are
    (lambda: ClampToBody(BodyPoint("hub"), BodyPoint("hub")), ("ClampToBody.node", "NodeRef", "BodyPoint")),
    (lambda: Pin(NodeRef("rod", 0), BeamPoint("rod", 0.5)), ("Pin.node_b", "NodeRef", "BodyPoint", "BeamPoint")),
    (lambda: _hub_and_rod(bodies=(HUB, RigidBody("rod", 1.0, 1.0))), ("names", "['rod', 'hub', 'rod']")),
    (lambda: _hub_and_rod(bodies=(HUB, HUB)), ("names", "['rod', 'hub', 'hub']")),
    (lambda: _hub_and_rod(bodies=(ROD,)), ("bodies[0]", "RigidBody", "PlacedBeam")),
    (lambda: _hub_and_rod(loads=(SpringDamper(NodeRef("rod", -1), BodyPoint("hub"), 1.0),)),
     ("loads[0].node_b", "NodeRef", "BodyPoint")),
    (lambda: _hub_and_rod(loads=(Moment(BodyPoint("wheel"), Constant(1.0)),)), ("body", "wheel", "hub")),
    (lambda: _hub_and_rod(point_masses=(PointMass(BeamPoint("rdo", 0.5), 1.0),)), ("beam", "rdo", "rod")),
    (lambda: _hub_and_rod(outputs=(BodyAngle("a", "wheel"),)), ("outputs[0]", "BodyAngle", "body", "wheel", "hub")),
    (lambda: solve_static(_hub_and_rod(), outputs=["hub_rate"]), ("outputs", "hub_rate")),
]


@pytest.mark.parametrize("make, facts", BAD, ids=[f[0] + str(k) for k, (_, f) in enumerate(BAD)])
def test_bad_rigid_input_is_one_line_naming_it(make, facts):
    with raises(BadInput, *facts) as error:
        make()
    assert "\n" not in str(error.value), str(error.value)


WHEEL = RigidBody("wheel", 1.0, 0.01, position=(0.3, 0.0))
_RIM = BodyPoint("hub", (0.1, 0.0))
#: Joints that repeat each other's constraints through rigid bodies, and the joints the refusal names: the
#: redundant one first, then those it repeats (Exudyn and the reference engine found them singular, the FFR
#: solved them).
REDUNDANT = [
    ("clamped and pinned", (HUB,), (Clamp(BodyPoint("hub")), ClampToBody(NodeRef("rod", 0), _RIM),
                                    PinToGround(BodyPoint("hub"))), (2, 0)),
    ("a node clamped to a body twice", (HUB,), (PinToGround(BodyPoint("hub")), ClampToBody(NodeRef("rod", 0), _RIM),
                                                ClampToBody(NodeRef("rod", 0), _RIM)), (2, 1)),
    ("a node clamped and on a clamped body", (HUB,), (Clamp(BodyPoint("hub")), ClampToBody(NodeRef("rod", 0), _RIM),
                                                      Clamp(NodeRef("rod", 0))), (2, 0, 1)),
    ("two bodies pinned, each to ground", (HUB, WHEEL),
     (PinToGround(BodyPoint("hub")), ClampToBody(NodeRef("rod", 0), _RIM), PinToGround(BodyPoint("wheel")),
      Pin(NodeRef("rod", -1), BodyPoint("wheel")), PinToGround(NodeRef("rod", -1))), (4, 2, 3)),
    # two links pinned to ground and to each other, in line: a toggle, free to first order (Exudyn's and
    # the reference engine's Jacobians were singular, the FFR let it fall)
    ("a toggle", (HUB, RigidBody("link", 1.0, 0.01, position=(0.1, 0.0))),
     (PinToGround(BodyPoint("hub")), PinToGround(BodyPoint("link", (0.1, 0.0))),
      Pin(_RIM, BodyPoint("link", (-0.1, 0.0)))), (2, 0, 1)),
]


@pytest.mark.parametrize("bodies, joints, named", [r[1:] for r in REDUNDANT], ids=[r[0] for r in REDUNDANT])
def test_redundant_joints_of_bodies_are_refused_naming_them(bodies, joints, named):
    with raises(BadInput, "redundant", *(f"joints[{k}]" for k in named)) as error:
        _hub_and_rod(bodies=bodies, joints=joints)
    assert "\n" not in str(error.value)


def test_joints_of_bodies_that_do_not_repeat_each_other_are_allowed():
    """A body clamped to ground through a clamped node; two bodies pinned to each other, one grounded."""
    _hub_and_rod(joints=(Clamp(NodeRef("rod", 0)), ClampToBody(NodeRef("rod", 0), _RIM)))
    _hub_and_rod(bodies=(HUB, WHEEL), joints=(PinToGround(BodyPoint("hub")), ClampToBody(NodeRef("rod", 0), _RIM),
                                              Pin(NodeRef("rod", -1), BodyPoint("wheel"))))


RIGID_CRANK = Path(__file__).resolve().parents[1] / "examples" / "rigid_crank.toml"


@pytest.mark.parametrize("joint, facts", [
    ('node_a = { body = "crank" }\nnode_b = { body = "crank", local = [0.05, 0.0] }', ("crank",)),
    ('node_a = { beam = "rod", index = 1 }\nnode_b = { beam = "rod", index = 1 }', ("rod",)),
    ('node_a = { beam = "rod", index = 0 }\nnode_b = { beam = "rod", index = 1 }', ("rod", 0.1, 0.15))])
def test_a_bad_joint_in_a_file_is_named_by_its_own_index(joint, facts):
    """The rigid crank's file has four joints: a fifth, bad, is joints[4] in its message, never joints[0]."""
    text = RIGID_CRANK.read_text().replace("[[loads]]", f'[[joints]]\ntype = "Pin"\n{joint}\n\n[[loads]]', 1)
    with raises(BadInput, "joints[4]", *facts) as error:
        parse_model(text)
    assert not names(error.value, "joints[0]"), str(error.value)


def test_a_free_body_is_allowed():
    # no joint, no initial motion: under gravity alone it falls (the engines check that it does)
    free = Mechanism(beams=(ROD,), bodies=(RigidBody("stone", 1.0, 1e-3, position=(1.0, 1.0)),),
                     joints=(Clamp(NodeRef("rod", 0)),), gravity=(0.0, -9.81))
    assert free.bodies[0].name == "stone" and free.all_states()[-1] == BodyRef("stone")


def test_a_body_in_a_file_round_trips_and_takes_set(in_tmp, capsys):
    mech = _hub_and_rod(point_masses=(PointMass(NodeRef("rod", -1), 0.05),),
                        loads=(Moment(BodyPoint("hub"), Constant(0.2)),
                               PointForce(BodyPoint("hub", (0.0, 0.1)), (1.0, 0.0))))
    text = model_text(mech, t_end=0.01)
    assert "[bodies.hub]" in text and "[[point_masses]]" in text and 'node = { body = "hub"' in text
    assert parse_model(text).model == mech
    changed = parse_model(text, assignments=["bodies.hub.inertia=0.02", "point_masses[0].mass=0.1"]).model
    assert changed.bodies[0].inertia == 0.02 and changed.point_masses[0].mass == 0.1
    (in_tmp / "m.toml").write_text(text)
    for assignment, path, facts in (("bodies.hub.mass=-1", "bodies.hub", ("hub.mass", -1, 0)),
                                    ("joints[0].node.body=wheel", "joints[0].node.body", ("wheel", "hub")),
                                    ("bodies.hub.mas=1", "bodies.hub.mas", ("hub", "mass", "inertia"))):
        assert main(["run", "m.toml", "--set", assignment]) == 2
        err = capsys.readouterr().err
        assert err.startswith("error: ") and err.count("\n") == 1, err
        assert_names(err, "m.toml", path, *facts)          # the file, the key path, the value and the allowed ones


def test_velocity_outputs_need_an_engine_that_reports_rates():
    from ancf_models.engines.reference_engine import ReferenceEngine

    class NoRates(ReferenceEngine):
        name = "no-rates"
        reports_velocities = False

    with raises(BadInput, "outputs", "hub_rate", "NoRates"):        # the outputs and the engine that cannot
        simulate(_hub_and_rod(), NoRates, t_end=0.01)
