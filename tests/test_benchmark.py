"""The work-precision benchmark: ``bench --quick`` writes complete, well-formed output;
the physical errors and the cheapest fronts; the shipped table; Exudyn's explicit solver with
penalty joints (``simulate(accuracy=...)``: tests/test_accuracy.py).  No test asserts a wall time."""
import csv
import functools
import json
import math
import pathlib
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pytest

from ancf_models import Pendulum, simulate
from ancf_models.accuracy import converged, metrics
from ancf_models.accuracy.table import TABLE, TABLE_COLUMNS, read_table
from ancf_models.cli import main
from ancf_models.engines import engine_profile
from ancf_models.engines.ffr_engine.options import PAPER_MODES
from ancf_models.errors import BadInput, SimulationError
from ancf_models.model.specification import mechanism_of
from ancf_models.problems.cases import BENCHMARK_NAMES, case
from ancf_models.reports.bench import format_summary, read_report, update_table
from ancf_models.settings import DEFAULT_STEP
from ancf_models.studies import bench as bm
from ancf_models.studies.bench.analyse import QUICK_VERDICT
from messages import raises

# ``bench --quick`` is a sweep of seconds per benchmark: the tests of its report are the full tier's; the
# everyday tier measures a few runs through the sweeps' executors
# (test_any_executor_runs_the_sweeps_and_every_run_has_its_physical_error) and draws the figures of a saved
# report (tests/test_figures.py).


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    """One ``bench --quick`` run of every benchmark through the command line (default executors:
    process pools); the tests taking it are the full tier's."""
    out = tmp_path_factory.mktemp("bench") / "out"
    assert main(["bench", "--quick", "--out", str(out)]) == 0
    return out, json.loads((out / "bench.json").read_text())


def _measured(report) -> set:
    """The benchmarks the quick run was asked for."""
    return set(report["benchmarks"])


@pytest.mark.slow
def test_quick_bench_covers_every_benchmark(quick):
    _, report = quick
    assert _measured(report) == set(BENCHMARK_NAMES)


@pytest.mark.slow
def test_quick_bench_writes_every_file(quick):
    """Every table and figure is written, and no temporary file is left."""
    out, report = quick
    names = {p.name for p in out.iterdir()}
    expected = {"bench.json", "histories.npz", "work_precision.csv", "baseline.csv", "scaling.csv", "scaling.png"}
    expected |= {f"work_precision_{b}.png" for b in _measured(report)}
    expected |= {f"work_precision_physical_{b}.png" for b in _measured(report) if b in converged.names()}
    assert expected <= names
    assert not [n for n in names if n.startswith(".tmp")]
    for name in expected:
        if name.endswith(".png"):
            assert (out / name).stat().st_size > 10_000


@pytest.mark.slow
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
                assert r["solve_time"] > 0 and r["call_time"] >= r["solve_time"] and r["repeats"] >= 1
                assert r["steps"] > 0
                if r["mesh"] == 1:   # the self-convergence error: against its engine's reference on the case's mesh
                    assert set(r["errors"]) == outputs and all(e >= 0 for e in r["errors"].values())
                    assert math.isfinite(r["max_relative_error"])
                else:
                    assert r["errors"] == {} and math.isnan(r["max_relative_error"])
        default = bm.default_run(report, name)
        assert default is not None and default["process_time"] > 0   # the whole-process run
        exudyn_ga = [r for r in rows if r["family"] == engine_profile("exudyn").reference_family]
        assert all(r["status"] == "ok" and r["newton_iterations"] >= r["steps"] for r in exudyn_ga)
        assert all(r["sample"] == bm.QUICK.sample for r in rows if r["engine"] != "ffr")


