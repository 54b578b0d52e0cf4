"""Small vibrations about the reference configuration or an equilibrium: ``(K - omega^2 M) phi = 0``.

The mechanism is linearised about its undeformed, unloaded reference
configuration (no stress, so no geometric stiffness), or about a configuration
``z`` under loads (a static equilibrium: the tangent stiffness there, the
stresses' geometric stiffness and the moments' load stiffness in it), with its joints
eliminated as in the dynamics (ghost coordinates left out); the rows kept with
multipliers (driven joints, joints of rigid bodies) restrict the motion to the null
space of their gradient there.
"""
from __future__ import annotations

import numpy as np

from .assembly import System
from .constraints import NODE_COORDINATES


def natural_modes(system: System, z=None, load=None):
    """``(omega, shapes)``: angular frequencies (rad/s, ascending; rigid modes at about 0, on either side)
    and the mode shapes as absolute nodal displacements ``[x, y, x', y']``, shape
    (n_nodes, 4, modes), mass-normalised; linearised about the coordinates ``z`` (default: the
    reference configuration) under the :class:`~reference_solver.assembly.LoadState` ``load``
    (default: none).  The symmetric part of the tangent stiffness is taken; a negative
    eigenvalue ``-w^2`` (an unstable equilibrium, or round-off about a rigid mode) is returned as
    the angular frequency ``-w``."""
    zero = np.zeros(system.n)
    z = zero if z is None else np.asarray(z, dtype=float)
    free = ~system.map.ghost
    load = system.unloaded() if load is None else load
    stiffness = system.band.to_dense(system.forces_and_tangent(z, zero, load)[1])
    mass = system.band.to_dense(system.mass_band)
    from scipy.linalg import eigh, null_space  # only here: importing scipy.linalg is slow (reference_solver/lapack.py)

    basis = np.eye(int(free.sum()))
    if system.driven.count:
        rows = system.driven.at(0.0, system.driven.pieces(0.0, 1.0), system.n)
        rows.update(z)
        basis = null_space(rows.matrix[:, free])
    k, m = (basis.T @ matrix[np.ix_(free, free)] @ basis for matrix in (stiffness, mass))
    values, vectors = eigh(0.5 * (k + k.T), 0.5 * (m + m.T))
    full = np.zeros((system.n, len(values)))
    full[free] = basis @ vectors
    shapes = full[system.map.column] * system.map.scale[:, None]
    return np.sign(values) * np.sqrt(np.abs(values)), shapes.reshape(-1, NODE_COORDINATES, len(values))
