"""Tracking modes across spin speeds by mode-shape continuity (docs/theory.md, eq. N.4).

Between consecutive speeds the modal assurance criterion
MAC_ij = |x_i^H M x_j|^2 / ((x_i^H M x_i)(x_j^H M x_j)) is computed for every pair and an
optimal one-to-one assignment (Hungarian method, scipy's linear_sum_assignment) maximises the
summed MAC. Pairs below ``MAC_THRESHOLD`` are not continued: such a mode starts a new line.
Modes of different nodal diameters are M-orthogonal, so lines stay continuous through their
crossings. Where a line's frequency passes through 0 Hz (a backward disk wave at its critical
speed) the member of the conjugate pair that is kept changes from x to conj(x): a mode whose
energy sign (``spindyn.modal.signature``, eq. C.5) differs from the previous speed's is
compared through conj(x) (eq. C.6), so the line continues through the reflection.

``ModeTracker`` does this one speed at a time (a sweep can be streamed through it): it keeps
only the previous speed's shapes and their product with M, so each speed costs one sparse
product M X.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from spindyn.modal.degenerate import frequency_clusters
from spindyn.modal.stacked import herm_product, real_times
from spindyn.modeset import HarmonicRows, ModeSet
from spindyn.system import SpinningSystem

MAC_THRESHOLD = 0.5
"""Smallest MAC with which a mode continues a line from the previous speed."""

SIGN_DAMPING_LIMIT = 0.1
"""Damping ratio above which a mode's energy sign (eq. C.5) does not decide whether it
continues as x or as conj(x) (eq. C.6): both are compared."""


def _heavily_damped(eigenvalues: NDArray[np.complex128]) -> NDArray[np.bool_]:
    lam = np.asarray(eigenvalues)
    return np.asarray(np.abs(lam.real) > SIGN_DAMPING_LIMIT * np.maximum(np.abs(lam), 1e-300))


def mac_matrix(
    mass: sp.spmatrix, shapes_a: NDArray[np.complex128], shapes_b: NDArray[np.complex128]
) -> NDArray[np.float64]:
    """MAC between every column of ``shapes_a`` (rows) and of ``shapes_b`` (columns)."""
    ma, mb = real_times(mass, shapes_a), real_times(mass, shapes_b)
    return _mac(shapes_a, ma, shapes_b, mb)


def signed_mac_matrix(
    mass: sp.spmatrix,
    shapes_a: NDArray[np.complex128],
    signs_a: NDArray[np.int8],
    shapes_b: NDArray[np.complex128],
    signs_b: NDArray[np.int8],
) -> NDArray[np.float64]:
    """MAC of every column of ``shapes_a`` with every column of ``shapes_b``, taken with
    conj(x_b) where the two modes' energy signs differ (eq. C.6)."""
    direct = mac_matrix(mass, shapes_a, shapes_b)
    differ = np.asarray(signs_a)[:, None] != np.asarray(signs_b)[None, :]
    if not np.any(differ):
        return direct
    mirrored = mac_matrix(mass, shapes_a, shapes_b.conj())
    return np.where(differ, mirrored, direct)


def _modal_masses(x: NDArray[np.complex128], mx: NDArray[np.complex128]) -> NDArray[np.float64]:
    """Re(x^H M x) per column, from x and M x."""
    return np.einsum("ij,ij->j", x.real, mx.real) + np.einsum("ij,ij->j", x.imag, mx.imag)


def _mac(
    a: NDArray[np.complex128],
    ma: NDArray[np.complex128],
    b: NDArray[np.complex128],
    mb: NDArray[np.complex128],
) -> NDArray[np.float64]:
    """MAC from the shapes and their products with M (M real symmetric: a^H M b = (M a)^H b)."""
    cross = herm_product(ma, b)
    return np.abs(cross) ** 2 / np.outer(_modal_masses(a, ma), _modal_masses(b, mb))


