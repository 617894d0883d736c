"""Resolving degenerate modes by the direction of the spin (docs/theory.md, eq. N.3).

At Omega = 0 every disk mode with n >= 1 nodal diameters is a double eigenvalue and any
combination of its cos and sin shapes is a mode. The modes that continue smoothly into
Omega > 0 are those that diagonalise the first-order perturbation: for an M-orthonormal basis
X of the cluster, the Hermitian matrix H = i X^H G1 X; its eigenvectors rotate X into the
forward and backward travelling shapes, d omega / d Omega = -eig(H)/2 (eq. N.3).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from spindyn.modes.signature import signs_of
from spindyn.modes.stacked import herm_product, real_times
from spindyn.modeset import ModeSet
from spindyn.system import SpinningSystem

DEGENERATE_RELATIVE_GAP = 1e-7
"""Modes whose frequencies differ by less than this (relative) form one cluster."""


def frequency_clusters(
    frequencies_hz: np.ndarray, relative_gap: float, eigenvalues: np.ndarray | None = None
) -> list[np.ndarray]:
    """Index groups of consecutive (sorted) frequencies closer than ``relative_gap``: mode i
    joins mode i - 1's group when |f_i - f_(i-1)| <= relative_gap max(f_i, 1e-300).

    With ``eigenvalues`` a group is further split by the complex eigenvalue: in a damped or
    cross-coupled system two modes can share Im(lambda) exactly and differ in Re(lambda)
    (forward and backward whirl of a rotor on cross-coupled bearings, eq. X.6); those are
    distinct eigenvalues and must not be mixed (docs/theory.md §14)."""
    f = np.asarray(frequencies_hz, dtype=float)
    if f.size < 2:
        return []
    close = np.abs(np.diff(f)) <= relative_gap * np.maximum(f[1:], 1e-300)
    starts = np.flatnonzero(np.diff(np.concatenate([[0], close.astype(np.int8), [0]])) == 1)
    ends = np.flatnonzero(np.diff(np.concatenate([[0], close.astype(np.int8), [0]])) == -1)
    clusters = [np.arange(a, b + 1) for a, b in zip(starts, ends, strict=True)]
    if eigenvalues is None:
        return clusters
    lam = np.asarray(eigenvalues)
    split: list[np.ndarray] = []
    for c in clusters:
        groups: list[list[int]] = []
        for i in c.tolist():
            for g in groups:
                if abs(lam[i] - lam[g[0]]) <= relative_gap * max(abs(lam[g[0]]), 1e-300):
                    g.append(i)
                    break
            else:
                groups.append([i])
        split.extend(np.asarray(g) for g in groups if len(g) > 1)
    return split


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
) -> list[ModeSet]:
    """``resolve_degenerate_modes`` for many ModeSets (speeds) at once (eq. N.3).

    The clusters of all sets are gathered by size: M X and G1 X of all their columns (from the
    sets' ``mass_shapes`` and ``velocity_shapes`` where they have them, else two sparse
    products), then per cluster the small Cholesky factor, Hermitian eigenproblem and rotation.
    ``overwrite``: the caller owns the sets' shape arrays, whose cluster columns are then
    rotated in place (no copy of the shapes); ``mass_shapes`` and ``velocity_shapes`` are
    rotated with them.
    """
    sets = list(mode_sets)
    if system.gyroscopic_per_rad_s.nnz == 0:
        return sets
    # (set, columns) of every cluster, grouped by cluster size
    by_size: dict[int, list[tuple[int, NDArray[np.int64] | slice]]] = {}
    for i, modes in enumerate(sets):
        elastic = np.flatnonzero(~modes.is_rigid_body)
        lam = modes.eigenvalues[elastic]
        for c in frequency_clusters(modes.frequencies_hz[elastic], relative_gap, lam):
            by_size.setdefault(len(c), []).append((i, consecutive_columns(elastic[c])))
    if not by_size:
        return sets
    turns: dict[int, list[tuple[NDArray[np.int64] | slice, NDArray[np.complex128]]]] = {}
    for clusters in by_size.values():
        x = np.stack([sets[i].shapes[:, cols] for i, cols in clusters])  # (c, n, p)
        mx, gx = _cluster_products(system, sets, clusters, x)
        for j, (i, cols) in enumerate(clusters):
            turn = _resolved_cluster(x[j], mx[j], np.ascontiguousarray(gx[j]))
            turns.setdefault(i, []).append((cols, turn))
    return [_rotated(m, turns[i], overwrite) if i in turns else m for i, m in enumerate(sets)]


def _rotated(
    modes: ModeSet,
    turns: list[tuple[NDArray[np.int64] | slice, NDArray[np.complex128]]],
    overwrite: bool,
) -> ModeSet:
    """``modes`` with each cluster's columns X_c replaced by X_c T_c, and its products M x,
    D x and energy signs with them: all clusters by one block-diagonal GEMM per array (one
    gather and one scatter of whole rows)."""
    columns = np.concatenate([np.arange(modes.n_modes)[cols] for cols, _ in turns])
    sizes = [len(np.arange(modes.n_modes)[cols]) for cols, _ in turns]
    rotation = np.zeros((len(columns), len(columns)), dtype=complex)
    starts = np.cumsum([0, *sizes])
    for (_, turn), a, b in zip(turns, starts[:-1], starts[1:], strict=True):
        rotation[a:b, a:b] = turn

    def turned(array: NDArray[np.complex128] | None) -> NDArray[np.complex128] | None:
        if array is None:
            return None
        out = array if overwrite else array.copy()
        out[:, columns] = out[:, columns] @ rotation
        return out

    shapes, mass_x, velocity_x = (
        turned(modes.shapes),
        turned(modes.mass_shapes),
        turned(modes.velocity_shapes),
    )
    assert shapes is not None
    signs = modes.energy_signs
    if signs is not None and mass_x is not None and velocity_x is not None:
        signs = signs.copy()
        signs[columns] = signs_of(
            modes.eigenvalues[columns],
            shapes[:, columns],
            mass_x[:, columns],
            velocity_x[:, columns],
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


def consecutive_columns(cols: NDArray[np.int64]) -> NDArray[np.int64] | slice:
    """A cluster's columns as a slice where they are consecutive (always, for clusters of
    sorted frequencies): a strided view instead of a gather of whole rows."""
    if len(cols) and np.all(np.diff(cols) == 1):
        return slice(int(cols[0]), int(cols[-1]) + 1)
    return cols


def _cluster_products(
    system: SpinningSystem,
    sets: list[ModeSet],
    clusters: list[tuple[int, NDArray[np.int64] | slice]],
    x: NDArray[np.complex128],
) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """M X and G1 X of clusters of one size, each (c, n, p): from the products the
    certification formed (G1 x = D x / Omega without damping), else by one sparse product
    for all of them."""
    n_clusters, n, p = x.shape

    def product(matrix: sp.spmatrix) -> NDArray[np.complex128]:
        flat = np.ascontiguousarray(x.transpose(1, 0, 2).reshape(n, n_clusters * p))
        out = real_times(matrix, flat).reshape(n, n_clusters, p).transpose(1, 0, 2)
        return np.ascontiguousarray(out)

    masses = [sets[i].mass_shapes for i, _ in clusters]
    if all(m is not None for m in masses):
        mx = np.stack([m[:, cols] for m, (_, cols) in zip(masses, clusters, strict=True)])  # type: ignore[index]
    else:
        mx = product(system.mass)
    plain = not system.damping.nnz and not any(t.role == "velocity" for t in system.speed_terms)
    velocities = [sets[i].velocity_shapes for i, _ in clusters]
    spins = [sets[i].spin_speed_rad_s for i, _ in clusters]
    if plain and all(v is not None and w != 0.0 for v, w in zip(velocities, spins, strict=True)):
        gx = np.stack(
            [
                v[:, cols] / w  # type: ignore[index]
                for v, w, (_, cols) in zip(velocities, spins, clusters, strict=True)
            ]
        )
    else:
        gx = product(system.gyroscopic_per_rad_s)
    return mx, gx


def _resolved_cluster(
    x: NDArray[np.complex128], mx: NDArray[np.complex128], gx: NDArray[np.complex128]
) -> NDArray[np.complex128]:
    """The (p, p) change of basis X -> X T of one cluster X (n, p) into the eigenbasis of
    i X^H G1 X (eq. N.3), from X, M X and G1 X: M-orthonormalised (X L^-H; the solver's basis
    may be skewed), each column then scaled to x^H M x = 1 with its largest entry real > 0."""
    chol = np.linalg.cholesky(herm_product(x, mx))
    inv_h = np.linalg.inv(chol).conj().T
    herm = 1j * (inv_h.conj().T @ herm_product(x, gx) @ inv_h)
    _, rotation = np.linalg.eigh(0.5 * (herm + herm.conj().T))
    turn = inv_h @ rotation
    new, new_m = x @ turn, mx @ turn
    modal_mass = np.einsum("nq,nq->q", new.real, new_m.real) + np.einsum(
        "nq,nq->q", new.imag, new_m.imag
    )
    scale = 1.0 / np.sqrt(np.where(modal_mass > 0, modal_mass, 1.0))
    peak = new[np.argmax(np.abs(new), axis=0), np.arange(new.shape[1])]
    return turn * (scale * np.abs(peak) / np.where(peak == 0, 1.0, peak))[None, :]
