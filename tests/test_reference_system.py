"""The reference solver's assembled system, integrators and static solve.

Physics checks with known answers: Euler-Bernoulli frequencies, the rigid
pendulum, conservation of energy, second-order convergence (through the
eq. 46 jump), the elastica; joints, springs, and failures.
"""
import dataclasses
import math

import numpy as np
import pytest

import ancf_models as am
from ancf_models.problems.elastica import tip_displacement
from ancf_models.errors import SimulationError
from ancf_models.model.laws import Constant, ExponentialRise
from ancf_models.model.mechanism import (Beam, Clamp, Mechanism, NodeRef, PlacedBeam, PointForce, Slider,
                                   SpringDamper)
from ancf_models.problems.paper import Cantilever, Pendulum, SliderCrank, paper_crank, paper_rod
from ancf_models.settings import RunSettings, StaticSettings
from reference_solver.assembly import System
from reference_solver.integrators import integrate
from reference_solver.linear import bending_frequencies, natural_modes
from reference_solver.static import solve_static

from ancf_models.problems.exact import rigid_pendulum_angle

from conftest import euler_bernoulli_pinned_free

ENGINE = "reference"


def run(spec, **kw):
    return am.simulate(spec, engine=ENGINE, **kw)


# ------------------------------------------------------------------ linear dynamics
@pytest.mark.parametrize("elements, tolerance", [(10, 1e-3), (20, 1e-4)])
def test_bending_frequencies_approach_euler_bernoulli_pinned_free(elements, tolerance):
    spec = Pendulum(elements=elements)
    error = np.abs(bending_frequencies(spec.mechanism(), 3) / euler_bernoulli_pinned_free(spec) - 1.0)
    assert error.max() < tolerance, error     # measured at 10 elements: 1.7e-5, 1.6e-4, 7.1e-4


def test_bending_frequencies_converge_with_the_mesh():
    errors = [abs(bending_frequencies(Pendulum(elements=n).mechanism(), 3)[2]
                  / euler_bernoulli_pinned_free(Pendulum(elements=n))[2] - 1) for n in (5, 10, 20)]
    assert errors[0] > errors[1] > errors[2]


def test_natural_modes_leave_out_ghosts_and_keep_the_rigid_mode():
    omega, shapes = natural_modes(System(SliderCrank().mechanism()))
    assert omega[0] < 1e-3 * omega[1]                   # the mechanism's one rigid degree of freedom
    assert not np.any(np.isclose(omega, 1.0))           # no unit ghost oscillator
    assert shapes.shape == (4 + 9, 4, len(omega))


# ------------------------------------------------------------------ nonlinear dynamics
@pytest.mark.parametrize("step", [1e-3, 2.5e-4])
def test_stiff_pendulum_follows_the_rigid_pendulum(step):
    result = run(Pendulum(youngs_modulus=1e13), step=step, sample=1e-3)
    rigid = rigid_pendulum_angle(result.times, 0.4)
    assert np.abs(result["angle"] - rigid).max() < 1e-4       # measured 8.9e-5 and 5.6e-6


def energy_error(spec, step, t_end):
    """Times and total energy (J) minus its initial value, generalized-alpha with rho_inf = 1."""
    system = System(spec.mechanism())
    trajectory = integrate(system, RunSettings(t_end=t_end, step=step, sample=1e-2, spectral_radius=1.0))
    parts = [system.energies(z, v) for z, v in zip(trajectory.positions, trajectory.velocities)]
    total = np.array([sum(p.values()) for p in parts])
    return trajectory.times, total - total[0], np.array([p["kinetic"] for p in parts])


def test_pendulum_energy_does_not_drift_without_numerical_damping():
    spec = Pendulum()
    m_g_l = spec.beam.mass_per_length * spec.length * spec.gravity * spec.length
    times, error, kinetic = energy_error(spec, 1e-3, 1.0)
    # No drift: where the pendulum turns round (t ~ 0.6 s, no kinetic energy) the energy
    # is back to its initial value (measured 1e-10 m g L).
    turn = np.argmin(np.where(times > 0.3, kinetic, np.inf))
    assert abs(error[turn]) < 1e-5 * m_g_l
    assert abs(error[-1]) < 1e-5 * m_g_l
    # In between, the trapezoidal rule (rho_inf = 1) carries an O(h^2) error that follows
    # the kinetic energy: at most 1.4e-5 m g L at 1 ms, a quarter of that at 0.5 ms.
    assert np.abs(error).max() < 2e-5 * m_g_l
    _, finer, _ = energy_error(spec, 5e-4, 1.0)
    assert np.abs(finer).max() < 0.3 * np.abs(error).max()


