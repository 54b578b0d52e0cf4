"""The Exudyn builders: structure of the built system, physics checks, convergence."""
import dataclasses
import math
import os

import numpy as np
import pytest

from ancf_models import (Beam, Clamp, Coordinate, Mechanism, NodeRef, Pendulum, Pin, PinToGround,
                         PlacedBeam, PointForce, Slider, SliderCrank, SpringDamper, simulate, solve_static)
from ancf_models.problems.paper import paper_crank, paper_rod
from ancf_models.engines.exudyn_engine.build import build
from ancf_models.model.outputs import required_nodes

from ancf_models.problems.exact import rigid_pendulum_angle

STEEL = dict(area=1e-4, second_moment_of_area=1e-4**2 / 12, density=7850.0, youngs_modulus=2.1e11)


def test_pendulum_system_has_only_what_was_asked_for(in_tmp):
    mech = Pendulum().mechanism()
    nodes = required_nodes(mech, mech.outputs)
    model = build(mech, nodes)
    sd = model.mbs.systemData
    assert sd.NumberOfNodes() == 11 + 1          # 11 beam nodes and one ground node
    assert sd.NumberOfObjects() == 10 + 2        # 10 cables, pin = 2 coordinate constraints
    assert sd.NumberOfLoads() == 10              # gravity on each element
    assert sd.NumberOfSensors() == 2             # pin and tip node: all the outputs need
    result = simulate(Pendulum(), t_end=0.01)
    assert os.listdir(in_tmp) == []              # no solution or sensor file written
    assert set(result.coordinates) == set(nodes)


def test_slider_crank_system_counts():
    mech = SliderCrank().mechanism()
    model = build(mech, required_nodes(mech, mech.outputs))
    sd = model.mbs.systemData
    assert sd.NumberOfNodes() == (4 + 9) + 1
    assert sd.NumberOfObjects() == 3 + 8 + 2 + 2 + 1   # cables, ground pin, crank-rod pin, slider
    assert sd.NumberOfLoads() == 1                       # the moment; no gravity by default
    assert sd.NumberOfSensors() == 5                     # crank 0, crank tip, rod 0, rod mid, rod end


def test_stiff_pendulum_follows_rigid_pendulum():
    # E = 1e12: practically rigid (E = 1e13 and beyond: see tests/test_stress.py).
    result = simulate(Pendulum(youngs_modulus=1e12), step=5e-4, sample=1e-3)
    rigid = rigid_pendulum_angle(result.times, 0.4)
    assert np.abs(result["angle"] - rigid).max() < 1e-4


def test_default_pendulum_falls_and_deflects():
    result = simulate(Pendulum())
    assert result.times[0] == 0.0 and result.times[-1] == pytest.approx(1.0)
    assert len(result.times) == 1001
    assert result["angle"][0] == 0.0 and result["angle"].min() < -3.0   # swings past the bottom
    assert 3e-3 < np.abs(result["tip_deflection"]).max() < 1e-2        # mm-scale, as in Fig. 5
    assert result.steps == 1000 and result.newton_iterations >= 1000


# eq. 45 only to 1.2 s: after about 1.3 s the rod bends by centimetres, its
# chord shortens and the slider passes 0.1505 m (measured), which is physical.
@pytest.mark.parametrize("moment, t_end", [("eq45", 1.2), ("eq46", 2.0)])
def test_slider_stays_between_dead_centres(moment, t_end):
    result = simulate(SliderCrank(moment=moment), t_end=t_end)
    x = result["slider_x"]
    assert x[0] == pytest.approx(0.456, abs=1e-12)
    # Rigid bounds L_rod -/+ L_crank; the rod's axial strain under load shortens
    # it by a few 1e-5 m (measured 3e-5 m at the inner dead centre), hence 1e-4.
    assert x.min() > 0.152 - 1e-4 and x.max() < 0.456 + 1e-4
    assert x.min() < 0.16                                   # it does pass the inner dead centre


def _orders(spec, steps, t_end, name):
    runs = [simulate(spec, t_end=t_end, step=h, sample=1e-2) for h in steps]
    diffs = np.array([np.abs(a[name] - b[name]).max() for a, b in zip(runs, runs[1:])])
    return np.log2(diffs[:-1] / diffs[1:])


