"""The modes of one harmonic block, or of a stack of small ones, at one speed (docs/theory.md,
section 9, eqs. S.7, S.21, S.23-S.26): every block is a pencil (``HarmonicBlock.scaled``) and
is solved by the dense kernel, on its complex whirl half where it is isotropic, batched with
the blocks of its size where it is small, by Krylov where it is large, and, for the lateral
block of a sweep, on a reduced basis whose modes are certified on the full half.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from spindyn.harmonics.decomposition import (
    SMALL_BLOCK_MAX_DOFS,
    HarmonicBlock,
    HarmonicDecomposition,
)
from spindyn.infra.errors import SolverError
from spindyn.infra.memo import remember
from spindyn.modeset import RIGID_BODY_LIMIT_RAD_S
from spindyn.pencil import FIXED_PARTS, ParametricPencil, dense
from spindyn.solvers.kernel import damped_modes, dense_modes, hermitian_modes
from spindyn.solvers.reduced import ReducedBasis, count_below
from spindyn.solvers.sparse import krylov_modes

DENSE_BLOCK_MAX_DOFS = 400
"""Blocks up to this size are solved densely (eq. S.7 / S.11), larger ones by eqs. S.8-S.9."""

BlockModes = tuple[
    NDArray[np.complex128],
    NDArray[np.complex128],
    NDArray[np.float64],
    NDArray[np.complex128] | None,
]
"""(lambda, shapes in SI units (m, k), rigid-body shapes (m, r), left shapes (m, k) or None) of
one block; None: the block is conservative (y = x) or its path gives none."""


def half_modes(
    half: ParametricPencil, spin_speed_rad_s: float, n_modes: int
) -> tuple[NDArray[np.float64], NDArray[np.complex128]] | None:
    """Lowest ``n_modes`` frequencies omega > 0 [rad/s] and block shapes (m, k) of a
    conservative isotropic block from its whirl half (eqs. S.7, S.21): mu > 0 gives x = P y,
    mu < 0 the backward whirl conj(P y) at -1/mu; None if K is not positive definite."""
    mass, gyro, stiffness = (dense(a) for a in half.at(spin_speed_rad_s))
    found = hermitian_modes(mass, gyro, stiffness, n_modes, both_signs=True)
    if found is None:
        return None
    mu, y = found
    x = half.basis @ y
    backward = mu < 0
    x[:, backward] = x[:, backward].conj()
    return np.abs(1.0 / mu), x


def block_modes(
    block: HarmonicBlock,
    spin_speed_rad_s: float,
    n_modes: int,
    half: ParametricPencil | None = None,
    whole_half: bool = False,
) -> BlockModes:
    """Lowest oscillatory modes and rigid-body shapes of one block, in SI units; ``half``:
    the block's whirl half (eq. S.21), used where the block is conservative."""
    scaled = block.scaled
    back = scaled.basis
    if half is None and block.disk < 0:
        half = block.whirl
    # a mixed block above the dense size is solved whole, by eqs. S.8-S.9 (0.23 s against
    # 0.4 s for its dense half at 868 DOF, 0.5 s against 2.5 s at 1 600), except where its
    # half is asked for (``whole_half``: the training of its reduced basis, eq. S.23, whose
    # pairs at rest must come out exactly double)
    dense_half = whole_half or block.disk >= 0 or block.size <= DENSE_BLOCK_MAX_DOFS
    if block.conservative and half is not None and dense_half:
        whirl = half_modes(half, spin_speed_rad_s, n_modes)
        if whirl is not None and whirl[0][0] >= RIGID_BODY_LIMIT_RAD_S:
            return (1j * whirl[0]).astype(complex), back @ whirl[1], np.zeros((block.size, 0)), None
    left = None
    if block.size <= DENSE_BLOCK_MAX_DOFS:
        m_s, d_s, k_s = block.dense_scaled.at(spin_speed_rad_s)
        if block.conservative:
            lam, shapes, rigid = dense_modes(m_s, d_s, k_s, n_modes, True)
        else:  # the left vectors come with the solve (eq. S.29), y = W^-1 y_hat as x
            lam, shapes, rigid, y = damped_modes(m_s, d_s, k_s, n_modes)
            left = back @ y[:, :n_modes]
    else:
        lam, shapes, rigid = krylov_modes(scaled, spin_speed_rad_s, n_modes)
    return lam[:n_modes], back @ shapes[:, :n_modes], back @ rigid, left


def _small_form(block: HarmonicBlock) -> ParametricPencil | None:
    """The pencil a small block is batched as: its whirl half or its scaled pencil; None if
    the block is not batched (damped, larger than SMALL_BLOCK_MAX_DOFS, or touched by a
    speed term)."""
    if not block.conservative or block.size > SMALL_BLOCK_MAX_DOFS or block.terms:
        return None
    return block.whirl if block.whirl is not None else block.scaled


def stack_key(dec: HarmonicDecomposition, index: int) -> tuple[int, bool, bool] | None:
    """Blocks of equal keys are stacked (size, whirl half, G1 not zero); None: not batched."""
    block = dec.blocks[index]
    form = _small_form(block)
    if form is None:
        return None
    return block.size, block.whirl is not None, bool(np.any(dense(form.gyroscopic_per_rad_s)))


