"""The transformed pencil of a harmonic decomposition reordered block by block (docs/theory.md,
eq. S.18): each independent block a diagonal range, read without copying the rest; the
blocks' Jacobi weights (eq. S.10) and whether each is conservative, for all blocks at once."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from spindyn.pencil import SYMMETRY_TOLERANCE, ParametricPencil, jacobi_weights


@dataclass(frozen=True)
class BlockDiagonal:
    """The transformed pencil with y reordered block by block (eq. S.18): block b is the
    diagonal range ``starts[b]:starts[b + 1]`` of its matrices, its coordinates in y
    ``order[starts[b]:starts[b + 1]]`` (ascending)."""

    order: NDArray[np.int64]
    starts: NDArray[np.int64]
    pencil: ParametricPencil

    @classmethod
    def of(
        cls, transformed: ParametricPencil, labels: NDArray[np.int64], n_blocks: int
    ) -> BlockDiagonal:
        order = np.argsort(labels, kind="stable")
        starts = np.searchsorted(labels[order], np.arange(n_blocks + 1))
        return cls(order, starts, transformed.map(lambda m: _permuted(m, order)))

    def block(self, b: int, pencil: ParametricPencil | None = None) -> ParametricPencil:
        """Block b of the reordered pencil (of ``pencil`` if given, same ordering), every
        speed term kept (those that do not touch the block empty)."""
        lo, hi = int(self.starts[b]), int(self.starts[b + 1])
        return (pencil or self.pencil).map(lambda m: _diagonal_block(m, lo, hi))

    def jacobi(self) -> tuple[NDArray[np.float64], ParametricPencil]:
        """Jacobi weights w and W^-1 P W^-1 of every block at once (eq. S.10), in this order."""
        w = jacobi_weights(self.pencil.stiffness.diagonal(), self.pencil.mass.diagonal())
        inv = 1.0 / w

        def scaled(m: sp.csr_matrix) -> sp.csr_matrix:
            rows = np.repeat(inv, np.diff(m.indptr))
            out = sp.csr_matrix(((rows * m.data) * inv[m.indices], m.indices, m.indptr), m.shape)
            out.eliminate_zeros()
            return out

        return w, self.pencil.map(scaled)

    def conservative(self) -> NDArray[np.bool_]:
        """Whether each block is conservative (its own part of eq. S.2): no damping (and no
        velocity speed term), K0, K2 and the stiffness speed terms symmetric and G1 skew,
        each to SYMMETRY_TOLERANCE of the block's largest entry (``pencil.is_symmetric`` of
        the block)."""
        p = self.pencil
        out = _block_max(p.damping, self.starts) == 0
        checks = [(p.stiffness, 1.0), (p.stiffness_per_rad_s2, 1.0), (p.gyroscopic_per_rad_s, -1.0)]
        for term in p.speed_terms:
            if term.role == "velocity":
                out &= _block_max(term.matrix, self.starts) == 0
            else:
                checks.append((term.matrix, 1.0))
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
