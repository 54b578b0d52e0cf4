"""The command line writes the CSV files the README promises."""
import csv
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from ancf_models.cli import main
from messages import assert_names


def _read(path):
    with open(path) as fh:
        rows = list(csv.reader(fh))
    return rows[0], np.array(rows[1:], dtype=float)


def test_pendulum_csv(in_tmp):
    proc = subprocess.run([sys.executable, "-m", "ancf_models", "run", "pendulum", "--output", "p.csv"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    header, data = _read(in_tmp / "p.csv")
    assert header == ["time", "angle", "tip_deflection"]
    assert data.shape == (1001, 3)
    assert data[0, 0] == 0.0 and data[-1, 0] == pytest.approx(1.0)
    assert np.allclose(np.diff(data[:, 0]), 1e-3)
    assert sorted(p.name for p in in_tmp.iterdir()) == ["p.csv", "p.csv.json"]   # no temporary file left
    record = json.loads((in_tmp / "p.csv.json").read_text())
    assert record["command"] == ["ancf-models", "run", "pendulum", "--output", "p.csv"]
    assert record["engine"] == "exudyn" and record["specification"]["type"] == "Pendulum"
    assert record["specification"]["fields"]["elements"] == 10
    assert record["settings"]["fields"]["step"] == 1e-3 and record["settings"]["fields"]["t_end"] == 1.0
    assert {"ancf-models", "exudyn", "numpy", "scipy", "python"} <= set(record["versions"])
    assert record["versions"]["numpy"] == np.__version__


#: Runs ``run pendulum --output x.csv`` in this process and prints the modules it loaded.
LOADED = """
import sys
from ancf_models.cli import main
assert main(["run", "pendulum", "--output", "x.csv", "--engine", sys.argv[1]]) == 0
print(" ".join(sorted(sys.modules)))
"""
#: What a run needs on neither engine (start-up time, docs/performance.md).
NOT_FOR_A_RUN = ("matplotlib", "scipy.integrate", "scipy.sparse", "scipy.linalg", "importlib.metadata", "tomllib",
                 "ancf_models.studies", "ancf_models.reports.figures", "ancf_models.model.mechanism_files",
                 "ancf_models.engines.exudyn_engine.handoff", "ancf_models.engines.ffr_engine")


@pytest.mark.parametrize("engine", ["exudyn", "reference"])
def test_run_imports_only_what_it_uses(in_tmp, engine):
    proc = subprocess.run([sys.executable, "-c", LOADED, engine], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    loaded = set(proc.stdout.split())
    assert f"ancf_models.engines.{engine}_engine" in loaded and (in_tmp / "x.csv").is_file()
    unwanted = {m for m in loaded for n in NOT_FOR_A_RUN if m == n or m.startswith(n + ".")}
    assert unwanted <= {"scipy.linalg._flapack"}, unwanted   # LAPACK's compiled module alone (reference_solver/lapack.py)
    assert ("exudyn" in loaded) == (engine == "exudyn")


@pytest.mark.parametrize("moment", ["eq45", "eq46"])
def test_slider_crank_csv(in_tmp, moment):
    assert main(["run", "slider-crank", "--moment", moment, "--output", "s.csv", "--sample", "0.01"]) == 0
    header, data = _read(in_tmp / "s.csv")
    assert header == ["time", "crank_angle", "slider_x", "rod_midpoint_deflection"]
    assert data.shape == (201, 4) and data[-1, 0] == pytest.approx(2.0)
    assert data[0, 2] == pytest.approx(0.456)


def test_set_changes_the_model_and_summary_prints(capsys):
    assert main(["run", "pendulum", "--set", "elements=4", "--set", "youngs_modulus=2e9", "--t-end", "0.1"]) == 0
    out = capsys.readouterr().out
    assert "engine exudyn: 100 steps" in out and "angle" in out and "tip_deflection" in out


def test_plot_is_written(in_tmp):
    assert main(["run", "slider-crank", "--t-end", "0.1", "--plot", "s.png"]) == 0
    assert (in_tmp / "s.png").stat().st_size > 1000


def test_static_csv_records_its_run(in_tmp):
    """``static --output`` records the specification and the load stepping beside the CSV."""
    assert main(["static", "cantilever", "--engine", "reference", "--load-steps", "2", "--output", "c.csv"]) == 0
    record = json.loads((in_tmp / "c.csv.json").read_text())
    assert record["function"] == "solve_static" and record["engine"] == "reference"
    assert record["settings"] == {"type": "StaticSettings", "fields": {"load_steps": 2, "newton_tolerance": 1e-9,
                                                                       "options": {}}}


def test_version_flag(capsys):
    """``--version`` prints the package's version and those it runs on."""
    with pytest.raises(SystemExit) as info:
        main(["--version"])
    out = capsys.readouterr().out
    assert info.value.code == 0 and out.startswith("ancf-models ") and "exudyn" in out and "numpy" in out


def test_files_honour_the_umask(in_tmp):
    """CSV, JSON and PNG files are created with mode 0666 less the umask (0644 under 022)."""
    old = os.umask(0o022)
    try:
        assert main(["run", "pendulum", "--t-end", "0.01", "--output", "p.csv", "--plot", "p.png"]) == 0
    finally:
        os.umask(old)
    for name in ("p.csv", "p.csv.json", "p.png"):
        assert (in_tmp / name).stat().st_mode & 0o777 == 0o644, name


def _help(argv, capsys) -> str:
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 0
    return capsys.readouterr().out


def test_usage_names_the_command_it_was_run_as(capsys):
    """The installed command's usage says ``ancf-models``; ``python -m ancf_models`` says its own."""
    assert _help(["-h"], capsys).startswith("usage: ancf-models ")
    proc = subprocess.run([sys.executable, "-m", "ancf_models", "run", "-h"], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0 and proc.stdout.startswith("usage: python -m ancf_models run ")


def test_help_matches_the_program(capsys):
    """The top-level help names the three engines; each command's help describes it; ``static`` offers
    what the cantilever and a mechanism file take (and no dynamic option); ``run`` shows its defaults."""
    from ancf_models.engines import ENGINES
    from ancf_models.problems.cases import CASES

    top = " ".join(_help(["-h"], capsys).split())
    assert all(f"({engine})" in top for engine in ENGINES) and "floating frame of reference" in top
    validate = " ".join(_help(["validate", "-h"], capsys).split())
    assert f"on the {len(CASES)} named cases" in validate and all(c.name in validate for c in CASES)
    static = _help(["static", "-h"], capsys)
    assert "modes.rod" not in static and "--t-end" not in static and "--moment" not in static
    assert all(fact in " ".join(static.split()) for fact in ("load_parameter", "key path", "NAME.toml",
                                                             "--estimate-error"))
    run = " ".join(_help(["run", "-h"], capsys).split())
    assert ("--step H time step (s); default: the model's (pendulum 0.001, slider-crank 0.001, spin-up-beam 0.01, "
            "hub-beam 0.01, flexible-pendulum 0.001)") in run


def test_negative_step_is_a_value_refused_as_bad_input(capsys):
    """``--step -1e-3`` parses as a number and is refused before anything runs, naming the step."""
    assert main(["run", "pendulum", "--step", "-1e-3"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "expected one argument" not in err, err     # not argparse's refusal
    assert_names(err, "step", -0.001)


def test_run_says_what_it_wrote(in_tmp, capsys):
    assert main(["run", "pendulum", "--t-end", "0.01", "--output", "p.csv", "--plot", "p.png", "--quiet"]) == 0
    assert capsys.readouterr().out.splitlines() == ["wrote p.csv and its record p.csv.json", "wrote p.png"]


def test_accuracy_chooses_the_setting_and_says_how(capsys):
    """``--accuracy 1e-2`` on eq. 46 runs the table's cheapest measured setting and says which, before
    the errors against the converged solution; beside ``--step`` or ``--option`` it is refused by name
    before anything runs."""
    assert main(["run", "slider-crank", "--moment", "eq46", "--accuracy", "1e-2"]) == 0
    lines = capsys.readouterr().out.splitlines()
    asked = next(i for i, line in enumerate(lines) if line.startswith("accuracy asked: 0.01 of each output's peak; "
                                                                       "chosen from the table: exudyn"))
    assert lines[asked + 1] == "accuracy, against the converged solution of slider-crank-eq46:"
    for given in (["--step", "1e-4"], ["--option", "reduced_integration=1"]):
        assert main(["run", "pendulum", "--accuracy", "1e-2", *given]) == 2
        assert_names(capsys.readouterr().err, "--accuracy", given[0])
