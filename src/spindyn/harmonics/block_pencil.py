"""Modes in harmonic coordinates y: the block-diagonal pencil of the harmonic blocks a speed's
modes live in, on which they are finalized and certified, and their expansion to the system's
DOFs q = Q y (docs/theory.md, eqs. S.16, S.34): the modes of the cyclic path are normalised
and certified there, without a product with the full model.

A mode of block b is y_b on the block's coordinates, x = Q_b y_b in q (eq. S.16). Q is real
orthogonal and the blocks are decoupled up to the dropped coupling of eq. S.18 (at most
``COUPLING_TOLERANCE``), so every quantity of eqs. S.10 and S.28 that is invariant under Q is
computed on the block-diagonal pencil of the blocks present, of the size of those blocks:

- the Jacobi weights are constant over a disk group (cyclic symmetry), so W commutes with Q
  and the scaled residual ||W^-1 P(lambda) x|| / ||W x|| is the same in y with the weights
  w_y^2 = diag(Q^T W^2 Q);
- x^H M x, x^H (2 lambda M + D) x and the quadratic Rayleigh quotient (eq. S.31) are
  invariant;
- the rounding part of eq. S.28, eps |y|^T (|lambda|^2 |M| + |lambda| |D| + |K|) |x| in q, is
  not: it is bounded from above through the largest modulus of x over each disk group,
  max_j |x_gj| <= c_g ||y_g|| (Cauchy-Schwarz on the rows of the real DFT of the block's parts),
  and the group sums S = P^T |A| P of the absolute matrices (P: q DOF -> its group, or the DOF
  itself off the disks), so that the bound is never below the one computed in q.

A Campbell sweep asks of the modes only what is invariant under the orthogonal Q (frequencies,
energies, names, MAC), so they stay in y until a shape is asked for: ``full_modes`` then forms
x = Q y, M x, D x and the left vectors once.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from spindyn.assembly import block_diagonal
from spindyn.harmonics.decomposition import HarmonicDecomposition, harmonic_transformation
from spindyn.infra.memo import remember
from spindyn.modeset import HarmonicRows, ModeSet, peak_phase
from spindyn.pencil import FIXED_PARTS, ParametricPencil, real_times
from spindyn.system import SpinningSystem


@dataclass(frozen=True)
class GroupSums:
    """The coordinates of a decomposition gathered into groups for the rounding bound.

    group : (n_dofs,) group of each y (and q) index: (disk, ring-kind group) for disk
        coordinates, the DOF itself otherwise.
    part : (n_dofs,) Fourier part p of each disk coordinate (-1 off the disks).
    disk : (n_dofs,) disk of each coordinate (-1 off the disks).
    absolute : the pencil of the group sums P^T |A| P of M, C, G1, K0, K2 and of each speed
        term's matrix (n_groups x n_groups).
    """

    group: NDArray[np.int64]
    part: NDArray[np.int64]
    disk: NDArray[np.int64]
    absolute: ParametricPencil

    @property
    def n_groups(self) -> int:
        return self.absolute.n_dofs


def group_sums(system: SpinningSystem, dec: HarmonicDecomposition) -> GroupSums:
    """``GroupSums`` of a decomposition (eq. S.34)."""
    n = dec.n_dofs
    group = np.full(n, -1, dtype=np.int64)
    part = np.full(n, -1, dtype=np.int64)
    disk_of = np.full(n, -1, dtype=np.int64)
    start = 0
    for d, disk in enumerate(dec.disks):
        n_groups, n_theta = disk.coordinates.shape
        flat = disk.coordinates.ravel()
        group[flat] = start + np.repeat(np.arange(n_groups), n_theta)
        part[flat] = np.tile(np.arange(n_theta), n_groups)
        disk_of[flat] = d
        start += n_groups
    other = np.flatnonzero(group < 0)
    group[other] = start + np.arange(len(other))
    n_groups = start + len(other)
    indicator = sp.csr_matrix((np.ones(n), (np.arange(n), group)), shape=(n, n_groups))

    def summed(a: sp.spmatrix) -> sp.csr_matrix:
        return sp.csr_matrix(indicator.T @ abs(sp.csr_matrix(a)) @ indicator)

    absolute = ParametricPencil(
        **{name: summed(getattr(system, name)) for name in FIXED_PARTS},
        speed_terms=tuple(replace(t, matrix=summed(t.matrix)) for t in system.speed_terms),
    )
    return GroupSums(group, part, disk_of, absolute)


@dataclass(frozen=True, kw_only=True)
class HarmonicPencil(ParametricPencil):
    """The block-diagonal pencil of some harmonic blocks, in their coordinates y (eq. S.34).

    Attributes
    ----------
    coordinates : (m,) the y indices of its rows: the blocks' coordinates, one after another.
    weights : (m,) Jacobi weights of the full model carried to y, w_y^2 = diag(Q^T W^2 Q).
    conservative : whether the full model is conservative (``ParametricPencil.is_conservative``).
    group_of_row : (m,) group of each row (``GroupSums.group``).
    group_factor : (m,) c of each row: max over the columns j of the norm of the real-DFT
        rows of its block's parts of its disk (1 off the disks), so max_j |x_gj| <= c ||y_g||.
    sums : the decomposition's ``GroupSums``.
    """

    coordinates: NDArray[np.int64]
    weights: NDArray[np.float64]
    conservative: bool
    group_of_row: NDArray[np.int64]
    group_factor: NDArray[np.float64]
    sums: GroupSums

    @property
    def jacobi_weights(self) -> NDArray[np.float64]:  # type: ignore[override]
        return self.weights

    @property
    def is_conservative(self) -> bool:  # type: ignore[override]
        return self.conservative

    @cached_property
    def _gather(self) -> sp.csr_matrix:
        """(n_groups, m) 0/1: which rows form each group."""
        m = len(self.coordinates)
        return sp.csr_matrix(
            (np.ones(m), (self.group_of_row, np.arange(m))), shape=(self.sums.n_groups, m)
        )

    def group_moduli(self, y: NDArray[np.complex128]) -> NDArray[np.float64]:
        """(n_groups, k) upper bounds of max_j |x_gj| of x = Q y, each column of y lying in
        one block (eq. S.34)."""
        power = (self.group_factor[:, None] ** 2) * (y.real**2 + y.imag**2)
        return np.sqrt(np.asarray(self._gather @ power))

    def rounding_forms(
        self,
        spin_speed_rad_s: float,
        shapes: NDArray[np.complex128],
        left_shapes: NDArray[np.complex128],
        abs_lambda: NDArray[np.float64],
    ) -> NDArray[np.float64]:
        """Upper bound of |y_q|^T (|lambda|^2 |M| + |lambda| |D| + |K|) |x_q| in q (eq. S.34)."""
        a = self.sums.absolute
        u = self.group_moduli(shapes)
        v = u if left_shapes is shapes else self.group_moduli(left_shapes)
        out = a.absolute_products(spin_speed_rad_s, u, abs_lambda)  # the sums are >= 0
        return np.asarray(np.einsum("ij,ij->j", v, out))


def harmonic_pencil(
    system: SpinningSystem, dec: HarmonicDecomposition, blocks: tuple[int, ...]
) -> tuple[HarmonicPencil, dict[int, int], sp.csr_matrix]:
    """The pencil of ``blocks`` (eq. S.34), the first row of each block in it, and Q on its
    coordinates (n_dofs x m, x = Q y); made once per decomposition and set of blocks."""
    return remember(dec.memo, ("pencil", blocks), lambda: _harmonic_pencil(system, dec, blocks))


def _harmonic_pencil(
    system: SpinningSystem, dec: HarmonicDecomposition, blocks: tuple[int, ...]
) -> tuple[HarmonicPencil, dict[int, int], sp.csr_matrix]:
    sums = remember(dec.memo, "group sums", lambda: group_sums(system, dec))
    coords = [dec.blocks[b].coordinates for b in blocks]
    starts = np.cumsum([0, *(len(c) for c in coords)])
    first = {b: int(s) for b, s in zip(blocks, starts[:-1], strict=True)}
    coordinates = np.concatenate(coords) if coords else np.zeros(0, np.int64)
    mats = [
        block_diagonal([dec.blocks[b].pencil.fixed_parts[i] for b in blocks])
        for i in range(len(FIXED_PARTS))
    ]
    speed_terms = []
    for j, term in enumerate(system.speed_terms):
        if not any(j in dec.blocks[b].terms for b in blocks):
            continue
        pieces = [
            dec.blocks[b].pencil.speed_terms[dec.blocks[b].terms.index(j)].matrix
            if j in dec.blocks[b].terms
            else sp.csr_matrix((dec.blocks[b].size, dec.blocks[b].size))
            for b in blocks
        ]
        speed_terms.append(replace(term, matrix=block_diagonal(pieces)))
    basis = sp.csr_matrix(dec.basis_columns(coordinates))
    top = float(system.jacobi_weights.max(initial=0.0)) or 1.0  # no overflow of w^2
    relative = (system.jacobi_weights / top) ** 2
    weights = top * np.sqrt(np.asarray(basis.multiply(basis).T @ relative).ravel())
    factor = np.ones(len(coordinates))
    for c, s in zip(coords, starts[:-1], strict=True):
        for d, disk in enumerate(dec.disks):
            mine = np.flatnonzero(sums.disk[c] == d)
            if len(mine):
                parts = np.unique(sums.part[c[mine]])
                factor[s + mine] = np.sqrt((disk.fourier[parts] ** 2).sum(axis=0).max())
    pencil = HarmonicPencil(
        mass=mats[0],
        damping=mats[1],
        gyroscopic_per_rad_s=mats[2],
        stiffness=mats[3],
        stiffness_per_rad_s2=mats[4],
        speed_terms=tuple(speed_terms),
        basis=basis,
        coordinates=coordinates,
        weights=weights,
        conservative=system.is_conservative,
        group_of_row=sums.group[coordinates],
        group_factor=factor,
        sums=sums,
    )
    return pencil, first, basis


def decomposition_of(system: SpinningSystem) -> HarmonicDecomposition:
    """The system's harmonic decomposition, which modes in harmonic coordinates imply."""
    dec = harmonic_transformation(system)
    if dec is None:
        raise ValueError("modes in harmonic coordinates of a system without a decomposition")
    return dec


