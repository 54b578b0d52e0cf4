"""The package's beams as the reference solver receives them (ancf_models.engines.reference_engine.describe).

The element itself, against the definitions of sections 2-3 of the paper, is checked without
ancf_models in tests/reference_solver/test_solver_element.py.
"""
import numpy as np
import pytest

from ancf_models.engines.reference_engine.describe import describe
from ancf_models.model.mechanism import Beam, Mechanism, PlacedBeam


@pytest.mark.parametrize("angle", [0.0, 0.7, -2.5])
def test_a_described_beam_is_the_package_beam(angle):
    """Its reference nodes, stiffnesses, mass per length and element length are the beam's (the
    solver's own tests check that such a beam has the rod's mass and end inertia)."""
    beam = Beam(length=0.4, area=0.0018, second_moment_of_area=1.215e-8, density=5540.0,
                youngs_modulus=1e9, elements=7)
    placed = PlacedBeam("b", beam, start=(0.3, -0.2), angle=angle)
    problem, _ = describe(Mechanism(beams=(placed,)))
    described = problem.beams[0]
    assert np.array_equal(described.nodes, placed.reference_nodes())
    assert (described.axial_stiffness, described.bending_stiffness, described.element_length,
            described.mass_per_length, described.elements) == (
        beam.axial_stiffness, beam.bending_stiffness, beam.element_length, beam.mass_per_length, beam.elements)
