"""The floating frame of reference engine: its mass matrix by three routes, its analytic
Jacobian, its frequencies, its agreement with the ANCF reference engine (geometric
stiffening and linear, as in the paper), its modes and reference conditions, its
small-deformation range, and its options."""
import numpy as np
import pytest

from ancf_models import (
    Beam,
    BeamPoint,
    Constant,
    Coordinate,
    Mechanism,
    Moment,
    NodeRef,
    Pendulum,
    Pin,
    PinToGround,
    PlacedBeam,
    PointForce,
    Slider,
    SliderCrank,
    SpringDamper,
    simulate,
)
from ancf_models.accuracy import metrics
from ancf_models.cli import main
from ancf_models.engines import get_engine
from ancf_models.engines.ffr_engine.jacobian import iteration_matrix
from ancf_models.engines.ffr_engine.run import build
from ancf_models.errors import BadInput, SimulationError
from ancf_models.model.mechanism_files import read_model
from ancf_models.problems.exact import rigid_pendulum_angle
from ancf_models.studies.sweeps import Case, run_cases
from conftest import STEEL, step_orders
from messages import assert_names, raises

FOUR_BAR = "examples/four_bar.toml"


@pytest.fixture(scope="module")
def pendulum_runs():
    """The pendulum over 1 s: the reference engine, FFR with 2, 5 and 10 modes (geometric
    stiffening), the linear FFR with 10 modes."""
    cases = [Case(Pendulum(), "reference")] + [Case(Pendulum(), "ffr", {"options": {"modes": m}}) for m in (2, 5, 10)]
    cases.append(Case(Pendulum(), "ffr", {"options": {"stiffening": "none"}}))
    reference, *geometric, linear = run_cases(cases)
    return reference, dict(zip((2, 5, 10), geometric)), linear


def loaded_chain() -> Mechanism:
    """Two pinned beams under every kind of load (moments and forces at nodes and inside
    elements, a damped spring), the second on a slider, the first clamped by a spring to ground."""
    beam = Beam(0.3, 1e-4, 1e-4 ** 2 / 12, 7850.0, 2.1e9, 4)
    return Mechanism(
        beams=(PlacedBeam("a", beam), PlacedBeam("b", beam, start=(0.3, 0.0), angle=0.4)),
        joints=(PinToGround(NodeRef("a", 0)), Pin(NodeRef("a", -1), NodeRef("b", 0)), Slider(NodeRef("b", -1), 0.4)),
        loads=(Moment(NodeRef("a", 0), Constant(0.3)), PointForce(BeamPoint("b", 0.6), (1.0, -2.0)),
               Moment(BeamPoint("b", 0.3), Constant(1.0)), SpringDamper(NodeRef("a", 2), NodeRef("b", 2), 100.0, 3.0)),
        gravity=(0.0, -9.81))


@pytest.mark.parametrize("spec", [Pendulum(), SliderCrank()], ids=["pendulum (clamped frame)", "slider-crank"])
def test_mass_matrix_of_eq43_equals_that_of_the_inertia_shape_integrals_of_eq35_and_the_invariants(spec):
    rng = np.random.default_rng(7)
    for body in build(spec.mechanism(), {}).bodies:
        for _ in range(3):   # any frame pose, any deformation
            p = body.reference_coordinates() + np.concatenate([rng.normal(size=3), 0.05 * rng.normal(size=body.modes)])
            eq43, eq35, invariants = body.mass_by_eq43(p), body.shape_integral_mass(p), body.mass_by_invariants(p)
            scale = np.abs(eq43).max()
            assert np.abs(eq43 - eq35).max() < 1e-12 * scale and np.abs(eq43 - invariants).max() < 1e-12 * scale


@pytest.mark.parametrize("stiffening", ["geometric", "none"])
@pytest.mark.parametrize("statics", [False, True], ids=["dynamics", "statics"])
def test_analytic_jacobian_equals_finite_differences_of_the_residual(stiffening, statics):
    system = build(loaded_chain(), {"stiffening": stiffening})
    rng = np.random.default_rng(3)
    n, k = system.n, system.points.rows
    z = system.reference() + 0.1 * rng.normal(size=n)
    z[3 * system.nb:] *= 0.1
    v, x = (np.zeros(n), np.zeros(n)) if statics else (rng.normal(size=n), rng.normal(size=n))
    lam, values = rng.normal(size=k), np.array([0.7, 1.3, 0.5])
    beta, gamma, factor = (1.0, 0.0, 0.7) if statics else (2.5e-3, 5e-2, 1.0)

    def residual(y):
        step = y[:n] if statics else beta * y[:n]
        r = system.residual(system.state(z + step, v + (0.0 if statics else gamma * y[:n]),
                                         x + (0.0 if statics else y[:n])), lam + y[n:], values, factor)
        r[n:] /= 1.0 if statics else beta
        return r

    analytic = iteration_matrix(system, system.state(z, v, x), lam, values, factor, beta, gamma, not statics)
    h, eye = 1e-6, np.eye(n + k)
    numeric = np.array([(residual(h * e) - residual(-h * e)) / (2 * h) for e in eye]).T
    scale = np.abs(numeric).max(axis=1, keepdims=True)
    assert np.abs(analytic - numeric).max() / scale.max() < 2e-8          # measured 2.6e-9 of the row scale
    assert (np.abs(analytic - numeric) / scale).max() < 2e-8


