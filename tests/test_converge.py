"""The converge study's machinery: Richardson extrapolation with error bars, refined meshes, the
converged data files, and ``score``."""
import numpy as np
import pytest

from ancf_models import Pendulum, SliderCrank, simulate
from ancf_models.accuracy.converged import BAR, Converged, load
from ancf_models.errors import BadInput
from ancf_models.model.refine import refined
from ancf_models.model.refs import NodeRef
from ancf_models.problems.ladders import CONVERGE_NAMES, ConvergeCase, Ladder, converge_case
from ancf_models.studies.converge import converge
from ancf_models.studies.converge.analyse import SAFETY, SAFETY_ASYMPTOTIC, extrapolate, moving_max, tolerance_bar
from ancf_models.studies.converge.richardson import PRECISION_FLOOR, agreement
from messages import assert_names, raises

T = np.linspace(0.0, 1.0, 201)
EXACT = np.sin(7.0 * T) * np.exp(-T)


def _ladder(order: float, levels: int = 4, h0: float = 0.1, shape=np.cos(3.0 * T)) -> list:
    """Histories u* + shape h^order at h0, h0/2, ... (coarse to fine)."""
    return [EXACT + shape * (h0 / 2**k) ** order for k in range(levels)]


@pytest.mark.parametrize("order", [1.0, 2.0, 4.0])
def test_richardson_recovers_the_exact_history_and_its_order(order):
    correction, bar, d = extrapolate(_ladder(order), 2.0, 4.0, 2, "mesh")
    finest_error = np.abs(_ladder(order)[-1] - EXACT).max()
    assert d.orders == pytest.approx((order,) * 2) and d.order == pytest.approx(order)
    assert d.asymptotic and d.safety == SAFETY_ASYMPTOTIC
    assert np.abs(_ladder(order)[-1] + correction - EXACT).max() < 1e-6 * finest_error + 1e-15
    assert np.all(bar >= SAFETY_ASYMPTOTIC * finest_error * np.abs(np.cos(3.0 * T)) * 0.999)


def test_an_order_faster_than_the_method_promises_is_not_trusted():
    """A ladder converging at 6 where the method's formal order is 2 gets the bar of order 2."""
    _, bar, d = extrapolate(_ladder(6.0), 2.0, 2.0, 2, "step")
    step = np.abs(_ladder(6.0)[-1] - _ladder(6.0)[-2])
    assert d.order == 2.0 and np.allclose(bar, SAFETY_ASYMPTOTIC * moving_max(step / 3.0, 2))


def test_a_ladder_outside_its_asymptotic_range_gets_the_wider_safety_factor():
    levels = [EXACT + np.cos(3 * T) * e for e in (1e-2, 6e-3, 1e-3, 8e-4)]   # orders -0.32, 4.64
    _, bar, d = extrapolate(levels, 2.0, 4.0, 2, "mesh")
    assert not d.asymptotic and d.safety == SAFETY and d.order == 0.5
    assert np.abs(levels[-1] - EXACT).max() <= bar.max()


def test_a_tolerance_ladder_is_not_extrapolated_and_its_bar_is_the_last_difference():
    t = np.linspace(0.0, 1.0, 201)
    exact = np.sin(2 * np.pi * t)
    levels = [exact + e * t for e in (1e-4, 1e-5, 1e-6, 1e-7)]   # errors in proportion to the tolerance
    bar, direction = tolerance_bar(levels, 1)
    assert direction.kind == "tolerance" and direction.ratio == 10.0 and direction.safety == 1.0
    assert direction.orders == pytest.approx((1.0, 1.0)) and direction.asymptotic
    assert np.allclose(bar, moving_max(np.abs(levels[-1] - levels[-2]), 1))
    assert np.all(bar >= np.abs(levels[-1] - exact))                   # 9 times the finest's error here