@pytest.mark.slow
def test_quick_bench_measures_the_ffr_families(quick):
    """The FFR's families (its default, the linear FFR, twice the modes): their steps, options, modes,
    sample grids, errors and reference."""
    _, report = quick
    assert "ffr" in report["engines"]
    profile = engine_profile("ffr")
    default, linear, modes = (profile.family(n) for n in ("ffr GA", "ffr GA stiffening=none", "ffr GA modes"))
    for name, entry in report["benchmarks"].items():
        assert entry["references"]["ffr"]["step"] == min(p.step for p in default.quick) / bm.QUICK.reference_divisor
        rows = [r for r in report["runs"] if r["benchmark"] == name and r["engine"] == "ffr"]
        steps = {(r["family"], r["mesh"], r["step"]) for r in rows}
        assert steps == {(f.name, p.mesh, p.step) for f in profile.bench for p in f.quick}
        for r in rows:
            assert r["status"] == "ok" and r["steps"] > 0 and r["newton_iterations"] >= r["steps"]
            assert r["options"] == ({"stiffening": "none"} if r["family"] == linear.name else {})
            # the modes ran: the case's own, or twice them on twice the elements
            beams = mechanism_of(case(name).spec).beams
            assert r["modes"] == "/".join(str(PAPER_MODES[case(name).spec.kind][p.name] * r["mesh"]) for p in beams)
            assert r["elements"] == "/".join(str(p.beam.elements * r["mesh"]) for p in beams)
            # a step above the sample interval is sampled on a coarser common grid
            assert r["sample"] == (r["step"] if r["step"] > bm.QUICK.sample else bm.QUICK.sample)
            assert all(math.isfinite(e) and e > 0 for e in r["errors"].values())
            assert (r["mesh"] == 1) == bool(r["errors"])
        assert {r["mesh"] for r in rows if r["family"] == modes.name} == {2}
    assert any("linear FFR" in note for note in report["notes"])


def test_config_samples_a_long_step_on_a_coarser_common_grid():
    """A step longer than the sample interval runs on the smallest common grid."""
    sample = lambda step: bm.Config("f", "ffr", step).run_sample(2e-3)
    assert [sample(h) for h in (1e-2, 5e-3, 3e-3, 2e-3, 1.25e-4, None)] == [1e-2, 1e-2, 6e-3, 2e-3, 2e-3, 2e-3]
    assert bm.Config("f", "ffr", 5e-3).kwargs(1.0, 2e-3) == {"t_end": 1.0, "sample": 1e-2, "step": 5e-3}


@pytest.mark.slow
def test_the_baseline_at_a_step_above_the_grid_runs_on_a_coarser_one():
    """The full plan's 2 ms baseline on its 1 ms grid: the baseline and the package's default at the
    same step both sampled every 2 ms, the same motion to about twice the difference measured (the
    baseline stops Newton by Exudyn's own criterion, the package by its ``auto`` rule)."""
    task = bm.Task("baseline", "pendulum", "exudyn", t_end=0.02, sample=1e-3, step=2e-3, repeats=1)
    data = bm.run_task(task)
    assert data["status"] == "ok" and np.allclose(data["times"], np.arange(11) * 2e-3)
    for name, values in data["outputs"].items():
        assert len(data["package_outputs"][name]) == len(values)
        assert np.abs(data["package_outputs"][name] - values).max() <= 2e-7 * np.abs(values).max()   # 2.3e-8, 8.6e-8 measured


@pytest.mark.slow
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
    # the FFR: timed against Exudyn at the same step and scaled; its targets against Exudyn and, beside
    # it, against the reference engine (issue 26)
    assert math.isfinite(report["scaling_fit"]["ffr"]["all"])
    assert "ffr GA / Exudyn GA at the same step" in names
    assert ("ffr GA / reference GA at the same step" in names) == ("reference" in report["engines"])
    found = {t["target"]: t for t in report["targets"]}
    if "reference" in report["engines"]:
        against = found["ffr GA / reference GA at the same step"]
        assert against["value"] == pytest.approx(max(r["ffr_solve_time"] / r["reference_solve_time"]
                                                     for r in report["engines_same_step"]))
        assert against["limit"] == 1.0 and found["reference GA / Exudyn GA at the same step"]["limit"] == 1.2
    for row in report["engines_same_step"]:
        assert row["against"] == "exudyn"
        assert row["ffr_ratio"] == pytest.approx(row["ffr_solve_time"] / row["exudyn_solve_time"])
        assert row["reference_ratio"] == pytest.approx(row["reference_solve_time"] / row["exudyn_solve_time"])
        assert row["ffr_time_per_step"] == pytest.approx(row["ffr_solve_time"] / row["steps"])
        for engine in report["engines"]:   # the floor beside every time (studies/bench/floor.py)
            floor = row[f"{engine}_floor_time_per_step"]
            assert 0 < floor < row[f"{engine}_time_per_step"] and row[f"{engine}_floor_flops_per_step"] > 0
            assert row[f"{engine}_measured_over_floor"] == pytest.approx(row[f"{engine}_time_per_step"] / floor)
    for t in report["targets"]:   # a quick run measures the ratios but gives them no verdict
        assert math.isfinite(t["value"]) and t["passed"] is None and "not measured in --quick" in t["detail"]


