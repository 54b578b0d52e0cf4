"""``simulate(accuracy=...)``: on a benchmark's problem the cheapest measured setting (mesh and
step) whose error against the converged solution, plus that solution's error bar, meets the
request; on any other model the step and mesh refined until the error estimate meets it."""
import dataclasses
import math

import numpy as np
import pytest

from ancf_models import (
    Beam,
    Coordinate,
    Mechanism,
    NodeRef,
    Pendulum,
    Pin,
    PinToGround,
    PlacedBeam,
    SliderCrank,
    SpinUpBeam,
    simulate,
)
from ancf_models.accuracy import adaptive, converged
from ancf_models.accuracy.estimate import not_estimated
from ancf_models.accuracy.table import TABLE_COLUMNS, bounds, choose, read_table, settings_for_accuracy, table_case
from ancf_models.errors import BadInput
from ancf_models.problems.cases import CASES
from ancf_models.settings import DEFAULT_STEP
from messages import raises

OUTPUTS = ("angle", "tip_deflection")


def _table():
    """A made-up work-precision table of the pendulum: four settings (one on twice the mesh) and a
    failed one, each with its physical errors against a converged solution of bar 1e-6 of peak."""
    rows = []
    for label, mesh, step, time, error in (("fast", 1, 2e-3, 0.01, 1e-2), ("middle", 1, 1e-3, 0.02, 1e-3),
                                           ("fine", 2, 1e-3, 0.04, 1e-4), ("slow", 1, 1e-4, 0.2, 1e-5),
                                           ("failed", 1, 5e-4, 0.001, 0.0)):
        row = dict.fromkeys(TABLE_COLUMNS, math.nan)
        row.update({"benchmark": "pendulum", "engine": "exudyn", "family": "f", "label": label, "mesh": mesh,
                    "elements": str(10 * mesh), "modes": "", "step": step, "newton_tolerance": 1e-6, "options": {},
                    "status": "ok" if label != "failed" else "failed: x", "solve_time": time,
                    "max_physical_relative_error": error})
        for name, peak in zip(OUTPUTS, (3.0, 5e-3)):
            row.update({f"physical_error:{name}": error * peak, f"physical_bar:{name}": 1e-6 * peak,
                        f"converged_peak:{name}": peak})
        rows.append(row)
    return rows


def test_accuracy_picks_the_cheapest_setting_that_meets_it():
    """The cheapest measured setting whose physical error plus the converged bar meets it, on the
    run's grid, on its mesh."""
    pick = lambda accuracy, **kw: settings_for_accuracy(Pendulum(), accuracy, table=_table(), **kw)
    model, kwargs, info = pick(1.1e-2, sample=2e-3)
    assert kwargs == {"step": 2e-3, "newton_tolerance": 1e-6} and model == Pendulum()
    assert pick(1.1e-2)[1]["step"] == 1e-3          # 2e-3 does not divide the default 1 ms sample grid
    model, kwargs, info = pick(5e-4)
    assert info["chosen"] == "fine" and info["mesh"] == 2 and model.beams[0].beam.elements == 20
    assert info["error_bounds"]["angle"] == pytest.approx(1e-4 + 1e-6)
    assert pick(5e-5)[2]["chosen"] == "slow"
    _, kwargs, info = pick({"angle": 3.5e-3})       # absolute, in rad
    assert kwargs["step"] == 1e-3 and info["chosen"] == "middle" and not info["relative"]
    with raises(BadInput, "exudyn", "pendulum", 1e-7, 1e-6):    # the request and the converged bar it is under
        pick(1e-7)
    table = _table()
    table[2]["physical_bar:tip_deflection"] = 1.0     # the converged solution cannot vouch for "fine"
    assert settings_for_accuracy(Pendulum(), 5e-4, table=table)[2]["chosen"] == "slow"


