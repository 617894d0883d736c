"""The ``sparse`` path: block shift-invert Krylov on the linearisation, then the pencil
projected on the displacement parts of the Krylov vectors (docs/theory.md, eqs. S.8-S.9).

The companion linearisation of (lambda^2 M + lambda D + K) x = 0 (eq. S.3) with a real shift
sigma is inverted with one sparse LU of Q(sigma) = K + sigma D + sigma^2 M (eq. S.8):

    S [w1; w2] = [x'; x' sigma + w1],   x' = -Q(sigma)^-1 (M w2 + (D + sigma M) w1),

whose dominant eigenvalues 1/(lambda - sigma) are the modes nearest sigma (the lowest ones for
a small real sigma). A block of ``block_size`` vectors is iterated so that modes of multiplicity
up to ``block_size`` (identical disks, n >= 1 disk modes at Omega = 0) are all found. The
displacement parts of the Krylov vectors span a real basis V; the pencil is projected on it,
V^T P V (eq. S.9, ``ParametricPencil.project``), which keeps the gyroscopic structure, and
solved by the dense kernel. Everything is done on the Jacobi-scaled pencil (eq. S.10).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from spindyn.infra.errors import SolverError
from spindyn.modeset import ModeSet
from spindyn.pencil import ParametricPencil
from spindyn.solvers.checks import finalize_modes
from spindyn.solvers.kernel import dense_modes
from spindyn.solvers.protocol import NotApplicable, PerSpeedPath, Request
from spindyn.system import SpinningSystem

SHIFT_RAD_S = 2.0 * np.pi * 0.5
"""|sigma| of the real shift sigma = -|sigma| [rad/s]: small, so the lowest modes come first,
and non-zero, so that Q(sigma) is regular for unsupported models (rigid-body modes)."""

BLOCK_SIZE = 8
"""Krylov block width: the largest mode multiplicity found reliably (3 identical disks: 6)."""

CONVERGED_RESIDUAL = 1e-8
"""The iteration stops when every wanted mode has this scaled residual (eq. S.10)."""

START_SEED = 20020101
"""Seed of the fixed start block: results are identical from run to run."""

_ORTH_DROP = 1e-10
"""A new direction is dropped if orthogonalisation leaves less than this fraction of it."""

KrylovModes = tuple[NDArray[np.complex128], NDArray[np.complex128], NDArray[np.float64]]
"""(lambda Im > 0 ascending, shapes (n, k), rigid-body shapes (n, r)), scaled coordinates."""


def _orthonormal_extension(
    basis: NDArray[np.float64], size: int, block: NDArray[np.float64]
) -> NDArray[np.float64]:
    """The part of ``block`` not in the first ``size`` columns of ``basis``, orthonormal
    (twice classical Gram-Schmidt, then a rank-revealing SVD)."""
    v = basis[:, :size]
    norms = np.linalg.norm(block, axis=0)
    new = block[:, norms > 0] / norms[norms > 0]
    for _ in range(2):
        new = new - v @ (v.T @ new)
    u, s, _ = np.linalg.svd(new, full_matrices=False)
    scale = s[0] if s.size and s[0] > 0 else 1.0
    new = u[:, : int(np.sum(s > _ORTH_DROP * scale))]
    for _ in range(2):
        new = new - v @ (v.T @ new)
    return np.linalg.qr(new)[0]


def krylov_modes(
    scaled: ParametricPencil,
    spin_speed_rad_s: float,
    n_modes: int,
    *,
    start: NDArray[np.float64] | None = None,
    block_size: int = BLOCK_SIZE,
    tolerance: float = CONVERGED_RESIDUAL,
    max_basis: int | None = None,
) -> KrylovModes:
    """The lowest ``n_modes`` modes (rigid-body modes included) at one speed (eqs. S.8-S.9).

    Parameters
    ----------
    scaled : the Jacobi-scaled pencil (``ParametricPencil.scaled``); shapes are returned in
        its coordinates.
    spin_speed_rad_s : Omega [rad/s].
    n_modes : number of modes that must reach ``tolerance`` (rigid-body modes count).
    start : (n, p) real start vectors (e.g. real and imaginary parts of nearby modes); the
        fixed-seed block is used if None.
    block_size : Krylov block width (largest multiplicity handled).
    tolerance : scaled residual (eq. S.10) required of every wanted mode.
    max_basis : cap on the basis dimension (default min(n, 12 n_modes + 10 block_size)).

    Raises
    ------
    SolverError if the modes do not converge within ``max_basis`` vectors.
    """
    n = scaled.n_dofs
    mass, velocity, stiffness = scaled.at(spin_speed_rad_s)
    sigma = -SHIFT_RAD_S
    try:
        lu = spla.splu(sp.csc_matrix(stiffness + sigma * velocity + sigma**2 * mass))
    except RuntimeError as exc:  # SuperLU: "Factor is exactly singular"
        raise SolverError(f"sparse: Q(sigma) = K + sigma D + sigma^2 M: {exc}") from None
    vel_shifted = sp.csr_matrix(velocity + sigma * mass)
    norm_m, norm_k = float(spla.norm(mass, 1)), float(spla.norm(stiffness, 1))
    # scale of the velocity half so both halves of z have comparable norms
    omega_scale = np.sqrt(norm_k / norm_m) if norm_m > 0 and norm_k > 0 else 1.0
    conservative = scaled.is_conservative
    cap = min(n, max_basis or (12 * n_modes + 10 * block_size))
    basis = np.empty((n, cap))
    operators = (mass, velocity, stiffness)
    products = [np.empty((n, cap)) for _ in operators]  # A V
    projected = [np.empty((cap, cap)) for _ in operators]  # V^T A V, grown with V
    size = 0
    krylov = np.empty((2 * n, min(2 * n, cap + 2 * block_size)))
    n_krylov = 0
    if start is None:
        start = np.random.default_rng(START_SEED).standard_normal((n, block_size))
    block = np.vstack([start, np.zeros_like(start)])
    n_blocks = 0
    best: KrylovModes | None = None
    while n_krylov + 1 <= krylov.shape[1]:
        block = _orthonormal_extension(krylov, n_krylov, block)[:, : krylov.shape[1] - n_krylov]
        if block.shape[1] == 0:
            break
        krylov[:, n_krylov : n_krylov + block.shape[1]] = block
        n_krylov += block.shape[1]
        new = _orthonormal_extension(basis, size, block[:n])[:, : cap - size]
        end = size + new.shape[1]
        basis[:, size:end] = new
        for a, av, ar in zip(operators, products, projected, strict=True):
            av[:, size:end] = a @ new
            ar[:size, size:end] = basis[:, :size].T @ av[:, size:end]
            ar[size:end, :end] = new.T @ av[:, :end]
        size = end
        if size >= min(n, 2 * n_modes) and (n_blocks % 2 == 0 or size >= cap):
            v = basis[:, :size]
            m_r, d_r, k_r = (ar[:size, :size] for ar in projected)
            lam, y, rigid = dense_modes(m_r, d_r, k_r, n_modes + block_size, conservative)
            best = (lam, v @ y, v @ rigid)
            n_osc = max(n_modes - rigid.shape[1], 0)
            errors = np.concatenate(
                [
                    scaled.residual(spin_speed_rad_s, lam[:n_osc], best[1][:, :n_osc]),
                    scaled.residual(spin_speed_rad_s, np.zeros(rigid.shape[1]), best[2]),
                ]
            )
            if len(lam) >= n_osc and np.all(errors < tolerance):
                return best
            if size >= cap or n_krylov + block_size > krylov.shape[1]:
                break
        # next block: S applied to the last one (eq. S.8), velocity half scaled
        x_part, y_part = block[:n], block[n:] * omega_scale
        x_new = -lu.solve(np.asarray(mass @ y_part + vel_shifted @ x_part))
        block = np.vstack([x_new, (x_part + sigma * x_new) / omega_scale])
        n_blocks += 1
    if best is not None and size == n:
        return best  # the basis spans the whole space: the projection is exact
    raise SolverError(
        f"sparse: {n_modes} modes at {spin_speed_rad_s:.6g} rad/s did not reach the scaled "
        f"residual {tolerance:g} with {size} basis vectors"
    )


def solve_sparse(system: SpinningSystem, spin_speed_rad_s: float, n_modes: int) -> ModeSet:
    """Lowest ``n_modes`` modes at spin speed ``spin_speed_rad_s`` [rad/s] (eqs. S.8-S.9).

    Raises
    ------
    SolverError if the iteration does not converge (the solver chain then goes on).
    """
    scaled = system.scaled()
    lam, shapes, rigid = krylov_modes(scaled, spin_speed_rad_s, n_modes)
    return finalize_modes(
        system,
        spin_speed_rad_s,
        lam,
        scaled.basis @ shapes,
        n_modes,
        solver="sparse",
        rigid_shapes=scaled.basis @ rigid,
    )


class SparseSolver(PerSpeedPath):
    """Registry entry ``sparse``: block shift-invert Krylov at every speed (eqs. S.8-S.9)."""

    name = "sparse"

    def prepare(
        self,
        system: SpinningSystem,
        spin_speeds_rad_s: list[float],
        request: Request,
        n_workers: int = 1,
    ) -> NotApplicable | None:
        if system.n_dofs < 2 * request.n_modes + 2:
            return NotApplicable(f"{system.n_dofs} DOF is too few for a Krylov basis")
        return None

    def solve(
        self, system: SpinningSystem, spin_speed_rad_s: float, request: Request, state: Any
    ) -> ModeSet:
        return solve_sparse(system, spin_speed_rad_s, request.n_modes)