def test_an_adaptive_engine_runs_its_time_ladder_in_tolerances_on_the_second_finest_mesh():
    ladder = Ladder((1, 2, 4), (1e-4, 5e-5), tolerances=(1e-6, 1e-7))
    assert ladder.settings(adaptive=False) == [(4, 1e-4), (4, 5e-5), (1, 5e-5), (2, 5e-5), (2, 1e-4)]
    assert ladder.settings(adaptive=True) == [(2, 1e-6), (2, 1e-7), (1, 1e-7), (4, 1e-7), (1, 1e-6)]
    assert ladder.time_meshes(True) == (2, 1) and ladder.time_meshes(False) == (4, 2)
    two = Ladder((1, 2), (1e-4, 5e-5), tolerances=(1e-6, 1e-7))   # two meshes: the time ladder on the finest
    assert two.settings(adaptive=True) == [(2, 1e-6), (2, 1e-7), (1, 1e-7), (1, 1e-6)]
    from ancf_models.studies.converge.measure import adaptive_rungs
    assert adaptive_rungs(ladder, "reference") and not adaptive_rungs(ladder, "exudyn")
    assert not adaptive_rungs(Ladder((1, 2), (1e-4, 5e-5)), "reference")


@pytest.mark.slow   # 4-9 s
def test_a_tolerance_ladder_converges_the_paper_s_element_without_time_error():
    """A small pendulum (2 elements, 0.1 s) on meshes x1, x2, x4: Exudyn's step ladder beside the
    reference engine's tolerance ladder (DOP853 at 1e-5 and 1e-6).  The reference limit's time part
    is negligible (measured: 2.8e-12 and 1.7e-10 of the angle's and the tip deflection's peaks), its bar
    the smaller (the paper's element is then the converged solution), and the two limits agree within
    their joint bars (measured 0.26 and 0.33)."""
    from ancf_models.model.specification import mechanism_of
    from ancf_models.studies.converge import limits_of, solution
    from ancf_models.studies.converge.measure import measure

    ladder = Ladder((1, 2, 4), (1e-3, 5e-4), tolerances=(1e-5, 1e-6))
    runs = measure("small", mechanism_of(Pendulum(elements=2)), ladder, ("exudyn", "reference"), t_end=0.1,
                   sample=1e-3)
    assert set(runs["reference"]) == {(2, 1e-5), (2, 1e-6), (1, 1e-6), (4, 1e-6), (1, 1e-5)}
    limits = limits_of(runs, ladder, ["angle", "tip_deflection"])
    for output, (chosen, agree) in solution(limits).items():
        reference = limits[output]["reference"]
        assert reference.step.kind == "tolerance" and limits[output]["exudyn"].step.kind == "step"
        assert max(reference.step.differences) < 1e-8 * reference.peak, output      # measured <= 1.7e-10
        assert chosen is reference and agree <= 0.7, (output, agree)                # measured 0.26, 0.33


def test_moving_max_is_the_envelope():
    assert moving_max([0, 3, 0, 0, 0, 1], 1).tolist() == [3, 3, 3, 0, 1, 1]


def test_agreement_is_the_gap_over_the_joint_bars():
    from ancf_models.studies.converge.analyse import Direction
    from ancf_models.studies.converge.richardson import Limit

    d = Direction("mesh", 2.0, (1.0,), (), 4.0, False, SAFETY)
    a = Limit("a", "x", T, EXACT, np.full_like(T, 1e-3), d)
    b = Limit("b", "x", T, EXACT + 1.5e-3, np.full_like(T, 1e-3), d)
    assert agreement(a, b) == pytest.approx(0.75)


def test_a_refined_mechanism_is_the_same_mechanism_on_a_finer_mesh():
    """Refining the 3/8-element slider-crank by 2 moves its joints and outputs with it and runs as
    the slider-crank meshed with 6/16 elements."""
    coarse = SliderCrank().mechanism()
    fine = refined(coarse, 2)
    assert [p.beam.elements for p in fine.beams] == [6, 16]
    assert fine.joints[1].node_a == NodeRef("crank", -1) and fine.joints[1].node_b == NodeRef("rod", 0)
    same = Pendulum().mechanism()
    assert refined(same, 1) is same
    spec = Pendulum(elements=3)
    assert refined(spec.mechanism(), 4) == Pendulum(elements=12).mechanism()


def test_quick_converge_runs_the_ladder_of_both_engines():
    """The quick ladder of the cantilever: both ANCF engines, their limits within their joint bars,
    and the limits' errors against the exact elastica within their bars."""
    report = converge("cantilever-k10", quick=True)
    for output, (chosen, agree) in report.solution.items():
        assert agree <= 1.0 and chosen.relative_bar >= PRECISION_FLOOR
        for engine, e in report.exact_errors[output].items():
            assert e["error_over_bar"] <= 1.0, (output, engine, e)


