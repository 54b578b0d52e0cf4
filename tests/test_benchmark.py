"""The work-precision benchmark: ``bench --quick`` writes complete, well-formed output;
the shipped table and ``simulate(accuracy=...)``; Exudyn's explicit solver with
penalty joints.  No test asserts a wall time."""
import csv
import json
import math
import pathlib
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pytest

from ancf_models import Pendulum, SliderCrank, simulate
from ancf_models import metrics
from ancf_models.accuracy import TABLE, TABLE_COLUMNS, read_table, settings_for_accuracy
from ancf_models.cli import main
from ancf_models.engines import engine_profile
from ancf_models.problems.cases import BENCHMARK_NAMES
from ancf_models.reports.bench import format_summary, update_table
from ancf_models.settings import DEFAULT_STEP
from ancf_models.studies import bench as bm
from ancf_models.studies.bench.analyse import QUICK_VERDICT


#: The benchmarks the everyday tier's quick run measures (the full tier: every one).
EVERYDAY_MODELS = ("pendulum",)


@pytest.fixture(scope="module")
def quick(tmp_path_factory, request):
    """One ``bench --quick`` run through the command line (default executors: process pools): of
    every benchmark in the full tier, of EVERYDAY_MODELS in the everyday tier."""
    out = tmp_path_factory.mktemp("bench") / "out"
    models = () if request.config.getoption("--full") else [a for m in EVERYDAY_MODELS for a in ("--model", m)]
    assert main(["bench", "--quick", "--out", str(out), *models]) == 0
    return out, json.loads((out / "bench.json").read_text())


def _measured(report) -> set:
    """The benchmarks the quick run was asked for."""
    return set(report["benchmarks"])


@pytest.mark.slow
def test_quick_bench_covers_every_benchmark(quick):
    _, report = quick
    assert _measured(report) == set(BENCHMARK_NAMES)


def test_quick_bench_writes_every_file(quick):
    """Every table and figure is written, and no temporary file is left."""
    out, report = quick
    names = {p.name for p in out.iterdir()}
    expected = {"bench.json", "work_precision.csv", "baseline.csv", "scaling.csv", "scaling.png"}
    expected |= {f"work_precision_{b}.png" for b in _measured(report)}
    assert expected <= names
    assert not [n for n in names if n.startswith(".tmp")]
    for name in expected:
        if name.endswith(".png"):
            assert (out / name).stat().st_size > 10_000


def test_quick_bench_measures_every_configuration_and_output(quick):
    """Every configuration of every engine is measured on every case, its rows well formed."""
    _, report = quick
    engines = report["engines"]
    assert "exudyn" in engines
    configs = bm.configurations(bm.QUICK, engines)
    assert report["ladders"]["exudyn"]["exudyn GA"] == ["h=0.002", "h=0.001"]
    assert sum(len(points) for families in report["ladders"].values() for points in families.values()) == len(configs)
    assert _measured(report) <= set(BENCHMARK_NAMES)
    for name, entry in report["benchmarks"].items():
        rows = [r for r in report["runs"] if r["benchmark"] == name]
        assert sorted(r["label"] for r in rows) == sorted(c.label for c in configs)
        outputs = set(entry["units"])
        for engine in engines:
            ref = entry["references"][engine]
            assert ref["step"] == bm.reference_step(bm.QUICK, engine)
            assert set(ref["outputs"]) == outputs
            for check in ref["outputs"].values():
                assert check["peak"] > 0 and check["estimated_error"] >= 0
                assert {"difference_2h", "difference_4h", "observed_order"} <= set(check)
        for r in rows:
            assert r["status"] == "ok" or r["status"].startswith("failed: ")
            if r["status"] == "ok":
                assert set(r["errors"]) == outputs and all(e >= 0 for e in r["errors"].values())
                assert r["solve_time"] > 0 and r["call_time"] >= r["solve_time"] and r["repeats"] >= 1
                assert r["steps"] > 0
                assert math.isfinite(r["max_relative_error"])
        default = bm.default_run(report, name)
        assert default is not None and default["process_time"] > 0   # the whole-process run
        exudyn_ga = [r for r in rows if r["family"] == engine_profile("exudyn").reference_family]
        assert all(r["status"] == "ok" and r["newton_iterations"] >= r["steps"] for r in exudyn_ga)
        assert all(r["sample"] == bm.QUICK.sample for r in rows if r["engine"] != "ffr")


