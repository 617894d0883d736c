"""Cyclic-symmetry solver: the harmonic blocks of ``harmonic.harmonic_transformation`` solved
independently and exactly (docs/theory.md, section 9, eqs. S.18-S.21).

Identical blocks (identical disks) are solved once; blocks whose lower frequency bound
(1 - BOUND_MARGIN) f_r(k, 0) - k f_spin (eq. S.19) exceeds the modes already found are
skipped; conservative blocks use the real form of the Hermitian linearisation (eq. S.20) or,
isotropic lateral blocks, its complex whirl half (eq. S.21); small conservative blocks are
solved together, batched (eq. S.26). Inside a sweep the lateral block may be solved on a
reduced basis (``train_lateral_basis``, eq. S.23) whose modes are used only where certified on
the full block (eqs. S.24-S.25); elsewhere the speed is solved in full.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg as sla
from numpy.typing import NDArray

from spindyn.modeset import HarmonicRows, ModeSet
from spindyn.solvers.blas import blas_threads
from spindyn.solvers.checks import RIGID_BODY_FREQUENCY_HZ, finalize_modes
from spindyn.solvers.cyclic_batch import small_problem, solve_small_blocks, stack_key
from spindyn.solvers.cyclic_whirl import WhirlHalf, whirl_half, whirl_modes
from spindyn.solvers.harmonic import (
    BOUND_MARGIN,
    DENSE_BLOCK_MAX_DOFS,
    HarmonicBlock,
    HarmonicDecomposition,
    harmonic_transformation,
    real_fourier_matrix,
)
from spindyn.solvers.harmonic_modes import full_modes
from spindyn.solvers.harmonic_pencil import harmonic_pencil
from spindyn.solvers.hermitian import inverse_pencil_blocks
from spindyn.solvers.lateral_basis import (
    LATERAL_BASIS_MIN_SPEEDS,
    TRAINING_POSITIONS,
    LateralBasis,
    build_lateral_basis,
    certified_count,
    lateral_block_index,
    reduced_lateral_modes,
)
from spindyn.solvers.protocol import NotApplicable, Parallelism, Request
from spindyn.solvers.sparse import ScaledSystem, krylov_modes, projected_modes
from spindyn.solvers.twin_copies import with_twin_copies
from spindyn.system import SpinningSystem

__all__ = [
    "BOUND_MARGIN",
    "HarmonicBlock",
    "HarmonicDecomposition",
    "harmonic_transformation",
    "real_fourier_matrix",
    "skew_gyroscopic_modes",
    "solve_cyclic",
    "train_lateral_basis",
]


CLUSTER_MARGIN = 6
"""Extra modes computed by ``skew_gyroscopic_modes`` so that a degenerate cluster cut at the
edge of the wanted range never lies among the wanted modes (multiplicity <= 6, eq. S.20)."""


def skew_gyroscopic_modes(
    mass: NDArray[np.float64],
    gyroscopic: NDArray[np.float64],
    stiffness: NDArray[np.float64],
    n_modes: int,
) -> tuple[NDArray[np.float64], NDArray[np.complex128]] | None:
    """Lowest ``n_modes`` omega > 0 of (-omega^2 M + i omega G + K) y = 0 in real arithmetic
    (eq. S.20).

    The Hermitian T of eq. S.7 is i A_r with A_r = [[0, B], [-B^T, -S]] real skew
    (B = L_M^T L_K^-T, S = L_K^-1 G L_K^-T). The top 2p eigenvectors V of the real symmetric
    A_r^T A_r (eigenvalues 1/omega^2, each double) span an A_r-invariant subspace; the Hermitian
    Rayleigh-Ritz matrix i V^T A_r V gives +-1/omega and the complex eigenvectors.

    Parameters
    ----------
    mass : (m, m) SPD M (scaled) [kg].
    gyroscopic : (m, m) skew G = Omega G1 [kg/s].
    stiffness : (m, m) SPD K(Omega) [N/m].
    n_modes : modes wanted.

    Returns
    -------
    (omega [rad/s] ascending, shapes (m, k)), or None if M or K is not positive definite.
    """
    m = mass.shape[0]
    factors = inverse_pencil_blocks(mass, gyroscopic, stiffness)
    if factors is None:
        return None
    l_k, b, s = factors
    skew = np.zeros((2 * m, 2 * m))
    skew[:m, m:] = b
    skew[m:, :m] = -b.T
    skew[m:, m:] = -0.5 * (s - s.T)
    p = min(2 * m, 2 * (n_modes + CLUSTER_MARGIN))
    _, vec = sla.eigh(
        skew.T @ skew, subset_by_index=[2 * m - p, 2 * m - 1], driver="evx", check_finite=False
    )
    ritz = vec.T @ skew @ vec
    nu, coef = sla.eigh(1j * 0.5 * (ritz - ritz.T), check_finite=False)
    keep = np.flatnonzero(nu > 0)[::-1][: min(n_modes, m)]
    if keep.size == 0:
        return None
    w = vec @ coef[:, keep]
    shapes = sla.solve_triangular(l_k.T, w[m:], lower=False, check_finite=False)
    return 1.0 / nu[keep], shapes


def _block_modes(
    block: HarmonicBlock,
    spin_speed_rad_s: float,
    n_modes: int,
    conservative: bool,
    half: WhirlHalf | None = None,
    whole_half: bool = False,
) -> tuple[NDArray[np.complex128], NDArray[np.complex128], NDArray[np.float64]]:
    """Lowest oscillatory (lambda, shapes) and rigid-body shapes of one block, in SI units;
    ``half``: the block's whirl half (eq. S.21), used where it is conservative."""
    w, scaled = block.weights, block.scaled
    limit = 2.0 * np.pi * RIGID_BODY_FREQUENCY_HZ
    if half is None and block.disk < 0:
        half = block.whirl
    # a mixed block above the dense size is solved whole, by eqs. S.8-S.9 (0.23 s against
    # 0.4 s for its dense half at 868 DOF, 0.5 s against 2.5 s at 1 600), except where its
    # half is asked for (``whole_half``: the training of its reduced basis, eq. S.23, whose
    # pairs at rest must come out exactly double)
    dense_half = whole_half or block.disk >= 0 or block.size <= DENSE_BLOCK_MAX_DOFS
    if conservative and half is not None and dense_half:
        whirl = whirl_modes(half, spin_speed_rad_s, n_modes)
        if whirl is not None and whirl[0][0] >= limit:
            return (1j * whirl[0]).astype(complex), whirl[1] / w[:, None], np.zeros((block.size, 0))
    if block.size <= DENSE_BLOCK_MAX_DOFS:
        m_s, c_s, g_s, k0_s, k2_s = (s.toarray() for s in scaled)
        skew = (
            skew_gyroscopic_modes(
                m_s, spin_speed_rad_s * g_s, k0_s + spin_speed_rad_s**2 * k2_s, n_modes
            )
            if conservative
            else None
        )
        if skew is not None and skew[0][0] >= limit:
            return (1j * skew[0]).astype(complex), skew[1] / w[:, None], np.zeros((block.size, 0))
        lam, shapes, rigid = projected_modes(
            m_s,
            c_s + spin_speed_rad_s * g_s,
            k0_s + spin_speed_rad_s**2 * k2_s,
            n_modes,
            conservative,
        )
    else:
        found = krylov_modes(
            ScaledSystem(
                weights=w,
                mass=scaled[0],
                damping=scaled[1],
                gyroscopic_per_rad_s=scaled[2],
                stiffness=scaled[3],
                stiffness_per_rad_s2=scaled[4],
            ),
            spin_speed_rad_s,
            n_modes,
        )
        keep = found.eigenvalues.imag > 0
        lam, shapes, rigid = found.eigenvalues[keep], found.shapes[:, keep], found.rigid_shapes
    lam, shapes = lam[:n_modes], shapes[:, :n_modes]
    return lam, shapes / w[:, None], rigid / w[:, None]