def test_the_table_answers_only_for_a_benchmark_s_problem():
    """On any mesh of a benchmark's problem within its span; not on changed parameters, a longer
    span or an engine it did not measure with physical errors."""
    table = _table()
    assert table_case(Pendulum(elements=3), "exudyn", table=table).name == "pendulum"
    assert table_case(Pendulum().mechanism(), "exudyn", 0.5, table=table).name == "pendulum"
    assert table_case(Pendulum(youngs_modulus=2e9), "exudyn", table=table) is None
    assert table_case(Pendulum(), "exudyn", 2.0, table=table) is None
    assert table_case(Pendulum(), "reference", table=table) is None
    for row in table:
        row["max_physical_relative_error"] = math.nan   # measured before the converged solution was shipped
    assert table_case(Pendulum(), "exudyn", table=table) is None


@pytest.mark.parametrize("accuracy", [0, -1e-3, math.nan, math.inf, True, "1e-3", {}, {"angle": -1.0}])
def test_accuracy_rejects_bad_values(accuracy):
    """A bad ``accuracy`` is a BadInput naming it, before anything runs."""
    with raises(BadInput, "accuracy"):
        settings_for_accuracy(Pendulum(), accuracy, table=_table())
    with raises(BadInput, "accuracy"):
        simulate(Pendulum(youngs_modulus=2e9), accuracy=accuracy)


def test_accuracy_rejects_unknown_outputs_and_a_step():
    with raises(BadInput, "output", "slider_x", "angle", "tip_deflection"):
        settings_for_accuracy(Pendulum(), {"slider_x": 1e-3}, table=_table())
    with raises(BadInput, "step", "accuracy"):
        simulate(Pendulum(), step=1e-3, accuracy=1e-2)
    with raises(BadInput, "t_end", "default_t_end"):
        simulate(Pendulum().mechanism(), accuracy=1e-2)   # a bare mechanism has no default span


def test_simulate_with_accuracy_uses_the_shipped_table():
    """On eq. 45 (its converged solution shipped): the cheapest row of the shipped table meeting
    1e-3, run as measured; it meets every output against the converged solution."""
    table = read_table()
    accuracy = 1e-3
    result = simulate(SliderCrank(), t_end=0.3, accuracy=accuracy)
    info = result.info["accuracy"]
    assert info["method"] == "table" and all(e <= accuracy for e in info["error_bounds"].values())
    picked = choose(table, "slider-crank-eq45", "exudyn", dict.fromkeys(result.outputs, accuracy), True, 0.3, 1e-3)
    assert picked is not None and info["chosen"] == picked[0]["label"] and result.step == picked[1]
    on_grid = lambda r: "rtol" in r["options"] or abs(1e-3 / r["step"] - round(1e-3 / r["step"])) < 1e-9
    meeting = [r for r in table if r["benchmark"] == "slider-crank-eq45" and r["engine"] == "exudyn"
               and r["status"] == "ok" and on_grid(r) and max(bounds(r, result.outputs, True).values()) <= accuracy]
    assert info["measured_solve_time"] == min(r["solve_time"] for r in meeting)
    for name, e in result.errors["outputs"].items():
        assert e["relative"] + e["bar"] / converged.load("slider-crank-eq45").peak(name) <= accuracy


def test_the_shipped_tables_fixed_step_rows_cover_their_benchmarks_spans():
    """A row answers ``accuracy=`` over its benchmark's whole span (``table_case``), so it must have
    been measured over that span: a case's span changed without ``bench --write-table`` would serve
    settings whose errors were never measured at the end of the span."""
    spans = {c.name: c.t_end for c in CASES if c.benchmarked}
    rows = [r for r in read_table() if r["status"] == "ok" and "rtol" not in r["options"]]
    assert {r["benchmark"] for r in rows} == set(spans)
    short = {(r["benchmark"], r["label"], r["steps"] * r["step"]) for r in rows
             if not math.isclose(r["steps"] * r["step"], spans[r["benchmark"]], rel_tol=1e-9)}
    assert not short


