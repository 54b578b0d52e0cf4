"""The package's beams as the reference solver receives them (ancf_models.engines.reference_engine.describe).

The element itself, against the definitions of sections 2-3 of the paper, is checked without
ancf_models in tests/reference_solver/test_solver_element.py.
"""
import numpy as np
import pytest

from ancf_models.engines.reference_engine.describe import describe
from ancf_models.model.mechanism import Beam, Mechanism, PlacedBeam
from reference_solver.assembly import System


@pytest.mark.parametrize("angle", [0.0, 0.7, -2.5])
def test_a_described_beam_has_the_mass_and_end_inertia_of_the_rod(angle):
    beam = Beam(length=0.4, area=0.0018, second_moment_of_area=1.215e-8, density=5540.0,
                youngs_modulus=1e9, elements=7)
    placed = PlacedBeam("b", beam, start=(0.3, -0.2), angle=angle)
    problem, _ = describe(Mechanism(beams=(placed,)))
    described = problem.beams[0]
    assert np.array_equal(described.nodes, placed.reference_nodes())
    assert (described.axial_stiffness, described.bending_stiffness, described.element_length) == (
        beam.axial_stiffness, beam.bending_stiffness, beam.element_length)
    system = System(problem)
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

    m = beam.mass_per_length * beam.length
    assert 2 * system.energies(np.zeros(system.n), reduced(translation))["kinetic"] == pytest.approx(m, rel=1e-13)
    assert 2 * system.energies(np.zeros(system.n), reduced(rotation))["kinetic"] == pytest.approx(
        m * beam.length**2 / 3, rel=1e-13)