def disk_whirl_half(dec: HarmonicDecomposition, index: int) -> WhirlHalf | None:
    """The whirl half of single-disk block ``index`` (harmonic 1 <= k < n/2: its (cos_k,
    sin_k) parts of every ring-kind group are the quarter-turn pairs, eq. S.21), made on first
    use and kept in ``dec.whirl_halves``; None if the block does not commute with the turn."""
    block = dec.blocks[index]
    if block.whirl is not None:
        return block.whirl
    twin = block.twin
    if twin in dec.whirl_halves:
        return dec.whirl_halves[twin]
    half = None
    disk = dec.disks[block.disk] if block.disk >= 0 else None
    n = 0 if disk is None else disk.fourier.shape[0]
    if disk is not None and 1 <= block.harmonic and 2 * block.harmonic < n:
        where = np.full(dec.n_dofs, -1, dtype=np.int64)
        where[disk.coordinates.ravel()] = np.arange(disk.coordinates.size)
        local = where[block.coordinates]  # group * n + part of each coordinate
        if np.all(local >= 0):
            part = local % n
            position = {int(c): i for i, c in enumerate(local.tolist())}
            first = np.flatnonzero(part % 2 == 1)  # cos_k parts (2k - 1); sin_k is part + 1
            second = np.array([position.get(int(local[i]) + 1, -1) for i in first], np.int64)
            if len(first) and np.all(second >= 0):
                family = np.full(len(first), 2, dtype=np.int64)
                half = whirl_half(dec.blocks[twin].scaled, first, second, family)
    dec.whirl_halves[twin] = half
    return half


