"""Every run says what it is worth: against the shipped converged solution of its problem, or
estimated from the run repeated at half the step and on a finer discretisation."""
import json

import numpy as np
import pytest

from ancf_models import Pendulum, simulate
from ancf_models.accuracy.estimate import problem, with_estimate
from ancf_models.engines import engine_profile, simulation
from ancf_models.engines.ffr_engine.system import available_modes
from ancf_models.errors import BadInput, SimulationError
from ancf_models.model.mechanism_files import read_model
from ancf_models.problems.ladders import FOUR_BAR
from ancf_models.result import FLAG_RELATIVE, HOW_TO_ESTIMATE, statement
from ancf_models.settings import run_settings

from messages import assert_names


def test_a_run_without_an_estimate_says_so():
    """No estimate and no converged solution: the summary says how to ask for one, beside the indicator."""
    result = simulate(Pendulum(youngs_modulus=2e9, elements=2), t_end=0.02)   # no converged solution covers it
    assert result.errors["indicated"] and HOW_TO_ESTIMATE in result.summary()


def test_the_estimate_lies_near_the_error_against_a_much_finer_run():
    """Pendulum of 2 elements over 0.1 s at h = 2 ms: the estimated error of each output within a factor
    3 of its error against the same pendulum on 16 elements at h = 0.125 ms."""
    spec = Pendulum(elements=2)
    result = simulate(spec, t_end=0.1, step=2e-3, sample=2e-3, estimate_error=True)
    truth = simulate(Pendulum(elements=16), t_end=0.1, step=1.25e-4, sample=2e-3)
    errors = result.errors["outputs"]
    for name in result.outputs:
        actual = np.abs(result[name] - truth[name]).max()
        e = errors[name]
        assert e["error"] == pytest.approx(e["time_part"] + e["mesh_part"], rel=0.5)
        assert actual / 3 <= e["error"] <= 3 * actual, (name, e, actual)
    assert result.errors["cost"] > 0 and "estimated" in result.errors["source"]
    assert "time part" in result.summary() and "mesh part" in result.summary()


def test_an_estimate_of_a_case_with_a_converged_solution_states_the_errors_against_it_first():
    """Where the truth is known the estimate is read against it: the errors against the converged
    solution (those of the same run without an estimate) beside the estimate, under
    ``errors["converged"]``, and stated first in the summary."""
    kwargs = {"t_end": 0.1, "step": 2e-3, "sample": 2e-3}
    result = simulate(Pendulum(elements=2), estimate_error=True, **kwargs)
    plain = simulate(Pendulum(elements=2), **kwargs)
    assert "estimated" in result.errors["source"] and "time_part" in result.errors["outputs"]["angle"]
    assert result.errors["converged"]["outputs"] == plain.errors["outputs"]
    assert result.errors["converged"]["case"] == "pendulum"
    lines = result.summary().splitlines()
    against = lines.index("accuracy, against the converged solution of pendulum:")
    estimated = next(i for i, line in enumerate(lines) if line.startswith("accuracy, estimated"))
    assert against < estimated and "converged error bar" in lines[against + 1]
    no_case = simulate(Pendulum(youngs_modulus=2e9, elements=2), estimate_error=True, t_end=0.02)
    assert "converged" not in no_case.errors


def test_the_ffr_estimate_doubles_its_modes():
    from ancf_models.engines import engine_profile

    finer, options = engine_profile("ffr").refine(Pendulum(), {})        # the paper's 10 modes, doubled
    assert options == {"modes": {"beam": 20}} and finer.beams[0].beam.elements == 20
    _, options = engine_profile("ffr").refine(Pendulum().mechanism(), {"modes": {"beam": 3}})
    assert options == {"modes": {"beam": 6}}
    _, options = engine_profile("ffr").refine(Pendulum(), {"modes": 4})
    assert options == {"modes": {"beam": 8}}
    with pytest.warns(DeprecationWarning, match=r"options=\{'modes'"):
        deprecated = Pendulum(modes=3)
    assert engine_profile("ffr").refine(deprecated, {})[1] == {"modes": {"beam": 6}}


