"""Outputs any code has (issue 27): code-neutral twins of the named cases, converged and shipped, so that
a code without nodal slopes (a Cosserat rod, a chain of rigid links) can be scored: the pendulum's and
the tip-mass pendulum's tip position in the global frame (their ``tip_deflection`` is measured from the
slope at the pin), the slider-cranks' rod mid-point position besides their outputs."""
import numpy as np
import pytest

from ancf_models import mechanism_of, simulate
from ancf_models.accuracy import converged
from ancf_models.problems.ladders import converge_case

#: Each twin: its parent case, the positions it adds, and the largest bar over peak it may have (about
#: twice the largest measured: docs/benchmarks.md).
TWINS = {"pendulum-positions": ("pendulum", ("tip_x", "tip_y"), 5e-6),
         "pendulum-tip-mass-positions": ("pendulum-tip-mass", ("tip_x", "tip_y"), 1e-6),
         "slider-crank-eq45-positions": ("slider-crank-eq45", ("rod_midpoint_x", "rod_midpoint_y"), 1e-6),
         "slider-crank-eq46-positions": ("slider-crank-eq46", ("rod_midpoint_x", "rod_midpoint_y"), 2.5e-4)}


@pytest.mark.parametrize("name", TWINS)
def test_the_positions_are_shipped_with_their_bars(name):
    """The positions' largest error bars over their peaks within about twice those measured."""
    parent, positions, largest = TWINS[name]
    solution = converged.load(name)
    assert set(positions) <= set(solution.values)
    for output in positions:
        assert solution.bars[output].max() < largest * solution.peak(output), \
            (output, solution.bars[output].max() / solution.peak(output))


@pytest.mark.parametrize("name", TWINS)
def test_a_twin_agrees_with_its_case_on_every_output_they_share(name):
    """The same problem converged twice, with different outputs: the outputs both have agree within
    their joint error bars, or, where the two solutions are different engines' limits, within as many
    joint bars as those engines' limits part by (the record's agreement: the pendulum's angle, whose
    converged solution is the paper's element's since its time ladder is in tolerances, the twin's still
    Exudyn's; the two formulations part by 2.0 joint bars there, docs/accuracy.md)."""
    twin, original = converged.load(name), converged.load(TWINS[name][0])
    shared = set(twin.values) & set(original.values)
    assert shared and np.allclose(twin.times, original.times)
    for output in shared:
        gap = np.abs(twin.values[output] - original.values[output])
        mine, theirs = twin.record["chosen"][output], original.record["chosen"][output]
        parting = 1.0 if mine["engine"] == theirs["engine"] else max(1.0, theirs["agreement"], mine["agreement"])
        assert np.all(gap <= parting * (twin.bars[output] + original.bars[output])), output


def test_a_run_of_a_twin_is_compared_with_its_solution():
    spec = converge_case("pendulum-positions").specification()
    result = simulate(spec, t_end=0.2)
    assert result.errors["case"] == "pendulum-positions"
    assert set(result.errors["outputs"]) == {"angle", "tip_x", "tip_y"}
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
