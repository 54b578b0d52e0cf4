"""What is particular to the reference engine: the reference solver's assembled system,
its integrators and static solve, its options and failures, and what it imports.

(Its element against the paper: tests/test_reference_element.py; what every engine
does: tests/test_engine_contract.py.)
"""
import ast
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from ancf_models import (
    Beam,
    Clamp,
    Mechanism,
    NodeRef,
    Pendulum,
    PlacedBeam,
    PointForce,
    SimulationError,
    SliderCrank,
    SpringDamper,
    simulate,
)
from ancf_models.settings import RunSettings, StaticSettings
from reference_solver import System, integrate, solve_static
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


def test_natural_modes_leave_out_ghosts_and_keep_the_rigid_mode():
    omega, shapes = natural_modes(System(SliderCrank().mechanism()))
    assert omega[0] < 1e-3 * omega[1]                   # the mechanism's one rigid degree of freedom
    assert not np.any(np.isclose(omega, 1.0))           # no unit ghost oscillator
    assert shapes.shape == (4 + 9, 4, len(omega))


def test_system_rejects_what_is_not_a_mechanism():
    with pytest.raises(ValueError, match="mechanism"):
        System("pendulum")


# ------------------------------------------------------------------ integrators
def test_solve_ivp_radau_agrees_with_generalized_alpha():
    spec = Pendulum(elements=2)             # few elements: Radau follows the axial modes with few steps
    alpha = run(spec, t_end=0.1, step=1e-4, sample=1e-2, newton_tolerance=1e-8)
    radau = run(spec, t_end=0.1, step=1e-4, sample=1e-2, options={"method": "Radau", "rtol": 1e-6, "atol": 1e-9})
    assert np.abs(alpha["angle"] - radau["angle"]).max() < 2e-5                 # measured 1.7e-6
    assert np.abs(alpha["tip_deflection"] - radau["tip_deflection"]).max() < 2e-5   # measured 3.3e-6
    assert radau.info["method"] == "Radau" and radau.steps > 0
    assert alpha.info["method"] == "generalized-alpha" and alpha.info["jacobian_factorizations"] >= 1


def test_numerical_damping_removes_energy():
    system = System(Pendulum().mechanism())
    trajectory = integrate(system, RunSettings(t_end=0.5, step=1e-3, sample=0.5, spectral_radius=0.0))
    energies = [sum(system.energies(z, v).values()) for z, v in zip(trajectory.positions, trajectory.velocities)]
    assert energies[-1] < energies[0]


@pytest.mark.parametrize("options", [{"method": "Euler"}, {"rtol": 1e-3}, {"max_newton_iterations": 0},
                                     {"method": "Radau", "newton": 1}, {"refresh_contraction": 2.0}])
def test_bad_options_raise_value_error(options):
    with pytest.raises(ValueError):
        run(Pendulum(), t_end=0.01, options=options)


def test_newton_failure_raises_simulation_error():
    with pytest.raises(SimulationError) as failure:
        run(Pendulum(), t_end=0.1, newton_tolerance=1e-12, options={"max_newton_iterations": 1})
    assert failure.value.engine == ENGINE and 0.0 < failure.value.time <= 0.1


# ------------------------------------------------------------------ statics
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


# ------------------------------------------------------------------ what it imports
#: Imports the reference solver with a bare ``ancf_models`` package (its __init__, which
#: loads the api and every engine's front, not run) and prints what of ``ancf_models`` it
#: loaded, then whether the reference engine loads Exudyn.
IMPORTS = """
import pkgutil, sys, types
root = types.ModuleType("ancf_models"); root.__path__ = [{package!r}]; sys.modules["ancf_models"] = root
import reference_solver
for module in pkgutil.iter_modules(reference_solver.__path__):
    __import__("reference_solver." + module.name)
print(sorted(m for m in sys.modules if m.startswith("ancf_models.")))
import ancf_models.engines.reference_engine
print("exudyn" in sys.modules)
"""


def test_reference_solver_uses_only_the_model_and_never_exudyn():
    package = pathlib.Path(__file__).resolve().parent.parent / "ancf_models"
    proc = subprocess.run([sys.executable, "-c", IMPORTS.format(package=str(package))], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    loaded, exudyn = proc.stdout.splitlines()
    assert all(m == "ancf_models.model" or m.startswith("ancf_models.model.") for m in ast.literal_eval(loaded)), loaded
    assert "ancf_models.model.mechanism" in loaded and exudyn == "False"


def test_bdf_is_refused_with_its_reason():
    """solve_ivp's BDF reports success with a wrong answer on this system: the engine refuses it."""
    from ancf_models import Pendulum, simulate

    with pytest.raises(ValueError, match="BDF.*wrong answer"):
        simulate(Pendulum(elements=2), "reference", t_end=0.01, options={"method": "BDF"})
