"""The accuracy indicated from a run itself (:mod:`ancf_models.accuracy.indicator`): its time-step part."""
import dataclasses
import json
import math
import pathlib
import warnings

import numpy as np
import pytest

from ancf_models import BodyPoint, ClampToBody, NodeRef, Pendulum, RigidBody, SliderCrank, mechanism_of, simulate
from ancf_models.accuracy.indicator import STEP_CONSTANT, saturation_frequency, step_part, summed
from ancf_models.engines import engine_profile
from ancf_models.engines.reference_engine.stretch import chord_stretch
from ancf_models.model.mechanism_files import load_model
from ancf_models.problems.ladders import converge_case
from ancf_models.result import FLAG_RELATIVE, HOW_TO_ESTIMATE

#: The example mechanism files.
EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"


def test_a_sampled_sine_gives_the_trapezoidal_phase_error():
    """y = A sin(w t) stepped at h over T: the sum of h^3 |y'''| / 12, A (w h)^2 w T (2 / pi) / 12
    (the mean of |cos| is 2 / pi), within 1 %."""
    amplitude, w, h, span = 0.3, 40.0, 1e-3, 2.0
    t = np.arange(0.0, span + h / 2, h)
    expected = amplitude * (w * h) ** 2 * w * span * (2 / math.pi) * STEP_CONSTANT
    assert step_part(t, amplitude * np.sin(w * t), h) == pytest.approx(expected, rel=1e-2)


def test_sampling_every_fourth_step_indicates_the_same_step_error():
    """The same smooth output sampled every step or every 4th: the same indicator (within 3 %; 1.1 %
    measured, the fourth-order terms of the coarser differences)."""
    h, w = 1e-3, 25.0
    fine = np.arange(0.0, 1.0 + h / 2, h)
    coarse = fine[::4]
    assert step_part(coarse, np.sin(w * coarse), h) == pytest.approx(step_part(fine, np.sin(w * fine), h), rel=3e-2)


def test_a_kink_at_a_jump_of_a_law_is_left_out():
    """Two parabolas meeting with a kink at 0.5 s (a load switched there): their third differences
    vanish but across the kink; with the jump time given, nothing is indicated."""
    h = 1e-3
    t = np.arange(0.0, 1.0 + h / 2, h)
    y = np.where(t < 0.5, t ** 2, 0.25 + (t - 0.5) - 3 * (t - 0.5) ** 2)
    assert step_part(t, y, h) > 5e-7   # the kink's h^2 (2 + 6) / 12
    assert step_part(t, y, h, jump_times=(0.5,)) < 1e-12   # round-off of the parabolas alone


def test_a_mode_past_a_radian_of_phase_error_counts_twice_its_amplitude():
    """A slow swing plus a small fast mode whose phase error over the run, (w h)^2 w T / 12, is 41 rad:
    the fast mode contributes twice its (sampled) amplitude, not its sum (12 times more); the slow
    swing (4e-5 rad lost) its sum.  Within 1 %."""
    h, span = 1e-3, 2.0
    t = np.arange(0.0, span + h / 2, h)
    slow, fast = 2 * math.pi, 2 * math.pi * 100
    assert slow < saturation_frequency(h, span) < fast
    swing, ringing = np.sin(slow * t), 1e-3 * np.sin(fast * t)
    assert summed(t, ringing, h) > 10 * 2 * np.abs(ringing).max()
    expected = summed(t, swing, h) + 2 * np.abs(ringing).max()
    assert step_part(t, swing + ringing, h) == pytest.approx(expected, rel=1e-2)


def test_modes_within_a_radian_keep_their_whole_sum():
    """Every mode below the saturation frequency: the band split changes nothing."""
    h, span = 1e-3, 2.0
    t = np.arange(0.0, span + h / 2, h)
    y = np.sin(2 * math.pi * t) + 0.1 * np.sin(2 * math.pi * 5 * t + 0.3)
    assert step_part(t, y, h) == summed(t, y, h)


