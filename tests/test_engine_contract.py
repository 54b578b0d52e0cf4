"""The engine contract: what every registered engine must do, checked on each of them.

Every test takes the ``engine`` fixture, which runs over every registered engine, the
test plugin's among them (an engine from outside the package, ``tests/plugin``; in the
full tier): an engine added to the registry gets the whole suite.  Known answers (the
rigid pendulum, Euler-Bernoulli frequencies, beam theory, the elastica),
joints, convergence, energy, velocities, determinism, bad input and loud
failures.  Tolerances came from measurements, quoted beside them (Exudyn /
reference engine where they differ).
"""
import dataclasses
import math

import numpy as np
import pytest

from ancf_models import (
    Beam,
    BeamPoint,
    Clamp,
    Constant,
    Coordinate,
    ExponentialRise,
    Mechanism,
    Moment,
    NodeRef,
    Pendulum,
    Pin,
    PinToGround,
    PlacedBeam,
    PointForce,
    SimulationError,
    Slider,
    SliderCrank,
    SpinUp,
    SpinUpBeam,
    SpringDamper,
    simulate,
    solve_static,
)
from ancf_models.accuracy import metrics
from ancf_models.engines import get_engine
from ancf_models.errors import BadInput
from ancf_models.model.laws import evaluate
from ancf_models.problems.exact import pinned_free_frequencies, rigid_pendulum_angle
from ancf_models.problems.paper import Cantilever, paper_crank, paper_rod
from ancf_models.studies.sweeps import Case, run_cases
from conftest import (
    FREE_BEAM,
    STEEL,
    assert_loud,
    clamped_beam,
    elastica_errors,
    free_beam_strained,
    node_table,
    reference_vector,
    step_orders,
)
from messages import raises


# ---------------------------------------------------------------- the pendulum
def test_default_pendulum_falls_deflects_and_reports_every_sample(engine):
    result = simulate(Pendulum(), engine, velocities=True)
    assert result.times[0] == 0.0 and result.times[-1] == pytest.approx(1.0) and len(result.times) == 1001
    assert result.steps == 1000 and result.newton_iterations >= 1000 and result.solve_time > 0
    mech = Pendulum().mechanism()
    for ref in mech.all_nodes():        # the first sample is the reference configuration, at rest
        assert np.all(result.coordinates[ref][0] == mech.reference(ref))
        assert np.all(result.velocities[ref][0] == 0.0)
    assert result["angle"][0] == 0.0 and result["angle"].min() < -3.0   # swings past the bottom
    assert 3e-3 < np.abs(result["tip_deflection"]).max() < 1e-2        # mm-scale, as in Fig. 5


# at a quarter of the step (full tier): the error shrinks as the step does (in the everyday tier:
# test_second_order_convergence, below)
@pytest.mark.parametrize("step, bound", [(1e-3, 2e-4), pytest.param(2.5e-4, 1e-4, marks=pytest.mark.slow)])
def test_stiff_pendulum_follows_the_rigid_pendulum(engine, step, bound):
    # E = 1e13: practically rigid.  Measured 1.01e-4 / 8.9e-5 at 1 ms, 4.6e-6 / 5.6e-6 at 0.25 ms.
    result = simulate(Pendulum(youngs_modulus=1e13), engine, step=step, sample=1e-3)
    assert np.abs(result["angle"] - rigid_pendulum_angle(result.times, 0.4)).max() < bound


def test_pendulum_released_at_an_angle(engine):
    hanging = simulate(Pendulum(initial_angle=-math.pi / 2), engine, t_end=0.2, sample=1e-2)
    assert np.abs(hanging["angle"] + math.pi / 2).max() < 1e-9              # at rest, no rotation
    tilted = Pendulum(initial_angle=math.pi / 6)
    result = simulate(tilted, engine, sample=1e-2)
    assert result["angle"][0] == pytest.approx(math.pi / 6, abs=1e-15)
    rigid = rigid_pendulum_angle(result.times, tilted.length, tilted.gravity, tilted.initial_angle)
    assert np.abs(result["angle"] - rigid).max() < 5e-3       # as flexible as when horizontal (measured 2.9e-3)