def solve_cyclic(
    system: SpinningSystem,
    spin_speed_rad_s: float,
    n_modes: int,
    decomposition: HarmonicDecomposition | None = None,
    *,
    lateral: LateralBasis | None = None,
    harmonic: bool = False,
) -> ModeSet:
    """Lowest ``n_modes`` modes at ``spin_speed_rad_s`` [rad/s] block by block (eqs. S.18-S.19).

    Parameters
    ----------
    system : the assembled model.
    spin_speed_rad_s : Omega [rad/s].
    n_modes : number of modes, rigid-body modes first.
    decomposition : ``harmonic_transformation(system)``, computed here if None (pass it when
        solving many speeds).
    lateral : a reduced basis of the lateral block (``train_lateral_basis``, eq. S.23); its
        modes are used only if certified at this speed (eqs. S.24-S.25), else the block is
        solved in full.

    Raises
    ------
    ValueError if the model has no harmonic decomposition.
    """
    dec = decomposition if decomposition is not None else harmonic_transformation(system)
    if dec is None:
        raise ValueError("solve_cyclic: the model has no cyclic disk block structure")
    with blas_threads(1):  # small dense blocks: one BLAS thread
        if lateral is not None:
            solved = _solve_blocks(dec, spin_speed_rad_s, n_modes, lateral)
            if solved is not None:
                return _assemble_modes(
                    system, dec, spin_speed_rad_s, n_modes, solved[0], solved[1], harmonic
                )
        solved = _solve_blocks(dec, spin_speed_rad_s, n_modes, None)
        assert solved is not None
        return _assemble_modes(
            system, dec, spin_speed_rad_s, n_modes, solved[0], solved[1], harmonic
        )


SMALL_BATCH_MAX_BLOCKS = 3
"""Most blocks of one batch of small blocks (eq. S.26): the cut-off nth, updated between
batches, then stops the blocks whose lower bound lies above it from being solved at all (the
example's sweep solved 10 disk harmonics a speed where 5 reach its 45 modes)."""


