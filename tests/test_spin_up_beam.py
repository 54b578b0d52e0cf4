"""Driven motion and the spin-up beam of Kane, Ryan & Banerjee (1987): the laws and their
exact derivatives, initial rigid motion, the engines against each other and against the
linear theory of a spinning beam, and linear FFR's divergence."""
import dataclasses
import math

import numpy as np
import pytest

from ancf_models import (
    Clamp,
    Constant,
    ExponentialRise,
    Linear,
    NodeRef,
    Piecewise,
    PointForce,
    RigidMotion,
    SimulationError,
    SpinUp,
    SpinUpBeam,
    simulate,
)
from ancf_models.accuracy import metrics
from ancf_models.errors import BadInput
from ancf_models.model.laws import SpinUpRamp, breakpoints, evaluate, piece_at
from ancf_models.problems.exact import spinning_bar_tip_stretch, spinning_cantilever_frequency
from ancf_models.studies.sweeps import Case, run_cases
from messages import raises

ANCF_ENGINES = ("exudyn", "reference")


# ---------------------------------------------------------------- laws
@pytest.mark.parametrize("law", [SpinUp(6.0, 15.0), Linear(2.0, 0.5), ExponentialRise(0.01, 0.167), Constant(3.0),
                                 SpinUpRamp(6.0, 15.0)])
def test_law_derivatives_are_exact(law):
    t = np.linspace(0.1, 19.9, 40001)
    dt = t[1] - t[0]
    for order in (1, 2):
        numeric = np.gradient(evaluate(law, t, order - 1), dt)
        exact = evaluate(law, t, order)
        scale = max(1.0, np.abs(exact).max())
        inner = np.abs(numeric - exact)[5:-5]
        assert inner.max() < 1e-5 * scale, (law, order, inner.max())


def test_spin_up_law_is_smooth_at_its_end_and_rigid_without_a_ramp():
    law = SpinUp(6.0, 15.0)
    assert breakpoints(law) == (15.0,)
    before, after = piece_at(law, 14.0), piece_at(law, 16.0)
    for order in (0, 1, 2):
        assert before.expression(15.0, math, order) == pytest.approx(after.expression(15.0, math, order), abs=1e-12)
    assert float(evaluate(law, 20.0)) == pytest.approx(6.0 * (20.0 - 7.5))
    assert evaluate(SpinUp(6.0, 0.0), 2.0) == pytest.approx(12.0) and breakpoints(SpinUp(6.0, 0.0)) == ()


def test_driven_clamp_and_initial_motion_are_checked():
    with raises(BadInput, "angle", 0, 0.1):
        Clamp(NodeRef("beam", 0), angle=Linear(1.0, 0.1))
    with raises(BadInput, "Clamp.angle", "Constant", "float"):
        Clamp(NodeRef("beam", 0), angle=1.0)
    mech = SpinUpBeam(spin_up_time=0.0).mechanism()
    with raises(BadInput, "initial motion", "joints[0]"):
        dataclasses.replace(mech, initial_motion=RigidMotion(5.0))            # the hub turns at 6 rad/s
    with raises(BadInput, "initial motion", "joints[0]"):
        dataclasses.replace(mech, initial_motion=RigidMotion(6.0, center=(1.0, 0.0)))
    with raises(BadInput, "spin_up_time", -1.0):
        SpinUpBeam(spin_up_time=-1.0)


# ---------------------------------------------------------------- the benchmark
@pytest.fixture(scope="module")
def spin_up_runs():
    """The default spin-up beam (10 elements, h = 1e-2 s, 0-20 s) on every engine and variant,
    and the reference engine with 20 elements."""
    cases = [Case(SpinUpBeam(), e) for e in ANCF_ENGINES] + [Case(SpinUpBeam(), "ffr"),
                                                              Case(SpinUpBeam(elements=20), "reference")]
    return dict(zip(("exudyn", "reference", "ffr", "reference 20"), run_cases(cases)))


def test_ancf_engines_agree_on_the_spin_up_at_a_converged_mesh(spin_up_runs):
    reference = spin_up_runs["reference"]
    peak = metrics.peak(reference["tip_deflection"])
    assert 0.5 < peak < 0.65                        # Kane's beam lags by about 0.57 m (measured 0.575)
    difference = metrics.max_difference(spin_up_runs["exudyn"]["tip_deflection"], reference["tip_deflection"])
    assert difference < 0.008 * peak                # measured 0.40 % of peak
    mesh = metrics.max_difference(spin_up_runs["reference 20"]["tip_deflection"], reference["tip_deflection"])
    assert mesh < 0.008 * peak                      # 10 -> 20 elements: measured 0.31 % of peak
    assert reference["hub_angle"][-1] == pytest.approx(6.0 * (20.0 - 7.5), abs=1e-9)