def test_numerical_damping_removes_energy():
    spec = Pendulum()
    system = System(spec.mechanism())
    trajectory = integrate(system, RunSettings(t_end=0.5, step=1e-3, sample=0.5, spectral_radius=0.0))
    energies = [sum(system.energies(z, v).values()) for z, v in zip(trajectory.positions, trajectory.velocities)]
    assert energies[-1] < energies[0]


def orders(spec, steps, t_end, name):
    results = [run(spec, t_end=t_end, step=h, sample=1e-2, newton_tolerance=1e-8) for h in steps]
    differences = np.array([np.abs(a[name] - b[name]).max() for a, b in zip(results, results[1:])])
    return np.log2(differences[:-1] / differences[1:])


# The release rings the pendulum's elastic modes; those the steps do not resolve
# (up to 1e5 rad/s at 10 elements) keep their phase errors, which leave the
# asymptotic range below 0.25 ms for the angle and every step for the slope-based
# tip deflection (measured orders 1.0-1.4).  With a small strain-rate damping the
# ringing dies out and both converge at second order (measured 2.00).
def damped_pendulum(damping=1e-4):
    mech = Pendulum().mechanism()
    placed = mech.beams[0]
    beam = dataclasses.replace(placed.beam, stiffness_damping=damping)
    return dataclasses.replace(mech, beams=(dataclasses.replace(placed, beam=beam),))


def test_pendulum_angle_converges_at_second_order():
    assert orders(Pendulum(), [1e-3, 5e-4, 2.5e-4], 1.0, "angle").min() >= 1.8   # measured 2.02


@pytest.mark.parametrize("name", ["angle", "tip_deflection"])
def test_damped_pendulum_converges_at_second_order(name):
    assert orders(damped_pendulum(), [1e-3, 5e-4, 2.5e-4, 1.25e-4], 1.0, name).min() >= 1.8


# The eq. 46 jump rings every elastic mode of the undamped mechanism; their phase
# errors keep the undamped outputs out of the asymptotic range after it.  A small
# strain-rate damping calms them; the restart at t_c then keeps second order.
DAMPED_SLIDER_CRANK = SliderCrank(moment="eq46",
                                  crank=dataclasses.replace(paper_crank(), stiffness_damping=1.5e-4),
                                  rod=dataclasses.replace(paper_rod(), stiffness_damping=1.5e-4))


@pytest.mark.parametrize("name", ["crank_angle", "slider_x"])
def test_slider_crank_eq46_converges_at_second_order_through_the_jump(name):
    assert orders(DAMPED_SLIDER_CRANK, [2e-3, 1e-3, 5e-4, 2.5e-4], 2.0, name).min() >= 1.8


@pytest.mark.parametrize("name", ["crank_angle", "slider_x"])
def test_undamped_slider_crank_converges_at_second_order_before_the_jump(name):
    assert orders(SliderCrank(moment="eq46"), [2e-3, 1e-3, 5e-4], 0.7, name).min() >= 1.8   # 2.00, 1.96


def test_solve_ivp_radau_agrees_with_generalized_alpha():
    spec = Pendulum()
    alpha = run(spec, t_end=0.1, step=1e-4, sample=1e-2, newton_tolerance=1e-8)
    radau = run(spec, t_end=0.1, step=1e-4, sample=1e-2,
                options={"method": "Radau", "rtol": 1e-6, "atol": 1e-9})
    assert np.abs(alpha["angle"] - radau["angle"]).max() < 2e-5
    assert np.abs(alpha["tip_deflection"] - radau["tip_deflection"]).max() < 2e-5
    assert radau.info["method"] == "Radau" and radau.steps > 0