class ModeTracker:
    """Track ids of the modes of consecutive speeds, fed in speed order (eq. N.4).

    ``add(modes)`` (or ``add_many`` for several consecutive speeds, with one sparse product
    M X for all of them) aligns the degenerate clusters of each ModeSet to the previous
    speed (eq. N.5) and assigns the track ids; memory is the previous speed's shapes only.
    """

    def __init__(
        self,
        mass: sp.spmatrix,
        mac_threshold: float = MAC_THRESHOLD,
        relative_gap: float | None = None,
        system: SpinningSystem | None = None,
    ) -> None:
        self.mass = mass
        self.mac_threshold = mac_threshold
        self.relative_gap = CLUSTER_RELATIVE_GAP if relative_gap is None else relative_gap
        self.system = system  # needed only for modes kept in harmonic coordinates
        self.next_track = 0
        self._previous: _Previous | None = None

    def add(self, modes: ModeSet) -> tuple[NDArray[np.int64], ModeSet]:
        """(track id of every mode, ``modes`` with clusters aligned to the previous speed)."""
        ((ids, aligned),) = self.add_many([modes])
        return ids, aligned

    def add_many(
        self,
        mode_sets: Sequence[ModeSet],
        overwrite: bool = False,
        signs: Sequence[NDArray[np.int8]] | None = None,
    ) -> list[tuple[NDArray[np.int64], ModeSet]]:
        """``add`` for consecutive speeds, in order. ``overwrite``: the caller owns the sets'
        shape arrays, which may then be aligned in place (no copy of a single set's shapes).
        ``signs``: the modes' energy signs (``spindyn.modal.signature.energy_signs``, eq.
        C.5), one array per set; with them a line is followed through 0 Hz (eq. C.6), without
        them every mode counts as +1."""
        sets = list(mode_sets)
        counts = [m.n_modes for m in sets]
        if not sets:
            return []
        if len(sets) > 1 and any(m.coordinates is not None for m in sets):
            # rows differ from set to set: one set at a time
            return [
                done
                for i, one in enumerate(sets)
                for done in self.add_many([one], overwrite, None if signs is None else [signs[i]])
            ]
        if sets[0].coordinates is not None and sets[0].mass_shapes is None and self.system is None:
            raise ValueError("modes in harmonic coordinates need their mass_shapes or the system")
        own = overwrite and len(sets) == 1 and sets[0].shapes.flags.c_contiguous
        all_x = sets[0].shapes if own else np.ascontiguousarray(np.hstack([m.shapes for m in sets]))
        all_mx = _mass_products(self._mass_of(sets[0]), sets, all_x, own)
        bounds = np.cumsum([0, *counts])
        out = []
        for s, (modes, a, b) in enumerate(zip(sets, bounds[:-1], bounds[1:], strict=True)):
            kappa = np.ones(modes.n_modes, np.int8) if signs is None else np.asarray(signs[s])
            # one speed's shapes and M X as C-ordered arrays (zgemm on views, no copies)
            x = all_x if len(sets) == 1 else np.ascontiguousarray(all_x[:, a:b])
            mx = all_mx if len(sets) == 1 else np.ascontiguousarray(all_mx[:, a:b])
            ids = np.full(modes.n_modes, -1, dtype=np.int64)
            prev = self._previous
            if prev is not None and prev.x.shape[1] and modes.n_modes:
                prev_mx, prev_ids, prev_kappa = prev.mx, prev.ids, prev.kappa
                x_c, prev_mx_c = self._comparable(x, modes.coordinates, prev_mx, prev.rows)
                cross = herm_product(x_c, prev_mx_c)  # X^H M P: alignment and MAC, one zgemm
                differ = prev_kappa[:, None] != kappa[None, :]
                # a line through 0 Hz continues as conj(x) (eq. C.6): X^T M P as well
                mirrored = herm_product(x_c.conj(), prev_mx_c) if np.any(differ) else None
                aligned = _align(
                    x,
                    mx,
                    modes.frequencies_hz,
                    prev_mx,
                    self.relative_gap,
                    overwrite=True,
                    eigenvalues=modes.eigenvalues,
                    cross=cross,
                    mirrored=mirrored,
                )
                if aligned is not None:
                    x, mx = aligned
                    modes = replace(modes, shapes=x, mass_shapes=mx, velocity_shapes=None)
                masses = np.outer(prev.masses, _modal_masses(x, mx))
                mac = np.abs(cross.T) ** 2 / masses
                if mirrored is not None:
                    through_zero = np.abs(mirrored.T) ** 2 / masses
                    # the energy sign says nothing of a heavily damped mode (a film's
                    # half-frequency whirl): the better of x and conj(x) continues it
                    vague = prev.damped[:, None] | _heavily_damped(modes.eigenvalues)[None, :]
                    mac = np.where(
                        differ, np.where(vague, np.maximum(mac, through_zero), through_zero), mac
                    )
                rows, cols = best_assignment(mac)
                good = mac[rows, cols] >= self.mac_threshold
                ids[cols[good]] = prev_ids[rows[good]]
            new = np.flatnonzero(ids < 0)
            ids[new] = self.next_track + np.arange(len(new))
            self.next_track += len(new)
            self._previous = _Previous(
                x,
                mx,
                ids,
                kappa,
                modes.coordinates,
                _modal_masses(x, mx),
                _heavily_damped(modes.eigenvalues),
            )
            out.append((ids, modes))
        return out

    def _mass_of(self, modes: ModeSet) -> sp.spmatrix:
        """M in the coordinates of ``modes``' shapes: the system's, or the block-diagonal
        pencil's in harmonic coordinates (eq. S.34)."""
        if modes.coordinates is None or self.system is None:
            return self.mass
        from spindyn.harmonics.block_pencil import mass_and_gyroscopic

        return mass_and_gyroscopic(self.system, modes)[0]

    def _comparable(
        self,
        x: NDArray[np.complex128],
        rows: HarmonicRows | None,
        prev_mx: NDArray[np.complex128],
        prev_rows: HarmonicRows | None,
    ) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
        """X and the previous M P on common rows, so that X^H M P is their product: the
        shared harmonic coordinates, or both in q where one speed's modes are kept in
        harmonic coordinates and the other's are not (a speed another path solved)."""
        if (rows is None) == (prev_rows is None):
            at, prev_at = _common_rows(rows, prev_rows)
            return (x if at is None else x[at]), (prev_mx if prev_at is None else prev_mx[prev_at])
        from spindyn.harmonics.block_pencil import expanded, pencil_of

        if self.system is None:
            raise ValueError("tracking modes in harmonic coordinates needs the system")
        if rows is not None:
            return expanded(pencil_of(self.system, rows)[1], x), prev_mx
        assert prev_rows is not None
        return x, expanded(pencil_of(self.system, prev_rows)[1], prev_mx)