# on the FFR in the full tier: its three runs cost twice the ANCF engines'; the FFR keeps its energy in
# the everyday tier in tests/test_rigid_contract.py (a beam with rigid parts, undamped)
@pytest.mark.slow_on("ffr")
def test_undamped_pendulum_keeps_its_energy(engine):
    spec = Pendulum()
    mech = spec.mechanism()
    m_g_l = spec.beam.mass_per_length * spec.length * spec.gravity * spec.length
    options = get_engine(engine).conservative_options
    runs = run_cases([Case(spec, engine, dict(t_end=5.0, sample=1e-2, velocities=True, options=options))]
                     + [Case(spec, engine, dict(t_end=1.0, step=h, sample=1e-2, spectral_radius=1.0, velocities=True,
                                                options=options)) for h in (1e-3, 5e-4)])
    long, coarse, fine = (metrics.energies(mech, r) for r in runs)
    # 5 s at the default step and spectral radius: drift relative to the largest kinetic
    # energy (m g L / 2 released) measured 2.9e-5 / 2.8e-5 (7.4e-6 at half the step)
    assert long["kinetic"].max() == pytest.approx(7.8, rel=0.01)
    assert metrics.energy_drift(long) < 1e-4
    # Without numerical damping (rho_inf = 1) no drift: where the pendulum turns round
    # (t ~ 0.6 s, no kinetic energy) the energy is back to its initial value (measured
    # 1.5e-8 / 2.8e-10 m g L).  In between, the trapezoidal rule carries an O(h^2) error that
    # follows the kinetic energy: 1.4e-5 m g L at 1 ms, a quarter of that at 0.5 ms.
    error = coarse["total"] - coarse["total"][0]
    turn = np.argmin(np.where(runs[1].times > 0.3, coarse["kinetic"], np.inf))
    assert abs(error[turn]) < 1e-5 * m_g_l and abs(error[-1]) < 1e-5 * m_g_l
    assert np.abs(error).max() < 2e-5 * m_g_l
    assert np.abs(fine["total"] - fine["total"][0]).max() < 0.3 * np.abs(error).max()


def test_strain_energy_vanishes_for_rigid_motion(engine):
    c, s = math.cos(1.1), math.sin(1.1)
    turned = reference_vector(FREE_BEAM).reshape(-1, 2) @ np.array([[c, s], [-s, c]])   # every position and slope
    rigid = node_table(FREE_BEAM, turned.ravel() + np.tile([0.3, -0.2, 0.0, 0.0], 4))
    energy = get_engine(engine).strain_energy
    assert abs(energy(FREE_BEAM, rigid)[0]) < 1e-15 * FREE_BEAM.beams[0].beam.axial_stiffness
    assert energy(FREE_BEAM, free_beam_strained())[0] > 0


# ---------------------------------------------------------------- velocities
def test_velocities_are_the_derivative_of_the_coordinates(engine):
    result = simulate(Pendulum(), engine, t_end=0.3, step=1e-4, sample=1e-4, velocities=True)
    assert set(result.velocities) == set(Pendulum().mechanism().all_nodes())
    tip_speed = np.abs(result.velocities[NodeRef("beam", 10)][:, :2]).max()
    for ref, v in result.velocities.items():
        error = np.abs((result.coordinates[ref][2:] - result.coordinates[ref][:-2]) / 2e-4 - v[1:-1])
        # Positions to 1e-4 of the tip speed (measured 3.9e-5); slopes carry axial modes at ~10 kHz
        # that central differences at 1e-4 s cannot follow (measured 2.6e-3 of their peak rate).
        assert error[:, :2].max() < 1e-4 * tip_speed and error[:, 2:].max() < 1e-2 * np.abs(v[:, 2:]).max(), ref


def test_velocities_line_up_across_the_restart_at_a_jump(engine):
    through = simulate(SliderCrank(moment="eq46"), engine, t_end=0.8, sample=0.1, velocities=True)
    upto = simulate(SliderCrank(moment="eq46"), engine, t_end=0.7, sample=0.1, velocities=True)
    for ref, v in upto.velocities.items():
        assert np.array_equal(through.velocities[ref][:8], v)    # the first segment, sample for sample


