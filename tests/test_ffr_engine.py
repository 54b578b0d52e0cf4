"""The floating frame of reference engine: its mass matrix by two routes, its frequencies,
its agreement with the ANCF reference engine (geometric stiffening and linear, as in the
paper), its modes and reference conditions, and its options."""
import numpy as np
import pytest

from ancf_models import Pendulum, SliderCrank, metrics, simulate
from ancf_models.cli import main
from ancf_models.engines import get_engine
from ancf_models.engines.ffr_engine.run import build
from ancf_models.studies.sweeps import Case, run_cases

from conftest import step_orders


@pytest.fixture(scope="module")
def pendulum_runs():
    """The pendulum over 1 s: the reference engine, FFR with 2, 5 and 10 modes (geometric
    stiffening), the linear FFR with 10 modes."""
    cases = [Case(Pendulum(), "reference")] + [Case(Pendulum(), "ffr", {"options": {"modes": m}}) for m in (2, 5, 10)]
    cases.append(Case(Pendulum(), "ffr", {"options": {"stiffening": "none"}}))
    reference, *geometric, linear = run_cases(cases)
    return reference, dict(zip((2, 5, 10), geometric)), linear


@pytest.mark.parametrize("spec", [Pendulum(), SliderCrank()], ids=["pendulum (clamped frame)", "slider-crank"])
def test_mass_matrix_of_eq43_equals_that_of_the_inertia_shape_integrals_of_eq35(spec):
    rng = np.random.default_rng(7)
    for body in build(spec.mechanism(), {}).bodies:
        for _ in range(3):   # any frame pose, any deformation
            p = body.reference_coordinates() + np.concatenate([rng.normal(size=3), 0.05 * rng.normal(size=body.modes)])
            eq43, eq35 = body.mass(p), body.shape_integral_mass(p)
            assert np.abs(eq43 - eq35).max() < 1e-12 * np.abs(eq43).max()     # measured 1.7e-16


def test_reference_conditions_and_paper_modes():
    system = build(SliderCrank().mechanism(), {})
    frames = {b.placed.name: (b.frame, b.modes) for b in system.bodies}
    assert frames == {"crank": (("clamped", 0), 3), "rod": (("supported", None), 5)}
    pendulum = build(Pendulum().mechanism(), {}).bodies[0]
    assert pendulum.frame == ("clamped", 0) and pendulum.modes == 10
    # clamped-free modes: none moves the pinned node or turns its slope
    assert np.abs(pendulum.basis[[0, 1, 3]]).max() == 0.0
    assert np.allclose(pendulum.basis.T @ pendulum.mass_matrix @ pendulum.basis, np.eye(10), atol=1e-12)


def test_frequencies_linearised_about_rest_equal_the_reference_mesh():
    mech = Pendulum().mechanism()
    ffr, reference = (get_engine(e).frequencies(mech, 3) for e in ("ffr", "reference"))
    # measured 106.370, 344.759, 719.72 rad/s: 8e-8, 2.9e-6, 2.7e-5 from the reference mesh
    assert np.allclose(ffr, reference, rtol=1e-4, atol=0.0), (ffr, reference)


def test_geometric_stiffening_follows_the_ancf_pendulum(pendulum_runs):
    reference, geometric, _ = pendulum_runs
    peak = metrics.peak(reference["tip_deflection"])
    angle = metrics.max_difference(geometric[10]["angle"], reference["angle"])
    tip = metrics.max_difference(geometric[10]["tip_deflection"], reference["tip_deflection"]) / peak
    assert angle < 1.5e-4 and tip < 0.04, (angle, tip)          # measured 7.7e-5 rad, 2.06 % of peak


def test_linear_ffr_keeps_the_angle_but_loses_the_tip_deflection(pendulum_runs, capsys):
    reference, _, linear = pendulum_runs
    peak = metrics.peak(reference["tip_deflection"])
    angle = metrics.max_difference(linear["angle"], reference["angle"])
    tip = metrics.max_difference(linear["tip_deflection"], reference["tip_deflection"]) / peak
    with capsys.disabled():
        print(f"\nlinear FFR pendulum over 1 s: angle {angle:.2e} rad, tip deflection {100 * tip:.0f} % of peak")
    assert angle < 5e-3                                          # measured 3.4e-3 rad
    # no coupling of axial force and bending: the tip deflection drifts out of phase (measured 103 %)
    assert tip > 0.5


