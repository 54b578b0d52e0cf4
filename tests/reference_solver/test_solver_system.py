"""The reference solver on problems built from its own plain description (reference_solver.description),
against exact answers: the rod's mass and inertia (eq. 8 assembled), Euler-Bernoulli cantilevers under a
tip force, a tip moment (eq. 23), their weight (eq. 19) and a point mass, two cantilevers coupled by a
spring (eq. 24), the first bending frequency, a free fall and a driven clamp.  NumPy, pytest and
reference_solver alone: this folder runs without ancf_models.
"""
import math

import numpy as np
import pytest

from reference_solver import System, integrate, solve_static
from reference_solver import description as d
from reference_solver.linear import natural_modes

#: A steel strip: E a (N), E I (N m^2), rho a (kg/m), length (m).
EA, EI, RHO_A, LENGTH = 2.1e7, 2.1e11 * 1e-8 / 12, 0.785, 1.0


def beam(elements=4, start=(0.0, 0.0), angle=0.0, length=LENGTH, velocities=None):
    """A straight beam of the strip's material along ``angle`` (rad) from ``start`` (m)."""
    s = np.linspace(0.0, length, elements + 1)
    c, si = math.cos(angle), math.sin(angle)
    nodes = np.column_stack([start[0] + s * c, start[1] + s * si, np.full_like(s, c), np.full_like(s, si)])
    return d.Beam(nodes, length, EA, EI, RHO_A, velocities=velocities)


def constant(value=1.0) -> d.TimeLaw:
    """The constant law ``value``, for floats and arrays of times."""
    return d.TimeLaw((lambda t, derivative=0: (value if derivative == 0 else 0.0) + 0.0 * t,), constant=True)


def static(problem, load_steps=1):
    """The equilibrium (z, system) of ``problem`` at full load."""
    system = System(problem)
    path = solve_static(system, d.LoadStepping(np.arange(1, load_steps + 1) / load_steps, 1e-10))
    return path.positions[-1], system


def run(problem, t_end, step):
    """The trajectory and system of ``problem`` over ``[0, t_end]`` (s), sampled at every step."""
    system = System(problem)
    steps = round(t_end / step)
    return integrate(system, d.Integration(t_end, step, steps, np.arange(steps + 1) * step)), system


def tip(system, z, elements=4):
    """The tip node's ``[x, y, x', y']`` of the first beam."""
    return system.node_coordinates(np.atleast_2d(z), elements)[-1]


@pytest.mark.parametrize("angle", [0.0, 0.7, -2.5])
def test_assembled_beam_has_the_mass_and_end_inertia_of_the_rod(angle):
    length = 0.4
    system = System(d.Problem((beam(7, (0.3, -0.2), angle, length),)))
    q = system.coordinates(np.zeros(system.n))
    # A free beam: z maps one to one onto the absolute coordinates; build velocity fields.
    translation = np.zeros_like(q)
    translation[:, 0] = 1.0
    rotation = np.zeros_like(q)          # unit angular velocity about the first node
    rel = q[:, :2] - q[0, :2]
    rotation[:, 0], rotation[:, 1] = -rel[:, 1], rel[:, 0]
    rotation[:, 2], rotation[:, 3] = -q[:, 3], q[:, 2]

    def reduced(field):
        out = np.zeros(system.n)
        out[system.map.column] = field.ravel() * system.map.scale
        return out

    m = RHO_A * length
    assert 2 * system.energies(np.zeros(system.n), reduced(translation))["kinetic"] == pytest.approx(m, rel=1e-13)
    assert 2 * system.energies(np.zeros(system.n), reduced(rotation))["kinetic"] == pytest.approx(
        m * length**2 / 3, rel=1e-13)


CLAMPED = (d.Clamp(d.Node(0)),)