# ---------------------------------------------------------------- joints
def test_driven_clamp_keeps_its_position_and_slope_direction(engine):
    result = simulate(SpinUpBeam(), engine, t_end=6.0)
    hub = result.coordinates[NodeRef("beam", 0)]
    angle = evaluate(SpinUp(6.0, 15.0), result.times)
    normal = np.stack([-np.sin(angle), np.cos(angle)], axis=1)
    assert np.abs(hub[:, :2]).max() < 1e-9
    assert np.abs(np.einsum("kc,kc->k", normal, hub[:, 2:])).max() < 1e-9     # the slope's direction
    if get_engine(engine).axial_deformation:                                     # its length stays free
        assert np.abs(np.linalg.norm(hub[:, 2:], axis=1) - 1.0).max() > 1e-6


def test_driven_slider_carries_its_node_along_the_prescribed_path(engine):
    # the pendulum's pin on a guide at 0.3 rad, moved smoothly from rest (0.2 m/s after 0.5 s)
    law, direction = SpinUp(0.2, 0.5), 0.3
    mech = dataclasses.replace(Pendulum().mechanism(), joints=(Slider(NodeRef("beam", 0), direction, position=law),))
    result = simulate(mech, engine, t_end=0.6)
    pin = result.coordinates[NodeRef("beam", 0)]
    path = np.outer(evaluate(law, result.times), [math.cos(direction), math.sin(direction)])
    assert np.abs(pin[:, :2] - path).max() < 1e-9          # measured below 1e-17
    # the moving support changes the fall: the angle differs from the fixed pendulum's
    assert metrics.max_difference(result["angle"], simulate(Pendulum(), engine, t_end=0.6)["angle"]) > 1e-3


def test_initial_rigid_motion(engine):
    # Kane's beam spinning rigidly at 6 rad/s from the start: the driven hub follows 6 t exactly,
    # and the tip starts with the rigid velocity 60 m/s (the spin-up's step: the start is what counts)
    result = simulate(SpinUpBeam(spin_up_time=0.0), engine, t_end=1.0, step=SpinUpBeam.SPIN_UP_STEP,
                      velocities=True)
    assert np.abs(result["hub_angle"] - 6.0 * result.times).max() < 1e-9
    assert np.allclose(result.velocities[NodeRef("beam", 10)][0], [0.0, 60.0, 0.0, 6.0], atol=1e-9)


def test_double_pendulum_keeps_its_pins(engine):
    beam = Beam(length=0.3, elements=4, **STEEL)
    upper, elbow_upper, elbow_lower = NodeRef("upper", 0), NodeRef("upper", -1), NodeRef("lower", 0)
    mech = Mechanism(
        beams=(PlacedBeam("upper", beam), PlacedBeam("lower", beam, start=(0.3, 0.0))),
        joints=(PinToGround(upper), Pin(elbow_upper, elbow_lower)), gravity=(0.0, -9.81),
        outputs=(Coordinate("tip_y", NodeRef("lower", -1), 1), Coordinate("pin_x", upper, 0),
                 Coordinate("elbow_upper_x", elbow_upper, 0), Coordinate("elbow_lower_x", elbow_lower, 0)))
    result = simulate(mech, engine, t_end=0.5, step=2.5e-4, sample=1e-3)
    q = result.coordinates
    assert np.abs(q[mech.node(upper)][:, :2]).max() < 1e-10
    assert np.abs(q[mech.node(elbow_upper)][:, :2] - q[mech.node(elbow_lower)][:, :2]).max() < 1e-10
    assert result["tip_y"].min() < -0.3                                 # it really moved
    elbow = np.hypot(*q[mech.node(elbow_upper)][:, :2].T)
    assert np.abs(elbow - 0.3).max() < 1e-5        # the stiff upper beam keeps its length (measured 1.8e-7)


