"""Matrices for fast products: dense when small, CSR otherwise."""
from __future__ import annotations

import numpy as np

#: Above this many independent coordinates, matrix-vector products use sparse storage.
DENSE_LIMIT = 256
#: Above this many entries a CSR product costs less than a dense one (about 3 us against 0.085 ns an
#: entry, measured on the residual's matrices of 40 and 80 elements), once SciPy's sparse module is in
#: use anyway (its import costs about 0.16 s, more than the products of a short run save).
DENSE_ENTRIES = 1 << 15


def operator(matrix, sparse: bool = False):
    """``matrix`` for fast products: dense when small, CSR otherwise (more than :data:`DENSE_LIMIT`
    rows, or, with ``sparse``, for a caller whose other products are CSR, more than
    :data:`DENSE_ENTRIES` entries)."""
    if matrix.shape[0] > DENSE_LIMIT or (sparse and matrix.size > DENSE_ENTRIES):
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
