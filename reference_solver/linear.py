"""Small vibrations about the reference configuration: ``(K - omega^2 M) phi = 0``.

The mechanism is linearised about its undeformed, unloaded reference
configuration (no stress, so no geometric stiffness), with its joints
eliminated as in the dynamics (ghost coordinates left out).
"""
from __future__ import annotations

import numpy as np
from scipy.linalg import eigh

from ancf_models.mechanism import Mechanism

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
    values, vectors = eigh(stiffness[np.ix_(free, free)], mass[np.ix_(free, free)])
    full = np.zeros((system.n, len(values)))
    full[free] = vectors
    shapes = full[system.map.column] * system.map.scale[:, None]
    return np.sqrt(np.clip(values, 0.0, None)), shapes.reshape(-1, NODE_COORDINATES, len(values))


def bending_frequencies(mechanism: Mechanism, count: int = 3) -> np.ndarray:
    """The ``count`` lowest angular frequencies (rad/s) of modes that move the nodes
    mostly across their beams (bending), rigid modes left out."""
    if not isinstance(count, (int, np.integer)) or count < 1:
        raise ValueError(f"count must be an integer >= 1, got {count!r}")
    system = System(mechanism)
    omega, shapes = natural_modes(system)
    reference = system.coordinates(np.zeros(system.n))
    along = reference[:, 2:] / np.linalg.norm(reference[:, 2:], axis=1, keepdims=True)
    across = np.stack([-along[:, 1], along[:, 0]], axis=1)
    transverse = np.einsum("nc,ncm->nm", across, shapes[:, :2]) ** 2
    axial = (np.einsum("nc,ncm->nm", along, shapes[:, :2]) ** 2).sum(axis=0)
    bending = (transverse.sum(axis=0) > axial) & (omega > 1e-6 * omega.max())
    found = omega[bending][:count]
    if len(found) < count:
        raise ValueError(f"count: the mechanism has only {len(found)} bending modes")
    return found