def test_shortening_at_the_points_is_that_of_the_reported_nodes():
    system = build(read_model(FOUR_BAR).model, {})
    for body in system.bodies:
        at_nodes = np.array([body.point_geometric(arc) for arc in body.arc])
        assert np.abs(at_nodes - body.node_shortening).max() < 1e-12 * np.abs(at_nodes).max()
    z = system.reference() + 0.02 * np.random.default_rng(0).normal(size=system.n)
    nodal, _ = system.nodal(z[None])
    pts = system.points
    turned = pts.spread @ np.exp(1j * z[2 * system.nb:3 * system.nb])
    local = pts.local_at(z[3 * system.nb:], pts.shortened(z[3 * system.nb:]))
    e = pts.place @ z[:2 * system.nb].view(complex) + turned * local
    for (beam, element, x), k in pts._index.items():
        node = element + (x > 0)
        b = system.body_names[beam]
        assert abs(e[k] - complex(*nodal[b][0, 4 * node:4 * node + 2])) < 1e-14


def test_reference_conditions_and_paper_modes():
    ffr = get_engine("ffr")
    system = build(SliderCrank().mechanism(), ffr.run_options(SliderCrank(), {}))
    frames = {b.placed.name: (b.frame, b.modes) for b in system.bodies}
    assert frames == {"crank": (("clamped", 0), 3), "rod": (("supported", None), 5)}
    # the paper's modes are the option's defaults for the benchmarks' beams, not part of the mechanism
    assert ffr.run_options(SliderCrank(), {"modes": {"rod": 2}}) == {"modes": {"crank": 3, "rod": 2}}
    assert ffr.run_options(SliderCrank(), {"modes": 4}) == {"modes": 4}
    assert ffr.run_options(SliderCrank().mechanism(), {}) == {}
    pendulum = build(Pendulum().mechanism(), ffr.run_options(Pendulum(), {})).bodies[0]
    assert pendulum.frame == ("clamped", 0) and pendulum.modes == 10
    # clamped-free bending modes: none moves the pinned node, turns its slope or stretches the beam
    assert np.abs(pendulum.basis[[0, 1, 3]]).max() == 0.0 and np.abs(pendulum.basis[0::4]).max() < 1e-12
    assert np.allclose(pendulum.basis.T @ pendulum.mass_matrix @ pendulum.basis, np.eye(10), atol=1e-12)


def test_frequencies_linearised_about_rest_equal_the_reference_mesh():
    mech = Pendulum().mechanism()
    ffr = get_engine("ffr").frequencies(mech, 3, get_engine("ffr").run_options(Pendulum(), {}))   # 10 modes
    reference = get_engine("reference").frequencies(mech, 3)
    # measured 106.370, 344.759, 719.72 rad/s: 8e-8, 2.9e-6, 2.7e-5 from the reference mesh
    assert np.allclose(ffr, reference, rtol=1e-4, atol=0.0), (ffr, reference)


def test_geometric_stiffening_follows_the_ancf_pendulum(pendulum_runs):
    reference, geometric, _ = pendulum_runs
    peak = metrics.peak(reference["tip_deflection"])
    angle = metrics.max_difference(geometric[10]["angle"], reference["angle"])
    tip = metrics.max_difference(geometric[10]["tip_deflection"], reference["tip_deflection"]) / peak
    assert angle < 4e-4 and tip < 0.045, (angle, tip)          # measured 1.9e-4 rad, 2.1 % of peak
    assert geometric[10].info["small_deformation"]["within"]  # largest elastic rotation 0.021 rad


def test_linear_ffr_keeps_the_angle_but_loses_the_tip_deflection(pendulum_runs, capsys):
    reference, _, linear = pendulum_runs
    peak = metrics.peak(reference["tip_deflection"])
    angle = metrics.max_difference(linear["angle"], reference["angle"])
    tip = metrics.max_difference(linear["tip_deflection"], reference["tip_deflection"]) / peak
    with capsys.disabled():
        print(f"\nlinear FFR pendulum over 1 s: angle {angle:.2e} rad, tip deflection {100 * tip:.0f} % of peak")
    assert angle < 7e-3                                          # measured 3.3e-3 rad
    # no coupling of axial force and bending: the tip deflection drifts out of phase (measured 103 %)
    assert tip > 0.5