def test_the_converged_solutions_ship():
    """Installed or not, the package carries its converged solutions (package data)."""
    from ancf_models.accuracy.converged import names

    assert {"cantilever-k1", "cantilever-k5", "cantilever-k10", "cantilever-k10-slenderness50", "spin-up-beam",
            "slider-crank-eq45"} <= set(names())


def test_every_converge_case_builds():
    for name in CONVERGE_NAMES:
        entry = converge_case(name)
        assert isinstance(entry.ladder, Ladder) and entry.specification().mechanism().outputs
    with raises(BadInput, "case", "no-such-case", *CONVERGE_NAMES):
        converge_case("no-such-case")


def test_ladders_refuse_what_is_not_a_ladder():
    with raises(BadInput, "meshes", "(1, 3)"):
        Ladder((1, 3))
    with raises(BadInput, "steps", "(0.001, 0.0004)"):
        Ladder((1, 2), (1e-3, 4e-4))
    with raises(BadInput, "tolerances", "(1e-06, 2e-07)"):
        Ladder((1, 2), (1e-3, 5e-4), tolerances=(1e-6, 2e-7))
    with raises(BadInput, "tolerances", "steps"):       # the engines without an adaptive integrator need steps
        Ladder((1, 2), tolerances=(1e-6, 1e-7))
    # a sample that is no whole multiple of a step is refused before any run starts
    with raises(BadInput, "x", "sample", 1e-3, "step", 1.6e-4):
        ConvergeCase("x", Pendulum(), Ladder((1, 2), (1.6e-4, 8e-5)), Ladder((1, 2), (1e-3, 5e-4)), t_end=1.0,
                     sample=1e-3)


def _solution(tmp_path) -> Converged:
    """A made-up converged solution file of the pendulum (its two outputs on a 1 ms grid)."""
    from ancf_models.reports.converge import write_solution
    from ancf_models.studies.converge.analyse import Direction
    from ancf_models.studies.converge.richardson import Limit

    run = simulate(Pendulum(elements=2), t_end=0.05)
    d = Direction("mesh", 2.0, (1.0,), (), 4.0, False, SAFETY)
    solution = {o: (Limit("exudyn", o, run.times, run[o], np.full_like(run.times, 1e-6), d), 0.5)
                for o in run.outputs}
    write_solution(tmp_path, "pendulum", solution, dict(run.units), {"note": "test"})
    return load("pendulum", tmp_path), run


def test_a_converged_file_reads_back_with_its_bars(tmp_path):
    solution, run = _solution(tmp_path)
    assert np.array_equal(solution.times, run.times) and solution.units == dict(run.units)
    assert all(np.array_equal(solution.values[o], run[o]) for o in run.outputs)
    assert solution.record["chosen"]["angle"] == {"engine": "exudyn", "relative_bar": pytest.approx(
        1e-6 / np.abs(run["angle"]).max()), "agreement": 0.5}
    header = (tmp_path / "pendulum.csv").read_text().splitlines()[0].split(",")
    assert header == ["time", "angle", BAR + "angle", "tip_deflection", BAR + "tip_deflection"]
    errors = solution.error_of(run)
    assert all(e["error"] == 0.0 and e["bar"] == pytest.approx(1e-6) for e in errors.values())
    with raises(BadInput, "nothing"):
        load("nothing", tmp_path)


def test_interpolating_a_converged_solution_widens_its_bar(tmp_path):
    solution, run = _solution(tmp_path)
    middle = 0.5 * (run.times[:-1] + run.times[1:])
    values, bars = solution.at("angle", middle)
    assert np.allclose(values, 0.5 * (run["angle"][:-1] + run["angle"][1:]))
    assert np.all(bars > 1e-6)
    on, bars_on = solution.at("angle", run.times)
    assert np.allclose(bars_on, 1e-6)
    with raises(BadInput, 1.0, 0.05):          # the time asked for and the solution's end
        solution.at("angle", [0.0, 1.0])