def _stacked(
    dec: HarmonicDecomposition, indices: tuple[int, ...]
) -> tuple[ParametricPencil, NDArray[np.float64]]:
    """Small conservative blocks of one key solved together (eq. S.26): the pencil of their
    (half) scaled matrices stacked, (b, h, h), with their whirl bases (b, m, h) or None, and
    their Jacobi weights (b, m)."""

    def make() -> tuple[ParametricPencil, NDArray[np.float64]]:
        blocks = [dec.blocks[i] for i in indices]
        forms = [f for f in map(_small_form, blocks) if f is not None]
        cols = zip(*[[dense(a).astype(complex) for a in f.fixed_parts] for f in forms], strict=True)
        fixed: dict[str, Any] = dict(zip(FIXED_PARTS, map(np.stack, cols), strict=True))
        whirl = all(b.whirl is not None for b in blocks)
        basis = np.stack([f.basis for f in forms]) if whirl else None
        return ParametricPencil(**fixed, basis=basis), np.stack([b.weights for b in blocks])

    return remember(dec.memo, ("stack", indices), make)


def solve_small_blocks(
    dec: HarmonicDecomposition, indices: Sequence[int], spin_speed_rad_s: float, n_modes: int
) -> dict[int, BlockModes]:
    """Lowest ``n_modes`` modes of each block in ``indices`` by eq. S.7 on each stack of
    blocks of one key at once (eq. S.26); a stack where some K is not positive definite is
    left out (its blocks are then solved one by one by ``block_modes``)."""
    groups: dict[tuple[int, bool, bool], list[int]] = defaultdict(list)
    for index in indices:
        key = stack_key(dec, index)
        if key is not None:
            groups[key].append(index)
    out: dict[int, BlockModes] = {}
    for (m, half, _), members in groups.items():
        stack, weights = _stacked(dec, tuple(members))
        mass, gyro, stiffness = stack.at(spin_speed_rad_s)
        found = hermitian_modes(mass, gyro, stiffness, n_modes, both_signs=half)
        if found is None:
            continue
        mu, y = found
        omega = np.abs(1.0 / np.where(mu == 0, np.inf, mu))
        x = y if stack.basis is None else stack.basis @ y
        if half:
            x = np.where((mu < 0)[:, None, :], x.conj(), x)
        x = x / weights[:, :, None]
        for j, index in enumerate(members):
            if omega[j, 0] >= RIGID_BODY_LIMIT_RAD_S and np.isfinite(omega[j, -1]):
                out[index] = (1j * omega[j], x[j], np.zeros((m, 0)), None)
    return out


LATERAL_BASIS_MIN_SPEEDS = 8
"""Sweeps with fewer speeds solve the lateral block in full (training would not pay)."""

TRAINING_POSITIONS = (0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0)
"""Training speeds: these fractions of the way through the sorted speeds of the sweep."""

MODE_MARGIN = 2
"""Half-shapes kept per training speed beyond the lateral modes below the global cut-off
(so that a shape entering the wanted range between training speeds is in the basis)."""

RITZ_RESIDUAL = 1e-11
"""Largest accepted scaled residual of a reduced lateral mode on the full half (eq. S.25):
full solves reach ~1e-15 on the paper model, so that the Ritz modes are as exact as theirs."""

COUNT_GAP = 1e-6
"""The inertia count (eq. S.24) is taken at omega_c = (1 + COUNT_GAP) x the global cut-off,
so that a mode exactly at the cut-off is counted and P(omega_c) is not singular there."""


@dataclass(frozen=True)
class LateralRitz:
    """Every Ritz mode of the lateral block at one speed, lowest first: signed omega [rad/s]
    (< 0: backward) and unit shapes on the half, and the block's modes in SI units."""

    signed_rad_s: NDArray[np.float64]
    half_shapes: NDArray[np.complex128]
    modes: BlockModes


def lateral_ritz(
    lateral: ReducedBasis, block: HarmonicBlock, spin_speed_rad_s: float
) -> LateralRitz:
    """The Ritz modes of the lateral block's reduced basis (eq. S.23), for the cut-off of the
    speed to certify (``lateral_certified``)."""
    found = lateral.half_modes(spin_speed_rad_s)
    if found is None or abs(found[0][0]) < RIGID_BODY_LIMIT_RAD_S:
        raise SolverError("cyclic: the reduced lateral block is not definite")
    signed, y = found
    x = lateral.full.basis @ y
    x[:, signed < 0] = x[:, signed < 0].conj()
    modes = (
        (1j * np.abs(signed)).astype(complex),
        block.scaled.basis @ x,
        np.zeros((block.size, 0)),
        None,
    )
    return LateralRitz(signed, y, modes)


def lateral_certified(
    lateral: ReducedBasis, spin_speed_rad_s: float, ritz: LateralRitz, cutoff_hz: float
) -> int:
    """How many of the lowest Ritz modes are certified on the full half (eqs. S.24-S.25):
    with omega_c = 2 pi cutoff_hz (1 + COUNT_GAP) and k the Ritz frequencies <= omega_c, the
    k modes are accepted if each has a scaled residual <= ``RITZ_RESIDUAL`` on the full half,
    the half has exactly k modes below omega_c (inertia count, eq. S.24) and some Ritz value
    lies above omega_c.

    Raises
    ------
    SolverError if they are not (the chain then solves the speed in full).
    """
    signed, y = ritz.signed_rad_s, ritz.half_shapes
    omega = np.abs(signed)
    omega_c = 2.0 * np.pi * cutoff_hz * (1.0 + COUNT_GAP)
    k = int(np.searchsorted(omega, omega_c, side="right"))
    half = lateral.full
    if k == len(omega):
        raise SolverError("cyclic: the reduced lateral basis does not reach the cut-off")
    if k and np.max(half.residual(spin_speed_rad_s, 1j * signed[:k], y[:, :k])) > RITZ_RESIDUAL:
        raise SolverError("cyclic: a reduced lateral mode's residual is above its tolerance")
    if count_below(half, spin_speed_rad_s, omega_c) != k:
        raise SolverError("cyclic: the reduced lateral basis misses a mode below the cut-off")
    return k
