"""Success means right: from E = 1e5 to 1e15 N/m^2 at the default step, every run of the
pendulum, the slider-crank and the four-bar on both ANCF engines is right (against the
rigid-body limit, integrated independently, and against a tightly converged Newton) or a
SimulationError (docs/limits.md, "Newton's criterion").

The rigid-body limit itself is checked against the rigid pendulum's exact equation.
"""
import dataclasses
import os

import numpy as np
import pytest

from ancf_models import NodeRef, Pendulum, SliderCrank, simulate
from ancf_models.model.mechanism_files import read_model
from ancf_models.problems.exact import rigid_pendulum_angle
from ancf_models.problems.rigid import rigid_limit, rigid_outputs
from ancf_models.studies.sweeps import Case, run_tolerant

FOUR_BAR = os.path.join(os.path.dirname(__file__), os.pardir, "examples", "four_bar.toml")


def pendulum(e):
    return Pendulum(youngs_modulus=e)


def slider_crank(e):
    spec = SliderCrank()
    return SliderCrank(crank=dataclasses.replace(spec.crank, youngs_modulus=e),
                       rod=dataclasses.replace(spec.rod, youngs_modulus=e))


def four_bar(e):
    return read_model(FOUR_BAR, [f"beams.{name}.youngs_modulus={e!r}" for name in ("crank", "coupler", "rocker")])


#: model -> (specification at E, the angle compared, its largest difference from the rigid limit
#: over the model's whole run at the default step for E >= 1e12: about twice the measured)
MODELS = {"pendulum": (pendulum, "angle", 2e-4),            # measured 8.9e-5 rad (Exudyn), 9.1e-5 (reference)
          "slider-crank": (slider_crank, "crank_angle", 2e-3),   # 7.2e-4 (Exudyn), 9.8e-4 (reference)
          "four-bar": (four_bar, "crank_angle", 6e-3)}        # 3.0e-3 (Exudyn)


def _rigid_difference(spec, result, output):
    return np.abs(result[output] - rigid_outputs(spec.mechanism(), result.times)[output]).max()


def test_rigid_limit_is_the_rigid_pendulum():
    times = np.linspace(0.0, 0.5, 51)
    angle = rigid_outputs(pendulum(1e9).mechanism(), times)["angle"]
    assert np.abs(angle - rigid_pendulum_angle(times, 0.4)).max() < 1e-9      # measured 4e-11 rad


def test_rigid_limit_of_the_slider_crank_keeps_its_joints():
    mech = slider_crank(1e9).mechanism()
    q = rigid_limit(mech, np.linspace(0.0, 0.5, 6))
    crank_tip, rod_start, rod_end = (q[mech.node(ref)] for ref in (NodeRef("crank", -1), NodeRef("rod", 0),
                                                                   NodeRef("rod", -1)))
    assert np.abs(crank_tip[:, :2] - rod_start[:, :2]).max() < 1e-9
    assert np.abs(rod_end[:, 1]).max() < 1e-9                       # on the slider's guide
    assert np.abs(np.linalg.norm(rod_end[:, :2] - rod_start[:, :2], axis=1) - 0.304).max() < 1e-9


@pytest.mark.parametrize("model", ["pendulum", "four-bar"])
def test_exudyn_at_1e14_follows_the_rigid_limit(model):
    # The former criterion (newton_residual "force", jacobian_update "contraction") was 1.3e-2 rad (pendulum) and 1.1e-2 rad (four-bar) off
    # at 0.25 s and "succeeded"; the default is 1.6e-5 and 3.8e-6 rad off.
    make, output, _ = MODELS[model]
    spec = make(1e14)
    result = simulate(spec, t_end=0.25, sample=1e-2)
    assert _rigid_difference(spec, result, output) < {"pendulum": 4e-5, "four-bar": 1e-5}[model]


@pytest.mark.parametrize("model, e", [pytest.param("four-bar", 5.8e9, marks=pytest.mark.slow),   # as the slider-crank
                                      ("slider-crank", 2e9)])
def test_exudyn_auto_criterion_is_right_where_it_is_exudyns_own(model, e):
    # At h = 5e-4 s, near the largest axial element frequency at which "auto" is Exudyn's own
    # criterion (the four-bar 2.9e4 rad/s, the slider-crank's rod 2.2e4, of 3e4): its Newton error
    # (against the increment criterion converged to 1e-10) measured 2.6e-6 and 1.9e-6 rad, the
    # step's error (against h/4) 7.6e-4 and 1.6e-4 rad.
    make, output, _ = MODELS[model]
    spec = make(e)
    default = simulate(spec, step=5e-4, sample=1e-2)
    assert default.info["newton_criterion"] == ("force", "contraction")
    tight = simulate(spec, step=5e-4, sample=1e-2, newton_tolerance=1e-10,
                     options={"newton_residual": "increment", "jacobian_update": "step"})
    fine = simulate(spec, step=1.25e-4, sample=1e-2)
    newton = np.abs(default[output] - tight[output]).max()
    assert newton < 1e-5 and newton < 0.1 * np.abs(default[output] - fine[output]).max()


def test_reference_newton_error_is_far_below_the_step_error_on_a_very_stiff_beam():
    # Pendulum at E = 1e15 over 0.5 s: the default against Newton converged to 1e-10.  The
    # former criterion (relative to the step's change of the coordinates) left 4.4e-5 rad,
    # half the step's own error; relative to the accelerations, measured 8.4e-8 rad.
    spec = pendulum(1e15)
    default, tight = (simulate(spec, engine="reference", t_end=0.5, sample=1e-2, newton_tolerance=tol)
                      for tol in (None, 1e-10))
    assert np.abs(default["angle"] - tight["angle"]).max() < 2e-7


@pytest.mark.slow
@pytest.mark.parametrize("engine", ["exudyn", "reference"])
def test_stiffness_sweep_is_right_or_fails_loudly(engine):
    """E = 1e5 .. 1e15 on the three models: each run fails with a SimulationError, or its
    Newton error (against Newton converged to 1e-10 at the same step) is at most half its step
    error (against h/4), and from E = 1e12 it follows the rigid-body limit."""
    moduli = [10.0 ** k for k in range(5, 16)]
    keys, cases = [], []
    for model, (make, _, _) in MODELS.items():
        for e in moduli:
            for label, settings in (("default", {}), ("tight", {"newton_tolerance": 1e-10}),
                                    ("fine", {"step": 2.5e-4, "sample": 1e-3})):
                keys.append((model, e, label))
                cases.append(Case(make(e), engine, settings))
    outcomes = dict(zip(keys, run_tolerant(cases)))
    wrong = []
    for model, (make, output, bound) in MODELS.items():
        for e in moduli:
            default, tight, fine = (outcomes[model, e, label] for label in ("default", "tight", "fine"))
            if not default.ok:
                assert default.cause and default.time is not None
                continue
            values = default.result[output]
            if tight.ok and fine.ok:
                newton = np.abs(values - tight.result[output]).max()
                step = np.abs(values - fine.result[output]).max()
                if newton > 0.5 * step:
                    wrong.append(f"{model} E={e:g}: Newton error {newton:.2e}, step error {step:.2e}")
            if e >= 1e12:
                rigid = _rigid_difference(make(e), default.result, output)
                if rigid > bound:
                    wrong.append(f"{model} E={e:g}: {rigid:.2e} rad from the rigid limit")
    assert not wrong, wrong