def test_an_estimate_is_recorded_beside_the_csv(in_tmp):
    from ancf_models.cli import main

    assert main(["run", "pendulum", "--t-end", "0.02", "--set", "elements=2", "--estimate-error",
                 "--output", "p.csv"]) == 0
    record = json.loads((in_tmp / "p.csv.json").read_text())
    assert set(record["errors"]["outputs"]) == {"angle", "tip_deflection"}
    assert record["errors"]["outputs"]["angle"]["time_part"] >= 0


def test_a_problem_is_its_mechanism_without_the_mesh():
    assert problem(Pendulum(elements=3).mechanism()) == problem(Pendulum(elements=40).mechanism())
    assert problem(Pendulum().mechanism()) != problem(Pendulum(youngs_modulus=2e9).mechanism())


def test_the_statement_flags_an_output_far_off():
    errors = {"source": "the converged solution of x", "case": "x",
              "outputs": {"a": {"error": 1.0, "relative": 2 * FLAG_RELATIVE, "bar": 1e-3, "time": 0.5},
                          "b": {"error": 1e-6, "relative": 1e-6, "bar": 1e-9, "time": 0.1}}}
    lines = statement(errors)
    assert "OFF BY MORE THAN" in lines[1] and "OFF BY" not in lines[2]


def test_the_ffr_refinement_keeps_to_the_modes_each_mesh_has():
    """The four-bar's crank (2 elements) has 4 bending modes, which its run keeps (of the default 8): its
    refinement doubles those 4 on 4 elements, not the default's 8 past the 8 such a mesh has; a beam whose
    finer mesh has fewer modes than twice the run's keeps all it has (the coupler's chord frame: 23 of 24)."""
    spec = read_model(FOUR_BAR).model
    finer, options = engine_profile("ffr").refine(spec, {})
    assert options["modes"] == {"crank": 8, "coupler": 16, "rocker": 16}
    finer, options = engine_profile("ffr").refine(spec, {"modes": {"coupler": 12}})
    assert options["modes"]["coupler"] == available_modes(finer)["coupler"] == 23


def test_the_ffr_estimate_of_the_four_bar_is_made():
    result = simulate(read_model(FOUR_BAR).model, "ffr", t_end=0.01, estimate_error=True)
    assert set(result.errors["outputs"]) == set(result.outputs), result.errors


class _FailingOn:
    """The plain run that fails (a SimulationError, as a diverging Newton does; or ``refused``, a
    BadInput of the engine's checks) on a pendulum mesh of ``elements`` elements at any of ``steps``
    (a class: the estimate's pool pickles it)."""

    def __init__(self, elements: int, steps: tuple, refused: bool = False):
        self.elements, self.steps, self.refused = elements, steps, refused

    def __call__(self, mech, engine, settings, outputs):
        if mech.beams[0].beam.elements == self.elements and settings.step in self.steps:
            if self.refused:
                raise BadInput("modes: must lie in 1 .. 8, got 16 (this test's)")
            raise SimulationError(engine, 0.05, "Newton did not converge (this test's)")
        return simulation.run(mech, engine, settings, outputs)


def test_a_refinement_that_cannot_be_made_leaves_the_run_not_estimated():
    """600 elements refined twice pass the 1000 the package allows: the run is returned, not estimated."""
    result = simulate(Pendulum(elements=2), t_end=0.01)
    big = Pendulum(elements=600).mechanism()
    found = with_estimate(big, result, run_settings(big, t_end=0.01), list(result.outputs))
    assert found.errors["outputs"] == {} and np.array_equal(found["angle"], result["angle"])
    assert_names(found.errors["unavailable"], "elements", 1000, 1200)


