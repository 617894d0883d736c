"""Resolving degenerate modes by the direction of the spin (docs/theory.md, eq. N.3).

At Omega = 0 every disk mode with n >= 1 nodal diameters is a double eigenvalue and any
combination of its cos and sin shapes is a mode. The modes that continue smoothly into
Omega > 0 are those that diagonalise the first-order perturbation: for an M-orthonormal basis
X of the cluster, the Hermitian matrix H = i X^H G1 X; its eigenvectors rotate X into the
forward and backward travelling shapes, d omega / d Omega = -eig(H)/2 (eq. N.3).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from spindyn.modal.signature import signs_of
from spindyn.modal.stacked import real_times
from spindyn.modeset import ModeSet, frequency_clusters
from spindyn.system import SpinningSystem

DEGENERATE_RELATIVE_GAP = 1e-7
"""Modes whose frequencies differ by less than this (relative) form one cluster."""


def resolve_degenerate_modes(
    system: SpinningSystem, modes: ModeSet, relative_gap: float = DEGENERATE_RELATIVE_GAP
) -> ModeSet:
    """Rotate the shapes of every degenerate cluster into the spin's perturbation eigenbasis.

    Modes outside clusters are returned as they are; the cluster columns are M-orthonormal
    afterwards, each with its largest entry real > 0.
    """
    (out,) = resolve_degenerate_mode_sets(system, [modes], relative_gap)
    return out


def resolve_degenerate_mode_sets(
    system: SpinningSystem,
    mode_sets: Sequence[ModeSet],
    relative_gap: float = DEGENERATE_RELATIVE_GAP,
    overwrite: bool = False,
    operators: Operators | None = None,
    block_of_rows: BlockOfRows | None = None,
) -> list[ModeSet]:
    """``resolve_degenerate_modes`` for many ModeSets (speeds) (eq. N.3).

    Per set, the columns of all its clusters are gathered once, transposed (each cluster's
    shapes a contiguous block of rows), with M X and G1 X (from the set's ``mass_shapes`` and
    ``velocity_shapes`` where it has them, else two sparse products); the clusters of one
    size as one stack of small Cholesky factors, Hermitian eigenproblems and rotations; then
    scattered back once.
    ``overwrite``: the caller owns the sets' shape arrays, whose cluster columns are then
    rotated in place (no copy of the shapes); ``mass_shapes``, ``velocity_shapes`` and
    ``energy_signs`` are rotated with them. ``operators``: M and G1 in the coordinates of
    the sets' shapes where they are not the system's (modes in harmonic coordinates,
    ``harmonics.block_pencil.mass_and_gyroscopic``), for the products the sets do not carry.
    ``block_of_rows``: where the shapes' coordinates are those of a block-diagonal pencil
    (``harmonics.block_pencil.block_of_rows``), the clusters of modes of distinct blocks are left as
    they are (``coupled_clusters``).
    """
    sets = list(mode_sets)
    if system.gyroscopic_per_rad_s.nnz == 0:
        return sets
    out = []
    for modes in sets:
        elastic = np.flatnonzero(~modes.is_rigid_body)
        lam = modes.eigenvalues[elastic]
        clusters = [
            elastic[c] for c in frequency_clusters(modes.frequencies_hz[elastic], relative_gap, lam)
        ]
        if clusters and block_of_rows is not None:
            clusters = coupled_clusters(modes.shapes, clusters, block_of_rows(system, modes))
        if clusters:
            modes = _resolved_set(system, modes, clusters, overwrite, operators)
        out.append(modes)
    return out


BlockOfRows = Callable[[SpinningSystem, ModeSet], "NDArray[np.int64] | None"]
"""(system, modes) -> the block of a block-diagonal pencil each row of the modes' shapes
belongs to (modes in harmonic coordinates), or None."""


def coupled_clusters(
    shapes: NDArray[np.complex128],
    clusters: list[NDArray[np.int64]],
    row_blocks: NDArray[np.int64] | None,
) -> list[NDArray[np.int64]]:
    """The clusters (column indices of ``shapes``) whose modes are not each alone in a block
    of a block-diagonal pencil (``row_blocks``: the block of each row; None: all clusters).
    A cluster whose modes lie each in one block, no two in the same (the identical disks'
    copies of one mode at k >= 2), has diagonal X^H A X for every block-diagonal A: it is
    the spin's eigenbasis already, so a rotation of it (eq. N.3) only re-normalises what
    ``finalize_modes`` normalised, and each of its modes overlaps only the previous speed's
    mode of its own block, which the tracker's assignment then follows without an alignment
    (eq. N.5)."""
    if row_blocks is None or not clusters:
        return clusters
    block = column_blocks(shapes[:, np.concatenate(clusters)], row_blocks)
    out, start = [], 0
    for members in clusters:
        mine = block[start : start + len(members)]
        start += len(members)
        if not (np.all(mine >= 0) and len(np.unique(mine)) == len(members)):
            out.append(members)
    return out


def column_blocks(
    shapes: NDArray[np.complex128], row_blocks: NDArray[np.int64]
) -> NDArray[np.int64]:
    """The block (``row_blocks``: the block of each row, blocks one after another) that all
    the non-zero entries of each column of ``shapes`` lie in; -1 for a column spread over
    several blocks or all zero."""
    nonzero = np.abs(shapes) > 0
    n = nonzero.shape[0]
    first = row_blocks[np.argmax(nonzero, axis=0)]
    last = row_blocks[n - 1 - np.argmax(nonzero[::-1], axis=0)]
    return np.where((first == last) & nonzero.any(axis=0), first, -1)


Operators = Callable[[SpinningSystem, ModeSet], tuple[sp.spmatrix, sp.spmatrix]]
"""(system, modes) -> M and G1 in the coordinates of the modes' shapes."""


