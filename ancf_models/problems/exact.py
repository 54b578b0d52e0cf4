"""Exact answers the engines are checked against: the rigid pendulum and the
Euler-Bernoulli frequencies of a pinned-free beam (the elastica: :mod:`.elastica`)."""
from __future__ import annotations

import math

import numpy as np

#: beta L of the three lowest bending modes of a pinned-free Euler-Bernoulli beam
#: (roots of tan(beta L) = tanh(beta L)).
PINNED_FREE_BETA_L = (3.9266, 7.0686, 10.2102)


def rigid_pendulum_angle(times, length: float, gravity: float = 9.81, initial_angle: float = 0.0) -> np.ndarray:
    """Angle (rad) at ``times`` (s) of a uniform rigid rod of ``length`` (m) pinned at
    one end and released from rest at ``initial_angle`` (rad, from +x,
    counter-clockwise) under ``gravity`` (m/s^2) along -y:
    ``theta'' = -(3 g / 2 L) cos(theta)``, integrated tightly (DOP853, rtol 1e-12)."""
    from scipy.integrate import solve_ivp  # only here: importing scipy.integrate is slow

    times = np.asarray(times, dtype=float)
    w2 = 1.5 * gravity / length
    sol = solve_ivp(lambda t, y: (y[1], -w2 * math.cos(y[0])), (0.0, float(times[-1])), (initial_angle, 0.0),
                    method="DOP853", rtol=1e-12, atol=1e-14, t_eval=times)
    return sol.y[0]


def pinned_free_frequencies(beam) -> np.ndarray:
    """Angular frequencies (rad/s) ``(beta L)^2 sqrt(EI / (rho a L^4))`` of the three lowest
    bending modes of ``beam`` (a :class:`~ancf_models.model.mechanism.Beam`), pinned-free."""
    return np.array(PINNED_FREE_BETA_L) ** 2 * np.sqrt(
        beam.bending_stiffness / (beam.mass_per_length * beam.length**4))
