"""Which natural modes of a mechanism are bending modes: one definition for every engine."""
from __future__ import annotations

import numpy as np

from ..errors import BadInput


def bending_frequencies(reference: np.ndarray, omega: np.ndarray, shapes: np.ndarray, count: int) -> np.ndarray:
    """The ``count`` lowest of the angular frequencies ``omega`` (rad/s) whose modes move the
    nodes mostly across their beams, rigid modes (below 1e-6 of the highest) left out.

    reference: the nodes' reference coordinates ``[x, y, x', y']``, shape (n_nodes, 4);
    omega: ascending angular frequencies, shape (modes,); shapes: the mode shapes as
    nodal displacements ``[x, y, x', y']``, shape (n_nodes, 4, modes).  A mode is a
    bending mode when the squared nodal displacements normal to the beam's reference
    slope add up to more than those along it.  Raises ValueError when fewer than
    ``count`` are found.
    """
    if not isinstance(count, (int, np.integer)) or count < 1:
        raise BadInput(f"count must be an integer >= 1, got {count!r}")
    along = reference[:, 2:] / np.linalg.norm(reference[:, 2:], axis=1, keepdims=True)
    across = np.stack([-along[:, 1], along[:, 0]], axis=1)
    transverse = np.einsum("nc,ncm->nm", across, shapes[:, :2]) ** 2
    axial = (np.einsum("nc,ncm->nm", along, shapes[:, :2]) ** 2).sum(axis=0)
    bending = (transverse.sum(axis=0) > axial) & (omega > 1e-6 * omega.max())
    found = omega[bending][:count]
    if len(found) < count:
        raise BadInput(f"count: the mechanism has only {len(found)} bending modes")
    return found
