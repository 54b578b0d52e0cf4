"""What is particular to the reference engine: the mechanism described for the reference solver,
the solver's assembled system, its integrators, its options and failures, and what it imports.

(The solver alone, from its own description: tests/reference_solver/; what every engine
does: tests/test_engine_contract.py.)
"""
import pathlib
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest

from ancf_models import (
    BeamPoint,
    Constant,
    Linear,
    NodeRef,
    Pendulum,
    Piecewise,
    SimulationError,
    SliderCrank,
    SpinUp,
    SpinUpBeam,
    simulate,
)
from ancf_models.engines.reference_engine.describe import describe, integration, time_law
from ancf_models.errors import BadInput
from ancf_models.model.laws import evaluate
from ancf_models.problems.paper import paper_crank, paper_rod
from ancf_models.settings import RunSettings
from messages import raises
from reference_solver import InvalidInput, System, integrate
from reference_solver.linear import natural_modes
from reference_solver.residual import Residual

ENGINE = "reference"


def run(spec, **kw):
    return simulate(spec, ENGINE, **kw)


# ------------------------------------------------------------------ the assembled system
@pytest.mark.parametrize("spec", [Pendulum(), SliderCrank(moment="eq45")], ids=["pendulum", "slider-crank"])
def test_fast_residual_equals_the_plain_system_forces(spec):
    # The integrator's preallocated residual must be exactly M x - F(z, v) and its
    # tangent that of System.tangent_cache, at a random deformed state.
    system = System(describe(spec.mechanism())[0])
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


def test_natural_modes_leave_out_ghosts_and_keep_the_rigid_mode():
    omega, shapes = natural_modes(System(describe(SliderCrank().mechanism())[0]))
    assert omega[0] < 1e-3 * omega[1]                   # the mechanism's one rigid degree of freedom
    assert not np.any(np.isclose(omega, 1.0))           # no unit ghost oscillator
    assert shapes.shape == (4 + 9, 4, len(omega))


def test_describe_and_system_reject_what_is_not_a_mechanism_or_a_problem():
    with raises(ValueError, "mechanism", "Mechanism", "str"):      # the engine's own description: internal
        describe("pendulum")
    with raises(InvalidInput, "problem", "Problem", "Mechanism"):  # the reference solver's own bad input
        System(Pendulum().mechanism())


@pytest.mark.parametrize("law", [Constant(2.5), Linear(0.3, 0.1), SpinUp(6.0, 0.5), SpinUp(6.0, 0.0),
                                 Piecewise((Constant(1.0), Linear(2.0)), (0.25,))], ids=lambda law: repr(law)[:12])
def test_described_laws_are_the_package_laws(law):
    described = time_law(law)
    assert described.constant == isinstance(law, Constant) and described.label == repr(law)
    times = np.linspace(0.01, 0.99, 7)
    for t0, t1 in zip((0.0, *described.breakpoints), (*described.breakpoints, 1.0)):
        inside = times[(times > t0) & (times <= t1)]
        piece = described.piece_on(t0, t1)
        for derivative in range(3):
            expected = evaluate(law, inside, derivative)
            assert np.array_equal(np.broadcast_to(piece(inside, derivative), inside.shape), expected)
            assert [float(piece(float(t), derivative)) for t in inside] == pytest.approx(expected, rel=1e-15)


def test_described_places_number_nodes_and_elements_beam_after_beam():
    mechanism = SliderCrank().mechanism()
    problem, numbers = describe(mechanism)
    crank, rod = mechanism.beams
    assert [b.elements for b in problem.beams] == [crank.beam.elements, rod.beam.elements]
    assert numbers.node(NodeRef(rod.name, -1)) == crank.beam.elements + 1 + rod.beam.elements
    point = numbers.place(BeamPoint(rod.name, 0.5))
    k = int(0.5 * rod.beam.elements)
    assert (point.element, point.xi) == (crank.beam.elements + k, 0.5 * rod.beam.elements - k)


