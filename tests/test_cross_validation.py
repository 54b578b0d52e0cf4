"""The engines against the reference engine on the named cases; the two ANCF engines' mesh
studies, frequencies and strain energies against each other."""
import numpy as np
import pytest

from ancf_models import Pendulum, SliderCrank
from ancf_models.accuracy import metrics
from ancf_models.engines import engine_profile, get_engine
from ancf_models.model.specification import mechanism_of
from ancf_models.problems.cases import CASES
from ancf_models.reports.validation import format_table
from ancf_models.studies import validate
from ancf_models.studies.formulations import cantilever_study, pendulum_mesh_study
from conftest import FREE_BEAM, free_beam_strained, step_orders
from messages import assert_names

#: The two ANCF engines: Exudyn's cable element and the paper's own (eq. 14).
ANCF_ENGINES = ("exudyn", "reference")


def _with_rigid_parts(case) -> bool:
    mech = mechanism_of(case.spec)
    return bool(mech.bodies or mech.point_masses)


#: The cases with rigid parts are validated in the full tier (their exact-answer tests,
#: tests/test_rigid_contract.py, run in the everyday tier on every engine).
RIGID_CASES = tuple(c for c in CASES if _with_rigid_parts(c))
#: The cases validated in the everyday tier: the pendulum and the slider-crank under eq. 45.  The
#: slider-crank under eq. 46 (its jump: tests/test_ffr_engine.py, and the slider's dead centres of
#: tests/test_engine_contract.py on every engine, in the everyday tier) and the spin-up beam
#: (tests/test_spin_up_beam.py) are validated in the full tier, as are the cases with rigid parts.
EVERYDAY_CASES = ("pendulum", "slider-crank-eq45")


def test_eq45_is_validated_over_a_shorter_span_than_it_is_converged_and_benchmarked():
    """eq. 45's engines are compared at their default settings over 0-1.2 s (later they part at the
    paper's mesh by about 1 % of peak); its converged solution and benchmark cover 0-2 s; a
    validated span outside (0, t_end) is refused, naming it."""
    from ancf_models.problems.cases import NamedCase, case

    eq45 = case("slider-crank-eq45")
    assert (eq45.t_end, eq45.validation_t_end) == (2.0, 1.2) == (eq45.spec.default_t_end, 1.2)
    assert validate.plan([eq45])[0].settings["t_end"] == 1.2
    assert case("pendulum").validation_t_end == case("pendulum").t_end
    for bad in (0.0, 2.0, 3.0):
        with pytest.raises(ValueError) as caught:
            NamedCase("x", eq45.spec, 2.0, validated_to=bad)
        assert_names(str(caught.value), "validated_to", bad, "t_end")


def _flexible_cases(config) -> tuple:
    """The cases without rigid parts that the tier validates."""
    full = config.getoption("--full")
    return tuple(c for c in CASES if c not in RIGID_CASES and (full or c.name in EVERYDAY_CASES))


@pytest.fixture(scope="module")
def validation_runs(request):
    return validate.measure(_flexible_cases(request.config))


@pytest.fixture(scope="module")
def rigid_validation_runs():
    return validate.measure(RIGID_CASES)


@pytest.mark.parametrize("case", [pytest.param(c, id=c.name,
                                               marks=[] if c.name in EVERYDAY_CASES else [pytest.mark.slow])
                                  for c in CASES])
def test_engines_agree_on_the_named_cases(request, case):
    runs = request.getfixturevalue("rigid_validation_runs" if case in RIGID_CASES else "validation_runs")
    (case, results), = [(c, r) for c, r in runs if c == case]
    assert validate.engines() == ("reference", "exudyn", "ffr")
    assert tuple(results) == validate.engines_for(case)                  # those whose profile runs the case
    assert all(r.engine == name for name, r in results.items())
    rows = validate.analyse([(case, results)])
    assert [(r.engine, r.output) for r in rows] == [(e, o) for e in tuple(results)[1:]
                                                    for o in validate.tolerances(e, case)]
    failed = [(r.engine, r.output, r.max_difference, r.allowed) for r in rows if not r.passed]
    assert not failed, failed


