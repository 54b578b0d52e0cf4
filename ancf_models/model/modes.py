"""Which natural modes of a mechanism are bending, axial or rigid modes: one definition for every engine."""
from __future__ import annotations

import numpy as np

from ..errors import BadInput

#: A mode whose angular frequency is below this fraction of the highest is a rigid mode.
RIGID_FRACTION = 1e-6
#: The kinds of mode :func:`mode_kinds` tells apart.
KINDS = ("rigid", "bending", "axial")


def mode_kinds(reference: np.ndarray, omega: np.ndarray, shapes: np.ndarray) -> tuple:
    """The kind of each mode: ``"rigid"`` (angular frequency below :data:`RIGID_FRACTION` of the
    highest), ``"bending"`` (the squared nodal displacements normal to the beams' slopes add up to
    more than those along them) or ``"axial"`` (the others).

    reference: the nodes' coordinates ``[x, y, x', y']`` the mechanism was linearised about, shape
    (n_nodes, 4); omega: ascending angular frequencies (rad/s), shape (modes,); shapes: the mode
    shapes as nodal displacements ``[x, y, x', y']``, shape (n_nodes, 4, modes).
    """
    along = reference[:, 2:] / np.linalg.norm(reference[:, 2:], axis=1, keepdims=True)
    across = np.stack([-along[:, 1], along[:, 0]], axis=1)
    transverse = (np.einsum("nc,ncm->nm", across, shapes[:, :2]) ** 2).sum(axis=0)
    axial = (np.einsum("nc,ncm->nm", along, shapes[:, :2]) ** 2).sum(axis=0)
    rigid = omega <= RIGID_FRACTION * omega.max() if len(omega) else np.zeros(0, dtype=bool)
    return tuple("rigid" if r else "bending" if t > a else "axial" for r, t, a in zip(rigid, transverse, axial))


def bending_frequencies(reference: np.ndarray, omega: np.ndarray, shapes: np.ndarray, count: int) -> np.ndarray:
    """The ``count`` lowest of the angular frequencies ``omega`` (rad/s) whose modes are bending
    modes (:func:`mode_kinds`; rigid modes left out).  Arguments as :func:`mode_kinds`.  Raises
    ValueError when fewer than ``count`` are found.
    """
    if not isinstance(count, (int, np.integer)) or count < 1:
        raise BadInput(f"count must be an integer >= 1, got {count!r}")
    bending = np.array([kind == "bending" for kind in mode_kinds(reference, omega, shapes)], dtype=bool)
    found = omega[bending][:count]
    if len(found) < count:
        raise BadInput(f"count: the mechanism has only {len(found)} bending modes")
    return found
