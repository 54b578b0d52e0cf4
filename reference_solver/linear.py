"""Small vibrations about the reference configuration: ``(K - omega^2 M) phi = 0``.

The mechanism is linearised about its undeformed, unloaded reference
configuration (no stress, so no geometric stiffness), with its joints
eliminated as in the dynamics (ghost coordinates left out).
"""
from __future__ import annotations

import numpy as np

from .assembly import System
from .constraints import NODE_COORDINATES


def natural_modes(system: System):
    """``(omega, shapes)``: angular frequencies (rad/s, ascending; rigid modes at about 0)
    and the mode shapes as absolute nodal displacements ``[x, y, x', y']``, shape
    (n_nodes, 4, modes), mass-normalised."""
    zero = np.zeros(system.n)
    free = ~system.map.ghost
    stiffness = system.band.to_dense(system.forces_and_tangent(zero, zero, system.unloaded())[1])
    mass = system.band.to_dense(system.mass_band)
    from scipy.linalg import eigh  # only here: importing scipy.linalg is slow (reference_solver/lapack.py)

    values, vectors = eigh(stiffness[np.ix_(free, free)], mass[np.ix_(free, free)])
    full = np.zeros((system.n, len(values)))
    full[free] = vectors
    shapes = full[system.map.column] * system.map.scale[:, None]
    return np.sqrt(np.clip(values, 0.0, None)), shapes.reshape(-1, NODE_COORDINATES, len(values))