@pytest.mark.slow
def test_quick_bench_summary_presents_no_nan_or_negative_order(quick):
    """The quick run's text summary: no NaN, no negative observed order, no recommendation from runs too short
    to rank settings; the Richardson checks name every reference."""
    _, report = quick
    text = format_summary(report)
    assert "nan" not in text.lower() and "p=-" not in text
    assert f"recommended: {QUICK_VERDICT}" in text
    assert "scaling exponent: p in" in text and "elements^p" in text           # the exponent said in words
    assert "% of the output's peak" in text                                    # relative errors as everywhere
    assert "floor µs/step" in text and "measured/floor" in text                # the floor beside every time
    checks = text.split("references (Richardson", 1)[1].split("\nnote: ")[0]
    assert checks.count(" h=") == sum(len(e["references"]) for e in report["benchmarks"].values())


@pytest.mark.slow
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


@pytest.mark.slow
def test_bench_from_a_saved_report_measures_nothing(quick, tmp_path):
    """``bench --from`` re-analyses a saved report, comparing its saved histories with the converged
    solutions again; without them it keeps the physical errors it has; a missing file is an error."""
    out, report = quick
    assert main(["bench", "--from", str(out / "bench.json"), "--out", str(tmp_path / "again")]) == 0
    again = json.loads((tmp_path / "again" / "bench.json").read_text())
    assert again["targets"] == report["targets"] and again["runs"] == report["runs"]
    assert again["cheapest"] == report["cheapest"] and again["fronts"] == report["fronts"]
    saved = read_report(tmp_path / "again" / "bench.json")
    labels = {r["label"] for r in report["runs"] if r["status"] == "ok"}
    assert {label for runs in saved["histories"].values() for label in runs} >= labels
    alone = tmp_path / "alone"
    alone.mkdir()
    (alone / "bench.json").write_text((out / "bench.json").read_text())   # no histories beside it
    assert bm.reanalyse(read_report(alone / "bench.json"))["runs"] == report["runs"]
    assert (tmp_path / "again" / "scaling.png").is_file()
    assert main(["bench", "--from", str(tmp_path / "missing.json")]) == 2