def _meets(spec, name: str, accuracy: float, outputs=None, engine: str = "exudyn"):
    """``accuracy=`` on the named case ``name``'s problem ``spec`` over its span on ``engine`` meets
    every output (or ``outputs``) against the converged solution, by the table."""
    if name not in converged.names():
        pytest.skip(f"no converged solution of {name} is shipped yet")
    solution = converged.load(name)
    result = simulate(spec, engine, accuracy=accuracy, outputs=outputs)
    assert result.info["accuracy"]["method"] == "table"
    too_wide = []
    for output, e in result.errors["outputs"].items():
        bar = e["bar"] / solution.peak(output)
        if bar > accuracy / 2:   # the check needs the converged solution's bar well inside the request
            too_wide.append(f"{output} (bar {bar:.1e} of peak)")
            continue
        assert e["relative"] + bar <= accuracy, (output, e)
    if too_wide:
        pytest.skip(f"the converged solution's error bar does not allow checking {accuracy} on {', '.join(too_wide)}")
    return result


def test_accuracy_1e_3_on_eq45_over_its_default_span_meets_every_output_by_the_table():
    """eq. 45 over its model's default span, 0-2 s (the rod deformed most at the end): the table, not
    the estimates, answers 0.1 % of every output's peak, and the run meets it against the converged
    solution (whose bars are below 1e-5 of the peaks)."""
    assert SliderCrank().default_t_end == 2.0 == converged.load("slider-crank-eq45").times[-1]
    result = _meets(SliderCrank(), "slider-crank-eq45", 1e-3)
    assert result.times[-1] == 2.0


def _pendulum_meets(accuracy: float, outputs=None, engine: str = "exudyn"):
    """``accuracy=`` on the pendulum over its span on ``engine`` meets every output (or ``outputs``)."""
    return _meets(Pendulum(), "pendulum", accuracy, outputs, engine)


@pytest.mark.slow
def test_accuracy_1e_2_on_the_pendulum_meets_every_output():
    result = _pendulum_meets(1e-2)
    assert result.step < DEFAULT_STEP     # the default step leaves the tip deflection about 10 % of peak off


@pytest.mark.slow
def test_accuracy_1e_2_on_eq46_meets_every_output():
    """The paper's headline case served at 1 % of every output's peak: its converged solution's bars
    are within a fifth of that (the rod's mid-point's, the widest, 1.5e-3 of its peak: docs/accuracy.md),
    so no output is left unchecked."""
    solution = converged.load("slider-crank-eq46")
    assert all(solution.bars[o].max() / solution.peak(o) <= 2e-3 for o in solution.bars)
    _meets(SliderCrank(moment="eq46"), "slider-crank-eq46", 1e-2)


def test_accuracy_1e_2_on_eq46_is_served_by_the_table():
    """Chosen from the shipped table before running (the everyday tier: no run): a measured setting
    whose error against the converged solution plus its bar is within 1 % of every output's peak."""
    model, kwargs, info = settings_for_accuracy(SliderCrank(moment="eq46"), 1e-2)
    assert info["method"] == "table" and max(info["error_bounds"].values()) <= 1e-2
    assert kwargs["step"] > 0 and info["measured_solve_time"] > 0


@pytest.mark.slow
def test_accuracy_1e_3_on_the_spin_up_beam_meets_every_output_by_estimates():
    """The spin-up beam has no rows in the table (bench does not measure it): refined by estimates from
    its defaults (10 ms, which leave its tip 2.3e-3 of peak off), the run meets 0.1 % of every output's
    peak against the converged solution (bars 1e-5 and 2e-5 of the peaks: docs/accuracy.md)."""
    solution = converged.load("spin-up-beam")
    result = simulate(SpinUpBeam(), accuracy=1e-3)
    info = result.info["accuracy"]
    assert info["method"] == "estimated" and info["met"] and info["step"] < SpinUpBeam().default_step
    for output, e in solution.error_of(result).items():   # result.errors holds the estimates here
        assert e["relative"] + e["bar"] / solution.peak(output) <= 1e-3, (output, e)


def test_the_summary_says_what_was_asked_in_each_outputs_unit():
    """An absolute request is stated in its output's unit, with the chosen setting's measured bound."""
    result = simulate(Pendulum(), accuracy={"angle": 1e-3})
    bound = result.info["accuracy"]["error_bounds"]["angle"]
    assert bound <= 1e-3
    assert (f"accuracy asked: angle 0.001 rad; chosen from the table: {result.info['accuracy']['chosen']} on 10 "
            f"elements (measured within angle {bound:.2g} rad of the converged solution") in result.summary()