def test_quick_bench_measures_the_ffr_families(quick):
    """The FFR's two families: their steps, options, sample grids, errors and reference."""
    _, report = quick
    assert "ffr" in report["engines"]
    default, linear = engine_profile("ffr").bench
    assert (default.name, linear.name) == ("ffr GA", "ffr GA stiffening=none")
    for name, entry in report["benchmarks"].items():
        assert entry["references"]["ffr"]["step"] == min(p.step for p in default.quick) / bm.QUICK.reference_divisor
        rows = [r for r in report["runs"] if r["benchmark"] == name and r["engine"] == "ffr"]
        steps = {(r["family"], r["step"]) for r in rows}
        assert steps == {(f.name, p.step) for f in (default, linear) for p in f.quick}
        for r in rows:
            assert r["status"] == "ok" and r["steps"] > 0 and r["newton_iterations"] >= r["steps"]
            assert r["options"] == ({"stiffening": "none"} if r["family"] == linear.name else {})
            # a step above the sample interval is sampled on a coarser common grid
            assert r["sample"] == (r["step"] if r["step"] > bm.QUICK.sample else bm.QUICK.sample)
            assert all(math.isfinite(e) and e > 0 for e in r["errors"].values())
    assert any("linear FFR" in note for note in report["notes"])


def test_config_samples_a_long_step_on_a_coarser_common_grid():
    """A step longer than the sample interval runs on the smallest common grid."""
    sample = lambda step: bm.Config("f", "ffr", step).run_sample(2e-3)
    assert [sample(h) for h in (1e-2, 5e-3, 3e-3, 2e-3, 1.25e-4, None)] == [1e-2, 1e-2, 6e-3, 2e-3, 2e-3, 2e-3]
    assert bm.Config("f", "ffr", 5e-3).kwargs(1.0, 2e-3) == {"t_end": 1.0, "sample": 1e-2, "step": 5e-3}


def test_quick_bench_baseline_overhead_scaling_and_targets(quick):
    """The baseline, overhead, same-step and scaling measurements and the targets."""
    _, report = quick
    assert {r["benchmark"] for r in report["baseline"]} == _measured(report)
    assert all(r["status"] == "ok" and r["process_time"] > r["solve_time"] > 0 for r in report["baseline"])
    assert all(r["package_process_time"] > r["package_solve_time"] > 0 for r in report["baseline"])
    for row in report["baseline"]:   # same model, same step: the same error to Newton's tolerance
        assert row["max_relative_error"] == pytest.approx(row["package_max_relative_error"], rel=0.05) \
            or row["benchmark"] == "slider-crank-eq46"           # the baseline integrates through the jump
    assert [c["benchmark"] for c in report["baseline_comparison"]] == list(report["benchmarks"])
    for row in report["overhead"]:
        assert row["call_time"] > 0 and row["bare_solve_time"] > 0 and row["cli_time"] > 0
    elements = {(r["engine"], r["elements"]) for r in report["scaling"]}
    assert elements == {(e, n) for e in report["engines"] for n in bm.QUICK.scaling_elements}
    assert math.isfinite(report["scaling_fit"]["exudyn"]["all"])
    names = [t["target"] for t in report["targets"]]
    assert names[:2] == ["package run / bare SolveDynamic", "baseline / package default at equal error"]
    assert "scaling exponent, exudyn" in names
    if "reference" in report["engines"]:
        assert "reference GA / Exudyn GA at the same step" in names
        assert [r["benchmark"] for r in report["engines_same_step"]] == list(report["benchmarks"])
    # the FFR: timed against Exudyn at the same step and scaled, with no target
    assert math.isfinite(report["scaling_fit"]["ffr"]["all"]) and not [n for n in names if "ffr" in n]
    for row in report["engines_same_step"]:
        assert row["against"] == "exudyn"
        assert row["ffr_ratio"] == pytest.approx(row["ffr_solve_time"] / row["exudyn_solve_time"])
        assert row["reference_ratio"] == pytest.approx(row["reference_solve_time"] / row["exudyn_solve_time"])
        assert row["ffr_time_per_step"] == pytest.approx(row["ffr_solve_time"] / row["steps"])
    for t in report["targets"]:   # a quick run measures the ratios but gives them no verdict
        assert math.isfinite(t["value"]) and t["passed"] is None and "not measured in --quick" in t["detail"]