def test_slider_crank_pin_keeps_positions_equal_and_slopes_free(engine):
    result = simulate(SliderCrank(moment="eq45"), engine, t_end=0.5)
    tip, start = result.coordinates[NodeRef("crank", 3)], result.coordinates[NodeRef("rod", 0)]
    # eliminated exactly by the ANCF engines (below 1e-15), kept to Newton's tolerance by
    # an engine with multipliers (FFR: measured 1.1e-12)
    assert np.abs(tip[:, :2] - start[:, :2]).max() < 1e-10
    assert np.abs(tip[:, 2:] - start[:, 2:]).max() > 1e-2


def test_inclined_slider_keeps_its_node_on_the_guide(engine):
    beam = Beam(length=0.3, area=1e-4, second_moment_of_area=1e-9, density=2770.0, youngs_modulus=1e9, elements=3)
    angle, node = 0.6, NodeRef("b", 0)
    mech = Mechanism(beams=(PlacedBeam("b", beam, angle=-0.4),), joints=(Slider(node, direction=angle),),
                     gravity=(0.0, -9.81), outputs=(Coordinate("x", node, 0),))
    position = simulate(mech, engine, t_end=0.3, sample=1e-2).coordinates[node][:, :2]
    assert np.abs(position @ [-math.sin(angle), math.cos(angle)]).max() < 1e-14      # measured 6e-18 / 2e-18
    assert np.abs(position @ [math.cos(angle), math.sin(angle)]).max() > 1e-3        # it slides (8.7 cm)


def test_a_beam_pinned_at_its_last_node_swings_as_one_pinned_at_its_first(engine):
    # the pendulum's beam laid the other way, from (0.4, 0) back to the pin at the origin: the same
    # motion (the FFR's frame is then clamped at the last node); measured 2.1e-15 / 1.3e-12 / 5.4e-12 m
    beam = Pendulum().beam
    ends = {"first": (PlacedBeam("beam", beam), NodeRef("beam", 0), NodeRef("beam", -1)),
            "last": (PlacedBeam("beam", beam, start=(0.4, 0.0), angle=math.pi), NodeRef("beam", -1), NodeRef("beam", 0))}
    free = {}
    for name, (placed, pin, tip) in ends.items():
        mech = Mechanism(beams=(placed,), joints=(PinToGround(pin),), gravity=(0.0, -9.81),
                         outputs=(Coordinate("x", tip, 0), Coordinate("y", tip, 1)))
        result = simulate(mech, engine, t_end=0.5, sample=1e-2)
        free[name] = np.column_stack([result["x"], result["y"]])
    assert free["first"][:, 1].min() < -0.39 and np.abs(free["first"] - free["last"]).max() < 5e-11


# eq. 45 only to 1.2 s: after about 1.3 s the rod bends by centimetres, its
# chord shortens and the slider passes 0.1505 m (measured), which is physical.
@pytest.mark.parametrize("moment, t_end", [("eq45", 1.2), ("eq46", 2.0)])
def test_slider_stays_between_dead_centres(engine, moment, t_end):
    x = simulate(SliderCrank(moment=moment), engine, t_end=t_end)["slider_x"]
    assert x[0] == pytest.approx(0.456, abs=1e-12)
    # Rigid bounds L_rod -/+ L_crank; the rod's axial strain under load shortens it by a few
    # 1e-5 m (measured 3.8e-5 m at the inner dead centre on both engines), hence 1e-4.
    assert x.min() > 0.152 - 1e-4 and x.max() < 0.456 + 1e-4
    assert x.min() < 0.16                                   # it does pass the inner dead centre


# ---------------------------------------------------------------- linear and static
def test_bending_frequencies_approach_euler_bernoulli_pinned_free(engine):
    errors = {n: np.abs(get_engine(engine).frequencies(Pendulum(elements=n).mechanism(), 3)
                        / pinned_free_frequencies(Pendulum(elements=n).beam) - 1.0) for n in (5, 10, 20)}
    assert errors[10].max() < 1e-3, errors      # measured 1.7e-5, 1.6e-4, 7.1e-4 on both engines
    assert errors[20].max() < 1e-4, errors      # measured 4.2e-5 (third mode)
    assert errors[5][2] > errors[10][2] > errors[20][2]


