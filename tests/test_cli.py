"""The command line writes the CSV files the README promises."""
import csv
import subprocess
import sys

import numpy as np
import pytest

from ancf_models.cli import main


def _read(path):
    with open(path) as fh:
        rows = list(csv.reader(fh))
    return rows[0], np.array(rows[1:], dtype=float)


def test_pendulum_csv(in_tmp):
    proc = subprocess.run([sys.executable, "-m", "ancf_models", "run", "pendulum", "--output", "p.csv"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    header, data = _read(in_tmp / "p.csv")
    assert header == ["time", "angle", "tip_deflection"]
    assert data.shape == (1001, 3)
    assert data[0, 0] == 0.0 and data[-1, 0] == pytest.approx(1.0)
    assert np.allclose(np.diff(data[:, 0]), 1e-3)
    assert [p.name for p in in_tmp.iterdir()] == ["p.csv"]   # nothing else, no temporary file left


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
