"""The large-deflection cantilever against the elastica (an exact answer nobody here wrote)."""
import numpy as np
import pytest

from ancf_models import solve_static
from ancf_models.cli import main
from ancf_models.problems.elastica import MATTIASSON, tip_displacement
from ancf_models.problems.paper import Cantilever


@pytest.mark.parametrize("k", sorted(MATTIASSON))
def test_shooting_elastica_reproduces_mattiasson(k):
    # Mattiasson's table is rounded to 5 digits
    assert np.allclose(tip_displacement(k), MATTIASSON[k], rtol=0.0, atol=6e-6)


def _errors(result):
    """Largest tip error over length per load step against the shooting elastica."""
    exact = np.array([tip_displacement(k) for k in result.times])
    return np.maximum(np.abs(-result["tip_x_displacement"] - exact[:, 0]),
                      np.abs(-result["tip_y_displacement"] - exact[:, 1]))


def test_exudyn_cantilever_within_1e_4_of_elastica_at_16_elements():
    result = solve_static(Cantilever(), load_steps=10)
    assert np.allclose(result.times, np.arange(1, 11))
    errors = _errors(result)
    # measured 2e-6 .. 5.1e-5 L, growing with the load: the cable is extensible
    # (axial strain P/EA = 8.3e-5 at PL^2/EI = 10), the elastica is not
    assert errors.max() < 1e-4


def test_exudyn_cantilever_converges_with_the_mesh():
    coarse, fine = (_errors(solve_static(Cantilever(elements=n), load_steps=10)).max() for n in (4, 8))
    assert fine < coarse / 4


def test_static_cli_csv(in_tmp):
    assert main(["static", "cantilever", "--set", "load_parameter=2", "--load-steps", "4", "--output", "c.csv"]) == 0
    lines = (in_tmp / "c.csv").read_text().splitlines()
    assert lines[0] == "load_parameter,tip_x_displacement,tip_y_displacement"
    rows = np.array([line.split(",") for line in lines[1:]], dtype=float)
    assert np.allclose(rows[:, 0], [0.5, 1.0, 1.5, 2.0])
    assert rows[1, 2] == pytest.approx(-MATTIASSON[1.0][1], abs=1e-4)