def test_cantilever_under_a_tip_force_bends_by_PL3_over_3EI():
    force = 1e-4 * 3 * EI / LENGTH**3       # a tip deflection of 1e-4 L: linear to 1e-8
    problem = d.Problem((beam(),), CLAMPED, (d.PointForce(d.Node(4), (0.0, -force), constant()),))
    z, system = static(problem)
    assert -tip(system, z)[1] == pytest.approx(force * LENGTH**3 / (3 * EI), rel=1e-6)


def test_cantilever_under_a_tip_moment_turns_by_ML_over_EI():
    moment = 1e-4 * EI / LENGTH
    problem = d.Problem((beam(),), CLAMPED, (d.Moment(d.ElementPoint(3, 1.0), constant(moment)),))
    z, system = static(problem)
    slope = tip(system, z)[2:]
    assert math.atan2(slope[1], slope[0]) == pytest.approx(moment * LENGTH / EI, rel=1e-6)


def test_cantilever_under_its_weight_and_a_tip_mass():
    g, mass = 9.81e-2, 0.3
    problem = d.Problem((beam(),), CLAMPED, gravity=(0.0, -g), point_masses=(d.PointMass(d.Node(4), mass),))
    z, system = static(problem)
    expected = RHO_A * g * LENGTH**4 / (8 * EI) + mass * g * LENGTH**3 / (3 * EI)
    assert -tip(system, z)[1] == pytest.approx(expected, rel=1e-5)


def test_springs_couple_two_cantilevers_statically():
    k_beam = 3 * EI / LENGTH**3
    k = 0.7 * k_beam
    force = 1e-4 * k_beam
    problem = d.Problem((beam(), beam(start=(0.0, 0.5))), (d.Clamp(d.Node(0)), d.Clamp(d.Node(5))),
                        (d.PointForce(d.Node(4), (0.0, -force), constant()),
                         d.SpringDamper(d.Node(4), d.Node(9), k)))
    z, system = static(problem)
    delta_a = -system.node_coordinates(z[None], 4)[0, 1]
    delta_b = 0.5 - system.node_coordinates(z[None], 9)[0, 1]
    expected_a = force * (k_beam + k) / (k_beam * (k_beam + 2 * k))
    assert delta_a == pytest.approx(expected_a, rel=1e-5)
    assert delta_b == pytest.approx(k * expected_a / (k_beam + k), rel=1e-5)


def test_first_bending_frequency_of_a_cantilever():
    omega, _ = natural_modes(System(d.Problem((beam(8),), CLAMPED)))
    exact = 1.8751040687 ** 2 * math.sqrt(EI / (RHO_A * LENGTH**4))
    assert omega[0] == pytest.approx(exact, rel=1e-5)


def test_a_free_beam_falls_as_a_point_and_keeps_its_shape():
    g = 9.81
    trajectory, system = run(d.Problem((beam(2, angle=0.4),), gravity=(0.0, -g)), 0.05, 1e-3)
    t = trajectory.times
    drop = system.coordinates(trajectory.positions)[..., :2] - system.coordinates(np.zeros(system.n))[:, :2]
    assert np.allclose(drop[..., 0], 0.0, atol=1e-13)
    assert np.allclose(drop[..., 1], -0.5 * g * t[:, None] ** 2, rtol=0.0, atol=1e-12)


def test_a_driven_clamp_turns_the_slope_by_its_law():
    rate = 2.0
    law = d.TimeLaw((lambda t, derivative=0: rate * t if derivative == 0 else (rate if derivative == 1 else 0.0)
                     + 0.0 * t,))
    x = np.linspace(0.0, LENGTH, 5)     # it turns with the clamp from the start: a rigid rotation at ``rate``
    start = np.column_stack([np.zeros_like(x), rate * x, np.zeros_like(x), np.full_like(x, rate)])
    problem = d.Problem((beam(velocities=start),), (d.Clamp(d.Node(0), law),))
    trajectory, system = run(problem, 0.05, 1e-3)
    slope = system.node_coordinates(trajectory.positions, 0)[:, 2:]
    assert np.allclose(np.arctan2(slope[:, 1], slope[:, 0]), rate * trajectory.times, rtol=0.0, atol=1e-9)