def test_agreement_converges_as_modes_are_added(pendulum_runs):
    reference, geometric, _ = pendulum_runs
    angle = {m: metrics.max_difference(r["angle"], reference["angle"]) for m, r in geometric.items()}
    tip = {m: metrics.max_difference(r["tip_deflection"], reference["tip_deflection"]) for m, r in geometric.items()}
    # measured 4.5e-4, 1.9e-4, 1.9e-4 rad and 12 %, 2.0 %, 2.1 % of peak: from 5 modes on the
    # difference is the formulation's, not the truncation's
    assert angle[2] > 2 * angle[5] and tip[2] > 3 * tip[10]
    assert abs(angle[10] - angle[5]) < 0.1 * angle[5] and abs(tip[10] - tip[5]) < 0.2 * tip[5]


def test_slider_crank_eq46_slider_position():
    spec = SliderCrank(moment="eq46")
    reference, ffr = run_cases([Case(spec, "reference"), Case(spec, "ffr")])
    assert metrics.max_difference(ffr["slider_x"], reference["slider_x"]) < 8e-5     # measured 3.8e-5 m
    assert ffr.info["small_deformation"]["within"]                                 # 0.037 rad


def test_step_differences_track_the_reference_engines_before_the_jump():
    # the nearest meaningful target to second order (see test_cross_validation.py): at 2, 1 and 0.5 ms
    spec = SliderCrank(moment="eq46")
    ffr, reference = (step_orders(e, spec, (2e-3, 1e-3, 5e-4), 0.7, ("crank_angle",))["crank_angle"]
                      for e in ("ffr", "reference"))
    assert ffr[0] >= 1.8 and reference[0] >= 1.8, (ffr, reference)   # 2 -> 1 -> 0.5 ms: measured 1.98, 2.00


def test_joint_rows_the_modes_cannot_violate_are_dropped():
    # a clamp fixes the slope's length, which no bending mode changes: that row is left out
    from conftest import clamped_beam
    mech = clamped_beam(Beam(1.0, elements=8, **STEEL), [PointForce(NodeRef("beam", -1), (0.0, -1.0))])
    assert build(mech, {"modes": 4}).points.redundant == 1 and build(mech, {"modes": 16}).points.redundant == 1


def test_a_soft_chain_says_it_is_outside_the_small_deformation_range():
    # a soft beam (E = 3.1e7 N/m^2) carrying a stiffer one, swinging down: one of the random pinned
    # chains on which the FFR parts from ANCF (docs/ffr.md), and says so
    upper = Beam(0.34, 1.11e-4, 1.03e-9, 7920.0, 3.1e7, 6)
    lower = Beam(0.47, 9.9e-5, 8.2e-10, 2740.0, 5.2e8, 8)
    tip = 0.34 * np.array([np.cos(0.42), np.sin(0.42)])
    chain = Mechanism(beams=(PlacedBeam("upper", upper, angle=0.42), PlacedBeam("lower", lower, start=tuple(tip),
                                                                                angle=-1.41)),
                      joints=(PinToGround(NodeRef("upper", 0)), Pin(NodeRef("upper", -1), NodeRef("lower", 0))),
                      gravity=(0.0, -9.81), outputs=(Coordinate("tip_x", NodeRef("lower", -1), 0),
                                                     Coordinate("tip_y", NodeRef("lower", -1), 1)))
    reference, ffr = run_cases([Case(chain, "reference", {"t_end": 0.5}), Case(chain, "ffr", {"t_end": 0.5})])
    small = ffr.info["small_deformation"]
    error = max(metrics.max_difference(ffr[o], reference[o]) / np.ptp(reference[o]) for o in ("tip_x", "tip_y"))
    assert error > 0.05, error                                 # measured 16 % of the coordinate's range
    assert not small["within"] and small["elastic_rotation"] > 0.3 and small["limit"] == 0.1   # 0.78 rad
    assert "OUTSIDE the range" in ffr.summary()


def test_a_run_that_fails_far_outside_the_range_says_so():
    with raises(SimulationError, "ffr", "small-deformation"):
        simulate(Pendulum(youngs_modulus=1e7), "ffr")


