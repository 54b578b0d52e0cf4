"""Exact answers the engines are checked against: the rigid pendulum and the
Euler-Bernoulli frequencies of a pinned-free beam (the elastica: :mod:`.elastica`)."""
from __future__ import annotations

import math

import numpy as np

from ..model.kinematics import hermite, quadrature

#: beta L of the three lowest bending modes of a pinned-free Euler-Bernoulli beam
#: (roots of tan(beta L) = tanh(beta L)).
PINNED_FREE_BETA_L = (3.9266, 7.0686, 10.2102)


def rigid_pendulum_angle(times, length: float, gravity: float = 9.81, initial_angle: float = 0.0,
                         tip_mass_ratio: float = 0.0) -> np.ndarray:
    """Angle (rad) at ``times`` (s) of a uniform rigid rod of ``length`` (m) pinned at
    one end and released from rest at ``initial_angle`` (rad, from +x,
    counter-clockwise) under ``gravity`` (m/s^2) along -y, with a point mass at its
    free end of ``tip_mass_ratio`` times the rod's mass:
    ``theta'' = -(g / L) (1/2 + mu) / (1/3 + mu) cos(theta)`` (``3 g / 2 L`` without it),
    integrated tightly (DOP853, rtol 1e-12)."""
    from scipy.integrate import solve_ivp  # only here: importing scipy.integrate is slow

    times = np.asarray(times, dtype=float)
    mu = tip_mass_ratio
    w2 = 1.5 * gravity / length if mu == 0.0 else gravity / length * (0.5 + mu) / (1.0 / 3.0 + mu)
    sol = solve_ivp(lambda t, y: (y[1], -w2 * math.cos(y[0])), (0.0, float(times[-1])), (initial_angle, 0.0),
                    method="DOP853", rtol=1e-12, atol=1e-14, t_eval=times)
    return sol.y[0]


def pinned_free_frequencies(beam) -> np.ndarray:
    """Angular frequencies (rad/s) ``(beta L)^2 sqrt(EI / (rho a L^4))`` of the three lowest
    bending modes of ``beam`` (a :class:`~ancf_models.model.mechanism.Beam`), pinned-free."""
    return np.array(PINNED_FREE_BETA_L) ** 2 * np.sqrt(
        beam.bending_stiffness / (beam.mass_per_length * beam.length**4))


def spinning_bar_tip_stretch(beam, spin: float) -> float:
    """Axial displacement (m) of the free end of a uniform bar (``beam``: length L, density
    rho, Young's modulus E) spinning at ``spin`` Omega (rad/s) about its other end, linear
    theory: ``rho Omega^2 L^3 / (3 E)``."""
    return beam.density * spin**2 * beam.length**3 / (3.0 * beam.youngs_modulus)


def spinning_cantilever_frequency(beam, spin: float, elements: int = 40) -> float:
    """The lowest angular frequency (rad/s), in the rotating frame, of the in-plane bending
    vibration of a cantilever clamped at the axis of a hub spinning at ``spin`` (rad/s),
    linear theory: ``rho a w'' + (EI w'')'' - (N w')' - rho a Omega^2 w = 0`` with the
    centrifugal tension ``N = 1/2 rho a Omega^2 (L^2 - x^2)`` (stiffening) and the in-plane
    softening ``-rho a Omega^2 w``; solved by Galerkin's method with ``elements`` cubic
    Hermite elements (docs/spin-up.md gives its convergence)."""
    from scipy.linalg import eigh  # only here: importing scipy.linalg is slow


    l = beam.length / elements
    xs, ws = quadrature("gauss", 5)
    size = 2 * (elements + 1)
    mass, stiffness = np.zeros((size, size)), np.zeros((size, size))
    scale = np.array([1.0, l, 1.0, l])
    rho_a = beam.mass_per_length
    for k in range(elements):
        rows = slice(2 * k, 2 * k + 4)
        for xi, w in zip(xs, ws):
            x = (k + xi) * l
            n, d1, d2 = (np.array(hermite(xi, order)) * scale / l**order for order in (0, 1, 2))
            tension = 0.5 * rho_a * spin**2 * (beam.length**2 - x * x)
            mass[rows, rows] += w * l * rho_a * np.outer(n, n)
            stiffness[rows, rows] += w * l * (beam.bending_stiffness * np.outer(d2, d2) + tension * np.outer(d1, d1)
                                              - rho_a * spin**2 * np.outer(n, n))
    free = slice(2, size)   # clamped: no deflection, no slope at the hub
    values = eigh(stiffness[free, free], mass[free, free], eigvals_only=True, subset_by_index=(0, 0))
    return float(math.sqrt(values[0]))
