"""Harmonic decomposition of a system with cyclic disks (docs/theory.md, section 9,
eqs. S.15-S.18, S.21).

In the coordinates y = Q^T q of the disks' real DFT (``circulant``, eqs. S.15-S.17) every disk
matrix is block diagonal by harmonic k, while the spindle touches a disk only through
harmonics 0 (z) and 1 (theta_x, theta_y). The blocks are found generically as connected
components of the transformed matrices' pattern (eq. S.18); identical blocks are marked as
twins, and each single-disk block carries f_r(k, 0) for the bound of eq. S.19.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from numpy.typing import NDArray
from scipy.sparse.csgraph import connected_components

from spindyn.dofs import RIGID_NODE, THETA_X, THETA_Y, U, V
from spindyn.harmonics.block_diagonal import BlockDiagonal
from spindyn.harmonics.circulant import (
    CyclicDisk,
    real_fourier_matrix,
    row_scale,
    transform,
)
from spindyn.infra.blas import blas_threads
from spindyn.infra.memo import remember
from spindyn.pencil import FIXED_PARTS, ParametricPencil, dense
from spindyn.substructures.disk import DiskSubstructure
from spindyn.substructures.head import HeadSubstructure
from spindyn.system import SpinningSystem

COUPLING_TOLERANCE = 1e-10
"""Largest accepted scaled Frobenius norm of everything dropped (non-circulant part of the
disk matrices and the dropped entries, eq. S.18); above it the decomposition is refused."""

TWIN_TOLERANCE = 1e-12
"""Blocks whose five matrices agree to this fraction of their largest entry are solved once."""

BOUND_MARGIN = 0.05
"""Fraction of f_r(k, 0) given up in the block bound of eq. S.19 for the discretisation:
blocks made of slope DOFs of an unresolved harmonic soften with speed by up to 0.6 % at
15 000 rpm on the paper's 2 x 16 disk mesh (docs/theory.md, sec. 9)."""

SMALL_BLOCK_MAX_DOFS = 32
"""Blocks up to this size are solved together, batched (eq. S.26); single-disk blocks of
harmonic k >= 1 up to this size get their whirl half too (eq. S.21)."""

WHIRL_BLOCK_MAX_DOFS = 2000
"""Largest mixed block given a whirl half (eq. S.21): its dense half matrices, 5 (m/2)^2
complex, are 80 MB at this size."""

MATRIX_FIELDS = FIXED_PARTS


@dataclass(frozen=True)
class HarmonicBlock:
    """One independent block of the transformed system (eq. S.18).

    Attributes
    ----------
    coordinates : ascending indices in y of the block's coordinates.
    disk : index into ``HarmonicDecomposition.disks`` if the block holds one harmonic of one
        disk only, else -1 (the axial and lateral blocks that hold the spindle).
    harmonic : its harmonic k (-1 for mixed blocks).
    pencil : the block's pencil (sparse, SI units).
    twin : index of the first block with identical matrices (itself if none).
    weights : Jacobi weights w = sqrt(diag(K0 + sigma^2 M)) of the block (eq. S.10).
    scaled : its Jacobi-scaled pencil W^-1 P W^-1, basis W^-1 (x = y_hat / w).
    rest_frequency_hz : lowest frequency of (K0, M) at rest for single-disk blocks [Hz]
        (f_r(k, 0) of eq. S.19); 0 for mixed blocks.
    conservative : the block has no damping, symmetric K0 and K2 and skew G1 (a block that
        no cross-coupled bearing touches stays conservative in a non-conservative model).
    terms : the indices in the system's ``speed_terms`` of the block pencil's speed terms
        (those that touch the block: bearing tables touch the harmonics 0 and 1 only).
    whirl : the complex half of the scaled pencil of an isotropic mixed block, or of a
        single-disk block of harmonic 1 <= k < n/2 with at most SMALL_BLOCK_MAX_DOFS DOF
        (eq. S.21); None if not isotropic (or not made yet: ``HarmonicDecomposition.whirl``).
    """

    coordinates: NDArray[np.int64]
    disk: int
    harmonic: int
    pencil: ParametricPencil
    twin: int
    weights: NDArray[np.float64]
    scaled: ParametricPencil
    rest_frequency_hz: float
    conservative: bool
    terms: tuple[int, ...] = ()
    whirl: ParametricPencil | None = None

    @property
    def size(self) -> int:
        return len(self.coordinates)

    @cached_property
    def dense_scaled(self) -> ParametricPencil:
        """``scaled`` with dense matrices (made on first use): a small block's pencil at each
        speed is then a sum of arrays, not of sparse matrices (a damped block carries every
        bearing-coefficient term)."""
        return self.scaled.map(dense, basis=self.scaled.basis)

    def lower_bound_hz(self, spin_speed_rad_s: float) -> float:
        """(1 - BOUND_MARGIN) f_r(k, 0) - k f_spin [Hz] (eq. S.19): the lowest fixed-frame
        frequency of a conservative single-disk block of harmonic k; -inf for mixed or damped
        blocks (always solved)."""
        if self.disk < 0 or not self.conservative:
            return -np.inf
        f_spin = abs(spin_speed_rad_s) / (2.0 * np.pi)
        return (1.0 - BOUND_MARGIN) * self.rest_frequency_hz - self.harmonic * f_spin


