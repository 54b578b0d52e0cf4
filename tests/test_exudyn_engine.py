"""What is particular to the Exudyn engine: the system it builds, its element's energy and
mass matrix against Exudyn's own, its Newton settings and how its failures are caught.

(The explicit solver with penalty joints: tests/test_benchmark.py; what every engine
does: tests/test_engine_contract.py.)
"""
import os

import exudyn as exu
import numpy as np
import pytest

from ancf_models import Pendulum, SimulationError, SliderCrank, simulate, solve_static
from ancf_models.accuracy import metrics
from ancf_models.engines import get_engine
from ancf_models.engines.exudyn_engine import options as exudyn_options
from ancf_models.engines.exudyn_engine import run as exudyn_run
from ancf_models.engines.exudyn_engine.build import build
from ancf_models.engines.exudyn_engine.run import _quiet
from ancf_models.model.outputs import required_nodes
from ancf_models.problems.paper import Cantilever
from conftest import FREE_BEAM, assert_loud, elastica_errors, node_table

STIFF = Pendulum(youngs_modulus=1e13)
#: The criterion on the residual of the equations of motion, the Jacobian kept across steps
#: (the engine's default before the increment criterion).
FORCE = {"newton_residual": "force", "jacobian_update": "contraction"}
#: Exudyn's own Newton settings (absolute tolerance 1e-10 N): Newton stalls on very stiff beams.
EXUDYN_OWN = {**FORCE, "newton_absolute_tolerance": 1e-10}
#: The increment criterion with the Jacobian at every step (the engine's default before "auto", and
#: what "auto" picks on stiff beams).
INCREMENT_STEP = {"newton_residual": "increment", "jacobian_update": "step"}


# ---------------------------------------------------------------- what the build contains
def test_pendulum_system_has_only_what_was_asked_for(in_tmp):
    mech = Pendulum().mechanism()
    nodes = required_nodes(mech, mech.outputs)
    model = build(mech, nodes)              # keeps the system container alive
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


# ---------------------------------------------------------------- the element against Exudyn's own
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
    engine = get_engine("exudyn")

    def energy(x):
        return engine.strain_energy(FREE_BEAM, node_table(FREE_BEAM, reference + x),
                                    {"reduced_integration": reduced_integration})[0]

    step = 1e-7
    gradient = np.array([(energy(u + step * e) - energy(u - step * e)) / (2 * step) for e in np.eye(16)])
    assert np.abs(rhs + gradient).max() < 1e-8 * np.abs(rhs).max()


def test_kinetic_energy_is_half_v_m_v_with_exudyns_mass_matrix():
    _, mass, _ = _exudyn_forces_and_mass(0, np.zeros(16))
    v = np.random.default_rng(2).standard_normal(16)
    assert metrics.kinetic_energy(FREE_BEAM, node_table(FREE_BEAM, v))[0] == pytest.approx(0.5 * v @ mass @ v,
                                                                                         rel=1e-13)


def test_cantilever_within_1e_4_of_elastica_at_16_elements():
    result = solve_static(Cantilever(), load_steps=10)
    assert np.allclose(result.times, np.arange(1, 11))
    # measured 2e-6 .. 5.1e-5 L, growing with the load: the cable is extensible
    # (axial strain P/EA = 8.3e-5 at PL^2/EI = 10), the elastica is not
    assert elastica_errors(result).max() < 1e-4


# ---------------------------------------------------------------- Newton
def test_modified_and_full_newton_agree():
    a = simulate(Pendulum(), t_end=0.5, options={"modified_newton": True})
    b = simulate(Pendulum(), t_end=0.5, options={"modified_newton": False}, newton_tolerance=1e-8)
    assert np.abs(a["angle"] - b["angle"]).max() < 1e-6
    assert np.abs(a["tip_deflection"] - b["tip_deflection"]).max() < 1e-7


def test_newton_failure_is_loud_and_silent_on_stdout(capfd):
    with pytest.raises(SimulationError) as info:
        simulate(STIFF, step=2.5e-4, newton_tolerance=1e-8, options=EXUDYN_OWN)
    assert_loud(info.value, "exudyn", 0.01, "SolverError")
    out = capfd.readouterr()
    assert out.out == "" and out.err == ""          # Exudyn's "DYNAMIC SOLVER FAILED" banner is switched off


def test_scaled_absolute_tolerance_is_the_remedy():
    # The same run with the residual's absolute tolerance scaled to E a runs to the end.
    result = simulate(STIFF, t_end=0.05, step=2.5e-4, newton_tolerance=1e-8, options=FORCE)
    assert result.steps == 200 and result.times[-1] == pytest.approx(0.05)