def test_any_executor_runs_the_sweeps_and_every_run_has_its_physical_error():
    """The benchmark runs on any executors given; each run, on the case's mesh or a refined one,
    is compared with the case's converged solution (eq. 45, shipped), as its own run would be."""
    plan = bm.Plan(quick=True, families=("exudyn GA", "exudyn GA mesh"), repeats=1, reference_divisor=2, sample=2e-3,
                   t_end=(("slider-crank-eq45", 0.02),), baseline_steps=(), scaling_elements=(), process_runs="none")
    with ProcessPoolExecutor(max_workers=2) as pool, ThreadPoolExecutor(max_workers=1) as timing:
        report = bm.run_bench(plan, ("slider-crank-eq45",), ("exudyn",), executor=pool, timing_executor=timing)
    assert len(report["runs"]) == len(bm.configurations(plan, ("exudyn",))) == 3
    assert all(r["status"] == "ok" for r in report["runs"])
    solution = converged.load("slider-crank-eq45")
    entry = report["benchmarks"]["slider-crank-eq45"]["converged"]
    assert entry["bars"] == {o: float(b.max()) for o, b in solution.bars.items()}
    for r in report["runs"]:
        model, kwargs = bm.Config(r["family"], "exudyn", r["step"], mesh=r["mesh"]).setup(
            case("slider-crank-eq45").spec, 0.02, plan.sample)
        again = simulate(model, "exudyn", **kwargs)
        assert r["elements"] == "/".join(str(p.beam.elements) for p in mechanism_of(model).beams)
        for name, e in again.errors["outputs"].items():
            assert r["physical_errors"][name] == pytest.approx(e["error"], rel=1e-6)
            assert r["physical_bars"][name] == pytest.approx(e["bar"]) and e["bar"] <= entry["bars"][name] * 1.01
        assert r["max_physical_relative_error"] == pytest.approx(
            max(e["relative"] for e in again.errors["outputs"].values()), rel=1e-6)
    assert {r["mesh"] for r in report["runs"]} == {1, 2}
    # the cheapest fronts, the cheapest settings and the defaults' worth are read from these rows
    fronts = report["fronts"]["slider-crank-eq45"]
    assert set(fronts) == {*solution.values, bm.EVERY_OUTPUT}
    for output, by_engine in fronts.items():
        assert set(by_engine) == {"exudyn", bm.EVERY_ENGINE} and by_engine["exudyn"] == by_engine[bm.EVERY_ENGINE]
        assert by_engine["exudyn"] == _non_dominated(report["runs"], output)
    worth = report["defaults_worth"]
    assert [(d["benchmark"], d["engine"], d["label"]) for d in worth] == [("slider-crank-eq45", "exudyn",
                                                                          "exudyn GA h=0.001")]
    assert {c["threshold"] for c in report["cheapest"]} == set(bm.THRESHOLDS)


def _non_dominated(runs, output) -> list:
    """The labels of the runs no other run dominates in solve time and physical error of ``output``
    (relative to peak; every output: the largest), by increasing solve time."""
    error = lambda r: (r["max_physical_relative_error"] if output == bm.EVERY_OUTPUT
                       else r["physical_errors"][output] / r["converged_peaks"][output])
    ok = [r for r in runs if r["status"] == "ok"]
    beaten = lambda r: any(o is not r and o["solve_time"] <= r["solve_time"] and error(o) <= error(r)
                           and (o["solve_time"], error(o)) != (r["solve_time"], error(r)) for o in ok)
    return [r["label"] for r in sorted(ok, key=lambda r: r["solve_time"]) if not beaten(r)]


@pytest.mark.parametrize("seed", range(5))
def test_the_front_is_the_front(seed):
    """:func:`front` keeps exactly the points no other point dominates (ties, NaN and inf included)."""
    rng = np.random.default_rng(seed)
    points = [tuple(p) for p in np.round(rng.uniform(0, 5, (40, 2)), 0)]   # many ties
    points += [(math.nan, 0.0), (1.0, math.inf)]
    on = bm.front(points)
    finite = [i for i, p in enumerate(points) if all(map(math.isfinite, p))]
    dominated = lambda i: any(points[j][0] <= points[i][0] and points[j][1] <= points[i][1] and points[j] != points[i]
                              for j in finite)
    first = {p: min(i for i in finite if points[i] == p) for p in map(points.__getitem__, finite)}
    assert on == sorted(i for i in finite if not dominated(i) and first[points[i]] == i)
    assert all(points[a][1] > points[b][1] for a, b in zip(sorted(on, key=lambda i: points[i]),
                                                          sorted(on, key=lambda i: points[i])[1:]))


@functools.lru_cache(maxsize=None)
def _mechanism(name: str):
    """The mechanism of the benchmark ``name`` (built once: the table has hundreds of rows)."""
    return mechanism_of(case(name).spec)


def _beams(name: str):
    return _mechanism(name).beams