# ------------------------------------------------------------------ integrators
def test_solve_ivp_radau_agrees_with_generalized_alpha():
    spec = Pendulum(elements=2)             # few elements: Radau follows the axial modes with few steps
    alpha = run(spec, t_end=0.1, step=1e-4, sample=1e-2, newton_tolerance=1e-8)
    radau = run(spec, t_end=0.1, step=1e-4, sample=1e-2, options={"method": "Radau", "rtol": 1e-6, "atol": 1e-9})
    assert np.abs(alpha["angle"] - radau["angle"]).max() < 2e-5                 # measured 1.7e-6
    assert np.abs(alpha["tip_deflection"] - radau["tip_deflection"]).max() < 2e-5   # measured 3.3e-6
    assert radau.info["method"] == "Radau" and radau.steps > 0
    assert alpha.info["method"] == "generalized-alpha" and alpha.info["jacobian_factorizations"] >= 1


def test_an_explicit_adaptive_method_runs_a_driven_mechanism_set_moving():
    """DOP853 on the beam spun at constant rate from its first instant (a driven clamp, initial
    velocities): the rows at their second derivative, drifting by the integrator's error alone;
    the same history as generalized-alpha at a fine step.  An implicit method is refused there."""
    spec = SpinUpBeam(elements=2, spin_up_time=0.0)
    alpha = run(spec, t_end=0.05, step=1e-5, sample=5e-3)
    dop = run(spec, t_end=0.05, sample=5e-3, options={"method": "DOP853", "rtol": 1e-8, "atol": 1e-11})
    assert dop.info["constraint_drift"] < 1e-12                                   # measured 1.1e-14
    # measured over the peak: hub angle 3.5e-14, tip deflection 1.6e-5, axial 1.1e-4 (alpha's step error)
    for output in ("hub_angle", "tip_deflection", "tip_axial_displacement"):
        peak = np.abs(dop[output]).max()
        assert np.abs(alpha[output] - dop[output]).max() < 2.5e-4 * peak, output
    with raises(ValueError, "Radau", "driven"):
        run(spec, t_end=0.01, options={"method": "Radau"})


#: Radau5 at rtol 1e-7 against DOP853 at 1e-9, over the peak, about twice what was measured: the pendulum's
#: angle 9.9e-10 and tip deflection 2.8e-8 (at 1e-5: 6.8e-8, 1.7e-6), the slider-crank's crank angle 1.3e-8
#: and rod deflection 8.5e-9.
ANGLE_7, TIP_7, SLIDER_CRANK_7 = 2e-9, 6e-8, 3e-8


def test_radau5_agrees_with_dop853_and_its_error_falls_with_the_tolerance():
    """Radau IIA of order 5 on banded matrices (reference_solver.radau) against DOP853 at 1e-9 on the
    pendulum (2 elements, 50 ms)."""
    spec = Pendulum(elements=2)
    dop = run(spec, t_end=0.05, sample=1e-3, options={"method": "DOP853", "rtol": 1e-9, "atol": 1e-12})
    errors = {}
    for rtol in (1e-5, 1e-7):
        radau = run(spec, t_end=0.05, sample=1e-3, options={"method": "Radau5", "rtol": rtol, "atol": rtol * 1e-3})
        errors[rtol] = {k: np.abs(radau[k] - dop[k]).max() / np.abs(dop[k]).max() for k in ("angle", "tip_deflection")}
        assert radau.info["method"] == "Radau5" and radau.steps == radau.info["steps"] > 0
        for counter in ("rejected_steps", "force_evaluations", "jacobian_evaluations", "jacobian_factorizations"):
            assert counter in radau.info
    assert errors[1e-7]["angle"] < ANGLE_7 and errors[1e-7]["tip_deflection"] < TIP_7
    for output in ("angle", "tip_deflection"):
        assert errors[1e-7][output] < errors[1e-5][output] / 10.0, output


