"""Outputs any code has (issue 27): the pendulum's and the tip-mass pendulum's tip positions in the
global frame, converged and shipped (``pendulum-positions``, ``pendulum-tip-mass-positions``), so that a
code without nodal slopes (a Cosserat rod, a chain of rigid links) can be scored; every other named
case's outputs are positions, chords and angles of chords already."""
import numpy as np
import pytest

from ancf_models import mechanism_of, simulate
from ancf_models.accuracy import converged
from ancf_models.problems.ladders import converge_case

CASES = {"pendulum-positions": "pendulum", "pendulum-tip-mass-positions": "pendulum-tip-mass"}


@pytest.mark.parametrize("name", CASES)
def test_the_positions_are_shipped_with_bars_fit_to_score_to_a_thousandth(name):
    """Each output's largest error bar below 1e-5 of its peak (measured 8e-7 to 2.3e-6 on the
    pendulum): a code can be scored to 0.1 % of peak."""
    solution = converged.load(name)
    assert set(solution.values) == {"angle", "tip_x", "tip_y"}
    for output, bar in solution.bars.items():
        assert bar.max() < 1e-5 * solution.peak(output), (output, bar.max() / solution.peak(output))


@pytest.mark.parametrize("name, parent", CASES.items())
def test_the_positions_solution_agrees_with_its_cases_angle(name, parent):
    """The same problem converged twice, with different outputs: the chord angles of the two shipped
    solutions agree within their joint error bars."""
    positions, original = converged.load(name), converged.load(parent)
    assert np.allclose(positions.times, original.times)
    gap = np.abs(positions.values["angle"] - original.values["angle"])
    assert np.all(gap <= positions.bars["angle"] + original.bars["angle"])


def test_a_run_of_the_positions_mechanism_is_compared_with_its_solution():
    spec = converge_case("pendulum-positions").specification()
    result = simulate(spec, t_end=0.2)
    assert result.errors["case"] == "pendulum-positions" and set(result.errors["outputs"]) == {"angle", "tip_x",
                                                                                                "tip_y"}
    assert [o.name for o in mechanism_of(spec).outputs] == ["angle", "tip_x", "tip_y"]


def test_a_code_without_nodal_slopes_is_scored_on_the_pendulums_tip(tmp_path, capsys):
    """A file of the tip's global position alone is scored on it; the angle it lacks is named as not
    scored."""
    from ancf_models.cli import main

    result = simulate(converge_case("pendulum-positions").specification(), "reference", t_end=0.3)
    history = tmp_path / "links.csv"
    np.savetxt(history, np.column_stack([result.times, result["tip_x"], result["tip_y"]]), delimiter=",",
               header="time,tip_x,tip_y", comments="")
    assert main(["score", str(history), "--case", "pendulum-positions"]) == 0
    out = capsys.readouterr().out
    assert "tip_x" in out and "tip_y" in out and "not scored: angle" in out
