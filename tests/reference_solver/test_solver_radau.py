"""The reference solver's Radau IIA integrator (``options={"method": "Radau5"}``, reference_solver.radau) on
problems built from its own plain description: an exact free fall from an initial velocity, a cantilever
under a tip moment that is cut off (a law that jumps) against DOP853, the error falling with the tolerance,
and what it refuses or reports as a failure.  NumPy, pytest and reference_solver alone: this folder runs
without ancf_models.
"""
import dataclasses
import math

import numpy as np
import pytest

from reference_solver import InvalidInput, SolverFailure, System, integrate
from reference_solver import description as d

#: A steel strip: E a (N), E I (N m^2), rho a (kg/m), length (m).
EA, EI, RHO_A, LENGTH = 2.1e7, 2.1e11 * 1e-8 / 12, 0.785, 1.0


def beam(elements=2, angle=0.0, velocities=None):
    s = np.linspace(0.0, LENGTH, elements + 1)
    c, si = math.cos(angle), math.sin(angle)
    nodes = np.column_stack([s * c, s * si, np.full_like(s, c), np.full_like(s, si)])
    return d.Beam(nodes, LENGTH, EA, EI, RHO_A, velocities=velocities)


def law(pieces, breakpoints=()):
    """A law of plain functions of t (their derivatives are not needed here)."""
    return d.TimeLaw(tuple((lambda t, derivative=0, f=f: f(t)) for f in pieces), tuple(breakpoints))


def run(problem, t_end, sample, options):
    system = System(problem)
    steps = round(t_end / sample)
    return integrate(system, d.Integration(t_end, sample, steps, np.arange(steps + 1) * sample,
                                           options=options)), system


def tip_moment(cut=0.01, elements=2):
    """A cantilever under a tip moment of 1e-4 of the one that bends it to a quarter turn, switched
    off at ``cut`` (s)."""
    moment = 1e-4 * EI / LENGTH
    return d.Problem((beam(elements),), (d.Clamp(d.Node(0)),),
                     (d.Moment(d.Node(elements), law((lambda t: moment + 0.0 * t, lambda t: 0.0 * t), (cut,))),))


def test_a_thrown_free_beam_follows_the_exact_parabola():
    """A rigid translation from an initial velocity under gravity: the collocation polynomial is
    exact for it, steps and samples alike."""
    g, velocity = 9.81, (1.5, 2.0)
    start = np.tile([velocity[0], velocity[1], 0.0, 0.0], (3, 1))
    trajectory, system = run(d.Problem((beam(2, angle=0.4, velocities=start),), gravity=(0.0, -g)), 0.05, 1e-3,
                             {"method": "Radau5", "rtol": 1e-6, "atol": 1e-9})
    t = trajectory.times[:, None]
    moved = system.coordinates(trajectory.positions)[..., :2] - system.coordinates(np.zeros(system.n))[:, :2]
    assert np.allclose(moved[..., 0], velocity[0] * t, rtol=0.0, atol=1e-13)
    assert np.allclose(moved[..., 1], velocity[1] * t - 0.5 * g * t ** 2, rtol=0.0, atol=1e-13)
    assert trajectory.info["method"] == "Radau5" and trajectory.info["rejected_steps"] == 0


@pytest.mark.slow   # the everyday tier runs it in tests/test_reference_solver_alone.py
def test_a_moment_cut_off_agrees_with_dop853_and_the_error_falls_with_the_tolerance():
    """The law jumps at 10 ms: each segment integrated with its own piece (the tip swings back after the cut)."""
    problem = tip_moment()
    dop, system = run(problem, 0.02, 1e-4, {"method": "DOP853", "rtol": 1e-8, "atol": 1e-11})   # 8e-14 of
    tip = system.node_coordinates(dop.positions, 2)[:, 1]                                        # 1e-9's peak
    peak = np.abs(tip).max()
    errors = []
    for rtol in (1e-5, 1e-7):
        radau, _ = run(problem, 0.02, 1e-4, {"method": "Radau5", "rtol": rtol, "atol": rtol * 1e-3})
        errors.append(np.abs(system.node_coordinates(radau.positions, 2)[:, 1] - tip).max() / peak)
        info = radau.info
        assert info["steps"] == radau.steps > 0 and info["force_evaluations"] > 3 * info["steps"]
        assert 0 < info["jacobian_evaluations"] <= info["jacobian_factorizations"]
    assert errors[1] < 1.5e-7                # measured 1.7e-6 and 7.2e-8 of the peak
    assert errors[1] < errors[0] / 10.0
    assert tip[-1] < 0.8 * tip[np.searchsorted(dop.times, 0.01)]   # it swings back after the cut


@pytest.mark.slow   # the everyday tier runs it in tests/test_reference_solver_alone.py
def test_a_damped_beam_agrees_with_solve_ivps_radau_in_few_steps():
    """Strain-rate damping (C in the iteration matrices): the damped modes make the system stiff (DOP853 takes
    55,000 steps over these 20 ms); Radau5 follows solve_ivp's dense Radau (itself within 2.3e-10 of DOP853)."""
    problem = tip_moment()
    problem = d.Problem(tuple(dataclasses.replace(b, stiffness_damping=1e-3) for b in problem.beams),
                        problem.joints, problem.loads)
    dense, system = run(problem, 0.02, 1e-4, {"method": "Radau", "rtol": 1e-9, "atol": 1e-12})
    assert system.damped
    tip = system.node_coordinates(dense.positions, 2)[:, 1]
    radau, _ = run(problem, 0.02, 1e-4, {"method": "Radau5", "rtol": 1e-7, "atol": 1e-10})
    error = np.abs(system.node_coordinates(radau.positions, 2)[:, 1] - tip).max() / np.abs(tip).max()
    assert error < 7e-7 and radau.steps < 300          # measured 3.5e-7, 135 steps


@pytest.mark.parametrize("options, words", [
    ({"method": "Radau5", "newton": 3}, "unknown"),
    ({"method": "Radau5", "rtol": 0.0}, "rtol"),
    ({"method": "Radau5", "rtol": 1e-16}, "rtol"),
    ({"method": "Radau5", "atol": -1.0}, "atol"),
    ({"method": "Radau5", "max_step": "big"}, "max_step"),
    ({"method": "Radau5", "first_step": math.nan}, "first_step"),
])
def test_bad_options_are_refused(options, words):
    with pytest.raises(InvalidInput, match=words):
        run(tip_moment(), 0.01, 1e-3, options)


def test_a_driven_clamp_is_refused():
    problem = d.Problem((beam(),), (d.Clamp(d.Node(0), law((lambda t: 2.0 * t,))),))
    with pytest.raises(InvalidInput, match="Radau5.*driven"):
        run(problem, 0.01, 1e-3, {"method": "Radau5"})


def test_forces_that_turn_non_finite_raise_a_solver_failure():
    """A moment whose law is NaN after 2 ms: no step can be taken past it, and the step size underflows."""
    problem = d.Problem((beam(),), (d.Clamp(d.Node(0)),),
                        (d.Moment(d.Node(2), law((lambda t: np.where(t > 2e-3, np.nan, 1.0 + 0.0 * t),))),))
    with pytest.raises(SolverFailure, match="underflow.*non-finite") as failure:
        run(problem, 0.01, 1e-3, {"method": "Radau5", "rtol": 1e-6, "atol": 1e-9})
    assert failure.value.time == pytest.approx(2e-3, abs=1e-9)
