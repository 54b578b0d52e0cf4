"""Shared fixtures and helpers of the test suite."""
import numpy as np
import pytest


#: beta L of the three lowest bending modes of a pinned-free Euler-Bernoulli beam.
PINNED_FREE_BETA_L = (3.9266, 7.0686, 10.2102)


def euler_bernoulli_pinned_free(spec):
    """Angular frequencies (rad/s) (beta L)^2 sqrt(EI / (rho a L^4)) of the three
    lowest bending modes of the pendulum ``spec``'s beam, pinned-free."""
    beam = spec.beam
    return np.array(PINNED_FREE_BETA_L) ** 2 * np.sqrt(
        beam.bending_stiffness / (beam.mass_per_length * beam.length**4))


@pytest.fixture
def in_tmp(tmp_path, monkeypatch):
    """Run the test inside an empty temporary folder."""
    monkeypatch.chdir(tmp_path)
    return tmp_path