def test_static_cantilever_small_load_matches_beam_theory(engine):
    ei = STEEL["youngs_modulus"] * STEEL["second_moment_of_area"]
    load = 1e-3 * 3 * ei            # tip deflection 1e-3 L: linear regime
    result = solve_static(clamped_beam(Beam(1.0, elements=8, **STEEL), [PointForce(NodeRef("beam", -1), (0.0, -load))]),
                          engine, load_steps=4)
    assert np.allclose(result.times, [0.25, 0.5, 0.75, 1.0])
    assert np.allclose(result["tip_y"], -load * result.times / (3 * ei), rtol=1e-4)    # measured 1.0e-6 / 1.3e-6


@pytest.mark.parametrize("kind", ["force", "moment"])
def test_loads_inside_an_element_match_beam_theory(engine, kind):
    # 3 elements: the point at 0.5 L lies inside the middle element (xi = 0.5)
    beam = Beam(length=1.0, elements=3, **STEEL)
    ei, a, length = beam.bending_stiffness, 0.5, 1.0
    if kind == "force":
        load = PointForce(BeamPoint("beam", a), (0.0, -1e-3 * ei))      # P a^2 (3L - a) / (6 EI), downwards
        expected = -1e-3 * a**2 * (3 * length - a) / 6
    else:
        load = Moment(BeamPoint("beam", a), Constant(1e-3 * ei))        # M a (2L - a) / (2 EI), upwards
        expected = 1e-3 * a * (2 * length - a) / 2
    result = solve_static(clamped_beam(beam, [load]), engine, load_steps=1)
    assert result["tip_y"][-1] == pytest.approx(expected, rel=2e-3)     # measured below 5e-6


def test_static_spring_adds_stiffness(engine):
    ei = STEEL["youngs_modulus"] * STEEL["second_moment_of_area"]
    k_beam = 3 * ei
    load = 1e-3 * k_beam
    # a short, very stiff clamped post whose tip sits at the cantilever's tip, a spring between the tips
    post = Beam(length=0.1, elements=1, area=1e-2, second_moment_of_area=1e-5, density=7850.0, youngs_modulus=2.1e11)
    mech = clamped_beam(Beam(1.0, elements=8, **STEEL),
                        [PointForce(NodeRef("beam", -1), (0.0, -load)),
                         SpringDamper(NodeRef("post", -1), NodeRef("beam", -1), stiffness=k_beam)],
                        beams=[PlacedBeam("post", post, start=(1.0, -0.1), angle=math.pi / 2)],
                        joints=[Clamp(NodeRef("post", 0))])
    result = solve_static(mech, engine, load_steps=1)
    assert result["tip_y"][-1] == pytest.approx(-load / (2 * k_beam), rel=1e-3)      # measured 2e-7 / 2.5e-7


def test_elastica_error_shrinks_with_the_mesh(engine):
    if not get_engine(engine).large_deformation:
        pytest.skip(f"the {engine} engine is a small-deformation formulation")
    coarse, fine = (elastica_errors(solve_static(Cantilever(elements=n), engine, load_steps=10)).max() for n in (8, 16))
    assert fine < coarse / 4            # measured 1.5e-3 -> 5.1e-5 / 4.7e-2 -> 6.6e-3


# ---------------------------------------------------------------- convergence in time
# The eq. 46 jump excites every elastic mode of the undamped model (up to 15 kHz);
# their phase error accumulates over the 1.3 s after the jump, so the undamped
# outputs have no second-order range for any step >= 2e-6 s (measured orders
# 0.3-1.2).  A small strain-rate damping (1.5e-4 s) removes that ringing; the
# restart at t_c then gives second order over 0-2 s.  Likewise the release rings
# the pendulum's elastic modes: the slope-based tip deflection converges at second
# order only with a small damping (undamped: measured orders 1.0-1.4).
def _damped(beam, damping):
    return dataclasses.replace(beam, stiffness_damping=damping)


