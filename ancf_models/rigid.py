"""The rigid limit of the pendulum: what a very stiff flexible pendulum must follow."""
from __future__ import annotations

import math

import numpy as np


def rigid_pendulum_angle(times, length: float, gravity: float = 9.81, initial_angle: float = 0.0) -> np.ndarray:
    """Angle (rad) at ``times`` (s) of a uniform rigid rod of ``length`` (m) pinned at
    one end and released from rest at ``initial_angle`` (rad, from +x,
    counter-clockwise) under ``gravity`` (m/s^2) along -y:
    ``theta'' = -(3 g / 2 L) cos(theta)``, integrated tightly (DOP853, rtol 1e-12)."""
    from scipy.integrate import solve_ivp  # only here: importing scipy.integrate costs 0.4 s

    times = np.asarray(times, dtype=float)
    w2 = 1.5 * gravity / length
    sol = solve_ivp(lambda t, y: (y[1], -w2 * math.cos(y[0])), (0.0, float(times[-1])), (initial_angle, 0.0),
                    method="DOP853", rtol=1e-12, atol=1e-14, t_eval=times)
    return sol.y[0]
