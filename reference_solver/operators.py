"""Matrices for fast products: dense when small, CSR otherwise."""
from __future__ import annotations

import numpy as np
from scipy.sparse import csr_array

#: Above this many independent coordinates, matrix-vector products use sparse storage.
DENSE_LIMIT = 256


def operator(matrix):
    """``matrix`` for fast products: dense when small, CSR otherwise."""
    return matrix if matrix.shape[0] <= DENSE_LIMIT else csr_array(matrix)


def product(matrix, vector, out):
    """``out[:] = matrix @ vector`` (dense in place, or sparse)."""
    if isinstance(matrix, np.ndarray):
        np.dot(matrix, vector, out=out)
    else:
        out[:] = matrix @ vector


def dense(matrix) -> np.ndarray:
    """``matrix`` as a dense NumPy array (sparse ones converted)."""
    return matrix.toarray() if hasattr(matrix, "toarray") else np.asarray(matrix)