@pytest.mark.slow   # about 1 s; Radau5 across a jump is also tested alone (tests/reference_solver)
def test_radau5_integrates_the_moment_law_that_jumps_piece_by_piece():
    """eq. 46 cut off at 10 ms, over 20 ms, on a coarse slider-crank: each segment integrated with its
    own piece, in agreement with DOP853."""
    spec = SliderCrank(moment="eq46", moment_cutoff=0.01, crank=replace(paper_crank(), elements=1),
                       rod=replace(paper_rod(), elements=2))
    dop = run(spec, t_end=0.02, sample=1e-3, options={"method": "DOP853", "rtol": 1e-9, "atol": 1e-12})
    radau = run(spec, t_end=0.02, sample=1e-3, options={"method": "Radau5", "rtol": 1e-7, "atol": 1e-10})
    for output in ("crank_angle", "rod_midpoint_deflection"):
        peak = np.abs(dop[output]).max()
        assert np.abs(radau[output] - dop[output]).max() < SLIDER_CRANK_7 * peak, output


def test_radau5_refuses_driven_joints_and_reports_failures():
    with raises(ValueError, "Radau5", "driven"):
        run(SpinUpBeam(elements=2, spin_up_time=0.0), t_end=0.01, options={"method": "Radau5"})
    with pytest.raises(SimulationError, match="underflow") as failure:   # gravity that overflows the forces
        run(Pendulum(elements=2, gravity=1e300), t_end=0.01, options={"method": "Radau5"})
    assert failure.value.engine == ENGINE


def test_numerical_damping_removes_energy():
    mechanism = Pendulum().mechanism()
    system = System(describe(mechanism)[0])
    trajectory = integrate(system, integration(RunSettings(t_end=0.5, step=1e-3, sample=0.5, spectral_radius=0.0),
                                               mechanism))
    energies = [sum(system.energies(z, v).values()) for z, v in zip(trajectory.positions, trajectory.velocities)]
    assert energies[-1] < energies[0]


@pytest.mark.parametrize("options", [{"method": "Euler"}, {"rtol": 1e-3}, {"max_newton_iterations": 0},
                                     {"method": "Radau", "newton": 1}, {"refresh_contraction": 2.0},
                                     {"method": "Radau5", "newton": 1}, {"method": "Radau5", "rtol": -1.0}])
def test_bad_options_raise_value_error(options):
    with pytest.raises(ValueError):
        run(Pendulum(), t_end=0.01, options=options)


def test_newton_failure_raises_simulation_error():
    with pytest.raises(SimulationError) as failure:
        run(Pendulum(), t_end=0.1, newton_tolerance=1e-12, options={"max_newton_iterations": 1})
    assert failure.value.engine == ENGINE and 0.0 < failure.value.time <= 0.1


# ------------------------------------------------------------------ what it imports
#: Imports every module of the reference solver where ``import ancf_models`` fails, then the reference
#: engine with a bare ``ancf_models`` package (its __init__, which loads the api and every engine's front,
#: not run) and prints whether that loads Exudyn.
IMPORTS = """
import pkgutil, sys, types
sys.modules["ancf_models"] = None
import reference_solver
for module in pkgutil.iter_modules(reference_solver.__path__):
    __import__("reference_solver." + module.name)
root = types.ModuleType("ancf_models"); root.__path__ = [{package!r}]; sys.modules["ancf_models"] = root
import ancf_models.engines.reference_engine
print("exudyn" in sys.modules)
"""


def test_reference_solver_imports_no_ancf_models_and_the_engine_no_exudyn():
    package = pathlib.Path(__file__).resolve().parent.parent / "ancf_models"
    proc = subprocess.run([sys.executable, "-c", IMPORTS.format(package=str(package))], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["False"], proc.stdout


def test_bdf_is_refused_with_its_reason():
    """solve_ivp's BDF reports success with a wrong answer on this system: the engine refuses it."""
    from ancf_models import Pendulum, simulate

    with raises(BadInput, "method", "BDF"):
        simulate(Pendulum(elements=2), "reference", t_end=0.01, options={"method": "BDF"})
