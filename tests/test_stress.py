"""The stress command and what it measures with: energies of both elements,
nodal velocities, the initial-angle pendulum, the rigid pendulum."""
import json
import math

import numpy as np
import pytest

import exudyn as exu

from ancf_models import Beam, Mechanism, NodeRef, Pendulum, PlacedBeam, SliderCrank, simulate, stress
from ancf_models.cli import main
from ancf_models.engines.exudyn_engine import _quiet, build


#: Largest energy drift of the undamped pendulum over 5 s at the default step and
#: spectral radius, relative to its largest kinetic energy (7.8 J).  Measured:
#: 2.9e-5 (Exudyn; 7.4e-6 at half the step, second order).
ENERGY_DRIFT_BOUND = 1e-4

BEAM = Beam(0.4, 0.0018, 1.215e-8, 5540.0, 1e9, 3)
FREE_BEAM = Mechanism(beams=(PlacedBeam("b", BEAM, angle=0.3),))


def _table(mech, vector):
    """Per-node rows (one sample) of a flat coordinate vector in node order."""
    return {ref: vector[None, 4 * i:4 * i + 4] for i, ref in enumerate(mech.all_nodes())}


def _exudyn_forces_and_mass(reduced_integration, displacement):
    """Exudyn's ODE2 right-hand side (minus the elastic forces) and mass matrix of the free beam."""
    model = build(FREE_BEAM, FREE_BEAM.all_nodes(), reduced_integration)
    mbs, solver, settings = model.mbs, exu.MainSolverStatic(), exu.SimulationSettings()
    settings.solution.file.write = False
    with _quiet():
        solver.InitializeSolver(mbs, settings)
    mbs.systemData.SetODE2Coordinates(list(displacement), configuration=exu.ConfigurationType.Current)
    solver.ComputeODE2RHS(mbs)
    solver.ComputeMassMatrix(mbs)
    n = len(displacement)
    reference = np.array(mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Reference))
    return np.array(solver.GetSystemResidual())[:n], np.array(solver.GetSystemMassMatrix())[:n, :n], reference


@pytest.mark.parametrize("reduced_integration", [0, 1, 2])
def test_cable_strain_energy_is_the_potential_of_exudyns_elastic_forces(reduced_integration):
    u = 0.02 * np.random.default_rng(1).standard_normal(16)      # a large, arbitrary deformation
    rhs, _, reference = _exudyn_forces_and_mass(reduced_integration, u)

    def energy(x):
        return stress.cable_strain_energy(FREE_BEAM, _table(FREE_BEAM, reference + x),
                                          {"reduced_integration": reduced_integration})[0]

    step = 1e-7
    gradient = np.array([(energy(u + step * e) - energy(u - step * e)) / (2 * step) for e in np.eye(16)])
    assert np.abs(rhs + gradient).max() < 1e-8 * np.abs(rhs).max()


def test_kinetic_energy_is_half_v_m_v_with_exudyns_mass_matrix():
    _, mass, _ = _exudyn_forces_and_mass(0, np.zeros(16))
    v = np.random.default_rng(2).standard_normal(16)
    assert stress.kinetic_energy(FREE_BEAM, _table(FREE_BEAM, v))[0] == pytest.approx(0.5 * v @ mass @ v, rel=1e-13)


def test_both_strain_energies_vanish_for_rigid_motion_and_agree_for_small_strain():
    reference = np.concatenate([FREE_BEAM.reference(ref) for ref in FREE_BEAM.all_nodes()])
    c, s = math.cos(1.1), math.sin(1.1)
    rotated = reference.reshape(-1, 2) @ np.array([[c, s], [-s, c]])     # turn every position and slope
    rigid = _table(FREE_BEAM, rotated.ravel() + np.tile([0.3, -0.2, 0.0, 0.0], 4))
    small = _table(FREE_BEAM, reference + 1e-5 * np.random.default_rng(3).standard_normal(16))
    for energy in (stress.cable_strain_energy, stress.paper_strain_energy):
        assert abs(energy(FREE_BEAM, rigid)[0]) < 1e-15 * BEAM.axial_stiffness
    cable, paper = stress.cable_strain_energy(FREE_BEAM, small)[0], stress.paper_strain_energy(FREE_BEAM, small)[0]
    assert cable > 0 and paper == pytest.approx(cable, rel=1e-3)


def test_gravity_energy_of_a_hanging_beam():
    spec = Pendulum(initial_angle=-math.pi / 2)
    mech = spec.mechanism()
    q = {ref: mech.reference(ref)[None, :] for ref in mech.all_nodes()}
    mass = spec.density * spec.area * spec.length
    assert stress.gravity_energy(mech, q)[0] == pytest.approx(-mass * spec.gravity * spec.length / 2, rel=1e-13)


def test_velocities_are_the_derivative_of_the_coordinates():
    result = simulate(Pendulum(), t_end=0.3, step=1e-4, sample=1e-4, velocities=True)
    assert set(result.info["velocities"]) == set(Pendulum().mechanism().all_nodes())
    tip_speed = np.abs(result.info["velocities"][NodeRef("beam", 10)][:, :2]).max()
    for ref, v in result.info["velocities"].items():
        error = np.abs((result.coordinates[ref][2:] - result.coordinates[ref][:-2]) / 2e-4 - v[1:-1])
        # Positions to 1e-4 of the tip speed; slopes carry axial modes at ~10 kHz that central
        # differences at 1e-4 s cannot follow (measured 2.6e-3 of their peak rate).
        assert error[:, :2].max() < 1e-4 * tip_speed and error[:, 2:].max() < 1e-2 * np.abs(v[:, 2:]).max(), ref


def test_velocities_line_up_across_the_restart_at_a_jump():
    through = simulate(SliderCrank(moment="eq46"), t_end=0.8, sample=0.1, velocities=True)
    upto = simulate(SliderCrank(moment="eq46"), t_end=0.7, sample=0.1, velocities=True)
    for ref, v in upto.info["velocities"].items():
        assert np.array_equal(through.info["velocities"][ref][:8], v)    # the first segment, sample for sample


def test_energies_need_velocities():
    with pytest.raises(ValueError, match="velocities"):
        stress.energies(Pendulum().mechanism(), simulate(Pendulum(), t_end=0.01))


@pytest.mark.parametrize("engine", stress.available_engines()[0])
def test_undamped_pendulum_energy_drift_over_5_s(engine):
    if not stress.reports_velocities(engine):
        pytest.skip(f"the {engine} engine reports no nodal velocities yet")
    result = simulate(Pendulum(), engine, t_end=5.0, sample=1e-2, velocities=True)
    parts = stress.energies(Pendulum().mechanism(), result)
    assert parts["kinetic"].max() == pytest.approx(7.8, rel=0.01)       # m g L / 2 released
    assert stress.energy_drift(parts) < ENERGY_DRIFT_BOUND


@pytest.mark.parametrize("engine", stress.available_engines()[0])
def test_pendulum_released_at_an_angle(engine):
    hanging = simulate(Pendulum(initial_angle=-math.pi / 2), engine, t_end=0.2, sample=1e-2)
    assert np.abs(hanging["angle"] + math.pi / 2).max() < 1e-9              # at rest, no rotation
    tilted = Pendulum(initial_angle=math.pi / 6)
    result = simulate(tilted, engine, sample=1e-2)
    assert result["angle"][0] == pytest.approx(math.pi / 6, abs=1e-15)
    assert stress._rigid_error(tilted, result) < 5e-3                        # as flexible as when horizontal
