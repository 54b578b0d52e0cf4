"""The floor of a step (ancf_models.studies.bench.floor, the engines' counts of ancf_models.engines.arithmetic):
the counts against hand-computed values on one element, their growth with the problem's size, the counters of a
run, the bench's columns, bad input."""
import dataclasses
import json
import pathlib

import pytest

from ancf_models import Pendulum, simulate
from ancf_models.engines import arithmetic
from ancf_models.engines.base import Engine
from ancf_models.engines.exudyn_engine.arithmetic import cable_flops
from ancf_models.engines.ffr_engine.arithmetic import body_flops
from ancf_models.model.mechanism_files import read_model
from ancf_models.problems.cases import case as named_case
from ancf_models.reports.bench import FLOOR_COLUMNS, floor_lines
from ancf_models.studies.bench import floor
from ancf_models.studies.bench.analyse import same_step_row
from ancf_models.studies.bench.measure import Task
from messages import raises


@pytest.fixture(scope="module")
def one_element():
    """Each engine's run of the pendulum on one element (the FFR with one mode), three steps."""
    return {engine: simulate(Pendulum(elements=1), engine, t_end=0.003, options=options)
            for engine, options in (("exudyn", {}), ("reference", {}), ("ffr", {"modes": 1}))}


def test_dense_and_band_lu_count_as_gaussian_elimination():
    # dense n x n: 2/3 n^3 - 1/2 n^2 - 1/6 n; forward and back substitution 2 n^2 - n
    for n in (1, 2, 3, 8, 15):
        assert arithmetic.band_lu_flops(n, n - 1) == (4 * n**3 - 3 * n**2 - n) // 6
        assert arithmetic.band_substitution_flops(n, n - 1) == 2 * n * n - n
    assert arithmetic.band_lu_flops(3, 2) == 13                       # by hand: 2 + 2*2*2, 1 + 2*1*1, 0
    assert arithmetic.band_lu_flops(4, 1) == 9                        # tridiagonal: 3 pivots of 1 + 2
    assert arithmetic.band_lu_flops(30, 29) / arithmetic.band_lu_flops(15, 14) == pytest.approx(8, rel=0.1)  # n^3
    for n in (8, 50, 100):   # a band: n - b pivots of b + 2 b^2 (linear in n), then a dense tail of b
        assert arithmetic.band_lu_flops(n, 7) == (n - 7) * (7 + 2 * 49) + arithmetic.band_lu_flops(7, 6)


def test_elimination_of_a_pattern_costs_what_its_band_costs():
    chain = [(i, i + 1) for i in range(4)]                       # tridiagonal, 5 x 5
    band = arithmetic.band_lu_flops, arithmetic.band_substitution_flops
    assert arithmetic.elimination_flops(5, chain) == (band[0](5, 1), band[1](5, 1))
    assert arithmetic.elimination_flops(6, [range(6)]) == (band[0](6, 5), band[1](6, 5))
    # an arrow eliminated from its tips first: no fill, 3 pivots of one neighbour (the hub last)
    assert arithmetic.elimination_flops(4, [(0, 3), (1, 3), (2, 3)]) == (9, 4 * 3 + 4)


def test_one_element_by_hand(one_element):
    """The pendulum on one element, pinned at its first node, counted by hand from the module's conventions."""
    exudyn = floor.step_floor(one_element["exudyn"])
    # 8 coordinates and 2 coordinate constraints; a residual: 5 axial points of 42 flops, 3 bending points
    # of 86, 8 to assemble, the mass product 72, 6 per coordinate, 2 per constraint's coordinate
    assert (exudyn["coordinates"], exudyn["constraints"], exudyn["unknowns"]) == (8, 2, 10)
    assert exudyn["residual"] == 5 * 42 + 3 * 86 + 8 + 72 + 6 * 8 + 2 * 2 == 600
    assert exudyn["matrix"] == 5 * 175 + 3 * 688 + 128 == 3067
    # the two constraint rows (one neighbour each) first, then the element's dense 8 x 8
    assert exudyn["factorisation"] == 2 * 3 + arithmetic.band_lu_flops(8, 7) == 314
    reference = floor.step_floor(one_element["reference"])
    # the pin eliminated: 6 coordinates, a band as wide as the matrix; the chord element's 107 flops
    assert (reference["unknowns"], reference["bandwidth"], reference["solver"]) == (6, 5, "band LU")
    assert reference["residual"] == 107 + 72 + 6 * 6
    assert reference["factorisation"] == 125 and reference["substitution"] == 66 + 6 * 6
    ffr = floor.step_floor(one_element["ffr"])
    # one body of one mode (4 coordinates), one joint point, 2 rows: dense 6 x 6
    assert (ffr["coordinates"], ffr["constraints"], ffr["unknowns"], ffr["solver"]) == (4, 2, 6, "dense LU")
    assert ffr["residual"] == (2 * 16 + 4 + 25 + 6 + 3) + (8 + 20) + 4 * 4 + 2 * 2 == 118
    assert ffr["matrix"] == (4 * 16 + 4 + 20 + 6) + (12 + 20) == 126
    assert (ffr["factorisation"], ffr["substitution"]) == (125, 66)