def test_ffr_with_geometric_stiffening_follows_ancf(spin_up_runs):
    reference, ffr = spin_up_runs["reference"], spin_up_runs["ffr"]
    peak = metrics.peak(reference["tip_deflection"])
    assert metrics.max_difference(ffr["tip_deflection"], reference["tip_deflection"]) < 0.035 * peak   # 1.7 %


def test_linear_ffr_diverges_as_the_spin_passes_the_first_bending_frequency():
    with pytest.raises(SimulationError) as failure:
        simulate(SpinUpBeam(), "ffr", options={"stiffening": "none"})
    # measured: at t = 9.17 s; it passes 10 times the ANCF deflection at about 8.8 s, when the hub
    # spins at 4.0 rad/s (the first bending frequency is 3.8 rad/s)
    assert 8.0 < failure.value.time < 10.5 and "diverged" in failure.value.cause


# ---------------------------------------------------------------- against the linear theory
def test_constant_spin_stretches_the_bar_as_linear_theory_says():
    # Spinning rigidly at 6 rad/s from the start, unstretched: the start rings the beam's axial
    # mode (759 rad/s) and, through the Coriolis forces of the stretching, its bending mode.  A
    # strain-rate damping of 0.05 s (bending damping ratio 0.11) lets that ringing die out within
    # 10 s; the mean stretch after it is run at the spin-up's coarse step.
    spec = SpinUpBeam(spin_up_time=0.0, stiffness_damping=0.05)
    theory = spinning_bar_tip_stretch(spec.beam, spec.final_spin)
    for result in run_cases([Case(spec, e, {"step": spec.SPIN_UP_STEP}) for e in ANCF_ENGINES]):
        mean = np.mean(result["tip_axial_displacement"][result.times > 10.0])
        assert mean == pytest.approx(theory, rel=0.02), result.engine      # measured 0.06 % high


def _pulsed(spin):
    """The beam spinning at ``spin`` from the start, its tip struck by a 2 N pulse of 0.1 s."""
    mech = SpinUpBeam(final_spin=spin, spin_up_time=0.0).mechanism()
    pulse = PointForce(NodeRef("beam", -1), (0.0, 2.0), Piecewise((Constant(1.0), Constant(0.0)), (0.1,)))
    return dataclasses.replace(mech, loads=(pulse,))


SPINS = (0.0, 2.0, 4.0, 6.0)


@pytest.mark.slow
def test_in_plane_bending_frequency_follows_the_spinning_cantilever_theory():
    cases = [Case(_pulsed(spin), e, {"t_end": 20.0}) for e in ANCF_ENGINES for spin in SPINS]
    beam = SpinUpBeam().beam
    errors = {}
    for k, (case, result) in enumerate(zip(cases, run_cases(cases))):
        spin = SPINS[k % len(SPINS)]
        later = result.times > 0.5
        measured = metrics.dominant_frequency(result.times[later], result["tip_deflection"][later])
        errors[case.engine, spin] = measured / spinning_cantilever_frequency(beam, spin) - 1.0
    # measured -1.2e-4 .. -2.1e-3 (Exudyn), -1.2e-4 .. -6.6e-3 (reference, at 6 rad/s)
    assert max(abs(e) for e in errors.values()) < 0.01, errors


@pytest.mark.slow
@pytest.mark.parametrize("engine", ANCF_ENGINES)
def test_the_constant_spin_default_is_near_the_converged_motion_or_says_so(engine):
    """Started at constant spin, the default step (h = 1e-4 s) over the converged solution's 0-2 s:
    every output within 10 % of its converged peak or flagged in the summary; the tip deflection
    within 1 % (Exudyn, measured 0.45 %) and 8 % (reference: its mesh error on 10 elements, 3.9 %)."""
    from ancf_models.result import FLAG_RELATIVE

    result = simulate(SpinUpBeam(spin_up_time=0.0), engine, t_end=2.0)
    assert result.step == SpinUpBeam.CONSTANT_SPIN_STEP
    errors = result.errors["outputs"]
    assert set(errors) == set(result.outputs)
    lines = result.summary().splitlines()
    for name, e in errors.items():
        line = next(x for x in lines if x.strip().startswith(name) and "error" in x)
        assert e["relative"] <= FLAG_RELATIVE or "OFF BY MORE THAN" in line, (name, e)
    assert errors["tip_deflection"]["relative"] < (0.01 if engine == "exudyn" else 0.08)
