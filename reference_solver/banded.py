"""Banded square matrices in LAPACK's general band storage, assembled by scatter.

A matrix with ``bandwidth`` b (entries ``A[i, j]`` zero for ``|i - j| > b``) is
stored as ``ab[2 b + i - j, j] = A[i, j]`` in an array of ``3 b + 1`` rows,
the layout ``dgbtrf`` factorises in place (the top b rows are its work space).
"""
from __future__ import annotations

import numpy as np

from .lapack import positive_routines, routines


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

    def solve(self, factors, rhs):
        """``A^-1 rhs`` from :meth:`factor`'s factors; ``rhs`` of shape (n,) or (n, k)."""
        lu, piv = factors
        x, info = routines()[1](lu, self.bandwidth, self.bandwidth, rhs, piv)
        if info != 0:
            raise ValueError(f"dgbtrs rejected argument {-info}")
        return x


class PositiveBand:
    """``A^-1 rhs`` for a constant symmetric positive definite band matrix ``A`` (dense, ``n x n``),
    factored once by band Cholesky (LAPACK ``dpbtrf``).

    When ``A`` acts alike on the two coordinates of each pair (``A[2i, 2j] = A[2i+1, 2j+1]`` and no
    entry between the two: a beam's mass on x and on y), only the pairs' matrix ``A[0::2, 0::2]`` is
    factored and the pairs are solved as complex numbers (``zpbtrs``): half the length and half
    the width of the band, the same solution.  Build it with :meth:`of`.
    """

    def __init__(self, factor, paired: bool):
        self.paired = paired
        self._factor = factor.astype(complex) if paired else factor
        self._solve = positive_routines()[2 if paired else 1]

    @classmethod
    def of(cls, matrix) -> "PositiveBand | None":
        """The factored ``matrix`` (dense, symmetric), or None if it is not positive definite."""
        matrix = np.asarray(matrix, dtype=float)
        paired = (len(matrix) % 2 == 0 and not np.any(matrix[0::2, 1::2]) and not np.any(matrix[1::2, 0::2])
                  and np.array_equal(matrix[0::2, 0::2], matrix[1::2, 1::2]))
        half = matrix[0::2, 0::2] if paired else matrix
        i, j = np.nonzero(np.triu(half))
        width = int(np.max(j - i, initial=0))
        upper = np.zeros((width + 1, len(half)))   # LAPACK's upper band storage: upper[w + i - j, j] = A[i, j]
        upper[width + i - j, j] = half[i, j]
        factor, info = positive_routines()[0](upper)
        return cls(factor, paired) if info == 0 else None

    def solve(self, rhs, overwrite: bool = False):
        """``A^-1 rhs`` for ``rhs`` of shape (n,) or (n, k); a contiguous float ``rhs`` of shape (n,)
        is overwritten with the solution if ``overwrite`` (the solution returned in any case)."""
        if not self.paired:
            x, info = self._solve(self._factor, rhs, overwrite_b=overwrite)
        elif np.ndim(rhs) == 1:
            x, info = self._solve(self._factor, np.ascontiguousarray(rhs, dtype=float).view(np.complex128),
                                  overwrite_b=overwrite)
            x = x.view(float)
        else:   # the columns' pairs as complex columns (a Fortran-ordered array)
            x, info = self._solve(self._factor, np.ascontiguousarray(np.transpose(rhs), dtype=float)
                                  .view(np.complex128).T)
            x = x.T.view(float).T
        if info != 0:
            raise ValueError(f"band Cholesky solve rejected argument {-info}")
        return x