def test_a_step_is_the_evaluations_times_the_runs_counters(one_element):
    for engine, result in one_element.items():
        found = floor.step_floor(result)
        per = found["per_step"]
        assert per["residuals"] == per["substitutions"] == result.newton_iterations / result.steps
        assert found["flops"]["residual"] == per["residuals"] * found["residual"]
        assert found["flops"]["iteration_matrix"] == per["matrices"] * found["matrix"] + per["turns"] * found["turn"]
        assert found["flops"]["solve"] == (per["factorisations"] * found["factorisation"]
                                           + per["substitutions"] * found["substitution"])
        assert found["total"] == pytest.approx(sum(found["flops"].values())) and found["total"] > 0
        json.dumps(found)                                          # plain data, as the bench report is
    for engine, keys in (("reference", ("jacobian_evaluations", "jacobian_turns", "jacobian_factorizations")),
                         ("exudyn", ("jacobians", None, "jacobians")), ("ffr", ("jacobian_evaluations", None,
                                                                               "jacobian_evaluations"))):
        result = one_element[engine]
        per = floor.step_floor(result)["per_step"]
        assert [per[c] * result.steps for c in ("matrices", "turns", "factorisations")] == pytest.approx(
            [result.info[k] if k else 0 for k in keys])


#: Each engine's counters per step at the package's defaults (h = 1 ms, the case's span), as measured
#: (docs/performance.md, "The floor of a step"): Newton iterations (a residual and a substitution each),
#: iteration matrices (the reference engine's fresh ones and its turned ones together) and factorisations.
#: They set each engine's price per step; being counts, they do not scatter as times do.
COUNTERS_PER_STEP = {
    "pendulum": {"exudyn": (5.762, 0.254, 0.254), "reference": (3.006, 0.667, 0.667), "ffr": (2.606, 1.0, 1.0)},
    "slider-crank-eq45": {"exudyn": (5.432, 0.388, 0.388), "reference": (2.886, 0.645, 0.645),
                          "ffr": (2.147, 1.0, 1.0)},
    "slider-crank-eq46": {"exudyn": (5.528, 0.184, 0.184), "reference": (3.235, 0.656, 0.656),
                          "ffr": (2.483, 1.0, 1.0)},
    "four-bar": {"exudyn": (5.845, 0.435, 0.435), "reference": (3.787, 0.675, 0.675), "ffr": (2.915, 1.0, 1.0)},
}
#: A rise above the measured counts by more than this fraction fails: 15 % more Newton iterations
#: or factorisations cost about 10 % more a step (the residual is 40-60 % of a step, the LU 15-20 %).
COUNTER_RISE = 0.15
FOUR_BAR = pathlib.Path(__file__).resolve().parent.parent / "examples" / "four_bar.toml"


@pytest.mark.slow
@pytest.mark.parametrize("case", list(COUNTERS_PER_STEP))
def test_the_counters_that_set_each_engines_price_per_step_do_not_rise(case):
    """Issue 26's per-step targets are ratios of times, which a test cannot assert; what sets them and
    does not scatter is each step's count of Newton iterations, iteration matrices and factorisations,
    checked here against their measured values on every engine (a criterion or refresh rule that
    iterated more would pass every accuracy test and cost more).  With them, the paper's claim as its
    arithmetic states it (docs/performance.md, "The paper's claim"): per step the FFR needs less than the
    same ANCF element on the reference engine on the paper's cases, and more on the four-bar, whose 37
    unknowns make a dense LU dearer than the band LU of 52."""
    spec, t_end = (read_model(FOUR_BAR).model, 1.0) if case == "four-bar" else (named_case(case).spec,
                                                                              named_case(case).t_end)
    totals = {}
    for engine, measured in COUNTERS_PER_STEP[case].items():
        found = floor.step_floor(simulate(spec, engine, t_end=t_end))
        per, totals[engine] = found["per_step"], found["total"]
        counts = (per["residuals"], per["matrices"] + per["turns"], per["factorisations"])
        for name, value, limit in zip(("Newton iterations", "iteration matrices", "factorisations"), counts,
                                      measured):
            assert value <= limit * (1 + COUNTER_RISE), (case, engine, name, value, limit)
    assert (totals["ffr"] < totals["reference"]) == (case != "four-bar"), totals
    assert totals["reference"] < totals["exudyn"], totals