def test_score_reports_zero_on_the_converged_file_and_names_extra_columns(tmp_path, capsys, monkeypatch):
    import csv

    import ancf_models.accuracy.converged as converged
    from ancf_models.cli import main

    _solution(tmp_path)
    with open(tmp_path / "pendulum.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    history = tmp_path / "mine.csv"
    with open(history, "w", newline="") as fh:
        csv.writer(fh).writerows([rows[0][:2] + rows[0][3:4] + ["extra"]]
                                 + [r[:2] + r[3:4] + ["1"] for r in rows[1:]])
    monkeypatch.setattr(converged, "DATA", tmp_path)
    assert main(["score", str(history), "--case", "pendulum"]) == 0
    out = capsys.readouterr().out
    assert out.count("0.000e+00") == 2 and "ignored: extra" in out
    history.write_text("time,angle\n0,1\n0,2\n")
    assert main(["score", str(history), "--case", "pendulum"]) == 2
    assert_names(capsys.readouterr().err, history, "time")       # the file and its column of times


def test_docs_give_the_values_of_every_shipped_converged_solution():
    """docs/accuracy.md holds the table of every shipped solution as the ``converged`` command prints it
    (peaks, their times, values at fixed instants, error bars), so that it cannot go stale."""
    from pathlib import Path

    from ancf_models.accuracy.converged import names
    from ancf_models.reports.converged import values_table

    docs = (Path(__file__).parents[1] / "docs" / "accuracy.md").read_text()
    missing = [name for name in names() if values_table(load(name)) not in docs]
    assert not missing, f"docs/accuracy.md lacks (or has stale) values of {missing}: python -m ancf_models converged"


def test_the_converged_command_prints_values_with_bars(capsys):
    from ancf_models.cli import main

    assert main(["converged", "cantilever-k1"]) == 0
    out = capsys.readouterr().out
    solution = load("cantilever-k1")
    for name in solution.values:
        row = next(line for line in out.splitlines() if line.startswith(f"| {name} |"))
        peak = row.split(" | ")[2]
        assert float(peak.split(" ± ")[0]) == pytest.approx(solution.values[name][np.abs(solution.values[name]).argmax()],
                                                           rel=1e-6)
        assert float(peak.split(" ± ")[1]) > 0
    assert main(["converged", "no-such-case"]) == 2
    from ancf_models.accuracy.converged import names
    assert_names(capsys.readouterr().err, "case", "no-such-case", *names())     # the case and the shipped ones


@pytest.mark.slow
@pytest.mark.parametrize("name", ["cantilever-k1", "cantilever-k5", "cantilever-k10"])
def test_a_shipped_converged_solution_is_recomputed_within_its_bars(name):
    """The cheap cases recomputed from their ladders: the same solution within its bars, the same
    bars, the two engines' limits agreeing within their joint bars (as shipped: at most 1.21), and
    the converged solution's error against the exact elastica within its bar (measured <= 0.31)."""
    report = converge(name)
    shipped = load(name)
    for output, (limit, agreeing) in report.solution.items():
        assert np.allclose(limit.times, shipped.times)
        assert np.all(np.abs(limit.values - shipped.values[output]) <= shipped.bars[output]), output
        assert limit.bar == pytest.approx(shipped.bars[output], rel=1e-3, abs=1e-12), output
        assert agreeing <= 1.25, (output, agreeing)
        assert report.exact_errors[output][limit.engine]["error_over_bar"] <= 1.0, (output, report.exact_errors[output])


def test_the_benchmarks_page_gives_the_bars_of_every_shipped_solution():
    """docs/benchmarks.md holds the table of how tight each shipped solution is, as bars_table makes it, so
    that it cannot go stale; the table says no where a bar exceeds a tenth of the accuracy."""
    from pathlib import Path

    from ancf_models.accuracy.converged import names
    from ancf_models.reports.converged import bars_table

    table = bars_table([load(name) for name in names()])
    assert table in (Path(__file__).parents[1] / "docs" / "benchmarks.md").read_text(), \
        "docs/benchmarks.md lacks (or has a stale) table of bars: reports.converged.bars_table"
    rows = {tuple(cells[:2]): cells for cells in ([c.strip() for c in line.strip("|").split("|")]
                                                  for line in table.splitlines()[2:])}
    assert rows[("slider-crank-eq46", "rod_midpoint_deflection")][-2:] == ["no", "no"]    # 1.5e-3 of its peak
    assert rows[("pendulum", "angle")][-2:] == ["yes", "yes"]
