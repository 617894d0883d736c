"""Modes kept in harmonic coordinates y, and their expansion to the system's DOFs q = Q y
(docs/theory.md, eqs. S.16, S.34).

The cyclic path finds and certifies its modes on the block-diagonal pencil of the harmonic
blocks they live in (eq. S.34). A Campbell sweep asks of them only what is invariant under the
orthogonal Q (frequencies, energies, names, MAC), so they stay in y, of the size of those
blocks, until a shape is asked for: ``full_modes`` then forms x = Q y, M x, D x and the left
vectors once, each column turned so that its largest entry in q is real > 0.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from spindyn.modeset import HarmonicRows, ModeSet
from spindyn.pencil import real_times
from spindyn.solvers.checks import peak_phase
from spindyn.solvers.harmonic import HarmonicDecomposition, harmonic_transformation
from spindyn.solvers.harmonic_pencil import HarmonicPencil, harmonic_pencil
from spindyn.system import SpinningSystem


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