def test_the_shipped_table_states_the_mesh_and_the_physical_errors():
    """The table's mesh columns say what ran, and its physical errors are those against the shipped
    converged solutions, with their error bars and peaks; the self-convergence error is on the case's
    own mesh only."""
    table = read_table()
    shipped = set(converged.names())
    solutions = {name: converged.load(name) for name in shipped}       # read once, not once a row
    for r in table:
        mesh = r["mesh"]
        assert mesh == int(mesh) >= 1
        assert r["elements"] == "/".join(str(p.beam.elements * int(mesh)) for p in _beams(r["benchmark"])), r["label"]
        # a failed run (the FFR on twice its modes at 10 ms diverges after eq. 46's jump) reports no modes
        assert (r["modes"] != "") == (r["engine"] == "ffr" and r["status"] == "ok"), r["label"]
        outputs = [o.name for o in _mechanism(r["benchmark"]).outputs]
        if r["status"] != "ok":
            continue
        assert all(math.isfinite(r[f"error:{n}"]) for n in outputs) == (mesh == 1)
        if r["benchmark"] not in shipped:
            assert all(math.isnan(r[f"physical_error:{n}"]) for n in outputs)
            continue
        solution = solutions[r["benchmark"]]
        for n in outputs:
            assert r[f"physical_error:{n}"] >= 0
            assert r[f"converged_peak:{n}"] == pytest.approx(solution.peak(n), rel=1e-5)
            bar = float(solution.bars[n].max())   # the largest on the converged solution's grid, the run's own
            assert r[f"physical_bar:{n}"] == pytest.approx(bar, rel=1e-5) if r["step"] <= 1e-3 else \
                0 < r[f"physical_bar:{n}"] <= bar * (1 + 1e-5)   # a coarser run's samples: a part of the grid
        assert r["max_physical_relative_error"] == pytest.approx(
            max(r[f"physical_error:{n}"] / r[f"converged_peak:{n}"] for n in outputs), rel=1e-4)
    for engine in {r["engine"] for r in table}:   # every point of every family of the engine's profile
        labels = {f"{f.name} {p.label}" for f in engine_profile(engine).bench for p in f.full}
        for name in BENCHMARK_NAMES:
            assert {r["label"] for r in table if r["benchmark"] == name and r["engine"] == engine} == labels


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


@pytest.mark.slow
def test_write_table_replaces_only_the_engines_run(quick, tmp_path):
    """``bench --write-table`` puts the engines (and benchmarks) it ran into the table and keeps the other
    engines' (and benchmarks') rows."""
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
    # one benchmark's rows replaced, the other benchmarks' kept (bench --model ... --write-table)
    path.write_text(TABLE.read_text())
    update_table(path, report["runs"], ("exudyn",), ("pendulum",))
    lines = path.read_text().splitlines()
    assert [line for line in lines if not line.startswith("pendulum,exudyn,")] == \
        [line for line in shipped if not line.startswith("pendulum,exudyn,")]
    assert sum(line.startswith("pendulum,exudyn,") for line in lines) == \
        sum(r["benchmark"] == "pendulum" and r["engine"] == "exudyn" for r in report["runs"]) > 0
    path.write_text("benchmark,engine,step\npendulum,exudyn,0.001\n")   # another format
    with raises(BadInput, path, "columns"):
        update_table(path, report["runs"], ("ffr",))
    update_table(path, report["runs"], ("exudyn", "ffr"))
    assert {r["engine"] for r in read_table(path)} == {"exudyn", "ffr"}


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
    with raises(SimulationError, "exudyn", "non-finite"):      # above the stability limit
        simulate(spec, t_end=0.1, step=1e-4, options={"solver": "RK44"})
    with raises(BadInput, "solver", "nope", "RK44"):
        simulate(spec, t_end=0.1, options={"solver": "nope"})
    with raises(BadInput, "penalty_stiffness", -1.0):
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


@pytest.mark.slow
def test_bench_ships_everything_it_needs(quick):
    """The hand-written baseline ships inside the package (found wherever it is installed, and run
    by its path), imports nothing of ancf_models, and the quick run measured it."""
    import ast

    import ancf_models

    _, report = quick
    script = bm.baseline_script("exudyn")
    assert script is not None and script.parent == pathlib.Path(ancf_models.__file__).parent / "engines" / "exudyn_engine"
    imported = {n.module if isinstance(n, ast.ImportFrom) else a.name for n in ast.walk(ast.parse(script.read_text()))
                if isinstance(n, (ast.Import, ast.ImportFrom)) for a in getattr(n, "names", [])}
    assert not [m for m in imported if m and m.startswith("ancf_models")]
    assert report["baseline"] and not [n for n in report["notes"] if "not found" in n]
