"""The real DFT of a cyclic disk's coordinates and the transformed matrices Q^T A Q, their
dropped non-circulant part measured (docs/theory.md, section 9, eqs. S.15-S.18).

Each disk's elastic DOFs form groups (ring, kind) of n_theta columns; the disk's matrices are
block circulant in the column index (eq. S.15). The real orthogonal change of coordinates
q = Q y, y = F q on every group (F: the real DFT, eq. S.16), makes every circulant block
2 x 2 block diagonal by harmonic k (eq. S.17); what is not circulant, and the transformed
entries at the rounding level, are dropped and measured (eq. S.18).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

DROP_TOLERANCE = 1e-12
"""An entry |A_ij| <= DROP_TOLERANCE sqrt(r_i r_j) (r: row maxima of |A|) of a transformed
matrix is rounding and is dropped before the blocks are found (eq. S.18)."""


@dataclass(frozen=True)
class CyclicDisk:
    """One disk's elastic coordinates as groups of sectors and their real DFT.

    Attributes
    ----------
    name : the disk's part name.
    coordinates : (n_groups, n_theta) index in q of group g (ring, kind) at column j.
    fourier : (n_theta, n_theta) orthogonal F[p, j] (eq. S.16); y_p = sum_j F[p, j] q_j.
    harmonics : (n_theta,) harmonic k of each Fourier part p.
    """

    name: str
    coordinates: NDArray[np.int64]
    fourier: NDArray[np.float64]
    harmonics: NDArray[np.int64]


def real_fourier_matrix(n: int) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Orthogonal real DFT F (n x n) and the harmonic of each row (eq. S.16).

    Rows: 1/sqrt(n); sqrt(2/n) cos(k phi_j), sqrt(2/n) sin(k phi_j) for 1 <= k < n/2;
    (-1)^j / sqrt(n) if n is even; phi_j = 2 pi j / n.
    """
    phi = 2.0 * np.pi * np.arange(n) / n
    harmonics = np.concatenate([[0], np.repeat(np.arange(1, (n + 1) // 2), 2)])
    if n % 2 == 0:
        harmonics = np.append(harmonics, n // 2)
    fourier = np.empty((n, n))
    fourier[0] = 1.0 / np.sqrt(n)
    k = np.arange(1, (n + 1) // 2)
    fourier[1 : 2 * len(k) : 2] = np.sqrt(2.0 / n) * np.cos(np.outer(k, phi))
    fourier[2 : 2 * len(k) + 1 : 2] = np.sqrt(2.0 / n) * np.sin(np.outer(k, phi))
    if n % 2 == 0:
        fourier[-1] = np.cos(np.pi * np.arange(n)) / np.sqrt(n)
    return fourier, harmonics.astype(np.int64)


def row_scale(mat: sp.csr_matrix, disks: list[CyclicDisk]) -> NDArray[np.float64]:
    """Row maxima of |A|, replaced by their maximum over each disk group (eq. S.18)."""
    scale = np.asarray(abs(sp.csr_matrix(mat)).max(axis=1).todense()).ravel()
    for disk in disks:
        coords = disk.coordinates
        scale[coords] = scale[coords].max(axis=1, keepdims=True)
    return np.where(scale > 0, scale, 1.0)


@dataclass(frozen=True)
class _Circulant:
    """The circulant part of one disk-disk block (eqs. S.15, S.17): for each coupled group
    pair (row group, column group) the coefficients alpha_k + i beta_k, k = 0 ... n/2, and
    the scaled squared Frobenius norm of what is not circulant."""

    row_group: NDArray[np.int64]
    col_group: NDArray[np.int64]
    alpha: NDArray[np.float64]
    beta: NDArray[np.float64]
    error2: float
    """Also of the transformed entries dropped as rounding (``kept``: the others)."""
    kept: tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.float64]] = field(
        default=(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)), repr=False
    )

    @classmethod
    def of(
        cls, block: sp.coo_matrix, n: int, n_groups: int, scale: NDArray[np.float64]
    ) -> _Circulant:
        """From the block in local indices l = g n + j and the row maxima (uniform over a
        group's columns)."""
        group = np.repeat(np.arange(n_groups, dtype=block.row.dtype), n)
        column = np.tile(np.arange(n, dtype=block.row.dtype), n_groups)
        shift = column[block.col] - column[block.row]
        shift = np.where(shift < 0, shift + n, shift)
        pair_id, present = _compact(group[block.row] * n_groups + group[block.col], n_groups**2)
        keys, inverse, counts = _classes(pair_id * n + shift, len(present) * n)
        mean = np.bincount(inverse, weights=block.data) / n
        # non-circulant remainder, scaled by the row maxima (uniform over a group's columns)
        res = block.data - mean[inverse]
        root = np.sqrt(scale)  # sqrt(s_i) sqrt(s_j): s_i s_j overflows for stiff parts
        error2 = np.sum((res / root[block.row] / root[block.col]) ** 2)
        pair_id_k, d = np.divmod(keys, n)
        pair = present[pair_id_k]  # ascending with keys: the keys (pair, d) in order
        gr_k, gc_k = np.divmod(pair, n_groups)
        group_root = np.sqrt(scale.reshape(n_groups, n).max(axis=1))
        error2 += np.sum((n - counts) * (mean / group_root[gr_k] / group_root[gc_k]) ** 2)
        # alpha_k + i beta_k = sum_d c_d exp(i k phi_d) for each group pair (eq. S.17)
        first = np.flatnonzero(np.diff(pair, prepend=-1))  # the keys of a pair form a run
        k_all = np.arange(n // 2 + 1)
        angle = 2.0 * np.pi * np.outer(d, k_all) / n
        alpha = _run_sums(mean[:, None] * np.cos(angle), first)
        beta = _run_sums(mean[:, None] * np.sin(angle), first)
        pg_r, pg_c = np.divmod(pair[first], n_groups)
        part = cls(pg_r, pg_c, alpha, beta, float(error2))
        # the transformed entries in local indices l = g n + p, rounding dropped (eq. S.18)
        rows, cols, vals = part.entries(np.arange(n_groups * n).reshape(n_groups, n))
        rows, cols, vals, dropped2 = _dropped(rows, cols, vals, scale)
        return replace(part, error2=part.error2 + dropped2, kept=(rows, cols, vals))

    def placed(
        self, coords: NDArray[np.int64]
    ) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.float64]]:
        """The kept entries (rows and columns in y) of the disk with group coordinates
        ``coords`` (n_groups, n)."""
        flat = coords.ravel()
        rows, cols, vals = self.kept
        return flat[rows], flat[cols], vals

    def entries(
        self, coords: NDArray[np.int64]
    ) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.float64]]:
        """Rows, columns (in y) and values of the transformed block of the disk whose groups
        have coordinates ``coords`` (n_groups, n) (eq. S.17)."""
        n = coords.shape[1]
        pg_r, pg_c, alpha, beta = self.row_group, self.col_group, self.alpha, self.beta
        rows, cols, vals = [coords[pg_r, 0]], [coords[pg_c, 0]], [alpha[:, 0]]
        k_mid = np.arange(1, (n + 1) // 2)
        if len(k_mid):
            pc, ps = 2 * k_mid - 1, 2 * k_mid
            a, b = alpha[:, k_mid].ravel(), beta[:, k_mid].ravel()
            row_c, row_s = coords[pg_r][:, pc].ravel(), coords[pg_r][:, ps].ravel()
            col_c, col_s = coords[pg_c][:, pc].ravel(), coords[pg_c][:, ps].ravel()
            rows += [row_c, row_s, row_c, row_s]
            cols += [col_c, col_c, col_s, col_s]
            vals += [a, -b, b, a]
        if n % 2 == 0:
            rows.append(coords[pg_r, n - 1])
            cols.append(coords[pg_c, n - 1])
            vals.append(alpha[:, n // 2])
        return np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)


def _compact(values: NDArray[np.int64], bound: int) -> tuple[NDArray[np.int64], NDArray]:
    """Ids 0 ... m-1 of the values 0 <= v < bound in ascending order of value, and the m
    values present."""
    present = np.flatnonzero(np.bincount(values, minlength=bound))
    table = np.zeros(bound, dtype=values.dtype)
    table[present] = np.arange(len(present), dtype=values.dtype)
    return table[values], present


def _classes(
    key: NDArray[np.int64], bound: int
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.int64]]:
    """``np.unique(key, return_inverse=True, return_counts=True)`` for 0 <= key < bound, by
    counting when the bound is small against the number of keys (no sort)."""
    if bound > 8 * len(key) + 1024:
        return np.unique(key, return_inverse=True, return_counts=True)
    counts = np.bincount(key, minlength=bound)
    keys = np.flatnonzero(counts)
    position = np.zeros(bound, dtype=np.int64)
    position[keys] = np.arange(len(keys))
    return keys, position[key], counts[keys]


def _run_sums(values: NDArray[np.float64], first: NDArray[np.int64]) -> NDArray[np.float64]:
    """Sums of the runs of rows of ``values`` starting at ``first``, added in row order (as
    ``np.add.at`` does); a loop over the position in a run, runs being short (a group pair
    has one row per circulant shift d it couples)."""
    length = np.diff(np.append(first, len(values)))
    out = values[first].copy()
    for r in range(1, int(length.max(initial=1))):
        more = length > r
        out[more] += values[first[more] + r]
    return out


def transform(
    mat: sp.csr_matrix, disks: list[CyclicDisk], scale: NDArray[np.float64]
) -> tuple[sp.csr_matrix, float]:
    """Q^T A Q with entries |A_ij| <= DROP_TOLERANCE sqrt(s_i s_j) dropped, and the scaled
    Frobenius norm of what was dropped (eqs. S.17-S.18); ``scale`` s is uniform over each
    disk group, so it is the same in q and in y. The pieces (other x other, disk x other,
    other x disk, disk x disk) hold distinct entries: each is pruned on its own."""
    mat = sp.csr_matrix(mat)
    n = mat.shape[0]
    cyclic = np.zeros(n, dtype=bool)
    for disk in disks:
        cyclic[disk.coordinates.ravel()] = True
    rows_of = np.repeat(np.arange(n), np.diff(mat.indptr))
    if not np.any(cyclic[rows_of] | cyclic[mat.indices]):  # Q is the identity off the disks
        r, c, v, error2 = _dropped(rows_of, mat.indices, mat.data, scale)
        return sp.csr_matrix((v, (r, c)), shape=(n, n)), float(np.sqrt(error2))
    other = np.flatnonzero(~cyclic)
    other_rows = mat[other]
    sub = other_rows[:, other].tocoo()
    pieces = [_dropped(other[sub.row], other[sub.col], sub.data, scale)]
    done: list[tuple[sp.coo_matrix, NDArray[np.float64], _Circulant]] = []
    for disk in disks:
        local = disk.coordinates.ravel()
        n_groups, n_theta = disk.coordinates.shape
        fourier = disk.fourier
        disk_rows = mat[local]
        # disk rows x other columns, and other rows x disk columns: transform explicitly
        right = disk_rows[:, other].tocsc()
        nz = np.flatnonzero(np.diff(right.indptr))
        dense = right[:, nz].toarray().reshape(n_groups, n_theta, len(nz))
        out = np.einsum("pj,gjc->gpc", fourier, dense)
        rows = np.repeat(disk.coordinates.ravel(), len(nz))
        pieces.append(_dropped(rows, np.tile(other[nz], local.size), out.ravel(), scale))
        left = other_rows[:, local].tocsr()
        nz = np.flatnonzero(np.diff(left.indptr))
        dense = left[nz].toarray().reshape(len(nz), n_groups, n_theta)
        out = np.einsum("pj,cgj->cgp", fourier, dense)
        rows = np.repeat(other[nz], local.size)
        pieces.append(_dropped(rows, np.tile(local, len(nz)), out.ravel(), scale))
        block = disk_rows[:, local].tocoo()
        part = _known(done, block, scale[local])  # identical disks: computed once
        if part is None:
            part = _Circulant.of(block, n_theta, n_groups, scale[local])
            done.append((block, scale[local], part))
        pieces.append((*part.placed(disk.coordinates), part.error2))
    kept = sp.coo_matrix(
        (
            np.concatenate([v for _, _, v, _ in pieces]),
            (
                np.concatenate([r for r, _, _, _ in pieces]),
                np.concatenate([c for _, c, _, _ in pieces]),
            ),
        ),
        shape=(n, n),
    ).tocsr()
    return kept, float(np.sqrt(sum(e2 for _, _, _, e2 in pieces)))


def _dropped(
    rows: NDArray[np.int64],
    cols: NDArray[np.int64],
    vals: NDArray[np.float64],
    scale: NDArray[np.float64],
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.float64], float]:
    """Entries without those |A_ij| <= DROP_TOLERANCE sqrt(s_i s_j) (rounding, eq. S.18), and
    the scaled sum of squares of those dropped."""
    root = np.sqrt(scale)  # sqrt(s_i) sqrt(s_j): s_i s_j overflows for stiff parts
    relative = np.abs(vals) / root[rows] / root[cols]
    small = relative <= DROP_TOLERANCE
    error2 = float(np.sum(relative[small] ** 2))
    keep = ~small
    return rows[keep], cols[keep], vals[keep], error2


def _known(
    done: list[tuple[sp.coo_matrix, NDArray[np.float64], _Circulant]],
    block: sp.coo_matrix,
    scale: NDArray[np.float64],
) -> _Circulant | None:
    """The circulant part of an earlier disk block with the same entries and scales."""
    for other, other_scale, part in done:
        if (
            other.shape == block.shape
            and other.nnz == block.nnz
            and np.array_equal(other.row, block.row)
            and np.array_equal(other.col, block.col)
            and np.array_equal(other.data, block.data)
            and np.array_equal(other_scale, scale)
        ):
            return part
    return None