@dataclass(frozen=True)
class HarmonicDecomposition:
    """q = Q y and the independent blocks of Q^T A Q (eqs. S.16-S.18).

    Attributes
    ----------
    n_dofs : size of q.
    disks : the cyclic disks transformed.
    blocks : the independent blocks.
    coupling_error : scaled Frobenius norm of what was dropped (eq. S.18), largest over the
        five matrices.
    is_conservative : no damping.
    """

    n_dofs: int
    disks: tuple[CyclicDisk, ...]
    blocks: tuple[HarmonicBlock, ...]
    coupling_error: float
    is_conservative: bool
    memo: dict[object, object] = field(default_factory=dict, compare=False, repr=False)
    """What is made from the decomposition on first use (``spindyn.infra.memo.remember``):
    whirl halves, stacks of small blocks, block-diagonal pencils."""

    def block_basis(self, index: int) -> sp.csc_matrix:
        """Q restricted to block ``index``'s coordinates."""
        return remember(
            self.memo, ("basis", index), lambda: self.basis_columns(self.blocks[index].coordinates)
        )

    def basis_columns(self, coordinates: NDArray[np.int64]) -> sp.csc_matrix:
        """Columns ``coordinates`` of Q (n_dofs x len(coordinates)), sparse (eq. S.16)."""
        coordinates = np.asarray(coordinates, dtype=np.int64)
        rows, cols, vals = [], [], []
        plain = np.ones(len(coordinates), dtype=bool)
        for disk in self.disks:
            n = disk.fourier.shape[0]
            where = np.full(self.n_dofs, -1, dtype=np.int64)
            where[disk.coordinates.ravel()] = np.arange(disk.coordinates.size)
            local = where[coordinates]
            mine = np.flatnonzero(local >= 0)
            plain[mine] = False
            group, part = np.divmod(local[mine], n)
            rows.append(disk.coordinates[group].ravel())
            cols.append(np.repeat(mine, n))
            vals.append(disk.fourier[part].ravel())
        keep = np.flatnonzero(plain)
        rows.append(coordinates[keep])
        cols.append(keep)
        vals.append(np.ones(len(keep)))
        return sp.csc_matrix(
            (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
            shape=(self.n_dofs, len(coordinates)),
        )

    def basis(self) -> sp.csc_matrix:
        """The whole orthogonal Q, q = Q y (eq. S.16)."""
        return self.basis_columns(np.arange(self.n_dofs))

    @property
    def lateral_block(self) -> int | None:
        """The conservative isotropic mixed block with a whirl half (eq. S.21), or None."""
        for i, block in enumerate(self.blocks):
            if (
                block.disk < 0
                and block.whirl is not None
                and block.conservative
                and block.twin == i
            ):
                return i
        return None

    def whirl_half(self, index: int) -> ParametricPencil | None:
        """The whirl half of block ``index`` (eq. S.21): the one made with the decomposition,
        or for a larger single-disk block of harmonic 1 <= k < n/2 (its (cos_k, sin_k) parts
        of every ring-kind group are the quarter-turn pairs) made on first use; None if the
        block does not commute with the turn."""
        block = self.blocks[index]
        if block.whirl is not None or block.disk < 0:
            return block.whirl
        return remember(self.memo, ("whirl", block.twin), lambda: _disk_half(self, block))


def _disk_half(dec: HarmonicDecomposition, block: HarmonicBlock) -> ParametricPencil | None:
    disk = dec.disks[block.disk]
    n = disk.fourier.shape[0]
    if not (1 <= block.harmonic and 2 * block.harmonic < n):
        return None
    where = np.full(dec.n_dofs, -1, dtype=np.int64)
    where[disk.coordinates.ravel()] = np.arange(disk.coordinates.size)
    local = where[block.coordinates]  # group * n + part of each coordinate
    if not np.all(local >= 0):
        return None
    position = {int(c): i for i, c in enumerate(local.tolist())}
    first = np.flatnonzero(local % n % 2 == 1)  # cos_k parts (2k - 1); sin_k is part + 1
    second = np.array([position.get(int(local[i]) + 1, -1) for i in first], np.int64)
    if not len(first) or np.any(second < 0):
        return None
    return block.scaled.whirl_half(first, second, np.full(len(first), 2, dtype=np.int64))


def _cyclic_disks(system: SpinningSystem) -> list[CyclicDisk]:
    """Disks whose elastic coordinates are complete (ring, kind) groups of n_theta columns and
    that no head touches (a point load fixed in space breaks the disk's cyclic symmetry)."""
    loaded = {sub.disk for sub in system.substructures if isinstance(sub, HeadSubstructure)}
    disks = []
    for sub, offset in zip(system.substructures, system.offsets, strict=True):
        if not isinstance(sub, DiskSubstructure) or sub.name in loaded:
            continue
        n = int(sub.mesh.n_circumferential)
        coords = _sector_groups(sub, system.dof_coordinates[offset : offset + sub.n_dofs], n)
        if coords.size == 0 or np.any(coords < 0):
            continue  # some elastic DOF is tied or fixed: not a free cyclic disk
        fourier, harmonics = real_fourier_matrix(n)
        disks.append(CyclicDisk(sub.name, coords, fourier, harmonics))
    return disks


def _sector_groups(
    sub: DiskSubstructure, coordinate: NDArray[np.int64], n: int
) -> NDArray[np.int64]:
    """(n_groups, n) coordinates of a disk's elastic DOFs by group (ring, kind), groups in
    order of first appearance, column j = node mod n (eq. S.15); -1 where a DOF is missing."""
    nodes = np.asarray(sub.dofs.nodes, dtype=np.int64)
    elastic = np.flatnonzero(nodes != RIGID_NODE)
    if not len(elastic):
        return np.zeros((0, n), dtype=np.int64)
    kinds, kind = np.unique(np.asarray(sub.dofs.kinds)[elastic], return_inverse=True)
    key = (nodes[elastic] // n) * len(kinds) + kind
    _, first, group = np.unique(key, return_index=True, return_inverse=True)
    rank = np.empty(len(first), dtype=np.int64)
    rank[np.argsort(first, kind="stable")] = np.arange(len(first))
    coords = np.full((len(first), n), -1, dtype=np.int64)
    coords[rank[group], nodes[elastic] % n] = coordinate[elastic]
    return coords


def _disk_couplings_ok(system: SpinningSystem, disks: list[CyclicDisk]) -> list[CyclicDisk]:
    """Drop disks whose elastic coordinates couple to another disk's (not block circulant)."""
    owner = np.full(system.n_dofs, -1)
    for i, disk in enumerate(disks):
        owner[disk.coordinates.ravel()] = i
    bad: set[int] = set()
    for mat in (*system.fixed_parts, *(term.matrix for term in system.speed_terms)):
        mat = sp.csr_matrix(mat)
        row = np.repeat(owner, np.diff(mat.indptr))
        col = owner[mat.indices]
        cross = (row >= 0) & (col >= 0) & (row != col) & (mat.data != 0)
        bad.update(np.unique(row[cross]).tolist())
    return [d for i, d in enumerate(disks) if i not in bad]


def _same(a: tuple[sp.csr_matrix, ...], b: tuple[sp.csr_matrix, ...]) -> bool:
    for x, y in zip(a, b, strict=True):
        top = max(np.abs(x.data).max(initial=0.0), np.abs(y.data).max(initial=0.0))
        if _same_pattern(x, y):  # x - y entry by entry, without forming it
            gap = np.abs(x.data - y.data).max(initial=0.0)
            if gap > TWIN_TOLERANCE * top:
                return False
            continue
        diff = x - y
        if diff.nnz and abs(diff).max() > TWIN_TOLERANCE * top:
            return False
    return True


def _same_pattern(x: sp.csr_matrix, y: sp.csr_matrix) -> bool:
    return bool(
        x.shape == y.shape
        and x.has_canonical_format
        and y.has_canonical_format
        and np.array_equal(x.indptr, y.indptr)
        and np.array_equal(x.indices, y.indices)
    )


def _rest_frequency_hz(scaled: tuple[sp.csr_matrix, ...]) -> float:
    """Lowest frequency of (K0, M) [Hz], f_r(k, 0) of eq. S.19."""
    mu = sla.eigh(
        scaled[3].toarray(), scaled[0].toarray(), eigvals_only=True, subset_by_index=[0, 0]
    )
    return float(np.sqrt(max(mu[0], 0.0)) / (2.0 * np.pi))


def harmonic_transformation(system: SpinningSystem) -> HarmonicDecomposition | None:
    """The harmonic decomposition of ``system`` (eqs. S.15-S.18), or None if it does not apply.

    Parameters
    ----------
    system : the assembled model; its cyclic disks (DiskSubstructure with every elastic DOF a
        free coordinate) are Fourier-transformed, every other coordinate is kept.

    Returns
    -------
    The decomposition, or None if there is no cyclic disk, the transformed system is a single
    block or the dropped coupling exceeds ``COUPLING_TOLERANCE``: then use another solver.
    Speed terms (tabulated bearing coefficients) are transformed with the fixed parts, and
    each block keeps those that touch it.
    Computed once per system (kept in the system's own cache, like its other derived data),
    so that single-speed solves (root finding of critical speeds and onsets) do not repeat it.
    """

    def make() -> HarmonicDecomposition | None:
        with blas_threads(1):  # many small dense problems: one BLAS thread
            return _harmonic_transformation(system)

    return remember(system.memo, "harmonic_decomposition", make)


def _harmonic_transformation(system: SpinningSystem) -> HarmonicDecomposition | None:
    if not system.parts_are_finite:
        return None
    n = system.n_dofs
    disks = _disk_couplings_ok(system, _cyclic_disks(system))
    if not disks:
        return None
    # reference scales (eq. S.18): each matrix's own row maxima, raised to those of M for the
    # inertial matrices (G1 and K2 are M times harmonic numbers; a row of G1 may be 0)
    scales = {name: row_scale(getattr(system, name), disks) for name in MATRIX_FIELDS}
    mass_scale = scales["mass"]
    for name in ("gyroscopic_per_rad_s", "stiffness_per_rad_s2"):
        scales[name] = np.maximum(scales[name], mass_scale)
    fixed, errors = {}, []
    for name in MATRIX_FIELDS:
        fixed[name], err = transform(getattr(system, name), disks, scales[name])
        errors.append(err)
    terms = []
    for term in system.speed_terms:
        mat, err = transform(term.matrix, disks, row_scale(term.matrix, disks))
        terms.append(replace(term, matrix=mat))
        errors.append(err)
    transformed = ParametricPencil(**fixed, speed_terms=tuple(terms))
    coupling = max(errors)
    if not coupling <= COUPLING_TOLERANCE:  # NaN included
        return None
    pattern = sum(abs(m) for m in transformed.matrices) + sp.eye(n)
    n_blocks, labels = connected_components(pattern, directed=False)
    if n_blocks <= 1:
        return None
    y_disk = np.full(n, -1)
    y_harm = np.full(n, -1)
    y_group = np.full(n, -1)
    y_part = np.full(n, -1)
    for i, disk in enumerate(disks):
        n_groups, n_theta = disk.coordinates.shape
        y_disk[disk.coordinates.ravel()] = i
        y_harm[disk.coordinates.ravel()] = np.tile(disk.harmonics, n_groups)
        y_group[disk.coordinates.ravel()] = np.repeat(np.arange(n_groups), n_theta)
        y_part[disk.coordinates.ravel()] = np.tile(np.arange(n_theta), n_groups)

    def pairs(coords: NDArray[np.int64]):
        """Quarter-turn pairs (u, v), (theta_x, theta_y), (cos, sin) of a block (eq. S.21)."""
        pos = {int(c): i for i, c in enumerate(coords)}
        out = []
        for i, c in enumerate(coords):
            if y_disk[c] >= 0:
                disk, part = disks[y_disk[c]], y_part[c]
                if disk.harmonics[part] == 0 or 2 * disk.harmonics[part] == len(disk.harmonics):
                    return None
                if part % 2 == 0:
                    continue
                partner, family = disk.coordinates[y_group[c], part + 1], 2
            else:
                ref = system.dofs[c]
                if ref.kind in (V, THETA_Y):
                    continue
                if ref.kind not in (U, THETA_X):
                    return None
                other = V if ref.kind == U else THETA_Y
                partner = system.coordinate(ref.part, ref.node, other)
                family = 0 if ref.kind == U else 1
            if int(partner) not in pos:
                return None
            out.append((i, pos[int(partner)], family))
        return np.array(out, dtype=np.int64).reshape(-1, 3).T if out else None

    diagonal = BlockDiagonal.of(transformed, labels, n_blocks)
    starts = diagonal.starts
    weights, scaled_all = diagonal.jacobi()
    conservative = diagonal.conservative()

    def touching(block: ParametricPencil, basis: sp.spmatrix | None = None):
        """The block's pencil with the speed terms that do not touch it left out, and the
        indices of the terms kept."""
        kept = tuple(j for j, t in enumerate(block.speed_terms) if t.matrix.nnz)
        terms = tuple(block.speed_terms[j] for j in kept)
        return replace(block, speed_terms=terms, basis=basis), kept

    blocks: list[HarmonicBlock] = []
    candidates: dict[tuple, list[int]] = defaultdict(list)
    rest: dict[int, float] = {}
    scaling: dict[int, ParametricPencil] = {}
    block_weights: dict[int, NDArray[np.float64]] = {}
    block_mats: dict[int, tuple[sp.csr_matrix, ...]] = {}
    for b in range(n_blocks):
        coords = diagonal.order[starts[b] : starts[b + 1]]
        d, k = np.unique(y_disk[coords]), np.unique(y_harm[coords])
        single = len(d) == 1 and len(k) == 1 and d[0] >= 0
        disk_id, harm = (int(d[0]), int(k[0])) if single else (-1, -1)
        whole = diagonal.block(b)
        mats = whole.matrices
        key = (len(coords), harm, tuple(m.nnz for m in mats))
        twin = next((t for t in candidates[key] if _same(block_mats[t], mats)), b)
        if twin == b:
            candidates[key].append(b)
            block_mats[b] = mats
            block_weights[b] = weights[starts[b] : starts[b + 1]].copy()
            inverse = sp.diags(1.0 / block_weights[b])
            scaling[b] = touching(diagonal.block(b, scaled_all), inverse)[0]
            rest[b] = _rest_frequency_hz(scaling[b].fixed_parts) if single else 0.0
        whirl = None
        if b == twin and len(coords) <= (SMALL_BLOCK_MAX_DOFS if single else WHIRL_BLOCK_MAX_DOFS):
            found = pairs(coords)
            whirl = None if found is None else scaling[b].whirl_half(*found)
        pencil, kept = touching(whole)
        blocks.append(
            HarmonicBlock(
                coordinates=coords,
                disk=disk_id,
                harmonic=harm,
                pencil=pencil,
                twin=twin,
                weights=block_weights[twin],
                scaled=scaling[twin],
                rest_frequency_hz=rest[twin],
                conservative=bool(conservative[b]),
                terms=kept,
                whirl=whirl if b == twin else blocks[twin].whirl,
            )
        )
    return HarmonicDecomposition(n, tuple(disks), tuple(blocks), coupling, system.is_conservative)