def test_quick_bench_summary_presents_no_nan_or_negative_order(quick):
    """The quick run's text summary: no NaN, no negative observed order, no recommendation from runs too short
    to rank settings; the Richardson checks name every reference."""
    _, report = quick
    text = format_summary(report)
    assert "nan" not in text.lower() and "p=-" not in text
    assert f"recommended: {QUICK_VERDICT}" in text
    assert text.count(" h=") == sum(len(e["references"]) for e in report["benchmarks"].values())


def test_quick_bench_csv_matches_json(quick):
    """work_precision.csv holds the runs of bench.json in the shipped table's format."""
    out, report = quick
    with open(out / "work_precision.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    assert tuple(rows[0]) == tuple(TABLE_COLUMNS)
    assert len(rows) - 1 == len(report["runs"])
    table = read_table(out / "work_precision.csv")
    for row, run in zip(table, report["runs"]):
        assert row["label"] == run["label"] and row["options"] == run["options"]
        for name, error in run["errors"].items():
            assert row[f"error:{name}"] == pytest.approx(error, rel=1e-5)


def test_bench_from_a_saved_report_measures_nothing(quick, tmp_path):
    """``bench --from`` re-analyses a saved report; a missing file is an error."""
    out, report = quick
    assert main(["bench", "--from", str(out / "bench.json"), "--out", str(tmp_path / "again")]) == 0
    again = json.loads((tmp_path / "again" / "bench.json").read_text())
    assert again["targets"] == report["targets"] and again["runs"] == report["runs"]
    assert (tmp_path / "again" / "scaling.png").is_file()
    assert main(["bench", "--from", str(tmp_path / "missing.json")]) == 2


def test_any_executor_runs_the_sweeps():
    """The benchmark runs on any executors given."""
    plan = bm.Plan(quick=True, families=("exudyn GA",), repeats=1, reference_divisor=2,
                   t_end=(("pendulum", 0.02),), baseline_steps=(), scaling_elements=(), process_runs="none")
    with ProcessPoolExecutor(max_workers=2) as pool, ThreadPoolExecutor(max_workers=1) as timing:
        report = bm.run_bench(plan, ("pendulum",), ("exudyn",), executor=pool, timing_executor=timing)
    assert len(report["runs"]) == len(bm.configurations(plan, ("exudyn",))) == 2
    assert all(r["status"] == "ok" for r in report["runs"])


class _R(dict):
    """A stand-in Result: ``r[name]`` and ``r.outputs``."""

    @property
    def outputs(self):
        """The outputs: the dict itself."""
        return self


def test_richardson_recovers_order_and_error():
    """Richardson's check recovers the order and error of a made-up second-order run."""
    t = np.linspace(0.0, 1.0, 11)
    exact = np.sin(t)
    runs = [_R(y=exact + 3.0 * h**2 * t) for h in (1e-3, 2e-3, 4e-3)]
    check = metrics.richardson(*runs)["y"]
    assert check["observed_order"] == pytest.approx(2.0)
    assert check["estimated_error"] == pytest.approx(3e-6)


def test_shipped_table_covers_every_benchmark():
    """The shipped table has the default run of every case."""
    table = read_table()
    with open(TABLE, newline="") as fh:
        assert tuple(next(csv.reader(fh))) == tuple(TABLE_COLUMNS)
    for name in BENCHMARK_NAMES:
        rows = [r for r in table if r["benchmark"] == name]
        assert any(r["family"] == engine_profile("exudyn").reference_family and r["step"] == DEFAULT_STEP
                   and r["status"] == "ok"
                   for r in rows)
        assert all(r["solve_time"] > 0 for r in rows if r["status"] == "ok")


def test_write_table_replaces_only_the_engines_run(quick, tmp_path):
    """``bench --write-table`` puts the engines it ran into the table and keeps the other engines' rows."""
    _, report = quick
    path = tmp_path / "table.csv"
    path.write_text(TABLE.read_text())
    shipped = path.read_text().splitlines()
    ffr = [r for r in report["runs"] if r["engine"] == "ffr"]
    update_table(path, report["runs"], ("ffr",))
    lines = path.read_text().splitlines()
    assert [line for line in lines if ",ffr," not in line] == [line for line in shipped if ",ffr," not in line]
    table = read_table(path)
    assert sum(r["engine"] == "ffr" for r in table) == len(ffr) > 0
    order = [(BENCHMARK_NAMES.index(r["benchmark"]), ("exudyn", "reference", "ffr").index(r["engine"])) for r in table]
    assert order == sorted(order)
    update_table(path, report["runs"], ("reference",))
    table = read_table(path)
    assert sum(r["engine"] == "reference" for r in table) == sum(r["engine"] == "reference" for r in report["runs"])
    assert sum(r["engine"] == "ffr" for r in table) == len(ffr)
    assert [line for line in path.read_text().splitlines() if ",exudyn," in line] == \
        [line for line in shipped if ",exudyn," in line]
    path.write_text("benchmark,engine,step\npendulum,exudyn,0.001\n")   # another format
    with pytest.raises(ValueError, match="columns"):
        update_table(path, report["runs"], ("ffr",))
    update_table(path, report["runs"], ("exudyn", "ffr"))
    assert {r["engine"] for r in read_table(path)} == {"exudyn", "ffr"}


def _table():
    """A made-up work-precision table of the pendulum: three settings and a failed one."""
    rows = []
    for label, step, time, error in (("fast", 2e-3, 0.01, 1e-2), ("middle", 1e-3, 0.02, 1e-3),
                                     ("slow", 1e-4, 0.2, 1e-5), ("failed", 5e-4, 0.001, 0.0)):
        row = {"benchmark": "pendulum", "engine": "exudyn", "family": "f", "label": label, "step": step,
               "newton_tolerance": 1e-6, "options": {}, "status": "ok" if label != "failed" else "failed: x",
               "solve_time": time, "max_relative_error": error}
        row.update({"error:angle": error * 3.0, "peak:angle": 3.0, "error:tip_deflection": error * 5e-3,
                    "peak:tip_deflection": 5e-3, "reference_error:angle": 0.0, "reference_error:tip_deflection": 0.0})
        rows.append(row)
    return rows


def test_accuracy_picks_the_cheapest_setting_that_meets_it():
    """``accuracy`` picks the cheapest measured setting meeting it, on the run's grid."""
    pick = lambda accuracy, **kw: settings_for_accuracy(Pendulum(), accuracy, table=_table(), **kw)
    assert pick(1e-2, sample=2e-3)[0] == {"step": 2e-3, "newton_tolerance": 1e-6}
    assert pick(1e-2)[0]["step"] == 1e-3          # 2e-3 does not divide the default 1 ms sample grid
    assert pick(5e-4)[0]["step"] == 1e-4
    kwargs, info = pick({"angle": 3.5e-3})       # absolute, in rad
    assert kwargs["step"] == 1e-3 and info["chosen"] == "middle" and not info["relative"]
    with pytest.raises(ValueError, match="no measured"):
        pick(1e-7)
    table = _table()
    table[1]["reference_error:angle"] = 1.0          # the reference itself is too far off to vouch for "middle"
    assert settings_for_accuracy(Pendulum(), 1e-2, table=table)[1]["chosen"] == "slow"


@pytest.mark.parametrize("accuracy", [0, -1e-3, math.nan, math.inf, True, "1e-3", {}, {"angle": -1.0}])
def test_accuracy_rejects_bad_values(accuracy):
    """A bad ``accuracy`` is a ValueError naming it."""
    with pytest.raises(ValueError, match="accuracy"):
        settings_for_accuracy(Pendulum(), accuracy, table=_table())


def test_accuracy_rejects_unknown_output_mechanism_and_step():
    """Unknown outputs, a bare mechanism and a given step are ValueErrors."""
    with pytest.raises(ValueError, match="unknown output"):
        settings_for_accuracy(Pendulum(), {"slider_x": 1e-3}, table=_table())
    with pytest.raises(ValueError, match="benchmarks"):
        simulate(Pendulum().mechanism(), t_end=0.1, accuracy=1e-2)
    with pytest.raises(ValueError, match="step"):
        simulate(Pendulum(), step=1e-3, accuracy=1e-2)
    with pytest.raises(ValueError, match="no measurement of engine 'reference' on pendulum .it has exudyn."):
        settings_for_accuracy(Pendulum(), 1e-2, engine="reference", table=_table())


def test_simulate_with_accuracy_uses_the_shipped_table():
    """``simulate(accuracy=)`` chooses the cheapest row of the shipped table that meets it."""
    table = read_table()
    accuracy = 1e-2
    result = simulate(SliderCrank(), t_end=0.1, accuracy=accuracy)
    info = result.info["accuracy"]
    assert all(e <= accuracy for e in info["error_bounds"].values())
    on_grid = lambda r: "rtol" in r["options"] or abs(1e-3 / r["step"] - round(1e-3 / r["step"])) < 1e-9
    meeting = [r for r in table if r["benchmark"] == "slider-crank-eq45" and r["engine"] == "exudyn"
               and r["status"] == "ok" and on_grid(r)
               and all((r[f"error:{n}"] + r[f"reference_error:{n}"]) / r[f"peak:{n}"] <= accuracy
                       for n in ("crank_angle", "slider_x", "rod_midpoint_deflection"))]
    assert info["measured_solve_time"] == min(r["solve_time"] for r in meeting)
    assert result.step == next(r["step"] for r in meeting if r["solve_time"] == info["measured_solve_time"])


def test_bench_command_rejects_bad_input(capsys):
    """Bad models, engines and option mixes exit with status 2."""
    assert main(["bench", "--model", "nope"]) == 2
    assert main(["bench", "--quick", "--write-table"]) == 2
    assert main(["bench", "--engine", "nope"]) == 2
    assert capsys.readouterr().err.count("error:") == 3


def test_explicit_solver_with_penalty_joints_follows_generalized_alpha():
    """RK44 with penalty joints follows generalized-alpha below its stability limit."""
    spec = Pendulum()
    ga = simulate(spec, t_end=0.1, step=1e-4)
    rk = simulate(spec, t_end=0.1, step=2e-5, sample=1e-3, options={"solver": "RK44"})
    assert rk.newton_iterations == 0 and rk.steps == 5000 and rk.info["penalty_stiffness"] > 0
    assert np.abs(rk["angle"] - ga["angle"]).max() < 1e-4
    with pytest.raises(Exception, match="non-finite"):      # above the stability limit
        simulate(spec, t_end=0.1, step=1e-4, options={"solver": "RK44"})
    with pytest.raises(ValueError, match="solver"):
        simulate(spec, t_end=0.1, options={"solver": "nope"})
    with pytest.raises(ValueError, match="penalty_stiffness"):
        simulate(spec, t_end=0.1, options={"solver": "RK44", "penalty_stiffness": -1.0})


def test_dask_executor_runs_cases():
    """A dask client's executor runs the sweeps."""
    distributed = pytest.importorskip("distributed")   # the optional "dask" extra
    from ancf_models.studies.sweeps import Case, run_cases

    cases = [Case(Pendulum(elements=2), "exudyn", {"t_end": 0.01}), Case(Pendulum(elements=3), "exudyn", {"t_end": 0.01})]
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=2, dashboard_address=None) as client:
        results = run_cases(cases, executor=client.get_executor())
    assert [len(r.times) for r in results] == [11, 11]
    assert results[0]["tip_deflection"][-1] != results[1]["tip_deflection"][-1]


def test_bench_ships_everything_it_needs(quick):
    """The hand-written baseline ships inside the package (found wherever it is installed, and run
    by its path), imports nothing of ancf_models, and the quick run measured it."""
    import ast
    import ancf_models

    _, report = quick
    script = bm.baseline_script()
    assert script is not None and script.parent == pathlib.Path(ancf_models.__file__).parent / "studies" / "bench"
    imported = {n.module if isinstance(n, ast.ImportFrom) else a.name for n in ast.walk(ast.parse(script.read_text()))
                if isinstance(n, (ast.Import, ast.ImportFrom)) for a in getattr(n, "names", [])}
    assert not [m for m in imported if m and m.startswith("ancf_models")]
    assert report["baseline"] and not [n for n in report["notes"] if "not found" in n]