def test_a_refined_run_the_engine_refuses_leaves_the_run_not_estimated():
    """An estimate never costs the run: a refined discretisation the engine refuses is said, not raised."""
    mech = Pendulum(elements=2).mechanism()
    result = simulate(mech, t_end=0.02, step=2e-3, sample=2e-3)
    settings = run_settings(mech, t_end=0.02, step=2e-3, sample=2e-3)
    found = with_estimate(mech, result, settings, list(result.outputs), _FailingOn(4, (2e-3,), refused=True))
    assert found.errors["outputs"] == {} and np.array_equal(found["angle"], result["angle"])
    assert_names(found.errors["unavailable"], "refined mesh", "modes", 16)


@pytest.mark.parametrize("fails, source", [((2e-3,), "refined mesh at half the step"),
                                            ((2e-3, 1e-3), "not estimated")])
def test_a_refined_run_that_fails_is_retried_at_half_the_step_or_said(fails, source):
    """The refined mesh fails at the run's step (a fine mesh's high modes after a jump): it is run
    at half the step and compared with the half-step run; failing there too, the errors say so."""
    from ancf_models.accuracy.estimate import with_estimate
    from ancf_models.settings import run_settings

    mech = Pendulum(elements=2).mechanism()
    result = simulate(mech, t_end=0.1, step=2e-3, sample=2e-3)
    settings = run_settings(mech, t_end=0.1, step=2e-3, sample=2e-3)
    found = with_estimate(mech, result, settings, list(result.outputs), _FailingOn(4, fails)).errors
    assert source in found["source"]
    if source == "not estimated":
        assert found["outputs"] == {} and "refined mesh failed" in found["unavailable"]
        assert "not estimated" in statement(found)[0]
    else:   # the size of the plain estimate (measured 1.31 and 1.27 times it)
        plain = simulate(mech, t_end=0.1, step=2e-3, sample=2e-3, estimate_error=True).errors["outputs"]
        for name, e in found["outputs"].items():
            assert e["error"] == pytest.approx(plain[name]["error"], rel=0.6), name


@pytest.mark.slow
def test_the_estimate_is_honest_on_a_subset_of_the_table():
    """The honesty criteria (:mod:`ancf_models.studies.estimate_honesty`) on the pendulum and eq. 45 at two
    settings against their shipped converged solutions: every resolved pair's estimate within a
    factor 3 of the true error (measured 1.04-1.58 times it), none below a third where large."""
    from ancf_models import SliderCrank
    from ancf_models.studies.estimate_honesty import FACTOR, Setting, Subject, measure, verdict

    settings = (Setting(1, 1e-3), Setting(2, 5e-4))
    pairs = measure([Subject("pendulum", Pendulum(), 1.0, 1e-3, settings, "exudyn", truth="pendulum"),
                     Subject("slider-crank-eq45", SliderCrank(), 1.2, 1e-3, settings, "exudyn",
                             truth="slider-crank-eq45")])
    found = verdict(pairs)
    assert found["pairs"] == 10 and found["resolved"] >= 8 and found["not_estimated"] == 0, found
    assert found["passed"] and all(1 / FACTOR <= p.ratio <= FACTOR for p in pairs if p.resolved), found


def test_the_ffrs_estimate_includes_its_model_error():
    """Refining the FFR's modes and step does not see what its linear modes leave out: its estimate also
    runs the mechanism on the reference engine (its profile's model_check) and counts the difference.  On
    the spin-up beam over 0-3 s the FFR's tip deflection is 1.28e-4 m from the converged solution; the
    estimate says 1.36e-4 m, of which 1.31e-4 m is the model part (without it: 5.5e-6 m, 23 times low)."""
    from ancf_models.accuracy.estimate import against_converged
    from ancf_models.problems.kane import SpinUpBeam

    assert engine_profile("ffr").model_check == "reference" and not engine_profile("exudyn").model_check
    result = simulate(SpinUpBeam(), "ffr", t_end=3.0, estimate_error=True)
    assert "reference engine for the model error" in result.errors["source"]
    actual = against_converged(SpinUpBeam().mechanism(), result)["outputs"]["tip_deflection"]["error"]
    estimated = result.errors["outputs"]["tip_deflection"]
    assert actual / 3 <= estimated["error"] <= 3 * actual
    assert estimated["model_part"] > 10 * (estimated["time_part"] + estimated["mesh_part"])