def _operators(
    system: SpinningSystem, modes: ModeSet, operators: Operators | None
) -> tuple[sp.spmatrix, sp.spmatrix]:
    if operators is not None:
        return operators(system, modes)
    if modes.coordinates is not None:
        raise ValueError("resolving modes in harmonic coordinates needs their operators")
    return system.mass, system.gyroscopic_per_rad_s


def _resolved_set(
    system: SpinningSystem,
    modes: ModeSet,
    clusters: list[NDArray[np.int64]],
    overwrite: bool,
    operators: Operators | None = None,
) -> ModeSet:
    """One set with every cluster (its columns) turned into the spin's eigenbasis (eq. N.3)."""
    columns = np.concatenate(clusters)
    starts = np.cumsum([0, *(len(c) for c in clusters)])

    def rows(array: NDArray[np.complex128]) -> NDArray[np.complex128]:
        return np.ascontiguousarray(array[:, columns].T)  # (m, n): a cluster is a row block

    x_t = rows(modes.shapes)
    plain = not system.damping.nnz and not any(t.role == "velocity" for t in system.speed_terms)
    mass_t = None if modes.mass_shapes is None else rows(modes.mass_shapes)
    velocity_t = None if modes.velocity_shapes is None else rows(modes.velocity_shapes)
    if mass_t is None:
        mass, _ = _operators(system, modes, operators)
        mass_t = np.ascontiguousarray(real_times(mass, x_t.T).T)
    if plain and velocity_t is not None and modes.spin_speed_rad_s != 0.0:
        gyro_t = velocity_t / modes.spin_speed_rad_s  # D = Omega G1
    else:
        _, gyroscopic = _operators(system, modes, operators)
        gyro_t = np.ascontiguousarray(real_times(gyroscopic, x_t.T).T)
    sizes = np.diff(starts)
    for p in np.unique(sizes).tolist():  # the clusters of one size as one stack
        at = starts[:-1][sizes == p][:, None] + np.arange(p)[None, :]  # (clusters, p) rows
        turn_t = _resolved_clusters(x_t[at], mass_t[at], gyro_t[at]).transpose(0, 2, 1)
        for block in (x_t, mass_t, velocity_t):
            if block is not None:
                block[at] = turn_t @ block[at]

    def placed(array: NDArray[np.complex128] | None, new_t: NDArray[np.complex128] | None):
        if array is None or new_t is None:
            return None
        target = array if overwrite else array.copy()
        target[:, columns] = new_t.T
        return target

    shapes = placed(modes.shapes, x_t)
    mass_x = placed(modes.mass_shapes, mass_t)
    velocity_x = placed(modes.velocity_shapes, velocity_t)
    signs = modes.energy_signs
    if signs is not None and velocity_t is not None:
        signs = signs.copy()
        signs[columns] = signs_of(
            modes.eigenvalues[columns],
            x_t.T,
            mass_t.T,
            velocity_t.T,
            modes.is_rigid_body[columns],
        )
    else:
        signs = None  # computed later from the shapes
    return replace(
        modes,
        shapes=shapes,
        mass_shapes=mass_x,
        velocity_shapes=velocity_x,
        energy_signs=signs,
    )


def _resolved_clusters(
    x_t: NDArray[np.complex128], mass_t: NDArray[np.complex128], gyro_t: NDArray[np.complex128]
) -> NDArray[np.complex128]:
    """The (c, p, p) changes of basis X -> X T of c clusters of p modes each into the
    eigenbasis of i X^H G1 X (eq. N.3), from X, M X and G1 X given transposed (c, p, n):
    M-orthonormalised (X L^-H; the solver's basis may be skewed), each column then scaled
    to x^H M x = 1 with its largest entry real > 0."""
    x_h = x_t.conj()
    chol = np.linalg.cholesky(x_h @ mass_t.transpose(0, 2, 1))
    inv_h = np.linalg.inv(chol).conj().transpose(0, 2, 1)
    herm = 1j * (inv_h.conj().transpose(0, 2, 1) @ (x_h @ gyro_t.transpose(0, 2, 1)) @ inv_h)
    _, rotation = np.linalg.eigh(0.5 * (herm + herm.conj().transpose(0, 2, 1)))
    turn = inv_h @ rotation
    turn_t = turn.transpose(0, 2, 1)
    new_t, new_m_t = turn_t @ x_t, turn_t @ mass_t
    modal_mass = np.einsum("cqn,cqn->cq", new_t.real, new_m_t.real) + np.einsum(
        "cqn,cqn->cq", new_t.imag, new_m_t.imag
    )
    scale = 1.0 / np.sqrt(np.where(modal_mass > 0, modal_mass, 1.0))
    peak = np.take_along_axis(new_t, np.argmax(np.abs(new_t), axis=2)[:, :, None], axis=2)[..., 0]
    return turn * (scale * np.abs(peak) / np.where(peak == 0, 1.0, peak))[:, None, :]