# The eq. 46 jump excites every elastic mode of the undamped model (up to
# 15 kHz); their phase error accumulates over the 1.3 s after the jump, so the
# undamped outputs have no second-order range for any step >= 2e-6 s
# (measured orders 0.3-1.2).  A small strain-rate damping (1.5e-4 s) removes
# that ringing; the restart at t_c then gives second order over 0-2 s
# (measured 1.98 and 2.01 for the crank angle, 1.97 and 2.01 for slider_x).
DAMPED = SliderCrank(moment="eq46", crank=dataclasses.replace(paper_crank(), stiffness_damping=1.5e-4),
                     rod=dataclasses.replace(paper_rod(), stiffness_damping=1.5e-4))


@pytest.mark.parametrize("name", ["crank_angle", "slider_x"])
def test_slider_crank_eq46_converges_at_second_order_through_the_jump(name):
    orders = _orders(DAMPED, [2e-3, 1e-3, 5e-4, 2.5e-4], 2.0, name)
    assert orders.min() >= 1.8, orders


@pytest.mark.parametrize("name", ["crank_angle", "slider_x"])
def test_undamped_slider_crank_converges_at_second_order_before_the_jump(name):
    orders = _orders(SliderCrank(moment="eq46"), [2e-3, 1e-3, 5e-4], 0.7, name)
    assert orders.min() >= 1.8, orders   # measured 1.99 (crank angle), 1.95 (slider_x)


def test_modified_and_full_newton_agree():
    a = simulate(Pendulum(), t_end=0.5, options={"modified_newton": True})
    b = simulate(Pendulum(), t_end=0.5, options={"modified_newton": False}, newton_tolerance=1e-8)
    assert np.abs(a["angle"] - b["angle"]).max() < 1e-6
    assert np.abs(a["tip_deflection"] - b["tip_deflection"]).max() < 1e-7


def _double_pendulum():
    beam = Beam(length=0.3, elements=4, **STEEL)
    return Mechanism(
        beams=(PlacedBeam("upper", beam), PlacedBeam("lower", beam, start=(0.3, 0.0))),
        joints=(PinToGround(NodeRef("upper", 0)), Pin(NodeRef("upper", -1), NodeRef("lower", 0))),
        gravity=(0.0, -9.81),
        outputs=(Coordinate("pin_x", NodeRef("upper", 0), 0), Coordinate("pin_y", NodeRef("upper", 0), 1),
                 Coordinate("elbow_upper_x", NodeRef("upper", -1), 0),
                 Coordinate("elbow_upper_y", NodeRef("upper", -1), 1),
                 Coordinate("elbow_lower_x", NodeRef("lower", 0), 0),
                 Coordinate("elbow_lower_y", NodeRef("lower", 0), 1),
                 Coordinate("tip_y", NodeRef("lower", -1), 1)))


def test_double_pendulum_keeps_its_pins():
    result = simulate(_double_pendulum(), t_end=0.5, step=2.5e-4, sample=1e-3)
    assert np.abs(result["pin_x"]).max() < 1e-10 and np.abs(result["pin_y"]).max() < 1e-10
    for axis in "xy":
        gap = result[f"elbow_upper_{axis}"] - result[f"elbow_lower_{axis}"]
        assert np.abs(gap).max() < 1e-10
    assert result["tip_y"].min() < -0.3                 # it really moved
    elbow = np.hypot(result["elbow_upper_x"], result["elbow_upper_y"])
    assert np.abs(elbow - 0.3).max() < 1e-5             # the stiff upper beam keeps its length