def _solve_blocks(dec, spin_speed_rad_s, n_modes, lateral, whole_half=False):
    """Modes of every block that can contribute (eq. S.19): (found, rigid), or None if the
    reduced lateral modes (eq. S.23) are not certified (eqs. S.24-S.25); ``whole_half``:
    large isotropic mixed blocks by their dense half (eq. S.21), as training asks."""
    members: dict[int, list[int]] = defaultdict(list)
    for i, block in enumerate(dec.blocks):
        members[block.twin].append(i)
    bound = {t: dec.blocks[t].lower_bound_hz(spin_speed_rad_s) for t in members}
    batched = {
        t: small_problem(dec, t) is not None and (lateral is None or t != lateral.block)
        for t in members
    }
    # by bound (eq. S.19); among equal bounds the blocks solved one by one first, so that the
    # small blocks after them form one batch (eq. S.26)
    kinds = sorted(members, key=lambda t: (bound[t], batched[t], t))
    found: list[tuple[NDArray[np.complex128], int, NDArray[np.complex128]]] = []
    rigid: list[tuple[int, NDArray[np.float64]]] = []
    frequencies: list[float] = []
    n_rigid = 0
    ritz, ritz_at = None, -1
    i = 0
    while i < len(kinds):
        t = kinds[i]
        need = n_modes - n_rigid
        if need <= 0:
            break
        nth = np.inf
        if len(frequencies) >= need:
            nth = np.partition(np.asarray(frequencies), need - 1)[need - 1]
            if bound[t] > nth:
                break
        block = dec.blocks[t]
        solved: list[tuple[int, tuple]] = []
        if batched[t]:
            # the blocks always solved (bound -inf) form a batch of their own, so that the
            # cut-off nth is known before the disk blocks are chosen by their bounds
            # and a batch holds one stack (eq. S.26), so that nth is updated between stacks
            ceiling = -np.inf if bound[t] == -np.inf else nth
            key = stack_key(dec, t)
            batch = []
            while (
                i < len(kinds)
                and batched[kinds[i]]
                and bound[kinds[i]] <= ceiling
                and stack_key(dec, kinds[i]) == key
                and len(batch) < SMALL_BATCH_MAX_BLOCKS
            ):
                batch.append(kinds[i])
                i += 1
            modes = solve_small_blocks(dec, batch, spin_speed_rad_s, n_modes)
            for u in batch:
                if u not in modes:  # not definite: one by one
                    modes[u] = _block_modes(
                        dec.blocks[u], spin_speed_rad_s, n_modes, dec.blocks[u].conservative
                    )
                solved.append((u, modes[u]))
        elif lateral is not None and t == lateral.block:
            i += 1
            ritz = reduced_lateral_modes(lateral, spin_speed_rad_s)
            limit = 2.0 * np.pi * RIGID_BODY_FREQUENCY_HZ
            if ritz is None or ritz.omega_rad_s[0] < limit:
                return None
            ritz_at = len(found)
            shapes = ritz.shapes / block.weights[:, None]
            no_rigid = np.zeros((block.size, 0))
            solved.append((t, ((1j * ritz.omega_rad_s).astype(complex), shapes, no_rigid)))
        else:
            i += 1
            half = disk_whirl_half(dec, t) if block.disk >= 0 and block.conservative else None
            modes_t = _block_modes(
                block, spin_speed_rad_s, n_modes, block.conservative, half, whole_half
            )
            solved.append((t, modes_t))
        for u, (lam, shapes, phi) in solved:
            for b in members[u]:
                found.append((lam, b, shapes))
                frequencies.extend((lam.imag / (2.0 * np.pi)).tolist())
                if phi.shape[1]:
                    rigid.append((b, phi))
                    n_rigid += phi.shape[1]
    if lateral is not None:
        need = n_modes - n_rigid
        if ritz is None or need <= 0 or len(frequencies) < need:
            return None
        cutoff_hz = float(np.partition(np.asarray(frequencies), need - 1)[need - 1])
        k = certified_count(lateral, spin_speed_rad_s, ritz, cutoff_hz)
        if k is None:
            return None
        lam, b, shapes = found[ritz_at]
        found[ritz_at] = (lam[:k], b, shapes[:, :k])
    return found, rigid


def train_lateral_basis(
    system: SpinningSystem,
    decomposition: HarmonicDecomposition,
    spin_speeds_rad_s: Sequence[float],
    n_modes: int,
    harmonic: bool = False,
) -> tuple[LateralBasis | None, dict[int, ModeSet]]:
    """Reduced basis of the lateral block for a sweep (eq. S.23) and the full solves made
    for it.

    The speeds at ``TRAINING_POSITIONS`` of the sorted sweep are solved in full
    (``solve_cyclic``); their global cut-offs fix how many lateral half-shapes each
    contributes. Returns (basis or None, {index into spin_speeds_rad_s: ModeSet}) so that the
    sweep reuses the training solves (in harmonic coordinates if ``harmonic``); None if the
    sweep has fewer than ``LATERAL_BASIS_MIN_SPEEDS`` speeds or no isotropic conservative
    lateral block.
    """
    speeds = np.asarray(spin_speeds_rad_s, dtype=float)
    index = lateral_block_index(decomposition)
    if len(speeds) < LATERAL_BASIS_MIN_SPEEDS or index is None:
        return None, {}
    order = np.argsort(speeds, kind="stable")
    picks = sorted({int(order[round(p * (len(speeds) - 1))]) for p in TRAINING_POSITIONS})
    solved, training = {}, []
    weights = decomposition.blocks[index].weights

    with blas_threads(1):
        for i in picks:
            blocks = _solve_blocks(decomposition, speeds[i], n_modes, None, whole_half=True)
            assert blocks is not None
            solved[i] = _assemble_modes(
                system, decomposition, speeds[i], n_modes, blocks[0], blocks[1], harmonic
            )
            lam, shapes = next((lam, x) for lam, b, x in blocks[0] if b == index)
            cutoff_hz = float(solved[i].frequencies_hz[-1])
            training.append((speeds[i], lam.imag, shapes * weights[:, None], cutoff_hz))
        basis = build_lateral_basis(decomposition, training)
    return basis, solved