@dataclass(frozen=True)
class _Previous:
    """What the tracker keeps of the previous speed: shapes, M X, track ids, energy signs,
    the harmonic rows of the shapes (None in q) and the modal masses Re(x^H M x)."""

    x: NDArray[np.complex128]
    mx: NDArray[np.complex128]
    ids: NDArray[np.int64]
    kappa: NDArray[np.int8]
    rows: HarmonicRows | None
    masses: NDArray[np.float64]
    damped: NDArray[np.bool_]


def _common_rows(
    rows: HarmonicRows | None, prev_rows: HarmonicRows | None
) -> tuple[NDArray[np.int64] | None, NDArray[np.int64] | None]:
    """Positions of the harmonic coordinates two speeds' shapes share (None, None: the same
    rows, or both in q); the shapes are zero in the coordinates not shared."""
    if rows is None or prev_rows is None or rows.same_rows(prev_rows):
        return None, None
    _, at, prev_at = np.intersect1d(
        rows.rows, prev_rows.rows, assume_unique=True, return_indices=True
    )
    return at, prev_at


def best_assignment(mac: NDArray[np.float64]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """(rows, cols) of the one-to-one assignment that maximises the summed MAC (eq. N.4).

    Where each row (or each column, whichever are fewer) has a strictly largest entry and no
    two share it, those entries are the assignment: every other one has a smaller entry in
    some row, so it is the unique optimum, the one the Hungarian method finds. Otherwise the
    minimum-weight full matching of the complete bipartite graph with weights 2 - MAC
    (``scipy.sparse.csgraph``, LAPJVsp; scipy.optimize's Hungarian method would cost 0.2 s
    of import) decides: a full matching of the fewer side has a fixed number of pairs, so
    it minimises sum(2 - MAC) exactly where the sum of MAC is largest."""
    wide = mac.shape[0] <= mac.shape[1]
    short = mac if wide else mac.T
    if short.shape[0] and short.shape[1] >= 2:
        best = np.argmax(short, axis=1)
        top = short[np.arange(short.shape[0]), best]
        second = np.partition(short, -2, axis=1)[:, -2]
        if np.all(top > second) and len(np.unique(best)) == len(best):
            mine = np.arange(short.shape[0])
            return (mine, best) if wide else (best, mine)
    from scipy.sparse.csgraph import min_weight_full_bipartite_matching

    if mac.size == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    weights = sp.csr_matrix(2.0 - np.clip(mac, 0.0, 1.0))  # every entry >= 1: an edge
    rows, cols = min_weight_full_bipartite_matching(weights)
    return rows.astype(np.int64), cols.astype(np.int64)


def _mass_products(
    mass: sp.spmatrix, sets: list[ModeSet], all_x: NDArray[np.complex128], own: bool
) -> NDArray[np.complex128]:
    """M X of the sets' shapes side by side: their ``mass_shapes`` where every set has them
    (the certification formed them), else one sparse product."""
    products = [m.mass_shapes for m in sets]
    if any(p is None for p in products):
        return real_times(mass, all_x)
    if own:
        return products[0]  # type: ignore[return-value]
    return np.ascontiguousarray(np.hstack(products))  # type: ignore[arg-type]


def track_modes(
    mass: sp.spmatrix,
    mode_sets: Sequence[ModeSet],
    mac_threshold: float = MAC_THRESHOLD,
    signs: Sequence[NDArray[np.int8]] | None = None,
) -> tuple[list[NDArray[np.int64]], list[ModeSet]]:
    """Track id of every mode at every speed, and the mode sets with degenerate clusters
    aligned to the previous speed (both lists aligned with ``mode_sets``); ``signs`` as in
    ``ModeTracker.add_many`` (eq. C.6)."""
    done = ModeTracker(mass, mac_threshold).add_many(mode_sets, signs=signs)
    return [ids for ids, _ in done], [m for _, m in done]


CLUSTER_RELATIVE_GAP = 1e-6
"""Modes closer than this (relative frequency) are aligned as one degenerate subspace."""


def align_degenerate_clusters(
    mass: sp.spmatrix, previous: ModeSet, modes: ModeSet, relative_gap: float = CLUSTER_RELATIVE_GAP
) -> NDArray[np.complex128]:
    """Shapes of ``modes`` with every degenerate cluster rotated to match ``previous`` (eq. N.5).

    Within a cluster of p equal frequencies (identical disks) any M-orthonormal basis is a set of
    modes; the one closest to the previous speed's modes is X U with U the unitary polar factor
    of X^H M P (orthogonal Procrustes), P the p previous modes that overlap X most, taken in
    the previous speed's order (so X U continues them column by column).
    """
    x = np.ascontiguousarray(modes.shapes)
    aligned = _align(
        x,
        real_times(mass, x),
        modes.frequencies_hz,
        real_times(mass, previous.shapes),
        relative_gap,
        eigenvalues=modes.eigenvalues,
    )
    return x if aligned is None else aligned[0]


def _align(
    x: NDArray[np.complex128],
    mx: NDArray[np.complex128],
    frequencies_hz: NDArray[np.float64],
    prev_mx: NDArray[np.complex128],
    relative_gap: float,
    overwrite: bool = False,
    eigenvalues: NDArray[np.complex128] | None = None,
    cross: NDArray[np.complex128] | None = None,
    mirrored: NDArray[np.complex128] | None = None,
) -> tuple[NDArray[np.complex128], NDArray[np.complex128]] | None:
    """(X, M X) with the clusters aligned (``align_degenerate_clusters``), None if no cluster;
    ``overwrite`` rotates the columns of the given arrays in place.

    Per cluster: X_c^H (M P) (the cluster's rows of ``cross`` = X^H M P, one zgemm unless
    given; its rows are rotated with the clusters), the polar factor by SVD and a small GEMM
    on the cluster's columns, gathered once for all clusters as contiguous rows. With
    ``mirrored`` = X^T M P (modes whose branch went through 0 Hz continue as conj(x), eq. C.6)
    a cluster that overlaps the previous modes more as conj(X_c) is aligned as such:
    conj(X_c) V ~ P, X_c <- X_c conj(V).
    """
    # split by the complex eigenvalue: cross-coupled whirls can share Im(lambda) (eq. X.6)
    clusters = frequency_clusters(frequencies_hz, relative_gap, eigenvalues)
    if not clusters:
        return None
    if not overwrite:
        x, mx = x.copy(), mx.copy()
    if cross is None:
        cross = herm_product(x, prev_mx)  # X^H M P (k, k_previous)
    # all clusters' columns gathered once, transposed (a cluster is a contiguous row block),
    # turned cluster by cluster and scattered back once
    columns = np.concatenate(clusters)
    x_t = np.ascontiguousarray(x[:, columns].T)
    mx_t = np.ascontiguousarray(mx[:, columns].T)
    start = 0
    for members in clusters:
        p = len(members)
        overlap = cross[members]  # (p, k_previous)
        flipped = mirrored is not None and np.linalg.norm(mirrored[members]) > np.linalg.norm(
            overlap
        )
        matched = mirrored[members] if flipped else overlap  # type: ignore[index]
        # the p previous modes that overlap the cluster most, in their own order: then column
        # j of the aligned cluster continues the j-th of them (a tie in overlap, as between
        # the modes of identical disks, cannot reorder the lines)
        best = np.sort(np.argsort(-np.sum(np.abs(matched) ** 2, axis=0))[:p])
        left, _, right_h = np.linalg.svd(matched[:, best])
        turn = left @ right_h
        if flipped:
            turn = turn.conj()  # conj(X_c) V ~ P  <=>  X_c conj(V) ~ conj(P)
        turn_t = turn.T
        rows = slice(start, start + p)
        x_t[rows] = turn_t @ x_t[rows]
        mx_t[rows] = turn_t @ mx_t[rows]
        cross[members] = turn_t.conj() @ overlap  # (X_c U)^H M P = U^H X_c^H M P
        if mirrored is not None:
            mirrored[members] = turn_t @ mirrored[members]  # (X_c U)^T M P = U^T X_c^T M P
        start += p
    x[:, columns] = x_t.T
    mx[:, columns] = mx_t.T
    return x, mx