@pytest.mark.parametrize("engine", ["exudyn", "reference"])
def test_twice_the_elements_twice_the_arithmetic(engine):
    """ANCF: the residual, the iteration matrix and the (sparse or band) LU grow with the elements."""
    coarse, fine = (floor.step_floor(simulate(Pendulum(elements=n), engine, t_end=0.002)) for n in (10, 20))
    for part in ("residual", "matrix", "factorisation", "substitution"):
        assert fine[part] / coarse[part] == pytest.approx(2, rel=0.1), part


def test_the_ffr_body_grows_with_the_square_of_its_modes():
    small, large = body_flops(10, True), body_flops(20, True)
    assert 3 < large[0] / small[0] < 4 and 3 < large[1] / small[1] < 4
    assert body_flops(10, False)[0] < small[0]          # stiffening costs arithmetic


def test_the_bench_row_and_summary_carry_the_floor(one_element):
    """An "engines" task's row gets each engine's floor flops, floor time and ratio; the summary's lines
    show them in the floor's columns."""
    floors = {f"{engine}_floor": floor.step_floor(result) for engine, result in one_element.items()}
    data = {"exudyn_solve_time": 3e-4, "reference_solve_time": 6e-4, "ffr_solve_time": 9e-4, "steps": 3,
            "rate": 1e10, **floors}
    row = same_step_row(Task("engines", "pendulum", "exudyn", others=("reference", "ffr")), data)
    for engine in one_element:
        flops = floors[f"{engine}_floor"]["total"]
        assert row[f"{engine}_floor_flops_per_step"] == flops
        assert row[f"{engine}_floor_time_per_step"] == pytest.approx(flops / 1e10)
        assert row[f"{engine}_measured_over_floor"] == pytest.approx(row[f"{engine}_time_per_step"] / (flops / 1e10))
    lines = floor_lines({"engines": list(one_element), "engines_same_step": [row]})
    assert all(column in lines[1] for column in FLOOR_COLUMNS) and "10 Gflop/s" in lines[0]
    shown = [line.split() for line in lines[2:] if line]
    assert [cells[1] for cells in shown] == list(one_element)
    assert [float(cells[-1]) for cells in shown] == [float(f"{row[f'{e}_measured_over_floor']:.3g}")
                                                      for e in one_element]
    assert floor_lines({"engines": ["exudyn"], "engines_same_step": [{"exudyn_time_per_step": 1e-4}]}) == []


def test_the_rate_is_positive_and_the_floor_time_its_quotient():
    assert floor.attainable_rate(size=8, products=2, rounds=1) > 0
    assert floor.floor_time(2e9, 1e9) == 2.0


def test_bad_input_is_refused_in_words(one_element):
    result = one_element["exudyn"]
    with raises(ValueError, "bandwidth", 3):
        arithmetic.band_lu_flops(3, 3)
    with raises(ValueError, "0 .. 2", 3):
        arithmetic.elimination_flops(3, [(0, 3)])
    with raises(ValueError, "reduced_integration", 2):
        cable_flops(2)
    with raises(ValueError, "modes", -1):
        body_flops(-1, True)
    with raises(ValueError, "simulate", "solve_static"):
        floor.step_floor(dataclasses.replace(result, run={**result.run, "function": "solve_static"}))
    with raises(ValueError, "rigid bodies", "point masses"):
        floor.step_floor(dataclasses.replace(result, run={**result.run, "specification": Pendulum(tip_mass=0.1)}))
    with raises(ValueError, "generalized-alpha", "RK44"):
        floor.step_floor(dataclasses.replace(result, info={"solver": "RK44", "jacobians": 0}))
    with raises(ValueError, "per step", 0):
        floor.step_floor(dataclasses.replace(result, steps=0))
    with raises(ValueError, "rate", 0.0):
        floor.floor_time(1.0, 0.0)
    with raises(ValueError, "size", 0):
        floor.attainable_rate(size=0)


def test_an_engine_that_counts_nothing_has_no_floor(one_element, monkeypatch):
    """The contract's default: no count, no floor (a plugin engine in the bench: no floor columns)."""
    monkeypatch.setattr(type(floor.get_engine("exudyn")), "arithmetic", Engine.arithmetic)
    assert floor.step_floor(one_element["exudyn"]) is None
