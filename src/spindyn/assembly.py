"""One generic vectorised assembler: element matrices to sparse CSR.

``AssemblyPattern`` does the index work of a mesh once (the CSR structure and where each
element entry lands in it), so that every further matrix of the same mesh is one weighted
``bincount``; ``assemble`` is the one-off form.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray


class AssemblyPattern:
    """The sparsity pattern of element matrices summed into a global matrix.

    Parameters
    ----------
    element_dofs : (n_elements, n_e) global DOF index of each element DOF; a negative index
        drops that row and column (a DOF fixed to zero).
    n_dofs : size of the global matrix.
    """

    def __init__(self, element_dofs: NDArray[np.int64], n_dofs: int) -> None:
        dofs = np.asarray(element_dofs, dtype=np.int64)
        n_el, n_e = dofs.shape
        full = (n_el, n_e, n_e)
        valid = dofs >= 0
        kept = valid[:, :, None] & valid[:, None, :]
        self.keep = np.flatnonzero(kept)
        r = np.broadcast_to(dofs[:, :, None], full)[kept]  # no (n_el, n_e, n_e) copies
        c = np.broadcast_to(dofs[:, None, :], full)[kept]
        # the pattern by scipy's COO -> CSR (duplicates summed, columns sorted in each row),
        # then each entry's slot by binary search in the row-major keys of the pattern
        pattern = sp.csr_matrix((np.ones(len(r), dtype=np.int8), (r, c)), shape=(n_dofs, n_dofs))
        pattern.sum_duplicates()
        index_type = np.int32 if n_dofs < 2**31 else np.int64
        self.indices = pattern.indices.astype(index_type)
        self.indptr = pattern.indptr.astype(index_type)
        pattern_rows = np.repeat(np.arange(n_dofs, dtype=np.int64), np.diff(pattern.indptr))
        pattern_keys = pattern_rows * n_dofs + pattern.indices
        self.slot = np.searchsorted(pattern_keys, r * n_dofs + c)
        self.shape = (n_dofs, n_dofs)
        self.entries_per_element = n_e * n_e
        self.n_elements = n_el

    def assemble(self, element_matrices: NDArray[np.float64]) -> sp.csr_matrix:
        """sum_e P_e^T k_e P_e as CSR for (n_elements, n_e, n_e) element matrices."""
        values = np.asarray(element_matrices, dtype=float).reshape(-1)
        if values.size != self.n_elements * self.entries_per_element:
            raise ValueError(
                f"element matrices of shape {np.shape(element_matrices)} do not fit the pattern "
                f"({self.n_elements} elements of {self.entries_per_element} entries)"
            )
        data = np.bincount(self.slot, weights=values[self.keep], minlength=len(self.indices))
        return sp.csr_matrix((data, self.indices.copy(), self.indptr.copy()), shape=self.shape)


def assemble(
    element_matrices: NDArray[np.float64],
    element_dofs: NDArray[np.int64],
    n_dofs: int,
) -> sp.csr_matrix:
    """Sum element matrices into a global sparse matrix.

    Parameters
    ----------
    element_matrices : (n_elements, n_e, n_e) array of element matrices.
    element_dofs : (n_elements, n_e) global DOF index of each element DOF; a negative index
        drops that row and column (a DOF fixed to zero).
    n_dofs : size of the global matrix.
    """
    ke = np.asarray(element_matrices, dtype=float)
    dofs = np.asarray(element_dofs, dtype=np.int64)
    n_el, n_e = dofs.shape
    rows = np.broadcast_to(dofs[:, :, None], (n_el, n_e, n_e)).ravel()
    cols = np.broadcast_to(dofs[:, None, :], (n_el, n_e, n_e)).ravel()
    vals = ke.ravel()
    keep = (rows >= 0) & (cols >= 0)
    mat = sp.coo_matrix((vals[keep], (rows[keep], cols[keep])), shape=(n_dofs, n_dofs))
    return mat.tocsr()


def zeros(n_dofs: int) -> sp.csr_matrix:
    """An all-zero sparse matrix of size n_dofs."""
    return sp.csr_matrix((n_dofs, n_dofs))


def block_diagonal(matrices: list[sp.spmatrix]) -> sp.csr_matrix:
    """The CSR block-diagonal matrix of ``matrices`` (any shapes), from their CSR arrays
    directly: ``scipy.sparse.block_diag`` goes through COO and costs ~1 ms for the ~15 small
    blocks of a harmonic pencil, this ~0.05 ms. Entries equal to scipy's, in the same order."""
    blocks = [sp.csr_matrix(m) for m in matrices]
    if not blocks:
        return sp.csr_matrix((0, 0))
    rows = np.cumsum([0, *(b.shape[0] for b in blocks)])
    cols = np.cumsum([0, *(b.shape[1] for b in blocks)])
    nnz = np.cumsum([0, *(b.nnz for b in blocks)])
    data = np.concatenate([b.data for b in blocks])
    indices = np.concatenate([b.indices + c for b, c in zip(blocks, cols[:-1], strict=True)])
    indptr = np.concatenate(
        [[0], *(b.indptr[1:] + n for b, n in zip(blocks, nnz[:-1], strict=True))]
    )
    return sp.csr_matrix((data, indices, indptr), shape=(int(rows[-1]), int(cols[-1])))