#: The nearest request to 1e-3 of peak on every output of the pendulum that a measured Exudyn
#: setting meets (20 elements at 31 us).
TIP_NEAREST = 2e-3


def test_accuracy_1e_3_on_the_pendulum_is_refused_on_exudyn_naming_the_best_setting_and_the_bar():
    """The tip deflection's converged solution is known to 5.8e-5 of its peak (docs/accuracy.md); no
    measured Exudyn setting comes within the rest of 1e-3 (its most accurate, 40 elements at 7.8 us,
    is about 1.1e-3 off, as its 80 elements are: its cable's continuum, not its mesh), so refused before
    running, naming the most accurate setting, the bar and the engine whose measured setting meets it,
    the paper's element (below)."""
    if "pendulum" not in converged.names():
        pytest.skip("no converged solution of the pendulum is shipped yet")
    solution = converged.load("pendulum")
    assert solution.bars["tip_deflection"].max() / solution.peak("tip_deflection") < 1e-4
    with raises(BadInput, "accuracy", 1e-3, "exudyn", "pendulum", "most accurate", "error bar",
                "engine 'reference' meet it"):
        simulate(Pendulum(), accuracy=1e-3)
    model, kwargs, info = settings_for_accuracy(Pendulum(), 1e-3, engine="reference")
    assert info["method"] == "table" and max(info["error_bounds"].values()) <= 1e-3 and info["mesh"] == 4


@pytest.mark.slow
def test_accuracy_1e_3_on_the_pendulum_is_met_on_the_papers_element():
    """The paper's element's 40 elements at 7.8 us meet 1e-3 of every output's peak against the converged
    solution, its bars within a twentieth of the request."""
    result = _pendulum_meets(1e-3, engine="reference")
    assert result.info["accuracy"]["mesh"] == 4


@pytest.mark.slow
def test_accuracy_1e_3_on_the_pendulum_angle_and_the_nearest_tip_deflection_meet_them():
    """The nearest checkable requests to 1e-3 on every output: 1e-3 of peak on the angle alone, and
    TIP_NEAREST of peak on both outputs."""
    angle = _pendulum_meets(1e-3, outputs=["angle"])
    both = _pendulum_meets(TIP_NEAREST)
    assert both.info["accuracy"]["mesh"] >= 2 and angle.info["accuracy"]["mesh"] >= 1


def _double_pendulum(elements: int = 4) -> Mechanism:
    """The README's double pendulum."""
    beam = Beam(length=0.3, area=1e-4, second_moment_of_area=8.3e-10, density=7850.0, youngs_modulus=2.1e11,
                elements=elements)
    return Mechanism(beams=(PlacedBeam("upper", beam), PlacedBeam("lower", beam, start=(0.3, 0.0))),
                     joints=(PinToGround(NodeRef("upper", 0)), Pin(NodeRef("upper", -1), NodeRef("lower", 0))),
                     gravity=(0.0, -9.81), outputs=(Coordinate("tip_y", NodeRef("lower", -1), axis=1),))


@pytest.mark.slow
@pytest.mark.parametrize("accuracy", [1e-2, 1e-5])
def test_accuracy_on_the_readme_double_pendulum_meets_a_much_finer_run(accuracy):
    """No table covers it: refined from the defaults until the estimate meets the request (at 1e-2
    the defaults do; at 1e-5 the step must shrink); the run lies within it of the same pendulum on
    four times the elements at a sixteenth of the step."""
    result = simulate(_double_pendulum(), t_end=0.5, accuracy=accuracy)
    info = result.info["accuracy"]
    assert info["method"] == "estimated" and info["met"] and info["cost"] <= info["cost_limit"]
    finer = simulate(_double_pendulum(16), t_end=0.5, step=info["step"] / 16)
    error = np.abs(result["tip_y"] - finer["tip_y"]).max() / np.abs(finer["tip_y"]).max()
    assert error <= accuracy, (error, info)
    assert (len(info["tries"]) > 1) == (accuracy < 1e-4)