def test_auto_newton_criterion_is_exudyns_own_on_the_papers_pendulum_and_as_cheap():
    # docs/limits.md, "Newton's criterion": on the paper's pendulum (1 s, h = 1e-3 s) "auto" is Exudyn's own
    # criterion, measured 5.8 Newton iterations and 0.25 Jacobian evaluations per step; the increment
    # criterion with the Jacobian at every step (the default before) took 3.1 and 1.
    result = simulate(Pendulum())
    assert result.info["newton_criterion"] == ("force", "contraction")
    assert result.info["jacobians"] <= 0.5 * result.steps              # about twice the measured
    assert result.newton_iterations <= 12 * result.steps
    before = simulate(Pendulum(), t_end=0.1, options=INCREMENT_STEP)
    assert before.info["newton_criterion"] == ("increment", "step") and before.info["jacobians"] == before.steps


def test_auto_newton_criterion_on_a_very_stiff_beam_is_the_increment_with_a_jacobian_every_step():
    result = simulate(STIFF, t_end=0.02)
    assert result.info["newton_criterion"] == ("increment", "step")
    assert result.info["jacobians"] >= result.steps
    # either half may be set alone; the other stays chosen by the stiffness
    assert simulate(STIFF, t_end=0.02, options={"jacobian_update": "contraction"}).info["newton_criterion"] == (
        "increment", "contraction")


def test_axial_frequency_decides_the_auto_criterion():
    # sqrt(E / rho) / l: the paper's pendulum 1e9 N/m^2, 5540 kg/m^3, 0.04 m elements
    pendulum = Pendulum().mechanism()
    assert exudyn_options.axial_frequency(pendulum) == pytest.approx((1e9 / 5540.0) ** 0.5 / 0.04)
    crank = (1e9 / 2770.0) ** 0.5 / (0.152 / 3)                  # the slider-crank's crank, stiffer than its rod
    assert exudyn_options.axial_frequency(SliderCrank().mechanism()) == pytest.approx(crank)
    auto = exudyn_options.engine_options({})
    for step in (5e-4, 1e-3, 2e-3):                                 # omega h 5.3, 10.6, 21
        assert exudyn_options.newton_criterion(pendulum, step, auto) == ("force", "contraction")
    for step in (2.5e-4, 1e-2):                                     # omega h 2.7 (the step's error is small), 106
        assert exudyn_options.newton_criterion(pendulum, step, auto) == ("increment", "step")
    stiffer = Pendulum(youngs_modulus=1e10).mechanism()          # 3.4e4 rad/s, above the bound
    assert exudyn_options.axial_frequency(stiffer) > exudyn_options.AUTO_FORCE_FREQUENCY
    assert exudyn_options.newton_criterion(stiffer, 2.5e-4, auto) == ("increment", "step")
    chosen = exudyn_options.engine_options(INCREMENT_STEP)
    assert exudyn_options.newton_criterion(pendulum, 1e-3, chosen) == ("increment", "step")


# ---------------------------------------------------------------- what Exudyn would not report
def test_silent_step_shrinking_is_caught(monkeypatch):
    """Exudyn's adaptive step (switched off by the engine) shrinks the step when Newton
    stalls and reports success; the step count check turns that into an error."""
    returned = []
    solve = exu.MainSystem.SolveDynamic

    def adaptive(mbs, simulationSettings, *args, **kwargs):
        simulationSettings.timeIntegration.adaptiveStep = True
        returned.append(solve(mbs, simulationSettings, *args, **kwargs))
        return returned[-1]

    monkeypatch.setattr(exu.MainSystem, "SolveDynamic", adaptive)
    with pytest.raises(SimulationError) as info:
        simulate(Pendulum(), t_end=0.03, newton_tolerance=1e-10, options=EXUDYN_OWN)
    assert returned == [True]                          # Exudyn itself reported success
    assert_loud(info.value, "exudyn", 0.03, "cut short or step changed", "instead of 30")


def test_run_cut_short_is_caught(monkeypatch):
    def stopping_build(*args, **kwargs):
        model = build(*args, **kwargs)
        model.mbs.SetPreStepUserFunction(lambda mbs, t: t < 0.05)   # False stops Exudyn quietly
        return model

    monkeypatch.setattr(exudyn_run, "build", stopping_build)
    with pytest.raises(SimulationError) as info:
        simulate(Pendulum(), t_end=0.1)
    assert_loud(info.value, "exudyn", 0.06, "cut short")


def test_non_finite_state_with_reported_success():
    # RK44 is unstable far above its step limit (2.5e-5 s): NaN, while Exudyn reports success.
    with pytest.raises(SimulationError) as info:
        simulate(Pendulum(), t_end=0.05, step=1e-3, options={"solver": "RK44"})
    assert_loud(info.value, "exudyn", 0.05, "non-finite", "reported success")