def test_values_near_the_doubles_largest_raise_no_warning():
    """An output swinging between -1.7e308 and 1.7e308 (its range overflows): an infinite step part
    and no overflow warning; one of range 2e307: finite, the band split made."""
    t = np.arange(0.0, 1.0005, 1e-3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert step_part(t, np.where(t < 0.5, -1.7e308, 1.7e308), 1e-3) == math.inf
        assert math.isfinite(step_part(t, 1e307 * np.sin(40 * t), 1e-3))


def test_the_indicator_is_capped_at_the_outputs_range():
    """Noise at every sample (a motion the step cannot follow): no more than the output's range."""
    t = np.arange(0.0, 1.0005, 1e-3)
    y = np.random.default_rng(3).uniform(-1.0, 1.0, len(t))
    assert step_part(t, y, 1e-3) == pytest.approx(y.max() - y.min())


def test_on_a_pendulum_the_indicator_lies_near_the_step_error():
    """The paper's pendulum on 2 elements over 0.2 s at h = 2 ms: each output's indicated step part
    within a factor 3 of its difference from the same mesh at h = 0.125 ms (the step error alone)."""
    spec = Pendulum(elements=2, youngs_modulus=2e9)   # no converged solution: the indicator is the errors
    run = simulate(spec, t_end=0.2, step=2e-3, sample=2e-3)
    fine = simulate(spec, t_end=0.2, step=1.25e-4, sample=2e-3)
    assert run.errors["indicated"]
    for name, e in run.errors["outputs"].items():
        actual = np.abs(run[name] - fine[name]).max()
        assert 1 / 3 <= e["step_part"] / actual <= 3, (name, e["step_part"], actual)


@pytest.mark.parametrize("engine", ["exudyn", "reference", "ffr"])
def test_every_engine_indicates_on_a_mechanism_file(engine):
    """A mechanism file (no converged solution) on every engine: the errors are the indicator's, one
    per output, finite, and the summary states them after how to ask for an estimate."""
    result = simulate(load_model(EXAMPLES / "rigid_crank.toml"), engine=engine, t_end=0.1)
    assert result.errors["indicated"] and set(result.errors["outputs"]) == set(result.outputs)
    assert all(math.isfinite(e["step_part"]) and e["step_part"] >= 0 for e in result.errors["outputs"].values())
    lengths_and_angles = {name for name in result.outputs if result.units[name] in ("m", "rad")}
    for part, by in (("mesh_part", "reference"), ("model_part", "ffr")):
        found = {name for name, e in result.errors["outputs"].items() if e[part] is not None}
        assert found == (lengths_and_angles if engine == by else set()), part
    lines = result.summary().splitlines()
    start = next(k for k, line in enumerate(lines) if HOW_TO_ESTIMATE in line)
    assert "time-step part" in lines[start + 1] and len(lines) == start + 2 + len(result.outputs)


def test_a_step_far_too_long_is_flagged_with_the_coupled_outputs():
    """The pendulum at h = 10 ms: the tip deflection's step part exceeds 10 % of its peak; the summary
    flags it and says that the other outputs may be as far off."""
    result = simulate(Pendulum(youngs_modulus=2e9), t_end=0.5, step=1e-2, sample=1e-2)
    tip = result.errors["outputs"]["tip_deflection"]
    assert tip["relative"] > FLAG_RELATIVE
    summary = result.summary()
    assert "OFF BY MORE THAN 10 % OF PEAK" in summary and "the others move with it" in summary


def test_estimates_and_comparisons_carry_the_indicator_for_the_record(tmp_path):
    """A named case's comparison with its converged solution and an estimate both keep the indicator
    under ``errors["indicator"]``; the record beside a CSV holds it."""
    compared = simulate(Pendulum(), t_end=0.2)
    assert "case" in compared.errors and set(compared.errors["indicator"]) == {"angle", "tip_deflection"}
    estimated = simulate(Pendulum(elements=2), t_end=0.05, estimate_error=True)
    assert "time_part" in estimated.errors["outputs"]["angle"] and "angle" in estimated.errors["indicator"]
    compared.write_csv(tmp_path / "p.csv")
    recorded = json.loads((tmp_path / "p.csv.json").read_text())
    assert recorded["errors"]["indicator"]["tip_deflection"]["step_part"] == pytest.approx(
        compared.errors["indicator"]["tip_deflection"]["step_part"])


def test_a_law_that_jumps_is_not_indicated_at_its_kink():
    """The slider-crank with eq. 46 (its moment cut at 0.7 s) keeps the windows across the cut out:
    the indicator equals that of the run's outputs with the jump given, whose sum leaves the cut's
    windows out."""
    spec = SliderCrank(moment="eq46")
    result = simulate(spec, t_end=0.8)
    jumps = mechanism_of(spec).jump_times()
    assert 0.7 in jumps
    for name, values in result.outputs.items():
        assert result.errors["indicator"][name]["step_part"] == step_part(result.times, values, result.step, jumps)
        assert summed(result.times, values, result.step, jumps) < summed(result.times, values, result.step)


def test_a_run_far_off_is_never_silent_with_rigid_parts():
    """The pendulum with a disc clamped at its tip (no converged solution) at h = 2 ms over 1 s: its tip
    deflection is more than 10 % of peak off the same mechanism on twice the elements at a 16th of the
    step (14.8 % measured); the indicator says so (26.6 %, within a factor 3) and the summary flags it."""
    pendulum = mechanism_of(Pendulum())
    tip = NodeRef("beam", pendulum.beams[0].beam.elements)
    disc = dataclasses.replace(pendulum, bodies=(RigidBody("disc", 1.0, 2e-3, position=(0.4, 0.0)),),
                               joints=pendulum.joints + (ClampToBody(tip, BodyPoint("disc")),))
    run = simulate(disc, t_end=1.0, step=2e-3, sample=2e-3)
    fine, _ = engine_profile("exudyn").refine(disc, {})
    truth = simulate(fine, t_end=1.0, step=2e-3 / 16, sample=2e-3)
    actual = np.abs(run["tip_deflection"] - truth["tip_deflection"]).max() / np.abs(truth["tip_deflection"]).max()
    indicated = run.errors["outputs"]["tip_deflection"]["relative"]
    assert actual > FLAG_RELATIVE and 1 / 3 <= indicated / actual <= 3, (actual, indicated)
    assert "OFF BY MORE THAN 10 % OF PEAK" in run.summary()


def test_too_few_samples_are_not_indicated(tmp_path):
    """Three samples (a run of two steps): nothing to indicate by; the summary says so, and the
    record is written (no NaN in it)."""
    result = simulate(Pendulum(youngs_modulus=2e9), t_end=0.002, sample=1e-3)
    assert all(e["step_part"] is None and e["relative"] is None for e in result.errors["outputs"].values())
    assert "step part not indicated (fewer than four evenly spaced samples" in result.summary()
    result.write_csv(tmp_path / "short.csv")
    assert json.loads((tmp_path / "short.csv.json").read_text())["errors"]["outputs"]["angle"]["step_part"] is None


def test_an_estimate_that_cannot_be_made_shows_the_indicator():
    """Asked for an estimate whose refinement cannot be made (600 elements twice pass the 1000
    allowed): the summary says why, then what the run indicates of itself."""
    result = simulate(Pendulum(elements=600, youngs_modulus=2e9), t_end=0.005, estimate_error=True)
    assert "unavailable" in result.errors and set(result.errors["indicator"]) == set(result.outputs)
    lines = result.summary().splitlines()
    head = next(k for k, line in enumerate(lines) if "not estimated: the finer discretisation" in line)
    assert lines[head + 1].startswith("indicated from the run itself") and "step part" in lines[head + 2]


def test_the_chord_stretch_of_a_circular_arc():
    """The pendulum's beam (10 elements of l = 0.04 m) laid on an arc of radius R: every element's
    slopes make +-a = l / 2R with its chord, its chord-frame strain leaves out 1/2 (sin a (1 - 2 xi))^2,
    and the stretch is 10 l sin^2 a / 6; twice the elements, a quarter."""
    pendulum = mechanism_of(Pendulum())
    radius = 0.5
    for elements in (10, 20):
        mech = mechanism_of(Pendulum(elements=elements))
        beam = mech.beams[0].beam
        arc = np.linspace(0.0, beam.length, elements + 1) / radius
        nodes = np.array([[[radius * math.sin(p), radius * (1 - math.cos(p)), math.cos(p), math.sin(p)] for p in arc]])
        half = beam.element_length / (2 * radius)
        found = chord_stretch(mech, {"beam": nodes}, np.array([0.0]))
        assert found["stretch"] == pytest.approx(elements * beam.element_length * math.sin(half) ** 2 / 6, rel=1e-12)
        assert found["lever"] == beam.length == pendulum.beams[0].beam.length


def test_the_reference_engine_indicates_its_mesh_part():
    """Eq. 45 on the paper's element at its defaults, whose error is mostly its mesh's: the indicator
    (step part plus chord stretch) within a factor 3 of the error against the converged solution on
    every output (0.41-0.86 measured); the step part alone 7-11x low.  Exudyn's cable indicates no
    chord stretch."""
    result = simulate(SliderCrank(), engine="reference")
    assert result.errors["case"] == "slider-crank-eq45"
    for name, true in result.errors["outputs"].items():
        indicated = result.errors["indicator"][name]
        assert indicated["mesh_part"] > 0
        assert 1 / 3 <= indicated["relative"] / true["relative"] <= 3, (name, indicated, true)
        peak = indicated["error"] / indicated["relative"]
        assert indicated["step_part"] / peak < true["relative"] / 6, name
    cable = simulate(SliderCrank(), t_end=0.2)
    assert all(e["mesh_part"] is None for e in cable.errors["indicator"].values())


def test_the_ffr_indicates_its_shortening():
    """The FFR's model part: the shortening theta^2 L / 6 of its beam at its largest elastic rotation,
    whole in the tip deflection (m), over the beam's length in the angle (rad)."""
    result = simulate(Pendulum(), engine="ffr", t_end=0.3)
    small, shortening = result.info["small_deformation"], result.info["shortening"]
    length = mechanism_of(Pendulum()).beams[0].beam.length
    assert shortening["shortening"] == pytest.approx(small["elastic_rotation"] ** 2 * length / 6, rel=1e-12)
    assert shortening["lever"] == length and shortening["beam"] == small["beam"] == "beam"
    indicated = result.errors["indicator"]
    assert indicated["tip_deflection"]["model_part"] == shortening["shortening"]
    assert indicated["angle"]["model_part"] == pytest.approx(shortening["shortening"] / length, rel=1e-15)


def test_inside_its_range_the_ffr_indicates_its_model_error():
    """Eq. 45 with a slider block on the FFR (largest elastic rotation 0.043 rad, inside its range),
    whose error against the converged solution is mostly its model error: with its shortening the
    indicator is 1.2-3.0x the true error on every output (measured), without it 16-80x low."""
    case = converge_case("slider-crank-eq45-slider-mass")
    result = simulate(case.specification(), engine="ffr", t_end=case.t_end, sample=case.sample)
    assert result.info["small_deformation"]["within"] and result.errors["case"] == case.name
    for name, true in result.errors["outputs"].items():
        indicated = result.errors["indicator"][name]
        assert 1 / 3 <= indicated["relative"] / true["relative"] <= 6, (name, indicated, true)
        step_alone = indicated["step_part"] / (indicated["error"] / indicated["relative"])
        assert step_alone < true["relative"] / 8, name


@pytest.mark.slow
def test_the_calibration_holds_on_a_subset():
    """docs/honesty.md's calibration (:mod:`ancf_models.studies.indicator_calibration`) on the pendulum,
    eq. 45 with a slider block and the third random pendulum with rigid parts, at their default steps
    on the three engines: 21 pairs, the indicator within a factor 3 of the estimate in 20 of them
    (measured); here in all but 3, and no run off by more than 10 % of peak left silent."""
    from ancf_models.studies import indicator_calibration as calibration

    draws = [found for found in calibration.rigid_parts() if found[0].startswith("random draw 3")]
    rows = calibration.measure(cases=("pendulum", "slider-crank-eq45-slider-mass"), factors=(1.0,),
                               mechanisms=draws, log=lambda line: None)
    found = calibration.tally(rows)
    assert found["pairs"] == 21 and found["near_estimate"] >= 18 and found["silent"] == 0, found