# ------------------------------------------------------------------ statics
def test_static_cantilever_agrees_with_the_elastica():
    spec = Cantilever(load_parameter=1.0, elements=32)
    result = am.solve_static(spec, engine=ENGINE)
    horizontal, vertical = tip_displacement(1.0)
    assert abs(-result["tip_x_displacement"][-1] - horizontal * spec.length) < 1e-3 * spec.length
    assert abs(-result["tip_y_displacement"][-1] - vertical * spec.length) < 1e-3 * spec.length
    assert horizontal == pytest.approx(0.05643, abs=1e-5) and vertical == pytest.approx(0.30172, abs=1e-5)


def test_springs_couple_two_cantilevers_statically():
    beam = Beam(length=1.0, area=1e-4, second_moment_of_area=1e-8 / 12, density=7850.0,
                youngs_modulus=2.1e11, elements=4)
    k_beam = 3 * beam.bending_stiffness / beam.length**3
    k = 0.7 * k_beam
    force = 1e-4 * k_beam
    mech = Mechanism(beams=(PlacedBeam("a", beam), PlacedBeam("b", beam, start=(0.0, 0.5))),
                     joints=(Clamp(NodeRef("a", 0)), Clamp(NodeRef("b", 0))),
                     loads=(PointForce(NodeRef("a", -1), (0.0, -force)),
                            SpringDamper(NodeRef("a", -1), NodeRef("b", -1), k)))
    system = System(mech)
    path = solve_static(system, StaticSettings(load_steps=1))
    tips = system.node_coordinates(path.positions, [NodeRef("a", -1), NodeRef("b", -1)])
    delta_a = -tips[NodeRef("a", -1)][-1, 1]
    delta_b = 0.5 - tips[NodeRef("b", -1)][-1, 1]
    expected_a = force * (k_beam + k) / (k_beam * (k_beam + 2 * k))
    assert delta_a == pytest.approx(expected_a, rel=1e-3)
    assert delta_b == pytest.approx(k * expected_a / (k_beam + k), rel=1e-3)


# ------------------------------------------------------------------ joints
def test_inclined_slider_keeps_its_node_on_the_guide():
    beam = Beam(length=0.3, area=1e-4, second_moment_of_area=1e-9, density=2770.0, youngs_modulus=1e9,
                elements=3)
    angle = 0.6
    mech = Mechanism(beams=(PlacedBeam("b", beam, angle=-0.4),),
                     joints=(Slider(NodeRef("b", 0), direction=angle),),
                     gravity=(0.0, -9.81))
    result = run(mech, t_end=0.3, step=1e-3, outputs=())
    del result
    system = System(mech)
    trajectory = integrate(system, RunSettings(t_end=0.3, step=1e-3, sample=1e-2))
    node = system.node_coordinates(trajectory.positions, [NodeRef("b", 0)])[NodeRef("b", 0)]
    normal = np.array([-math.sin(angle), math.cos(angle)])
    assert np.abs(node[:, :2] @ normal).max() < 1e-14
    assert np.abs(node[:, :2] @ [math.cos(angle), math.sin(angle)]).max() > 1e-3   # it slides


def test_slider_crank_pin_keeps_positions_equal_and_slopes_free():
    result = run(SliderCrank(moment="eq45"), t_end=0.5)
    tip, start = result.coordinates[NodeRef("crank", 3)], result.coordinates[NodeRef("rod", 0)]
    assert np.abs(tip[:, :2] - start[:, :2]).max() < 1e-15
    assert np.abs(tip[:, 2:] - start[:, 2:]).max() > 1e-2


def test_engine_reports_every_sample_and_its_counters():
    result = run(Pendulum(), t_end=0.05, sample=1e-2, velocities=True)
    assert np.allclose(result.times, [0.0, 0.01, 0.02, 0.03, 0.04, 0.05])
    assert result.steps == 50 and result.newton_iterations >= 50 and result.solve_time > 0
    assert result.info["jacobian_factorizations"] >= 1
    assert np.all(result.coordinates[NodeRef("beam", 10)][0] == [0.4, 0.0, 1.0, 0.0])
    assert np.all(result.info["velocities"][NodeRef("beam", 10)][0] == 0.0)


