"""A mechanism handed to Exudyn: the maps into the MainSystem, the package's outputs read
back after Exudyn's own solve, and an Exudyn item added by the user changing the motion."""
import sys

import numpy as np

from ancf_models import NodeRef, Pendulum, SliderCrank, simulate
from ancf_models.engines.exudyn_engine import to_exudyn
from ancf_models.errors import BadInput
from ancf_models.problems.exact import rigid_pendulum_angle
from messages import raises

sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parent.parent / "examples"))
from exudyn_handoff import tip_mass_pendulum  # noqa: E402


def test_maps_into_the_main_system():
    handoff = to_exudyn(SliderCrank())
    mech = handoff.mechanism
    assert set(handoff.nodes) == set(mech.all_nodes()) and len(set(handoff.nodes.values())) == 4 + 9
    assert sorted(handoff.elements) == [("crank", k) for k in range(3)] + [("rod", k) for k in range(8)]
    # ground pin: 2 coordinate constraints; crank-rod pin: 2; slider on the x axis: 1
    assert [len(handoff.joints[k]) for k in range(3)] == [2, 2, 1]
    assert set(handoff.sensors) == {"crank_angle", "slider_x", "rod_midpoint_deflection"}
    assert set(handoff.sensors["slider_x"]) == {NodeRef("rod", 8)}
    objects = handoff.mbs.systemData.NumberOfObjects()
    assert all(0 <= o < objects for objs in handoff.joints.values() for o in objs)


def test_outputs_after_exudyns_own_solve_equal_the_engines():
    handoff = to_exudyn(Pendulum())
    handoff.mbs.SolveDynamic(handoff.simulation_settings(0.2, 1e-3))
    times, outputs = handoff.outputs()
    engine = simulate(Pendulum(), "exudyn", t_end=0.2)
    assert np.allclose(times, engine.times)
    for name in ("angle", "tip_deflection"):
        assert np.abs(outputs[name] - engine[name]).max() < 1e-12          # the same system and settings


def test_a_rigid_body_is_handed_over_with_its_outputs():
    from ancf_models.problems.hub import HubBeam

    handoff = to_exudyn(HubBeam())
    node, body = handoff.bodies["hub"]
    assert handoff.mbs.GetNodeOutput(node, __import__("exudyn").OutputVariableType.Coordinates).shape == (3,)
    assert [len(handoff.joints[k]) for k in range(2)] == [2, 1]    # ground and a revolute joint; a generic joint
    handoff.mbs.SolveDynamic(handoff.simulation_settings(1.0, 1e-2))
    times, outputs = handoff.outputs()
    engine = simulate(HubBeam(), "exudyn", t_end=1.0)
    assert np.allclose(times, engine.times) and outputs["hub_rate"][-1] > 0.1
    for name in ("hub_angle", "hub_rate", "tip_deflection"):        # the rate from the velocity sensors
        assert np.abs(outputs[name] - engine[name]).max() < 1e-12


def test_an_added_tip_mass_changes_the_swing_as_the_rigid_pendulum_says():
    times, outputs = tip_mass_pendulum(ratio=1.0)
    with_mass = rigid_pendulum_angle(times, Pendulum().length, tip_mass_ratio=1.0)
    without = rigid_pendulum_angle(times, Pendulum().length)
    assert np.abs(outputs["angle"] - with_mass).max() < 2e-5        # measured 7.7e-6 rad (E = 1e12)
    assert np.abs(outputs["angle"] - without).max() > 0.3           # the mass slows the fall (0.35 rad at 0.5 s)


def test_a_jumping_law_needs_the_next_segment_set():
    handoff = to_exudyn(SliderCrank(moment="eq46"))
    handoff.set_segment(1.0)                 # after t_c the moment is the zero piece
    assert len(handoff.model.user_functions) == 1
    with raises(BadInput, "spec", "Mechanism", "str"):
        to_exudyn("pendulum")
