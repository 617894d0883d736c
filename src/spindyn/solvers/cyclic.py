"""The ``cyclic`` paths: the exact harmonic blocks of a model with cyclic disks solved one by
one (docs/theory.md, section 9, eqs. S.18-S.26, S.34).

Blocks are taken by their lower frequency bound (1 - BOUND_MARGIN) f_r(k, 0) - k f_spin
(eq. S.19) until it exceeds the modes already found; identical blocks (identical disks) are
solved once; each block is solved by ``cyclic_blocks``. The modes are finalized and certified
on the block-diagonal pencil of their blocks (eq. S.34) and left in harmonic coordinates if
asked. ``cyclic`` solves the lateral block of a
sweep on its reduced basis (eq. S.23) and raises where that is not certified, so that the
chain's next entry, ``cyclic-exact``, solves the speed with every block in full.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from spindyn.harmonics.block_pencil import expanded, full_modes, harmonic_pencil, pencil_of
from spindyn.harmonics.decomposition import HarmonicDecomposition, harmonic_transformation
from spindyn.infra.blas import blas_threads
from spindyn.infra.errors import SolverError
from spindyn.modeset import HarmonicRows, ModeSet
from spindyn.solvers.checks import EIGENVALUE_TOLERANCE, error_bounds, finalize_modes
from spindyn.solvers.cyclic_blocks import (
    COUNT_GAP,
    LATERAL_BASIS_MIN_SPEEDS,
    MODE_MARGIN,
    TRAINING_POSITIONS,
    BlockModes,
    LateralRitz,
    block_modes,
    lateral_certified,
    lateral_ritz,
    solve_small_blocks,
    stack_key,
)
from spindyn.solvers.protocol import NotApplicable, Parallelism, Request
from spindyn.solvers.reduced import ReducedBasis
from spindyn.system import SpinningSystem

SMALL_BATCH_MAX_BLOCKS = 3
"""Most blocks of one batch of small blocks (eq. S.26): the cut-off nth, updated between
batches, then stops the blocks whose lower bound lies above it from being solved at all (the
example's sweep solved 10 disk harmonics a speed where 5 reach its 45 modes)."""


@dataclass(frozen=True)
class Found:
    """The modes of one block at one speed: ``block`` (an index into the decomposition's
    blocks; the blocks of one twin class share the arrays of one solve) and the block's
    (lambda, shapes, rigid-body shapes, left shapes) in SI units."""

    block: int
    modes: BlockModes


def solve_cyclic(
    system: SpinningSystem,
    spin_speed_rad_s: float,
    n_modes: int,
    decomposition: HarmonicDecomposition | None = None,
    *,
    lateral: ReducedBasis | None = None,
    harmonic: bool = False,
) -> ModeSet:
    """Lowest ``n_modes`` modes at ``spin_speed_rad_s`` [rad/s] block by block (eqs. S.18-S.19).

    Parameters
    ----------
    system : the assembled model.
    spin_speed_rad_s : Omega [rad/s].
    n_modes : number of modes, rigid-body modes first.
    decomposition : ``harmonic_transformation(system)`` (computed here if None).
    lateral : a reduced basis of the lateral block (eq. S.23); its modes must be certified
        at this speed (eqs. S.24-S.25).
    harmonic : leave the modes in harmonic coordinates (``ModeSet.coordinates``).

    Raises
    ------
    ValueError if the model has no harmonic decomposition; SolverError if the reduced lateral
    modes are not certified.
    """
    dec = decomposition if decomposition is not None else harmonic_transformation(system)
    if dec is None:
        raise ValueError("solve_cyclic: the model has no cyclic disk block structure")
    with blas_threads(1):  # small dense blocks: one BLAS thread
        found = solve_blocks(dec, spin_speed_rad_s, n_modes, lateral)
        return assemble_modes(system, dec, spin_speed_rad_s, n_modes, found, harmonic)


def solve_blocks(
    dec: HarmonicDecomposition,
    spin_speed_rad_s: float,
    n_modes: int,
    lateral: ReducedBasis | None,
    whole_half: bool = False,
) -> list[Found]:
    """The modes of every block that can contribute (eq. S.19), the twin copies included;
    ``whole_half``: large isotropic mixed blocks by their dense half (eq. S.21), as the
    training of the lateral basis asks."""
    lateral_index = None if lateral is None else dec.lateral_block
    members: dict[int, list[int]] = defaultdict(list)
    for i, block in enumerate(dec.blocks):
        members[block.twin].append(i)
    bound = {t: dec.blocks[t].lower_bound_hz(spin_speed_rad_s) for t in members}
    batched = {t: stack_key(dec, t) is not None and t != lateral_index for t in members}
    # by bound (eq. S.19); among equal bounds the blocks solved one by one first, so that the
    # small blocks after them form one batch (eq. S.26)
    kinds = sorted(members, key=lambda t: (bound[t], batched[t], t))
    found: list[Found] = []
    frequencies: list[float] = []
    n_rigid = 0
    ritz: LateralRitz | None = None
    i = 0
    while i < len(kinds) and n_modes - n_rigid > 0:
        t = kinds[i]
        need = n_modes - n_rigid
        nth = np.inf
        if len(frequencies) >= need:
            nth = np.partition(np.asarray(frequencies), need - 1)[need - 1]
            if bound[t] > nth:
                break
        solved: list[tuple[int, BlockModes]] = []
        if batched[t]:
            # the blocks always solved (bound -inf) form a batch of their own, so that the
            # cut-off nth is known before the disk blocks are chosen by their bounds, and a
            # batch holds one stack, so that nth is updated between stacks
            ceiling = -np.inf if bound[t] == -np.inf else nth
            key = stack_key(dec, t)
            batch: list[int] = []
            while (
                i < len(kinds)
                and batched[kinds[i]]
                and bound[kinds[i]] <= ceiling
                and stack_key(dec, kinds[i]) == key
                and len(batch) < SMALL_BATCH_MAX_BLOCKS
            ):
                batch.append(kinds[i])
                i += 1
            stacked = solve_small_blocks(dec, batch, spin_speed_rad_s, n_modes)
            for u in batch:  # a stack with an indefinite K: its blocks one by one
                modes = stacked.get(u) or block_modes(dec.blocks[u], spin_speed_rad_s, n_modes)
                solved.append((u, modes))
        elif lateral is not None and t == lateral_index:
            i += 1
            ritz = lateral_ritz(lateral, dec.blocks[t], spin_speed_rad_s)
            solved.append((t, ritz.modes))
        else:
            i += 1
            block = dec.blocks[t]
            half = dec.whirl_half(t) if block.disk >= 0 and block.conservative else None
            solved.append((t, block_modes(block, spin_speed_rad_s, n_modes, half, whole_half)))
        for u, modes in solved:
            lam, phi = modes[0], modes[2]
            for b in members[u]:
                found.append(Found(b, modes))
                frequencies.extend((lam.imag / (2.0 * np.pi)).tolist())
                n_rigid += phi.shape[1]
    if lateral is not None:
        need = n_modes - n_rigid
        if ritz is None or need <= 0 or len(frequencies) < need:
            raise SolverError("cyclic: the reduced lateral block is not among the lowest modes")
        cutoff_hz = float(np.partition(np.asarray(frequencies), need - 1)[need - 1])
        k = lateral_certified(lateral, spin_speed_rad_s, ritz, cutoff_hz)
        at = next(j for j, f in enumerate(found) if f.block == lateral_index)
        lam, shapes, phi, _ = found[at].modes
        found[at] = replace(found[at], modes=(lam[:k], shapes[:, :k], phi, None))
    return found


def assemble_modes(
    system: SpinningSystem,
    dec: HarmonicDecomposition,
    spin_speed_rad_s: float,
    n_modes: int,
    found: Sequence[Found],
    harmonic: bool = False,
) -> ModeSet:
    """Keep the lowest modes over all blocks, finalize them on the pencil of their blocks
    (eq. S.34), map them back q = Q y (eq. S.16)
    unless ``harmonic`` (then they stay in y)."""
    rigid = [(f.block, f.modes[2]) for f in found if f.modes[2].shape[1]]
    n_rigid = sum(phi.shape[1] for _, phi in rigid)
    lams = [f.modes[0] for f in found]
    lam_all = np.concatenate(lams) if lams else np.zeros(0, complex)
    owner = np.concatenate([np.full(len(lam), i) for i, lam in enumerate(lams)]).astype(int)
    column = np.concatenate([np.arange(len(lam)) for lam in lams]).astype(int)
    chosen = np.argsort(lam_all.imag, kind="stable")[: max(n_modes - n_rigid, 0)]
    blocks = tuple(sorted({found[i].block for i in np.unique(owner[chosen])} | dict(rigid).keys()))
    pencil, first, _ = harmonic_pencil(system, dec, blocks)
    shapes = np.zeros((pencil.n_dofs, len(chosen)), dtype=complex)
    left: NDArray[np.complex128] | None = np.zeros_like(shapes)
    for i in np.unique(owner[chosen]):
        sel = np.flatnonzero(owner[chosen] == i)
        local, local_left = found[i].modes[1], found[i].modes[3]
        start = first[found[i].block]
        rows = slice(start, start + local.shape[0])
        shapes[rows, sel] = local[:, column[chosen[sel]]]
        if left is None:
            continue
        if local_left is not None:
            left[rows, sel] = local_left[:, column[chosen[sel]]]
        elif dec.blocks[found[i].block].conservative:  # y = x (eq. S.29)
            left[rows, sel] = local[:, column[chosen[sel]]]
        else:
            left = None  # a damped block solved without them: checks computes them all
    rigid_shapes = np.zeros((pencil.n_dofs, n_rigid))
    col = 0
    for b, phi in rigid:
        rigid_shapes[first[b] : first[b] + phi.shape[0], col : col + phi.shape[1]] = phi
        col += phi.shape[1]
    modes = finalize_modes(
        pencil,
        spin_speed_rad_s,
        lam_all[chosen],
        shapes,
        n_modes,
        solver="cyclic",
        rigid_shapes=rigid_shapes,
        left_shapes=left if left is not None and not pencil.is_conservative else None,
    )
    in_y = replace(modes, coordinates=HarmonicRows(blocks, pencil.coordinates))
    in_y = sharper_rounding_bounds(system, in_y)
    return in_y if harmonic else full_modes(system, in_y)


def sharper_rounding_bounds(system: SpinningSystem, modes: ModeSet) -> ModeSet:
    """``modes`` (in harmonic coordinates) with the rounding bound of every mode whose bound
    from the group sums exceeds ``EIGENVALUE_TOLERANCE`` computed again in q, from the mode
    expanded there (eq. S.28): the group-sum bound of eq. S.34 is an upper bound of it, up to
    15 times higher for a mode that moves a stiff part on a soft support."""
    if modes.coordinates is None or modes.rounding_bounds is None or modes.error_bounds is None:
        return modes
    worse = np.flatnonzero(modes.rounding_bounds > EIGENVALUE_TOLERANCE)
    if not len(worse):
        return modes
    _, basis = pencil_of(system, modes.coordinates)
    x = expanded(basis, modes.shapes[:, worse])
    y = None if modes.left_shapes is None else expanded(basis, modes.left_shapes[:, worse])
    rounding, _ = error_bounds(
        system,
        modes.spin_speed_rad_s,
        modes.eigenvalues[worse],
        x,
        modes.residuals[worse],
        y,
        conservative=system.is_conservative,
    )
    sharper = np.minimum(rounding, modes.rounding_bounds[worse])
    rounding_all = modes.rounding_bounds.copy()
    error_all = modes.error_bounds.copy()
    error_all[worse] += sharper - rounding_all[worse]
    rounding_all[worse] = sharper
    return replace(modes, rounding_bounds=rounding_all, error_bounds=error_all)


def train_lateral_basis(
    system: SpinningSystem,
    decomposition: HarmonicDecomposition,
    spin_speeds_rad_s: Sequence[float],
    n_modes: int,
    harmonic: bool = False,
) -> tuple[ReducedBasis | None, dict[int, ModeSet]]:
    """Reduced basis of the lateral block for a sweep (eq. S.23) and the full solves made
    for it: the speeds at ``TRAINING_POSITIONS`` of the sorted sweep are solved with every
    block in full; the lateral modes below each one's global cut-off and ``MODE_MARGIN`` more
    span it.
    Returns (basis or None, {index into spin_speeds_rad_s: ModeSet}); None if the sweep has
    fewer than ``LATERAL_BASIS_MIN_SPEEDS`` speeds or no isotropic conservative lateral block.
    """
    speeds = np.asarray(spin_speeds_rad_s, dtype=float)
    index = decomposition.lateral_block
    if len(speeds) < LATERAL_BASIS_MIN_SPEEDS or index is None:
        return None, {}
    order = np.argsort(speeds, kind="stable")
    picks = sorted({int(order[round(p * (len(speeds) - 1))]) for p in TRAINING_POSITIONS})
    block = decomposition.blocks[index]
    assert block.whirl is not None
    solved, snapshots = {}, []
    with blas_threads(1):
        for i in picks:
            found = solve_blocks(decomposition, speeds[i], n_modes, None, whole_half=True)
            solved[i] = assemble_modes(system, decomposition, speeds[i], n_modes, found, harmonic)
            lam, shapes, _, _ = next(f.modes for f in found if f.block == index)
            cutoff_rad_s = 2.0 * np.pi * float(solved[i].frequencies_hz[-1]) * (1.0 + COUNT_GAP)
            keep = min(int(np.sum(lam.imag <= cutoff_rad_s)) + MODE_MARGIN, len(lam))
            scaled_shapes = shapes[:, :keep] * block.weights[:, None]
            snapshots.append(block.whirl.half_coordinates(scaled_shapes))
    return ReducedBasis.spanning(block.whirl, np.hstack(snapshots)), solved


CYCLIC_PARALLEL_MIN_DOFS = 5000
"""Below this size the cyclic sweep runs its speeds in forked processes (the small blocks are
GIL-bound); above it in threads (eq. S.22), unless its modes stay in harmonic coordinates
(then they are small and processes are faster: scipy's LAPACK calls hold the GIL)."""


@dataclass(frozen=True)
class CyclicState:
    """Per-sweep state of a cyclic path: the decomposition, the lateral basis (eq. S.23) and
    the speeds solved in full while training it."""

    decomposition: HarmonicDecomposition
    lateral: ReducedBasis | None
    trained: dict[float, ModeSet]


class CyclicSolver:
    """Registry entry ``cyclic``: the exact harmonic blocks of the cyclic disks (eqs.
    S.15-S.26), the lateral block of a sweep on its reduced basis (eq. S.23)."""

    name = "cyclic"
    reduced_lateral = True

    def parallelism(self, system: SpinningSystem, request: Request | None = None) -> Parallelism:
        # modes kept in harmonic coordinates are small enough to come back through a pipe
        small = request is not None and request.harmonic_shapes
        if small or system.n_dofs < CYCLIC_PARALLEL_MIN_DOFS:
            return "processes"
        return "threads"

    def prepare(
        self,
        system: SpinningSystem,
        spin_speeds_rad_s: list[float],
        request: Request,
        n_workers: int = 1,
    ) -> CyclicState | NotApplicable:
        dec = harmonic_transformation(system)
        if dec is None:
            return NotApplicable(
                "no cyclic disk block structure (no disks on the spindle, speed-dependent "
                "bearings, or a coupling above the tolerance of eq. S.18)"
            )
        if not self.reduced_lateral:
            return CyclicState(dec, None, {})
        lateral, trained = train_lateral_basis(
            system, dec, spin_speeds_rad_s, request.n_modes, request.harmonic_shapes
        )
        by_speed = {spin_speeds_rad_s[i]: modes for i, modes in trained.items()}
        return CyclicState(dec, lateral, by_speed)

    def solve(
        self,
        system: SpinningSystem,
        spin_speed_rad_s: float,
        request: Request,
        state: CyclicState,
    ) -> ModeSet:
        if spin_speed_rad_s in state.trained:  # a training speed, solved in full already
            return state.trained[spin_speed_rad_s]
        return solve_cyclic(
            system,
            spin_speed_rad_s,
            request.n_modes,
            state.decomposition,
            lateral=state.lateral,
            harmonic=request.harmonic_shapes,
        )


class ExactCyclicSolver(CyclicSolver):
    """Registry entry ``cyclic-exact``: every harmonic block solved in full (eqs. S.15-S.26)."""

    name = "cyclic-exact"
    reduced_lateral = False
