"""Energies and names of modes kept in harmonic coordinates y (docs/theory.md, eq. N.7).

Every quantity mode identification takes from a mode is a quadratic form or a linear
functional of its stacked shapes x = T Q y (eqs. N.1, N.2, E.8), so it is computed from y with
the operators carried to y once per set of harmonic blocks, and no (n_local, k) array is formed:

- the kinetic and strain forms per part category and per kind group, x^H A_f x = y^H F_f y
  with F_f = (T Q)^T P_f A (T Q), block by block (the shapes are zero outside their blocks);
- the disks' ring expansions c_k(r_i) of the total deflection and of its r-slope (eq. E.8):
  a harmonic-k coordinate of a disk holds only e^{+-ik theta}, a coordinate off the disks
  (the hub's axial and tilt motion) only k = 0, +-1 (eq. D.1), so the coefficients are
  sums over the sparse entries of R T Q (R: the total deflection at the nodes) with
  e^{-ik theta_j} / n_theta at those k only. Parseval's identity on every column checks that
  nothing else is there; where it fails the caller expands the shapes instead;
- the whirl amplitudes from the rows of T Q of the rotating parts' (x, y) pairs.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from spindyn.assembly import block_diagonal
from spindyn.harmonics.block_pencil import block_of_rows, decomposition_of
from spindyn.harmonics.decomposition import HarmonicDecomposition
from spindyn.infra.memo import remember
from spindyn.modal.degenerate import column_blocks
from spindyn.modal.disk_descriptors import descriptors_from_coefficients, norms_from_coefficients
from spindyn.modal.energy import ModeEnergy, energy_from_forms
from spindyn.modal.labels import DiskLabels, disk_mode_mask, labels_of
from spindyn.modal.stacked import KIND_GROUPS, StackedParts, stacked_parts, whirl_power
from spindyn.modeset import HarmonicRows, ModeSet
from spindyn.results import ModeLabel
from spindyn.substructures.base import CATEGORIES
from spindyn.substructures.disk import DiskSubstructure
from spindyn.system import SpinningSystem

PARSEVAL_TOLERANCE = 1e-9
"""Largest relative misfit of Parseval's identity on a column of the ring expansions."""

N_FORMS = 2 * len(CATEGORIES) + len(KIND_GROUPS)
"""Kinetic forms per category, strain forms per category, kinetic forms per kind group."""

NAMING_CACHE_MAX_SETS = 16
"""Sets of blocks whose naming operators are kept per system (a sweep meets a handful)."""

CACHE_KEY = "harmonic naming"
"""Where the operators are kept on the system (per block and per set of blocks)."""


class NotInHarmonicCoordinates(ValueError):
    """The disks' deflection is not confined to the harmonics of its coordinates (Parseval
    fails): name the modes from their expanded shapes instead."""


@dataclass(frozen=True)
class DiskExpansion:
    """The ring expansion of one disk's total deflection as linear maps of y (eq. E.8).

    harmonics : (bins,) signed harmonic k of each bin, +k before -k.
    value, slope : ((n_r + 1) * bins, m) complex: c_k(r_i) of w_total and of its r-slope.
    """

    disk: DiskSubstructure
    harmonics: NDArray[np.int64]
    value: sp.csr_matrix
    slope: sp.csr_matrix

    def coefficients(
        self, y: NDArray[np.complex128]
    ) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
        shape = (self.disk.mesh.n_radial + 1, len(self.harmonics), y.shape[1])
        return (self.value @ y).reshape(shape), (self.slope @ y).reshape(shape)