def _assemble_modes(
    system, dec, spin_speed_rad_s, n_modes, found, rigid, harmonic=False
) -> ModeSet:
    """Keep the lowest modes over all blocks, finalize them on the pencil of their blocks
    (eq. S.34; each twin block's copies once, eq. S.35), map them back q = Q y (eq. S.16)
    unless ``harmonic`` (then they stay in y)."""
    n_rigid = sum(phi.shape[1] for _, phi in rigid)
    lam_all = np.concatenate([lam for lam, _, _ in found]) if found else np.zeros(0, complex)
    owner = np.concatenate([np.full(len(lam), i) for i, (lam, _, _) in enumerate(found)])
    column = np.concatenate([np.arange(len(lam)) for lam, _, _ in found])
    chosen = np.argsort(lam_all.imag, kind="stable")[: max(n_modes - n_rigid, 0)]
    owners = np.unique(owner[chosen])
    blocks = tuple(sorted({found[i][1] for i in owners.tolist()} | {b for b, _ in rigid}))
    pencil, first, basis = harmonic_pencil(system, dec, blocks)
    copies = _twin_copies(found, owner, column, chosen, first) if pencil.is_conservative else None
    solved = chosen if copies is None else chosen[copies[0] == np.arange(len(chosen))]
    shapes = np.zeros((pencil.n_dofs, len(solved)), dtype=complex)
    for i in np.unique(owner[solved]):
        sel = np.flatnonzero(owner[solved] == i)
        _, b, local = found[i]
        shapes[first[b] : first[b] + local.shape[0], sel] = local[:, column[solved[sel]]]
    rigid_shapes = np.zeros((pencil.n_dofs, n_rigid))
    col = 0
    for b, phi in rigid:
        rigid_shapes[first[b] : first[b] + phi.shape[0], col : col + phi.shape[1]] = phi
        col += phi.shape[1]
    modes = finalize_modes(
        pencil,
        spin_speed_rad_s,
        lam_all[solved],
        shapes,
        n_modes if copies is None else None,
        solver="cyclic",
        rigid_shapes=rigid_shapes,
    )
    if copies is not None:
        modes = with_twin_copies(modes, lam_all[chosen], *copies)
    in_y = replace(modes, coordinates=HarmonicRows(blocks, pencil.coordinates))
    return in_y if harmonic else full_modes(system, in_y)


def _twin_copies(found, owner, column, chosen, first):
    """(representative, row shift, block rows) of ``twin_copies.with_twin_copies`` for the
    ``chosen`` columns, or None if none is a copy of another: a column is a copy where its
    block's entry of ``found`` holds the same arrays as an earlier entry (its twin, eq.
    S.35), whose same column is then chosen too (equal eigenvalues, sorted stably)."""
    source = np.arange(len(found))
    seen: dict[int, int] = {}
    for i, (_, _, local) in enumerate(found):
        source[i] = seen.setdefault(id(local), i)
    entries = owner[chosen]
    if np.all(source[entries] == entries):
        return None
    offsets = np.cumsum([0, *(len(lam) for lam, _, _ in found)])
    position = np.full(offsets[-1], -1, dtype=np.int64)
    position[chosen] = np.arange(len(chosen))
    representative = position[offsets[source[entries]] + column[chosen]]
    if np.any(representative < 0):
        return None
    block_of = np.array([first.get(b, -1) for _, b, _ in found], dtype=np.int64)
    size_of = np.array([local.shape[0] for _, _, local in found], dtype=np.int64)
    row_shift = block_of[entries] - block_of[source[entries]]
    block_rows = np.stack([block_of[source[entries]], size_of[source[entries]]], axis=1)
    return representative, row_shift, block_rows


CYCLIC_PARALLEL_MIN_DOFS = 5000
"""Below this size the cyclic sweep runs its speeds in forked processes (the small blocks are
GIL-bound); above it in threads (eq. S.22), unless its modes stay in harmonic coordinates
(then they are small and processes are faster: scipy's LAPACK calls hold the GIL)."""


@dataclass(frozen=True)
class CyclicState:
    """Per-sweep state of the cyclic path: the decomposition, the lateral basis (eq. S.23) and
    the speeds solved in full while training it."""

    decomposition: HarmonicDecomposition
    lateral: LateralBasis | None
    trained: dict[float, ModeSet]


class CyclicSolver:
    """Registry entry ``cyclic``: the exact harmonic blocks of the cyclic disks (eqs.
    S.15-S.26)."""

    name = "cyclic"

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
