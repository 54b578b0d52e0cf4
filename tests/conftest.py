"""Shared fixtures and helpers of the test suite."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp


#: beta L of the three lowest bending modes of a pinned-free Euler-Bernoulli beam.
PINNED_FREE_BETA_L = (3.9266, 7.0686, 10.2102)


def euler_bernoulli_pinned_free(spec):
    """Angular frequencies (rad/s) (beta L)^2 sqrt(EI / (rho a L^4)) of the three
    lowest bending modes of the pendulum ``spec``'s beam, pinned-free."""
    beam = spec.beam
    return np.array(PINNED_FREE_BETA_L) ** 2 * np.sqrt(
        beam.bending_stiffness / (beam.mass_per_length * beam.length**4))


def rigid_pendulum_angle(times, length, gravity=9.81):
    """Angle (rad) of a uniform rigid rod pinned at one end, released from rest
    along +x: theta'' = -(3 g / 2 L) cos(theta), integrated tightly (DOP853, rtol 1e-12)."""
    w2 = 1.5 * gravity / length
    sol = solve_ivp(lambda t, y: [y[1], -w2 * np.cos(y[0])], (0.0, times[-1]), [0.0, 0.0],
                    method="DOP853", rtol=1e-12, atol=1e-14, t_eval=times)
    return sol.y[0]


@pytest.fixture
def in_tmp(tmp_path, monkeypatch):
    """Run the test inside an empty temporary folder."""
    monkeypatch.chdir(tmp_path)
    return tmp_path
