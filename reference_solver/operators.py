"""Matrices for fast products: dense when small, CSR otherwise."""
from __future__ import annotations

import numpy as np

#: Above this many independent coordinates, matrix-vector products use sparse storage.
DENSE_LIMIT = 256


def operator(matrix):
    """``matrix`` for fast products: dense when small, CSR otherwise."""
    if matrix.shape[0] > DENSE_LIMIT:
        from scipy.sparse import csr_array  # only here: importing scipy.sparse is slow
        return csr_array(matrix)
    return matrix


def product(matrix, vector, out):
    """``out[:] = matrix @ vector`` (dense in place, or sparse)."""
    if isinstance(matrix, np.ndarray):
        np.dot(matrix, vector, out=out)
    else:
        out[:] = matrix @ vector


def dense(matrix) -> np.ndarray:
    """``matrix`` as a dense NumPy array (sparse ones converted)."""
    if isinstance(matrix, np.ndarray):
        return matrix
    from scipy.sparse import issparse  # only here: importing scipy.sparse is slow (a sparse matrix has loaded it)
    return matrix.toarray() if issparse(matrix) else np.asarray(matrix)
