"""The large-deflection cantilever's exact answer, the elastica (nobody here wrote it), and
the static command.  (Each engine against it: tests/test_engine_contract.py,
tests/test_exudyn_engine.py, tests/test_cross_validation.py.)"""
import numpy as np
import pytest

from ancf_models.cli import main
from ancf_models.problems.elastica import MATTIASSON, tip_displacement


@pytest.mark.parametrize("k", sorted(MATTIASSON))
def test_shooting_elastica_reproduces_mattiasson(k):
    # Mattiasson's table is rounded to 5 digits
    assert np.allclose(tip_displacement(k), MATTIASSON[k], rtol=0.0, atol=6e-6)


def test_static_cli_csv(in_tmp):
    assert main(["static", "cantilever", "--set", "load_parameter=2", "--load-steps", "4", "--output", "c.csv"]) == 0
    lines = (in_tmp / "c.csv").read_text().splitlines()
    assert lines[0] == "load_parameter,tip_x_displacement,tip_y_displacement"
    rows = np.array([line.split(",") for line in lines[1:]], dtype=float)
    assert np.allclose(rows[:, 0], [0.5, 1.0, 1.5, 2.0])
    assert rows[1, 2] == pytest.approx(-MATTIASSON[1.0][1], abs=1e-4)