@dataclass(frozen=True)
class HarmonicNaming:
    """The operators of mode identification in the coordinates of one set of blocks.

    forms : (r, m) the rows of the F_f that are not zero, stacked form by form (kinetic per
        category, strain per category, kinetic per kind group); ``form_rows`` (r,) the y
        index of each and ``form_starts`` (N_FORMS + 1,) where each form's rows begin.
    disks : every disk's ring expansion.
    whirl_x, whirl_y : (pairs, m) the rows of T Q of the whirl pairs; whirl_weight their
        weights (``StackedParts``).
    """

    forms: sp.csr_matrix
    form_rows: NDArray[np.int64]
    form_starts: NDArray[np.int64]
    disks: tuple[DiskExpansion, ...]
    whirl_x: sp.csr_matrix
    whirl_y: sp.csr_matrix
    whirl_weight: NDArray[np.float64]

    def quadratic_forms(
        self, y: NDArray[np.complex128]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """(kinetic, strain, kinds) forms, each (groups, k), as ``StackedParts.quadratic_forms``:
        Re(y^H F_f y) = sum over the rows i of F_f of (re, im of y_i) . (F_f re, im of y)_i."""
        k = y.shape[1]
        yf = np.ascontiguousarray(y, dtype=complex).view(np.float64)  # (m, 2k): re, im, ...
        products = yf[self.form_rows] * np.asarray(self.forms @ yf)
        summed = np.zeros((N_FORMS, 2 * k))
        present = np.flatnonzero(np.diff(self.form_starts))
        if len(present):
            summed[present] = np.add.reduceat(products, self.form_starts[present], axis=0)
        summed = summed.reshape(N_FORMS, k, 2).sum(axis=2)
        c = len(CATEGORIES)
        return summed[:c], summed[c : 2 * c], summed[2 * c :]

    def whirl_amplitudes(
        self, y: NDArray[np.complex128]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        return whirl_power(self.whirl_x @ y, self.whirl_y @ y, self.whirl_weight)


def describe_in_harmonic_coordinates(
    system: SpinningSystem, modes: ModeSet
) -> tuple[ModeEnergy, list[ModeLabel]]:
    """Energy bookkeeping (eq. N.1) and names of modes kept in harmonic coordinates, equal to
    those of their expanded shapes (``naming.describe_modes``).

    Raises
    ------
    NotInHarmonicCoordinates if a disk's deflection is not confined to the harmonics of its
    coordinates (then name the expanded shapes).
    """
    assert modes.coordinates is not None
    source = twin_copy_sources(system, modes)
    distinct = np.flatnonzero(source == np.arange(modes.n_modes))
    if len(distinct) == modes.n_modes:
        return _described(system, modes)
    # a copy of a mode in a twin block has its energies and its name (eq. S.35)
    energy, labels = _described(system, modes.subset(distinct))
    at = np.searchsorted(distinct, source)
    copied = ModeEnergy(
        energy.by_category[at], energy.strain_by_category[at], energy.kind_kinetic[at]
    )
    return copied, [labels[i] for i in at.tolist()]


def _described(system: SpinningSystem, modes: ModeSet) -> tuple[ModeEnergy, list[ModeLabel]]:
    """``describe_in_harmonic_coordinates`` of modes none of which copies another."""
    assert modes.coordinates is not None
    parts = stacked_parts(system)
    ops = harmonic_naming(system, parts, modes.coordinates)
    y = np.ascontiguousarray(modes.shapes, dtype=complex)
    energy = energy_from_forms(modes, *ops.quadratic_forms(y))
    is_disk_mode = disk_mode_mask(parts, modes, energy)
    descriptors = DiskLabels.none(modes.n_modes)
    if is_disk_mode.any():
        chosen = np.flatnonzero(is_disk_mode)
        expansions = [d.coefficients(y[:, chosen]) for d in ops.disks]
        norms = np.array(
            [
                norms_from_coefficients(d.disk, value)
                for d, (value, _) in zip(ops.disks, expansions, strict=True)
            ]
        )
        best = np.argmax(norms, axis=0)  # the disk that deflects most names the mode
        for d, (disk, (value, slope)) in enumerate(zip(ops.disks, expansions, strict=True)):
            mine = np.flatnonzero(best == d)
            if len(mine):
                desc = descriptors_from_coefficients(
                    disk.disk, disk.harmonics, value[:, :, mine], slope[:, :, mine]
                )
                descriptors.set(chosen[mine], desc)
    forward, backward = ops.whirl_amplitudes(y)
    return energy, labels_of(modes, energy, is_disk_mode, descriptors, forward, backward)


def twin_copy_sources(system: SpinningSystem, modes: ModeSet) -> NDArray[np.int64]:
    """For each mode (kept in harmonic coordinates), the first mode it is an exact copy of:
    one lying in a block whose twin (an identical decoupled block, eq. S.35) holds the
    same values; itself where there is none."""
    assert modes.coordinates is not None
    dec = decomposition_of(system)
    blocks = modes.coordinates.blocks
    row_blocks = block_of_rows(system, modes)
    assert row_blocks is not None
    starts = np.searchsorted(row_blocks, np.arange(len(blocks) + 1))
    block = column_blocks(modes.shapes, row_blocks)
    source = np.arange(modes.n_modes)
    seen: dict[tuple[int, bytes], int] = {}
    for j in np.flatnonzero(block >= 0).tolist():
        b = int(block[j])
        key = (dec.blocks[blocks[b]].twin, modes.shapes[starts[b] : starts[b + 1], j].tobytes())
        source[j] = seen.setdefault(key, j)
    return source


def harmonic_naming(
    system: SpinningSystem, parts: StackedParts, rows: HarmonicRows
) -> HarmonicNaming:
    """The ``HarmonicNaming`` of ``rows``' blocks (made once per set of blocks and kept, the
    ``NAMING_CACHE_MAX_SETS`` latest sets)."""
    cache: dict[str, Any] = remember(
        system.memo, CACHE_KEY, lambda: {"blocks": {}, "sets": {}, "lock": threading.Lock()}
    )
    hit = cache["sets"].get(rows.blocks)
    if hit is not None:
        return hit  # type: ignore[no-any-return]
    with cache["lock"]:  # the sweep's threads meet the same sets: one makes them
        hit = cache["sets"].get(rows.blocks)
        if hit is None:
            hit = _harmonic_naming(system, parts, rows, cache)
            cache["sets"][rows.blocks] = hit
            while len(cache["sets"]) > NAMING_CACHE_MAX_SETS:
                del cache["sets"][next(iter(cache["sets"]))]  # the oldest
    return hit  # type: ignore[no-any-return]


def _harmonic_naming(
    system: SpinningSystem,
    parts: StackedParts,
    rows: HarmonicRows,
    cache: dict,  # type: ignore[type-arg]
) -> HarmonicNaming:
    """``harmonic_naming`` made: the blocks' operators side by side (eq. N.7)."""
    dec = decomposition_of(system)
    blocks = [_block_operators(parts, dec, b, cache["blocks"]) for b in rows.blocks]
    mapped = sp.hstack([t for t, _ in blocks], format="csr")
    forms = sp.vstack(
        [block_diagonal([f[i] for _, f in blocks]) for i in range(N_FORMS)],
        format="csr",
    )
    nonzero = np.flatnonzero(np.diff(forms.indptr))
    m = mapped.shape[1]
    return HarmonicNaming(
        forms=forms[nonzero],
        form_rows=nonzero % m,
        form_starts=np.searchsorted(nonzero // m, np.arange(N_FORMS + 1)),
        disks=tuple(_disk_expansion(disk, dec, mapped[sl], rows.rows) for disk, sl in parts.disks),
        whirl_x=mapped[parts.whirl_x],
        whirl_y=mapped[parts.whirl_y],
        whirl_weight=parts.whirl_weight,
    )


def _block_operators(
    parts: StackedParts,
    dec: HarmonicDecomposition,
    index: int,
    cache: dict,  # type: ignore[type-arg]
) -> tuple[sp.csr_matrix, list[sp.csr_matrix]]:
    """(T Q_b, its N_FORMS forms F_f = (T Q_b)^T P_f A (T Q_b)) of block ``index``."""
    if index in cache:
        return cache[index]  # type: ignore[no-any-return]
    mapped = sp.csr_matrix(parts.transformation @ dec.block_basis(index))
    n, size = parts.n_local, mapped.shape[1]
    # a row's part is in one category and A is block-diagonal by parts: only the rows the
    # block reaches enter a form
    reached = np.flatnonzero(np.diff(mapped.indptr))
    empty = sp.csr_matrix((size, size))
    block = dec.blocks[index]
    i_disk = CATEGORIES.index("disk")
    if block.disk >= 0 and np.all(parts.category_of_row[reached] == i_disk):
        # a disk's elastic coordinates are its own (no other part, no kind group): its forms
        # are the block's own M and K0 (eq. N.7)
        forms = [empty] * N_FORMS
        forms[i_disk] = block.pencil.mass
        forms[len(CATEGORIES) + i_disk] = block.pencil.stiffness
        cache[index] = (mapped, forms)
        return mapped, forms
    applied = sp.csr_matrix(parts.operator @ mapped)  # [M_b; K_b; M_k] T Q_b
    row_sets = [
        *((0, np.flatnonzero(parts.category_of_row == c)) for c in range(len(CATEGORIES))),
        *((n, np.flatnonzero(parts.category_of_row == c)) for c in range(len(CATEGORIES))),
        *((2 * n, rows) for rows in parts.kind_rows),
    ]
    forms = []
    for offset, rows in row_sets:
        rows = np.intersect1d(rows, reached, assume_unique=True)
        if len(rows) == 0:
            forms.append(empty)
            continue
        forms.append(sp.csr_matrix(mapped[rows].T @ applied[offset + rows]))
    cache[index] = (mapped, forms)
    return mapped, forms


def _disk_expansion(
    disk: DiskSubstructure,
    dec: HarmonicDecomposition,
    mapped: sp.csr_matrix,
    coordinates: NDArray[np.int64],
) -> DiskExpansion:
    """The ring expansion of ``disk`` as maps of y (see the module docstring), from its rows
    of T Q (``mapped``, the disk's own DOFs x the m coordinates)."""
    nr, nt = disk.mesh.n_radial, disk.mesh.n_circumferential
    nodes = disk.total_deflection_matrix().dot(mapped).tocoo()  # rows: (quantity, ring, column)
    quantity, rest = np.divmod(nodes.row, (nr + 1) * nt)
    ring, column = np.divmod(rest, nt)
    harmonic = _coordinate_harmonics(dec)[coordinates[nodes.col]]
    # each entry goes to the bins of its coordinate's harmonics: +-k on a disk, 0 and +-1 off it
    off_disk = harmonic < 0
    signed = [np.where(off_disk, 0, harmonic)]
    signed.append(np.where(off_disk, 1, -harmonic))
    signed.append(np.where(off_disk, -1, harmonic))
    keep = [np.ones(len(harmonic), bool), off_disk | (harmonic > 0), off_disk]
    # +k and -k: one bin where they coincide (k = 0, and n/2 for even n, binned as -n/2)
    nyquist = (nt % 2 == 0) & (np.abs(harmonic) == nt // 2)
    keep[1] &= ~nyquist
    signed[0] = np.where(nyquist, -(nt // 2), signed[0])
    k_all = np.concatenate([s[m] for s, m in zip(signed, keep, strict=True)])
    pick = np.concatenate([np.flatnonzero(m) for m in keep])
    # bins by |k|, +k before -k: the order of the key 2 |k| + (k < 0)
    keys, bins = np.unique(2 * np.abs(k_all) + (k_all < 0), return_inverse=True)
    order = np.where(keys % 2 == 1, -(keys // 2), keys // 2)
    angle = disk.column_angles_rad[column[pick]]
    values = nodes.data[pick] * np.exp(-1j * k_all * angle) / nt
    n_bins = len(order)
    row = (ring[pick] * n_bins + bins, nodes.col[pick])
    shape = ((nr + 1) * n_bins, mapped.shape[1])
    is_value = quantity[pick] == 0
    value = sp.csr_matrix((values[is_value], (row[0][is_value], row[1][is_value])), shape=shape)
    slope = sp.csr_matrix((values[~is_value], (row[0][~is_value], row[1][~is_value])), shape=shape)
    _check_parseval(nodes, value, slope, nt)
    return DiskExpansion(disk, order.astype(np.int64), value, slope)


def _check_parseval(
    nodes: sp.coo_matrix, value: sp.csr_matrix, slope: sp.csr_matrix, nt: int
) -> None:
    """sum_j |v_j|^2 = n_theta sum_k |c_k|^2 over every column: the bins hold all of it."""
    at_nodes = np.bincount(nodes.col, weights=np.abs(nodes.data) ** 2, minlength=nodes.shape[1])
    in_bins = nt * (
        np.asarray(abs(value).power(2).sum(axis=0)).ravel()
        + np.asarray(abs(slope).power(2).sum(axis=0)).ravel()
    )
    scale = max(float(at_nodes.max(initial=0.0)), np.finfo(float).tiny)
    if np.any(np.abs(at_nodes - in_bins) > PARSEVAL_TOLERANCE * scale):
        raise NotInHarmonicCoordinates(
            "a disk's deflection has harmonics its harmonic coordinates do not"
        )


def _coordinate_harmonics(dec: HarmonicDecomposition) -> NDArray[np.int64]:
    """Harmonic k of every y coordinate of a disk, -1 off the disks (eq. S.16)."""
    out = np.full(dec.n_dofs, -1, dtype=np.int64)
    for disk in dec.disks:
        out[disk.coordinates] = disk.harmonics[None, :]
    return out