@pytest.mark.slow
def test_youngs_modulus_from_1e5_to_1e15_is_right_flagged_or_an_error():
    """At the default step: a SimulationError, a run that says it is outside its small-deformation
    range, or the documented agreement (with the reference engine at the same step; with the
    rigid pendulum from 1e11 on)."""
    outcomes = {}
    for exponent in range(5, 16):
        spec = Pendulum(youngs_modulus=10.0 ** exponent)
        try:
            ffr = simulate(spec, "ffr")
        except SimulationError:
            outcomes[exponent] = "error"
            continue
        if not ffr.info["small_deformation"]["within"]:
            outcomes[exponent] = "outside"
            continue
        reference = simulate(spec, "reference")
        assert metrics.max_difference(ffr["angle"], reference["angle"]) < 4e-4, exponent   # measured <= 1.9e-4 rad
        if exponent >= 11:
            rigid = rigid_pendulum_angle(ffr.times, spec.length, 9.81, spec.initial_angle)
            assert np.abs(ffr["angle"] - rigid).max() < 1e-4, exponent                      # measured <= 4.1e-5 rad
        outcomes[exponent] = "right"
    # measured: errors from 1e5 to 1e7, outside the range at 1e8, right from 1e9 on
    assert all(outcomes[e] == "right" for e in range(9, 16)) and outcomes[8] == "outside", outcomes


@pytest.mark.slow
def test_four_bar_against_the_ancf_solution_converged_in_mesh_and_step():
    """The four-bar (examples/four_bar.toml) against the reference engine at 40 elements a beam and
    1e-4 s (converged: 20 elements and 2e-4 s are within 1.9e-3 and 1.1e-3 of the deflection's
    peak).  The targets of 5 % (deflection) and 1e-3 (crank angle) of peak are out of reach: the
    coupler and rocker bend up to 0.28 rad, beyond the linear modes' range, and the FFR's
    difference is converged in modes (docs/ffr.md)."""
    model = read_model(FOUR_BAR).model
    beams = tuple(PlacedBeam(b.name, Beam(b.beam.length, b.beam.area, b.beam.second_moment_of_area, b.beam.density,
                                          b.beam.youngs_modulus, 40), b.start, b.angle) for b in model.beams)
    fine = Mechanism(beams=beams, joints=model.joints, loads=model.loads, gravity=model.gravity, outputs=model.outputs)
    converged, ffr, two = run_cases([Case(fine, "reference", {"t_end": 1.0, "step": 1e-4}),
                                     Case(model, "ffr", {"t_end": 1.0}),
                                     Case(model, "ffr", {"t_end": 1.0, "options": {"modes": 2}})])
    error = {name: metrics.max_difference(r[name], converged[name]) / metrics.peak(converged[name])
             for r in (ffr,) for name in ("crank_angle", "coupler_deflection")}
    assert error["crank_angle"] < 5.2e-3 and error["coupler_deflection"] < 0.25, error   # measured 2.6e-3, 0.125
    assert abs(metrics.max_difference(two["coupler_deflection"], converged["coupler_deflection"])
               / metrics.peak(converged["coupler_deflection"]) - error["coupler_deflection"]) < 0.05   # 0.107
    assert not ffr.info["small_deformation"]["within"]                                  # 0.28 rad


@pytest.mark.parametrize("options, facts", [
    ({"modes": 0}, ("modes", 0)), ({"modes": 42}, ("modes", 42)), ({"modes": {"rodd": 2}}, ("modes", "rodd")),
    ({"stiffening": "nonlinear"}, ("stiffening", "nonlinear")),
    ({"max_newton_iterations": 0}, ("max_newton_iterations", 0)),
])
def test_bad_options_are_rejected_before_solving(options, facts):
    spec = Pendulum() if "rodd" not in str(options) else SliderCrank()
    with raises(BadInput, *facts):
        simulate(spec, "ffr", t_end=0.01, options=options)


def test_cli_option_runs_the_linear_ffr(in_tmp, capsys):
    assert main(["run", "pendulum", "--engine", "ffr", "--option", "stiffening=none", "--option", "modes=5",
                 "--t-end", "0.05", "--output", "p.csv"]) == 0
    lines = (in_tmp / "p.csv").read_text().splitlines()
    assert lines[0] == "time,angle,tip_deflection" and len(lines) == 52
    import json
    record = json.loads((in_tmp / "p.csv.json").read_text())
    assert record["small_deformation"]["within"] and record["small_deformation"]["limit"] == 0.1
    assert main(["run", "slider-crank", "--engine", "ffr", "--option", "modes.rod=3", "--t-end", "0.01"]) == 0
    assert "small deformation: within the range" in capsys.readouterr().out
    assert main(["run", "pendulum", "--engine", "ffr", "--option", "stifening=none"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: "), err
    assert_names(err[0], "option", "stifening", "modes", "stiffening", "max_newton_iterations")