# ------------------------------------------------------------------ failures
def test_newton_failure_raises_simulation_error():
    with pytest.raises(SimulationError) as failure:
        run(Pendulum(), t_end=0.1, newton_tolerance=1e-12, options={"max_newton_iterations": 1})
    assert failure.value.engine == ENGINE and 0.0 < failure.value.time <= 0.1


def test_overflowing_forces_raise_simulation_error_not_nan():
    beam = Beam(length=0.1, area=1e-6, second_moment_of_area=1e-14, density=1000.0, youngs_modulus=1e9,
                elements=2)
    mech = Mechanism(beams=(PlacedBeam("b", beam),), joints=(Clamp(NodeRef("b", 0)),),
                     loads=(PointForce(NodeRef("b", -1), (1e308, 0.0), Constant(10.0)),))
    with pytest.raises(SimulationError, match="non-finite"):
        run(mech, t_end=0.01, step=1e-3, outputs=())


def test_static_solve_without_equilibrium_raises_simulation_error():
    beam = Beam(length=1.0, area=1e-4, second_moment_of_area=1e-10, density=1000.0, youngs_modulus=1e9,
                elements=2)
    free = Mechanism(beams=(PlacedBeam("b", beam),), loads=(PointForce(NodeRef("b", -1), (0.0, -1.0)),))
    with pytest.raises(SimulationError) as failure:
        am.solve_static(free, engine=ENGINE)
    assert failure.value.engine == ENGINE


@pytest.mark.parametrize("options", [{"method": "Euler"}, {"rtol": 1e-3}, {"max_newton_iterations": 0},
                                     {"method": "Radau", "newton": 1}, {"refresh_contraction": 2.0}])
def test_bad_options_raise_value_error(options):
    with pytest.raises(ValueError):
        run(Pendulum(), t_end=0.01, options=options)


def test_static_solve_needs_constant_laws():
    mech = Cantilever().mechanism()
    load = dataclasses.replace(mech.loads[0], law=ExponentialRise(1.0, 0.1))
    with pytest.raises(ValueError, match="Constant"):
        am.solve_static(dataclasses.replace(mech, loads=(load,)), engine=ENGINE)


def test_system_rejects_what_is_not_a_mechanism():
    with pytest.raises(ValueError, match="mechanism"):
        System("pendulum")


def test_reference_solver_does_not_import_exudyn():
    import subprocess
    import sys
    code = ("import sys, reference_solver, ancf_models.engines.reference_engine; "
            "sys.exit('exudyn' in sys.modules)")
    assert subprocess.run([sys.executable, "-c", code]).returncode == 0


@pytest.mark.parametrize("spec", [Pendulum(), SliderCrank(moment="eq45")], ids=["pendulum", "slider-crank"])
def test_fast_residual_equals_the_plain_system_forces(spec):
    # The integrator's preallocated residual must be exactly M x - F(z, v) and its
    # tangent that of System.tangent_cache, at a random deformed state.
    from reference_solver.assembly import Residual
    system = System(spec.mechanism())
    rng = np.random.default_rng(3)
    beta, gamma = 2.5e-7, 5e-4
    residual = Residual(system, beta, gamma)
    residual.bases[0] = 1e-3 * rng.standard_normal(system.n)
    residual.bases[1] = 1e-2 * rng.standard_normal(system.n)
    residual.x[:] = rng.standard_normal(system.n)
    load = system.loads_at(0.3, system.pieces(0.0, 1.0))
    residual.start(load)
    got = residual.evaluate().copy()
    z, v = residual.positions(), residual.velocities()
    forces, chords = system.forces_and_frames(z, v, load)
    expected = system.mass @ residual.x - forces
    assert np.allclose(got, expected, rtol=0.0, atol=1e-12 * np.abs(expected).max())
    assert np.allclose(residual.u, chords, rtol=0.0, atol=1e-14)
    jacobian, _ = residual.tangent()
    _, reference_jacobian, _, _ = system.tangent_cache(z, v, load, beta, gamma)
    dense = system.band.to_dense(jacobian)
    assert np.allclose(dense, system.band.to_dense(reference_jacobian), rtol=0.0, atol=1e-12 * np.abs(dense).max())