def test_accuracy_below_the_doubles_resolution_is_refused_before_running():
    """A fraction of the peaks below the doubles' relative resolution cannot be met or checked (found by
    the fuzz test: 2.2e-311 ended in an OverflowError): refused by name and range, no run made."""
    with raises(BadInput, "accuracy", "at least", "2.22e-16", "2.225e-311"):
        simulate(Pendulum(youngs_modulus=2e9, elements=2), t_end=0.01, accuracy=2.225e-311)


def test_an_absolute_accuracy_too_small_to_divide_by_ends_at_the_cost_limit():
    """An absolute limit so small that an error over it overflows (the smallest subnormal) needs
    refinement beyond any cost: AccuracyNotReached with the run attached, never an OverflowError."""
    with raises(adaptive.AccuracyNotReached, "accuracy", "cost limit") as caught:
        simulate(Pendulum(youngs_modulus=2e9, elements=2), t_end=0.01, sample=5e-3, accuracy={"angle": 5e-324})
    assert caught.value.result is not None and caught.value.tries


def test_accuracy_says_when_it_cannot_within_the_cost_limit(monkeypatch):
    """A request out of reach raises AccuracyNotReached (a ValueError) naming the best estimate, with
    that run attached."""
    monkeypatch.setattr(adaptive, "COST_LIMIT", 3.0)
    spec = Pendulum(youngs_modulus=2e9, elements=2)      # changed parameters: no table answers
    with raises(adaptive.AccuracyNotReached, 1e-9, "cost") as caught:
        simulate(spec, t_end=0.02, accuracy=1e-9)
    assert isinstance(caught.value, ValueError)
    assert caught.value.result.errors["outputs"]["angle"]["relative"] > 1e-9 and caught.value.tries


def test_accuracy_refined_past_its_first_try_meets_it():
    """The first setting's estimate misses the request, the next one meets it (measured 3.5 and 0.55 times
    the limit): the later tries' runs are recorded as the first's."""
    result = simulate(Pendulum(youngs_modulus=2e9, elements=2), t_end=0.05, accuracy=3e-2)
    info = result.info["accuracy"]
    assert info["met"] and len(info["tries"]) == 2 and result.run["accuracy"] == 3e-2


def test_accuracy_whose_estimate_cannot_be_made_is_refused_saying_why(monkeypatch):
    """A run whose estimate was not made cannot be checked: AccuracyNotReached naming the cause, with
    the run attached, never a KeyError."""
    def not_made(mechanism, result, settings, outputs):
        return dataclasses.replace(result, errors=not_estimated("the run on the refined mesh was refused (x)", 0.0))

    monkeypatch.setattr(adaptive, "with_estimate", not_made)
    with raises(adaptive.AccuracyNotReached, "accuracy", 1e-2, "refined mesh") as caught:
        simulate(Pendulum(youngs_modulus=2e9, elements=2), t_end=0.02, accuracy=1e-2)
    assert caught.value.result.errors["outputs"] == {}


class _Run:
    """A stand-in run with an error estimate: ``parts`` output -> (time part, mesh part), peak 1."""

    def __init__(self, parts, orders=(2.0, 2.0)):
        self.solve_time = 1.0
        self.errors = {"cost": 1.0, "outputs": {n: {"error": t + m, "relative": t + m, "time_part": t, "mesh_part": m,
                                                    "step_order": orders[0], "mesh_order": orders[1]}
                                                for n, (t, m) in parts.items()}}


def test_the_next_setting_brings_each_part_under_half_the_limit():
    """Halvings of the step and doublings of the mesh from the estimate's parts and orders; an order
    observed between two tries replaces a faster assumed one."""
    limits = {"a": 1e-3}
    assert adaptive._next([(0, 0, _Run({"a": (8e-3, 1e-4)}))], limits, True) == (2, 0)   # 8/16 = 0.5
    assert adaptive._next([(0, 0, _Run({"a": (1e-4, 3e-3)}))], limits, True) == (0, 2)
    assert adaptive._next([(0, 0, _Run({"a": (2e-3, 2e-3)}))], limits, True) == (1, 1)
    # the step halved twice and the time part only quartered: first order observed, two more halvings
    tries = [(0, 0, _Run({"a": (8e-3, 1e-4)})), (2, 0, _Run({"a": (2e-3, 1e-4)}))]
    assert adaptive._next(tries, limits, True) == (4, 0)
