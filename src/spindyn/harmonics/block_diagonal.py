"""The transformed matrices of a harmonic decomposition reordered block by block (docs/theory.md,
eq. S.18): each independent block a diagonal range, read without copying the rest; the
blocks' Jacobi weights (eq. S.10) and whether each is conservative, for all blocks at once."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from spindyn.pencil import SYMMETRY_TOLERANCE, jacobi_weights


@dataclass(frozen=True)
class BlockDiagonal:
    """The transformed matrices with y reordered block by block (eq. S.18): block b is the
    diagonal range ``starts[b]:starts[b + 1]`` of ``matrices``, its coordinates in y
    ``order[starts[b]:starts[b + 1]]`` (ascending)."""

    order: NDArray[np.int64]
    starts: NDArray[np.int64]
    matrices: tuple[sp.csr_matrix, ...]

    @classmethod
    def of(
        cls, transformed: list[sp.csr_matrix], labels: NDArray[np.int64], n_blocks: int
    ) -> BlockDiagonal:
        order = np.argsort(labels, kind="stable")
        starts = np.searchsorted(labels[order], np.arange(n_blocks + 1))
        return cls(order, starts, tuple(_permuted(m, order) for m in transformed))

    def block(
        self, b: int, matrices: tuple[sp.csr_matrix, ...] | None = None
    ) -> tuple[sp.csr_matrix, ...]:
        """Block b of the five matrices (of ``matrices`` if given, same ordering)."""
        lo, hi = int(self.starts[b]), int(self.starts[b + 1])
        return tuple(_diagonal_block(m, lo, hi) for m in matrices or self.matrices)

    def jacobi(self) -> tuple[NDArray[np.float64], tuple[sp.csr_matrix, ...]]:
        """Jacobi weights w and W^-1 A W^-1 of every block at once (eq. S.10), in this order."""
        w = jacobi_weights(self.matrices[3].diagonal(), self.matrices[0].diagonal())
        inv = 1.0 / w

        def scaled(m: sp.csr_matrix) -> sp.csr_matrix:
            rows = np.repeat(inv, np.diff(m.indptr))
            out = sp.csr_matrix(((rows * m.data) * inv[m.indices], m.indices, m.indptr), m.shape)
            out.eliminate_zeros()
            return out

        return w, tuple(scaled(m) for m in self.matrices)

    def conservative(self, roles: list[str]) -> NDArray[np.bool_]:
        """Whether each block is conservative (its own part of eq. S.2): no damping (and no
        velocity speed term), K0, K2 and the stiffness speed terms symmetric and G1 skew,
        each to SYMMETRY_TOLERANCE of the block's largest entry (``pencil.is_symmetric`` of
        the block); ``roles``: the role of each speed-term matrix after the five."""
        _, damping, gyro, k0, k2, *terms = self.matrices
        out = _block_max(damping, self.starts) == 0
        checks = [(k0, 1.0), (k2, 1.0), (gyro, -1.0)]
        for mat, role in zip(terms, roles, strict=True):
            if role == "velocity":
                out &= _block_max(mat, self.starts) == 0
            else:
                checks.append((mat, 1.0))
        for mat, sign in checks:
            gap = _block_max(sp.csr_matrix(mat - sign * mat.T), self.starts)
            out &= gap <= SYMMETRY_TOLERANCE * _block_max(mat, self.starts)
        return out


def _permuted(mat: sp.csr_matrix, order: NDArray[np.int64]) -> sp.csr_matrix:
    out = sp.csr_matrix(mat[order][:, order])
    out.sort_indices()
    return out


def _diagonal_block(mat: sp.csr_matrix, lo: int, hi: int) -> sp.csr_matrix:
    """Rows and columns lo:hi of a block-diagonal CSR matrix (nothing outside the block)."""
    a, b = mat.indptr[lo], mat.indptr[hi]
    return sp.csr_matrix(
        (mat.data[a:b].copy(), mat.indices[a:b] - lo, mat.indptr[lo : hi + 1] - a),
        shape=(hi - lo, hi - lo),
    )


def _block_max(mat: sp.csr_matrix, starts: NDArray[np.int64]) -> NDArray[np.float64]:
    """Largest |entry| of each diagonal block ``starts[b]:starts[b + 1]`` (0 if empty)."""
    bounds = mat.indptr[starts]
    out = np.zeros(len(starts) - 1)
    nonempty = np.diff(bounds) > 0
    if np.any(nonempty):
        out[nonempty] = np.maximum.reduceat(np.abs(mat.data), bounds[:-1][nonempty])
    return out
