"""The numbering of the independent coordinates: couplings, bandwidth, and reverse Cuthill-McKee
when it narrows the band of the iteration matrices."""
from __future__ import annotations

import numpy as np

from .constraints import CoordinateMap


def _couplings(cmap: CoordinateMap, groups) -> tuple:
    """Pairs of independent coordinates coupled through any group of absolute coordinates."""
    rows, cols = [], []
    for dofs in groups:
        dofs = np.asarray(dofs).reshape(-1, np.shape(dofs)[-1])
        free = cmap.scale[dofs] != 0.0
        c = cmap.column[dofs]
        pair = free[:, :, None] & free[:, None, :]
        rows.append(np.broadcast_to(c[:, :, None], pair.shape)[pair])
        cols.append(np.broadcast_to(c[:, None, :], pair.shape)[pair])
    return np.concatenate(rows), np.concatenate(cols)


def bandwidth(cmap: CoordinateMap, groups) -> int:
    """The bandwidth of the iteration matrices: the largest distance between independent coordinates
    coupled through a group of ``groups`` (arrays of absolute coordinates)."""
    rows, cols = _couplings(cmap, groups)
    return int(np.abs(rows - cols).max()) if len(rows) else 0


def narrow_band(cmap: CoordinateMap, groups) -> CoordinateMap:
    """``cmap`` with its pairs renumbered by reverse Cuthill-McKee if that narrows the band."""
    rows, cols = _couplings(cmap, groups)
    candidate = cmap.permuted(reverse_cuthill_mckee(rows // 2, cols // 2, cmap.size // 2))
    return candidate if bandwidth(candidate, groups) < bandwidth(cmap, groups) else cmap


def reverse_cuthill_mckee(rows, cols, count: int) -> np.ndarray:
    """The reverse Cuthill-McKee order of the ``count`` vertices of the symmetric graph with
    edges ``(rows[k], cols[k])``: breadth first from the unvisited vertex of least degree,
    neighbours by increasing degree, the whole order reversed (NumPy only: SciPy's sparse
    package costs a fifth of a second to import)."""
    neighbours: list[set[int]] = [set() for _ in range(count)]
    for a, b in zip(np.asarray(rows).tolist(), np.asarray(cols).tolist()):
        if a != b:
            neighbours[a].add(b)
            neighbours[b].add(a)
    degree = [len(n) for n in neighbours]
    seen = [False] * count
    order: list[int] = []
    for start in sorted(range(count), key=degree.__getitem__):
        if seen[start]:
            continue
        seen[start], head = True, len(order)
        order.append(start)
        while head < len(order):
            for vertex in sorted(neighbours[order[head]], key=lambda v: (degree[v], v)):
                if not seen[vertex]:
                    seen[vertex] = True
                    order.append(vertex)
            head += 1
    return np.array(order[::-1], dtype=int)
