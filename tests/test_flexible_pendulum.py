"""The very flexible pendulum of Berzeri & Shabana (problems/classic.py): their parameters, outputs any code
has, both ANCF engines converging together, the shipped converged solution scoring a run."""
import numpy as np
import pytest

from ancf_models import simulate
from ancf_models.accuracy import converged
from ancf_models.problems.catalog import make_model
from ancf_models.problems.classic import FlexiblePendulum
from ancf_models.problems.paper import Pendulum


def test_it_is_the_papers_pendulum_longer_and_softer():
    spec = FlexiblePendulum()
    paper = Pendulum()
    assert (spec.length, spec.youngs_modulus) == (1.2, 0.7e6)
    assert (spec.area, spec.second_moment_of_area, spec.density) == (paper.area, paper.second_moment_of_area,
                                                                      paper.density)
    assert spec.name == "flexible-pendulum" and make_model("flexible-pendulum", elements=8).elements == 8
    assert [o.name for o in spec.mechanism().outputs] == ["angle", "tip_x", "tip_y"]


def test_the_tip_starts_at_its_length_and_swings_below_the_pin():
    result = simulate(FlexiblePendulum(elements=8), "reference", t_end=0.3, step=1e-3)
    assert result["tip_x"][0] == pytest.approx(1.2) and result["tip_y"][0] == pytest.approx(0.0, abs=1e-15)
    assert np.all(np.hypot(result["tip_x"], result["tip_y"]) < 1.2 * 1.02)     # stretched a little (0.5 %)
    assert result["tip_y"][-1] < -0.3                                           # measured -0.44 m at 0.3 s


def test_the_ancf_engines_approach_each_other_with_the_mesh():
    """The tip's largest distance between the engines over 0.4 s: measured 1.30e-2 m on 8 elements, 2.7e-3 m
    on 16 (bounds twice those, and at least a halving)."""
    gaps = []
    for n in (8, 16):
        runs = [simulate(FlexiblePendulum(elements=n), engine, t_end=0.4, step=5e-4) for engine in ("exudyn",
                                                                                                    "reference")]
        gaps.append(max(float(np.max(np.abs(runs[0][o] - runs[1][o]))) for o in ("tip_x", "tip_y")))
    assert gaps[0] < 2.6e-2 and gaps[1] < 5.4e-3 and gaps[1] < gaps[0] / 2


def test_a_run_is_scored_against_the_shipped_solution():
    result = simulate(FlexiblePendulum(elements=8), "exudyn", t_end=0.2)
    assert result.errors["case"] == "flexible-pendulum"
    assert set(result.errors["outputs"]) == {"angle", "tip_x", "tip_y"}


def test_a_code_without_nodal_slopes_is_scored_on_the_tip_alone(tmp_path, capsys):
    """A file of the tip's global position only (what a Cosserat rod or a chain of rigid links has) is
    scored on it, and the output it lacks is named as not scored."""
    from ancf_models.cli import main

    result = simulate(FlexiblePendulum(elements=8), "reference", t_end=0.2)
    history = tmp_path / "rod.csv"
    rows = np.column_stack([result.times, result["tip_x"], result["tip_y"]])
    np.savetxt(history, rows, delimiter=",", header="time,tip_x,tip_y", comments="")
    assert main(["score", str(history), "--case", "flexible-pendulum"]) == 0
    out = capsys.readouterr().out
    assert "tip_x" in out and "tip_y" in out
    assert "not scored: angle" in out