def test_validation_table_gives_allowed_values_and_what_it_leaves_out(validation_runs):
    """Every row's difference and allowed value in the output's unit and the share used; every output of the
    package's engines is compared, and one an engine's profile gives no tolerance is listed as not compared."""
    rows = validate.analyse(validation_runs)
    assert validate.not_compared(validation_runs) == [          # only the cases an engine does not run
        validate.Skipped(c.name, e, "every output", f"not run: {validate.outside(e, c).reason}")
        for c, _ in validation_runs for e in validate.engines() if validate.outside(e, c)]
    case, results = validation_runs[0]
    untolerant = {case.name: {"angle": engine_profile("exudyn").tolerances[case.name]["angle"]}}
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(validate, "tolerances", lambda engine, c: untolerant[c.name])
        skipped = validate.not_compared([(case, results)])
    assert [(s.engine, s.output) for s in skipped] == [("exudyn", "tip_deflection"), ("ffr", "tip_deflection")]
    lines = format_table(rows, skipped).splitlines()
    table = [line for line in lines if not line.startswith(("of peak:", "used:"))]     # the note beneath
    assert len(table) == 2 + len(rows) + len(skipped) and "of peak" in lines[-2]
    for row, line in zip(rows, table[2:]):
        fields = line.split()
        assert fields[:3] == [row.benchmark, row.engine, row.output] and fields[4] == row.unit, line
        for column, cell in (("engine", row.engine), ("unit", row.unit), ("tolerance", row.tolerance.describe())):
            assert line[lines[0].index(column):].startswith(cell), (column, line)     # the columns line up
        assert float(fields[3]) == pytest.approx(row.max_difference, rel=6e-3)
        assert fields[5:7] == [f"{100 * row.ratio:.2g}", "%"]                          # % of peak
        assert float(fields[7]) == pytest.approx(row.allowed, rel=6e-3) and fields[8] == f"{100 * row.used:.0f}%"
    assert_names(table[-1], "pendulum", "ffr", "tip_deflection", "tolerance")     # the one not compared


def test_an_engine_outside_its_range_is_not_run_and_says_why():
    """The FFR's profile declares the very flexible pendulum outside its linear modes' range: validate
    plans no FFR run of it and lists it as not run, with that reason."""
    case = next(c for c in CASES if c.name == "flexible-pendulum")
    assert validate.engines_for(case) == ("reference", "exudyn")
    assert [c.label for c in validate.plan((case,))] == ["flexible-pendulum reference", "flexible-pendulum exudyn"]
    skipped, = validate.not_compared([(case, {})])
    assert (skipped.engine, skipped.output) == ("ffr", "every output")
    assert_names(skipped.reason, "not run", "small-deformation range")


@pytest.mark.slow   # a mesh study of three runs per engine (every tier: the engines' own mesh convergence, test_engine_contract)
def test_difference_shrinks_with_the_pendulum_mesh():
    data = pendulum_mesh_study(counts=(5, 10, 20))
    for name in ("angle", "tip_deflection"):
        assert np.all(np.diff(data[name]) < 0), (name, data[name])
        assert metrics.fitted_rate(data["elements"], data[name]) > 1.8      # measured 2.1-2.2
    # at 20 elements the tip deflections agree within 0.5 % of the peak (measured 0.17 %)
    assert data["tip_deflection"][-1] < 0.005 * data["tip_deflection_peak"][-1]


def test_cantilever_study_both_engines_approach_the_elastica():
    data = cantilever_study(counts=(8, 16, 32))
    assert np.allclose(data["load_parameter"], np.arange(1, 11))
    worst = data["reference"].max(axis=1)
    assert np.all(np.diff(worst) < 0), worst                      # measured 4.7e-2, 6.6e-3, 5.7e-4
    assert worst[-1] < 1e-3
    # Exudyn's extensible cable is closer at every mesh (measured 1.5e-3, 5.1e-5, 6.5e-5)
    assert np.all(data["exudyn"].max(axis=1) < worst)


def test_bending_frequencies_of_the_engines_agree():
    mech = Pendulum().mechanism()
    exudyn, reference = (get_engine(name).frequencies(mech, 3) for name in ANCF_ENGINES)
    # the same Hermite element linearised: measured 1e-8 apart (each 1.7e-5 .. 7.1e-4 from Euler-Bernoulli)
    assert np.allclose(exudyn, reference, rtol=1e-6, atol=0.0), (exudyn, reference)


def test_strain_energies_of_the_elements_agree_for_small_strain():
    small = free_beam_strained()
    exudyn, reference = (get_engine(name).strain_energy(FREE_BEAM, small)[0] for name in ANCF_ENGINES)
    assert exudyn > 0 and reference == pytest.approx(exudyn, rel=1e-3)


# The undamped slider-crank before the eq. 46 jump: the ANCF engines' step error is dominated
# by the rigid motion's and converges at second order (measured 2.00, 1.96 on both).  The FFR
# engine integrates the rigid motion in its frame coordinates with a smaller error (its step
# differences are 0.80-0.93 of the reference engine's at 2, 1 and 0.5 ms), which then meets the
# phase error of the crank's unresolved vibration (about 1000 rad/s): its observed orders are
# 1.98 and 1.74 here, falling to 1.0-1.5 at finer steps (tests/test_ffr_engine.py).
@pytest.mark.parametrize("engine", ANCF_ENGINES)
def test_ancf_slider_crank_converges_at_second_order_before_the_jump(engine):
    orders = step_orders(engine, SliderCrank(moment="eq46"), (2e-3, 1e-3, 5e-4), 0.7, ("crank_angle", "slider_x"))
    assert all(o.min() >= 1.8 for o in orders.values()), orders