def _cantilever(load, elements=8, spring=None):
    beam = Beam(length=1.0, elements=elements, **STEEL)
    beams = [PlacedBeam("beam", beam)]
    joints = [Clamp(NodeRef("beam", 0))]
    loads = [PointForce(NodeRef("beam", -1), (0.0, -load))]
    if spring is not None:
        # a short, very stiff clamped post whose tip sits at the cantilever's tip
        post = Beam(length=0.1, elements=1, area=1e-2, second_moment_of_area=1e-5, density=7850.0,
                    youngs_modulus=2.1e11)
        beams.append(PlacedBeam("post", post, start=(1.0, -0.1), angle=math.pi / 2))
        joints.append(Clamp(NodeRef("post", 0)))
        loads.append(SpringDamper(NodeRef("post", -1), NodeRef("beam", -1), stiffness=spring))
    return Mechanism(beams=tuple(beams), joints=tuple(joints), loads=tuple(loads),
                     outputs=(Coordinate("tip_y", NodeRef("beam", -1), 1),))


def test_static_cantilever_small_load_matches_beam_theory():
    ei = STEEL["youngs_modulus"] * STEEL["second_moment_of_area"]
    load = 1e-3 * 3 * ei            # tip deflection 1e-3 L: linear regime
    result = solve_static(_cantilever(load), load_steps=4)
    assert np.allclose(result.times, [0.25, 0.5, 0.75, 1.0])
    linear = -load * result.times / (3 * ei)
    assert np.allclose(result["tip_y"], linear, rtol=1e-4)


def test_static_spring_adds_stiffness():
    ei = STEEL["youngs_modulus"] * STEEL["second_moment_of_area"]
    k_beam = 3 * ei
    load = 1e-3 * k_beam
    result = solve_static(_cantilever(load, spring=k_beam), load_steps=1)
    assert result["tip_y"][-1] == pytest.approx(-load / (2 * k_beam), rel=1e-3)


def test_inclined_slider_keeps_node_on_guide():
    angle = math.radians(30.0)
    beam = Beam(length=0.3, elements=3, **STEEL)
    mech = Mechanism(
        beams=(PlacedBeam("beam", beam),),
        joints=(PinToGround(NodeRef("beam", 0)), Slider(NodeRef("beam", -1), direction=angle)),
        loads=(PointForce(NodeRef("beam", 1), (0.0, -50.0)),),
        outputs=(Coordinate("x", NodeRef("beam", -1), 0), Coordinate("y", NodeRef("beam", -1), 1)))
    result = simulate(mech, t_end=0.05, step=1e-4, sample=1e-3)
    dx, dy = result["x"] - 0.3, result["y"]
    normal = -dx * math.sin(angle) + dy * math.cos(angle)
    assert np.abs(normal).max() < 1e-10
    assert np.abs(dx).max() > 1e-7                     # it slides along the guide


@pytest.mark.parametrize("engine", ["exudyn", "reference"])
@pytest.mark.parametrize("kind", ["force", "moment"])
def test_loads_inside_an_element_match_beam_theory(engine, kind):
    # 3 elements: the point at 0.5 L lies inside the middle element (xi = 0.5)
    from ancf_models import BeamPoint, Constant, Moment
    beam = Beam(length=1.0, elements=3, **STEEL)
    ei, a, length = beam.bending_stiffness, 0.5, 1.0
    if kind == "force":
        load = PointForce(BeamPoint("beam", a), (0.0, -1e-3 * ei))      # P a^2 (3L - a) / (6 EI), downwards
        expected = -1e-3 * a**2 * (3 * length - a) / 6
    else:
        load = Moment(BeamPoint("beam", a), Constant(1e-3 * ei))        # M a (2L - a) / (2 EI), upwards
        expected = 1e-3 * a * (2 * length - a) / 2
    mech = Mechanism(beams=(PlacedBeam("beam", beam),), joints=(Clamp(NodeRef("beam", 0)),), loads=(load,),
                     outputs=(Coordinate("tip_y", NodeRef("beam", -1), 1),))
    result = solve_static(mech, engine, load_steps=1)
    assert result["tip_y"][-1] == pytest.approx(expected, rel=2e-3)


def test_a_load_on_an_unknown_beam_is_rejected():
    from ancf_models import BeamPoint
    beam = Beam(length=1.0, elements=3, **STEEL)
    with pytest.raises(ValueError, match="unknown beam"):
        Mechanism(beams=(PlacedBeam("beam", beam),), loads=(PointForce(BeamPoint("bean", 0.5), (0.0, 1.0)),))