def _damped_pendulum():
    mech = Pendulum().mechanism()
    placed = mech.beams[0]
    return dataclasses.replace(mech, beams=(dataclasses.replace(placed, beam=_damped(placed.beam, 1e-4)),))


#: spec, steps (s), t_end (s), outputs; measured orders (Exudyn / reference) at newton_tolerance 1e-8
#: (at the default 1e-6 the reference engine's Newton error shows through the jump: 1.56-1.73).  The eq. 46
#: ladder starts at 1 ms: at 2 ms the reference engine's Newton diverges after the cut on twice the case's
#: elements (the test plugin "refined"), a SimulationError, not a wrong answer
CONVERGENCE = {
    # 2.00-2.00, 2.00-2.00 / 2.00-2.00, 2.00-2.00
    "eq46 damped, through the jump": (SliderCrank(moment="eq46", crank=_damped(paper_crank(), 1.5e-4),
                                                  rod=_damped(paper_rod(), 1.5e-4)),
                                      (1e-3, 5e-4, 2.5e-4), 2.0, ("crank_angle", "slider_x")),
    # 2.00 / 2.02
    "pendulum undamped": (Pendulum(), (1e-3, 5e-4, 2.5e-4), 1.0, ("angle",)),
    # 2.00-2.02, 2.00 / 2.00-2.02, 2.00
    "pendulum damped": (_damped_pendulum(), (1e-3, 5e-4, 2.5e-4, 1.25e-4), 1.0, ("angle", "tip_deflection")),
}


#: the two long ladders run in the full tier only
LONG_LADDERS = ("eq46 damped, through the jump", "pendulum damped")


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n in LONG_LADDERS else n
                                  for n in CONVERGENCE])
def test_second_order_convergence(engine, name):
    orders = step_orders(engine, *CONVERGENCE[name])
    assert all(o.min() >= 1.8 for o in orders.values()), orders


# ---------------------------------------------------------------- determinism
def test_same_inputs_give_bit_identical_outputs(engine):
    cases = [Case(SliderCrank(moment="eq46"), engine, {"t_end": 0.8, "sample": 0.01})] * 2
    here = [simulate(c.spec, c.engine, **c.settings) for c in cases]
    for other in here[1:] + run_cases(cases):           # here, and in a process pool
        assert metrics.same_run(here[0], other)


# ---------------------------------------------------------------- bad input
def test_unknown_option_is_rejected_naming_it(engine):
    with raises(BadInput, "no_such_option"):
        simulate(Pendulum(), engine, t_end=0.01, options={"no_such_option": 1})
    with raises(BadInput, "no_such_option"):
        solve_static(Cantilever(), engine, options={"no_such_option": 1})


def test_static_solve_needs_constant_laws(engine):
    mech = Cantilever().mechanism()
    load = dataclasses.replace(mech.loads[0], law=ExponentialRise(1.0, 0.1))
    with raises(BadInput, "Constant", "ExponentialRise"):
        solve_static(dataclasses.replace(mech, loads=(load,)), engine)


# ---------------------------------------------------------------- failures are loud
def test_overflowing_force_fails_loudly_not_with_nan(engine):
    beam = Beam(length=0.1, area=1e-6, second_moment_of_area=1e-14, density=1000.0, youngs_modulus=1e9, elements=2)
    mech = clamped_beam(beam, [PointForce(NodeRef("beam", -1), (1e308, 0.0), Constant(10.0))])
    with pytest.raises(SimulationError) as failure:
        simulate(mech, engine, t_end=0.01, step=1e-3)
    assert_loud(failure.value, engine, 0.01)


def test_static_solve_without_equilibrium_fails_loudly(engine):
    beam = Beam(length=1.0, area=1e-4, second_moment_of_area=1e-10, density=1000.0, youngs_modulus=1e9, elements=2)
    free = Mechanism(beams=(PlacedBeam("b", beam),), loads=(PointForce(NodeRef("b", -1), (0.0, -1.0)),))
    with pytest.raises(SimulationError) as failure:
        solve_static(free, engine)
    assert_loud(failure.value, engine, 1.0)