def pencil_of(system: SpinningSystem, rows: HarmonicRows) -> tuple[HarmonicPencil, sp.csr_matrix]:
    """The block-diagonal pencil of ``rows``' blocks (eq. S.34) and Q on its coordinates."""
    pencil, _, basis = harmonic_pencil(system, decomposition_of(system), rows.blocks)
    return pencil, basis


def expanded(basis: sp.csr_matrix, y: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """x = Q y for every column of y (eq. S.16)."""
    return real_times(basis, np.ascontiguousarray(y, dtype=complex))


def full_modes(system: SpinningSystem, modes: ModeSet) -> ModeSet:
    """``modes`` with every (n, k) array in the system's DOFs q (itself if already there): x,
    M x, D x and the left vectors mapped by Q (eq. S.16), each column turned so that the
    largest entry of x is real > 0 (the left vectors and products turned with it)."""
    if modes.coordinates is None:
        return modes
    _, basis = pencil_of(system, modes.coordinates)
    x = expanded(basis, modes.shapes)
    turn = peak_phase(x)
    x *= turn

    def in_q(y: NDArray[np.complex128] | None) -> NDArray[np.complex128] | None:
        if y is None:
            return None
        out = expanded(basis, y)
        out *= turn
        return out

    return replace(
        modes,
        shapes=x,
        left_shapes=in_q(modes.left_shapes),
        mass_shapes=in_q(modes.mass_shapes),
        velocity_shapes=in_q(modes.velocity_shapes),
        coordinates=None,
    )


def mass_and_gyroscopic(
    system: SpinningSystem, modes: ModeSet
) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """M and G1 in the coordinates of ``modes``' shapes: the system's, or the block-diagonal
    pencil's in harmonic coordinates (eq. S.34)."""
    if modes.coordinates is None:
        return system.mass, system.gyroscopic_per_rad_s
    pencil, _ = pencil_of(system, modes.coordinates)
    return pencil.mass, pencil.gyroscopic_per_rad_s


def block_of_rows(system: SpinningSystem, modes: ModeSet) -> NDArray[np.int64] | None:
    """The block of the block-diagonal pencil (eq. S.34) each row of ``modes``' shapes lies
    in, numbered in ``HarmonicRows.blocks`` order; None for modes in q."""
    if modes.coordinates is None:
        return None
    dec = decomposition_of(system)
    sizes = [dec.blocks[b].size for b in modes.coordinates.blocks]
    return np.repeat(np.arange(len(sizes)), sizes)