def test_agreement_improves_as_modes_are_added(pendulum_runs):
    reference, geometric, _ = pendulum_runs
    errors = [metrics.max_difference(geometric[m]["angle"], reference["angle"]) for m in (2, 5, 10)]
    assert errors[0] > errors[1] > errors[2], errors            # measured 5.2e-4, 2.6e-4, 7.7e-5 rad
    tip = metrics.max_difference(geometric[2]["tip_deflection"], reference["tip_deflection"])
    assert tip > 3 * metrics.max_difference(geometric[10]["tip_deflection"], reference["tip_deflection"])


def test_slider_crank_eq46_slider_position():
    spec = SliderCrank(moment="eq46")
    reference, ffr = run_cases([Case(spec, "reference"), Case(spec, "ffr")])
    assert metrics.max_difference(ffr["slider_x"], reference["slider_x"]) < 2.5e-4     # measured 1.2e-4 m


def test_step_differences_track_the_reference_engines_before_the_jump():
    # the nearest meaningful target to second order (see test_cross_validation.py): at 2, 1 and 0.5 ms
    # the FFR's step differences are no larger than the reference engine's (measured 0.80-0.93 of them)
    spec = SliderCrank(moment="eq46")
    ffr, reference = (step_orders(e, spec, (2e-3, 1e-3, 5e-4), 0.7, ("crank_angle",))["crank_angle"]
                      for e in ("ffr", "reference"))
    assert ffr[0] >= 1.8 and reference[0] >= 1.8, (ffr, reference)   # 2 -> 1 -> 0.5 ms: measured 1.98, 2.00


def test_joint_rows_the_modes_cannot_violate_are_dropped():
    # a clamp fixes the slope's length, which no bending mode changes: that row is left out
    from conftest import STEEL, clamped_beam
    from ancf_models import Beam, NodeRef, PointForce
    mech = clamped_beam(Beam(1.0, elements=8, **STEEL), [PointForce(NodeRef("beam", -1), (0.0, -1.0))])
    assert build(mech, {"modes": 4}).redundant == 1 and build(mech, {"modes": 29}).redundant == 0


@pytest.mark.parametrize("options, word", [
    ({"modes": 0}, "modes"), ({"modes": 42}, "modes"), ({"modes": {"rodd": 2}}, "rodd"),
    ({"stiffening": "nonlinear"}, "stiffening"), ({"max_newton_iterations": 0}, "max_newton_iterations"),
])
def test_bad_options_are_rejected_before_solving(options, word):
    spec = Pendulum() if "rodd" not in str(options) else SliderCrank()
    with pytest.raises(ValueError, match=word):
        simulate(spec, "ffr", t_end=0.01, options=options)


def test_cli_option_runs_the_linear_ffr(in_tmp, capsys):
    assert main(["run", "pendulum", "--engine", "ffr", "--option", "stiffening=none", "--option", "modes=5",
                 "--t-end", "0.05", "--output", "p.csv"]) == 0
    lines = (in_tmp / "p.csv").read_text().splitlines()
    assert lines[0] == "time,angle,tip_deflection" and len(lines) == 52
    assert main(["run", "slider-crank", "--engine", "ffr", "--option", "modes.rod=3", "--t-end", "0.01"]) == 0
    assert main(["run", "pendulum", "--engine", "ffr", "--option", "stifening=none"]) == 2
    assert capsys.readouterr().err.strip().splitlines() == [
        "error: FFR engine option must be one of 'modes', 'stiffening', 'max_newton_iterations', got 'stifening'"]


def test_axial_strain_stiffening_keeps_the_geometric_stiffening():
    """``stiffening="axial-strain"`` takes the axial force from the bodies' own axial deformation: on the
    pendulum it follows the paper's element as the default does, unlike the linear FFR."""
    reference = simulate(Pendulum(), "reference", t_end=0.15, sample=1e-2)
    peak = np.abs(reference["tip_deflection"]).max()
    runs = {s: simulate(Pendulum(), "ffr", t_end=0.15, sample=1e-2, options={"stiffening": s})
            for s in ("axial-strain", "none")}
    errors = {s: np.abs(r["tip_deflection"] - reference["tip_deflection"]).max() / peak for s, r in runs.items()}
    assert errors["axial-strain"] < 0.005          # measured 0.26 % of the peak over 0.15 s
    assert errors["none"] > 0.035                  # measured 7.1 %: the linear FFR loses the deflection
    assert np.abs(runs["axial-strain"]["angle"] - reference["angle"]).max() < 4e-5    # measured 1.8e-5 rad
