"""Banded square matrices in LAPACK's general band storage, assembled by scatter.

A matrix with ``bandwidth`` b (entries ``A[i, j]`` zero for ``|i - j| > b``) is
stored as ``ab[2 b + i - j, j] = A[i, j]`` in an array of ``3 b + 1`` rows,
the layout ``dgbtrf`` factorises in place (the top b rows are its work space).
"""
from __future__ import annotations

import numpy as np

from .lapack import routines


class Band:
    """Index arithmetic, assembly and LU factorisation for ``n x n`` matrices of a fixed bandwidth."""

    def __init__(self, n: int, bandwidth: int):
        if n < 1:
            raise ValueError(f"n must be >= 1, got {n}")
        if not 0 <= bandwidth <= n - 1:
            raise ValueError(f"bandwidth must lie in [0, {n - 1}], got {bandwidth}")
        self.n, self.bandwidth = n, bandwidth
        self.shape = (3 * bandwidth + 1, n)
        self._inside = self._inside_index = None

    def flat_index(self, i, j):
        """Flat positions in the band storage of the entries ``(i, j)`` (arrays)."""
        i, j = np.asarray(i), np.asarray(j)
        if np.any(np.abs(i - j) > self.bandwidth):
            raise ValueError("an entry lies outside the band")
        return (2 * self.bandwidth + i - j) * self.n + j

    def assemble(self, flat_index, values):
        """Band storage of the sum of ``values`` scattered to ``flat_index``."""
        return np.bincount(flat_index, values, self.shape[0] * self.n).reshape(self.shape)

    def from_dense(self, matrix):
        """Band storage of a dense ``n x n`` matrix (entries outside the band must be zero)."""
        i, j = np.nonzero(matrix)
        return self.assemble(self.flat_index(i, j), matrix[i, j])

    def to_dense(self, ab):
        """The dense ``n x n`` matrix held in band storage ``ab``."""
        if self._inside is None:
            i, j = np.meshgrid(np.arange(self.n), np.arange(self.n), indexing="ij")
            self._inside = np.abs(i - j) <= self.bandwidth
            self._inside_index = self.flat_index(i[self._inside], j[self._inside])
        dense = np.zeros((self.n, self.n))
        dense[self._inside] = ab.ravel()[self._inside_index]
        return dense

    def factor(self, ab):
        """LU factors ``(lu, pivots)`` of the band matrix ``ab``; None if it is singular."""
        lu, piv, info = routines()[0](ab, self.bandwidth, self.bandwidth, overwrite_ab=True)
        if info != 0:
            return None
        return lu, piv

    def solve(self, factors, rhs, overwrite: bool = False):
        """``A^-1 rhs`` from :meth:`factor`'s factors; ``rhs`` of shape (n,) or (n, k), overwritten with
        the solution if ``overwrite`` (when it is a contiguous float array; the solution returned in any case)."""
        lu, piv = factors
        x, info = routines()[1](lu, self.bandwidth, self.bandwidth, rhs, piv, overwrite_b=overwrite)
        if info != 0:
            raise ValueError(f"dgbtrs rejected argument {-info}")
        return x
