"""Modes of identical harmonic blocks finalized once (docs/theory.md, eq. S.35).

The harmonic blocks of identical disks at one harmonic k >= 2 are decoupled copies of each
other (``HarmonicBlock.twin``): the cyclic solver solves one of them and places the same
eigenpairs in every copy's coordinates. Everything ``checks.finalize_modes`` computes of a
mode is a function of its own column on the block-diagonal pencil (normalisation, M x, D x,
K x, residual, Rayleigh quotient, rounding bound, energy sign), so a copy's results are its
representative's moved to the copy's rows; the one quantity of the whole set, the distance
to the nearest eigenvalue outside a mode's cluster in the residual bound (eq. S.14), does
not change either, since a copy's eigenvalue equals its representative's and so lies in its
cluster. With three identical disks this spares the finalisation ~40 % of its columns.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from spindyn.modeset import ModeSet
from spindyn.solvers.checks import oscillatory_order

SHAPE_FIELDS = ("shapes", "mass_shapes", "velocity_shapes")
"""The (n, k) arrays of a finalized conservative ModeSet (left_shapes is None there)."""

MODE_FIELDS = (
    "eigenvalues",
    "residuals",
    "is_rigid_body",
    "error_bounds",
    "rounding_bounds",
    "energy_signs",
)
"""The per-mode arrays of a ModeSet."""


def with_twin_copies(
    representatives: ModeSet,
    eigenvalues: NDArray[np.complex128],
    representative: NDArray[np.int64],
    row_shift: NDArray[np.int64],
    block_rows: NDArray[np.int64],
) -> ModeSet:
    """The ModeSet of every column, copies included, from ``representatives`` (the
    finalized ModeSet of the columns that are their own representative, rigid-body modes
    first).

    Parameters
    ----------
    eigenvalues : (c,) lambda of every column before finalisation, in the solver's order.
    representative : (c,) the column each one copies (itself for a representative).
    row_shift : (c,) first row of the column's block minus that of its representative's.
    block_rows : (c, 2) first row and size of each column's representative's block.
    """
    positions = np.flatnonzero(representative == np.arange(len(representative)))
    n_rigid = int(representatives.is_rigid_body.sum())
    finalized = np.full(len(representative), -1, dtype=np.int64)
    finalized[positions[oscillatory_order(eigenvalues[positions])]] = n_rigid + np.arange(
        representatives.n_modes - n_rigid
    )
    order = oscillatory_order(eigenvalues)
    source = finalized[representative[order]]
    if np.any(source < 0):
        raise ValueError("a twin copy whose representative was not finalized")
    columns = np.concatenate([np.arange(n_rigid), source])
    fields: dict[str, object] = {}
    for name in MODE_FIELDS:
        value = getattr(representatives, name)
        fields[name] = None if value is None else value[columns]
    # every entry a copy takes: (row, column) in its representative and in the copy
    copy = n_rigid + np.flatnonzero(row_shift[order] != 0)
    at = order[copy - n_rigid]
    sizes = block_rows[at, 1]
    offset = np.arange(int(sizes.sum())) - np.repeat(np.cumsum(sizes) - sizes, sizes)
    rows_from = np.repeat(block_rows[at, 0], sizes) + offset
    rows_to = rows_from + np.repeat(row_shift[at], sizes)
    cols_from, cols_to = np.repeat(columns[copy], sizes), np.repeat(copy, sizes)
    for name in SHAPE_FIELDS:
        value = getattr(representatives, name)
        if value is None:
            fields[name] = None
            continue
        out = value[:, columns]
        out[:, copy] = 0.0
        out[rows_to, cols_to] = value[rows_from, cols_from]
        fields[name] = out
    return replace(representatives, left_shapes=None, **fields)  # type: ignore[arg-type]
