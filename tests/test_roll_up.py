"""The cantilever rolled up by an end moment (problems/classic.py): exact circles at every load, both ANCF
engines converging to them, the FFR saying the roll-up is outside its range, the shipped solution."""
import math

import numpy as np
import pytest

from ancf_models import solve_static
from ancf_models.accuracy import converged
from ancf_models.cli import main
from ancf_models.errors import BadInput
from ancf_models.problems.classic import RollUp, roll_up_exact, rolled_up_tip
from messages import assert_names, raises


def _worst(result, spec) -> float:
    """The largest distance (over the load path and both axes) of the tip from the exact circle's, over L."""
    exact = roll_up_exact(spec, result.times)
    return max(float(np.max(np.abs(result[name] - exact[name]))) for name in exact) / spec.length


def test_the_exact_tip_closes_the_circle_at_one_turn():
    x, y = rolled_up_tip(2.0, [0.0, 0.25, 0.5, 1.0])
    assert np.allclose(x, [0.0, 2.0 * (2.0 / math.pi - 1.0), -2.0, -2.0], atol=1e-15)
    assert np.allclose(y, [0.0, 4.0 / math.pi, 4.0 / math.pi, 0.0], atol=1e-15)
    near = rolled_up_tip(1.0, [1e-9, 2e-8])       # the series and the closed form meet
    assert np.allclose(near[1], [math.pi * 1e-9, math.pi * 2e-8], rtol=1e-9)
    spec = RollUp()
    assert spec.tip_moment == pytest.approx(2.0 * math.pi * spec.beam.bending_stiffness / spec.length)


def test_exudyn_reaches_the_circle_at_fourth_order():
    """Measured: 2.1e-3 L on 8 elements, 1.0e-4 L on 16 (a factor 21); tolerance twice that."""
    coarse, fine = (solve_static(RollUp(elements=n), "exudyn") for n in (8, 16))
    assert _worst(fine, RollUp()) < 2e-4
    assert _worst(coarse, RollUp()) > 10 * _worst(fine, RollUp())


def test_the_papers_element_reaches_the_circle_on_a_fine_mesh():
    """Measured: 8.8e-3 L on 32 elements, 7.4e-4 L on 64 (its limit lies about 4e-3 L from the circle at
    one turn: docs/accuracy.md)."""
    assert _worst(solve_static(RollUp(elements=64), "reference"), RollUp()) < 1.5e-3


def test_the_ffr_says_the_roll_up_is_outside_its_range():
    result = solve_static(RollUp(elements=8), "ffr")
    small = result.info["small_deformation"]
    assert not small["within"] and small["elastic_rotation"] > 10 * small["limit"]
    assert _worst(result, RollUp()) > 0.1                                   # and it is far off (measured 0.86 L)


def test_the_shipped_solution_holds_the_exact_circle_within_its_bar():
    solution = converged.load("roll-up")
    exact = roll_up_exact(RollUp(), solution.times)
    for name, values in exact.items():
        limit, bar = solution.at(name, solution.times)
        assert np.all(np.abs(limit - values) <= bar), name


def test_the_command_line_rolls_it_up_with_its_accuracy(capsys):
    assert main(["static", "roll-up", "--set", "elements=16"]) == 0
    out = capsys.readouterr().out
    assert_names(out, "turns", "tip_x_displacement", "converged solution of roll-up", "% of peak")
    assert "OFF BY MORE THAN" not in out


def test_turns_may_not_be_negative():
    with raises(BadInput, "turns", -1):
        RollUp(turns=-1.0)
