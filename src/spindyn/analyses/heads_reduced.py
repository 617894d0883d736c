"""The reduced path of models with heads: the full pencil projected on the head-free modes
and the heads' attachment modes at each speed (``heads_basis``, eq. H.7), solved densely,
refined by exact inverse iteration where the model is damped (``heads_refine``, eq. H.9), and
checked on the full pencil by the one certification (docs/heads.md, eqs. H.7-H.10).

At each speed the small problem is solved by the dense kernel (``solvers.kernel``, eqs. S.7,
S.11), every eigenpair lifted, x = W^-1 V y (eq. H.8), and finalized on the full pencil by
``spindyn.solvers.checks.finalize_modes``. Real eigenvalues (divergence past a critical speed,
eq. H.10) are kept as modes at 0 Hz with their own residuals and first-order error bounds.

``HeadsReducedSolver`` is a solver path (``spindyn.solvers.protocol``): the chain runner
(``solvers.sweep``) tries the heads' paths first (``HEAD_PATHS``), certifies their modes
and, for a speed they do not certify, goes on down the model's chain. Nothing here falls
back or certifies.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from spindyn.analyses.heads_basis import HeadsBasis, build_basis, head_parts
from spindyn.analyses.heads_refine import refine_exactly
from spindyn.infra.blas import blas_threads
from spindyn.infra.memo import remember
from spindyn.modeset import RIGID_BODY_LIMIT_RAD_S, ModeSet, signs_of
from spindyn.pencil import real_times
from spindyn.solvers.checks import error_bounds, finalize_modes
from spindyn.solvers.kernel import hermitian_modes, quadratic_triples, stiffness_null_space
from spindyn.solvers.protocol import NotApplicable, Parallelism, PerSpeedPath, Request
from spindyn.solvers.sweep import sweep_modes
from spindyn.system import SpinningSystem

NAME = "heads-reduced"
"""The path's name (``ModeSet.solver``, ``Attempt.solver``): the reduced basis, its modes
refined by exact inverse iteration on a damped model (eq. H.9)."""

BASIS_NAME = "heads-basis"
"""The reduced basis' modes as they are (eq. H.8): on a damped model the second path whose
agreement settles a mode that only the pessimistic residual bound of eq. S.28 rejects."""

DIVERGENCE_RELATIVE_IMAG = 1e-9
"""An eigenvalue with |Im| below this fraction of |lambda| is real (a divergence mode)."""


CONSERVATIVE_RESIDUAL = 8e-7
"""The modes of a conservative model are refined only if a scaled residual (eq. S.10) exceeds
this: its eigenvalue error is quadratic in the residual (eq. S.14)."""

GUARD_MODES = 2
"""Modes beyond those asked for that are solved and refined too (the window's edge moves)."""


def _wanted(lam: NDArray[np.complex128], n_wanted: int) -> NDArray[np.int64]:
    """The lowest ``n_wanted`` oscillatory eigenvalues (Im > 0) and the real ones (eq. H.10)
    below the highest of them, rigid-body zeros excluded."""
    limit = RIGID_BODY_LIMIT_RAD_S
    finite = np.isfinite(lam) & (np.abs(lam) >= limit)
    real = finite & (np.abs(lam.imag) <= DIVERGENCE_RELATIVE_IMAG * np.abs(lam))
    osc = np.flatnonzero(finite & ~real & (lam.imag > 0))
    osc = osc[np.argsort(lam[osc].imag, kind="stable")][:n_wanted]
    top = float(np.abs(lam[osc]).max(initial=np.inf)) if len(osc) >= n_wanted else np.inf
    real_kept = np.flatnonzero(real & (np.abs(lam) <= top))
    return np.concatenate([real_kept, osc])


def basis_modes(
    spin_speed_rad_s: float,
    model: HeadsBasis,
    n_wanted: int,
    free_modes: ModeSet | None = None,
) -> tuple[NDArray[np.complex128], NDArray[np.complex128], NDArray[np.complex128] | None]:
    """The wanted eigenvalues of the pencil projected on V(Omega) (eqs. H.7, H.8), their right
    and left eigenvectors lifted to q (x = W^-1 V y; the left ones alike, since
    P_hat = W^-1 P W^-1): the Hermitian form of eq. S.7 where the model is conservative with
    K > 0 (left = right, None), else every eigenpair of the inverted state matrix (eq. S.11)."""
    basis, (mass, vel, stiff) = model.at(spin_speed_rad_s, free_modes)
    limit = RIGID_BODY_LIMIT_RAD_S
    lift = basis / model.weights[:, None]
    if model.conservative:
        found = hermitian_modes(mass, 0.5 * (vel - vel.T), stiff, min(n_wanted, len(mass)))
        if found is not None and 1.0 / found[0][0] >= limit:
            return np.asarray(1j / found[0], dtype=complex), lift @ found[1], None
    lam, right, left = quadratic_triples(mass, vel, stiff, -limit)
    keep = _wanted(lam, n_wanted)
    return lam[keep], lift @ right[:, keep], lift @ left[:, keep]


def reduced_modes(
    system: SpinningSystem,
    spin_speed_rad_s: float,
    model: HeadsBasis,
    n_modes: int,
    refine: bool = True,
    free_modes: ModeSet | None = None,
) -> ModeSet:
    """The lowest ``n_modes`` modes at one speed (eqs. H.8-H.10): from the reduced basis, on a
    damped model refined by exact inverse iteration if ``refine`` (eq. H.9), checked on the
    full pencil by ``finalize_modes``; divergence modes (real eigenvalues) after the
    rigid-body modes, at 0 Hz (eq. H.10)."""
    found = basis_modes(spin_speed_rad_s, model, n_modes + GUARD_MODES, free_modes)
    if refine:
        found = refined(system, spin_speed_rad_s, model, found)
    return lifted_modes(system, spin_speed_rad_s, model, n_modes, found, refine, free_modes)


Eigenpairs = tuple[NDArray[np.complex128], NDArray[np.complex128], NDArray[np.complex128] | None]
"""Eigenvalues, right and left eigenvectors (None: conservative, y = x) in q."""


def refined(
    system: SpinningSystem, spin_speed_rad_s: float, model: HeadsBasis, found: Eigenpairs
) -> Eigenpairs:
    """The reduced basis' eigenpairs of a damped model refined by exact inverse iteration
    (eq. H.9: the first-order error bound of eq. S.28 needs residuals near rounding); those of
    a conservative model as they are (its bound is quadratic in the residual)."""
    lam, x, y = found
    if model.exact is None or not len(lam):
        return found
    if y is None:  # conservative: y = x, and the bound is quadratic in the residual
        if float(system.residual(spin_speed_rad_s, lam, x).max()) <= CONSERVATIVE_RESIDUAL:
            return found
        lam, x, _ = refine_exactly(system, model.exact, spin_speed_rad_s, lam, x, x)
        return lam, x, None
    return refine_exactly(system, model.exact, spin_speed_rad_s, lam, x, y)


def lifted_modes(
    system: SpinningSystem,
    spin_speed_rad_s: float,
    model: HeadsBasis,
    n_modes: int,
    found: Eigenpairs,
    refine: bool,
    free_modes: ModeSet | None = None,
) -> ModeSet:
    """The ModeSet of eigenpairs in q (``finalize_modes``; divergence modes, eq. H.10);
    ``free_modes``: the head-free modes the basis was made of at this speed (solved again if
    None)."""
    lam, x, y = found
    # rigid-body modes only where the head-free model has them (a free model): the heads add
    # springs to ground, never a mechanism; a near-zero eigenvalue of a supported model is a
    # mode passing through a divergence boundary, below the rigid-body limit of eq. S.4, and
    # left out as every path leaves it out
    rigid = np.zeros((system.n_dofs, 0))
    if model.free_rigid:
        basis, (mass, _, stiff) = model.at(spin_speed_rad_s, free_modes)
        rigid = (basis / model.weights[:, None]) @ stiffness_null_space(stiff, mass)
    name = NAME if refine or y is None else BASIS_NAME
    real = np.abs(lam.imag) <= DIVERGENCE_RELATIVE_IMAG * np.abs(lam)
    modes = finalize_modes(
        system,
        spin_speed_rad_s,
        lam[~real],
        x[:, ~real],
        n_modes,
        name,
        rigid_shapes=rigid,
        left_shapes=None if y is None or model.conservative else y[:, ~real],
    )
    if not real.any():
        return modes
    return with_divergence(system, modes, lam[real].real, x[:, real].real)


def with_divergence(
    system: SpinningSystem,
    modes: ModeSet,
    eigenvalues: NDArray[np.float64],
    shapes: NDArray[np.float64],
) -> ModeSet:
    """``modes`` with the real eigenpairs (eigenvalues [1/s], shapes) added after the rigid-body
    modes (eq. H.10): normalised to x^T M x = 1, their residuals on the full pencil (eq. S.10),
    left eigenvectors by inverse iteration and first-order error bounds (eqs. S.28-S.29)."""
    if not len(eigenvalues):
        return modes
    w = float(modes.spin_speed_rad_s)
    lam = np.asarray(eigenvalues, dtype=complex)
    x = np.asarray(shapes, dtype=complex)
    x = x / np.sqrt(np.real(np.einsum("ij,ij->j", x.conj(), real_times(system.mass, x))))
    x = x * np.sign(x[np.argmax(np.abs(x), axis=0), np.arange(x.shape[1])].real)
    mass_x, vel, stiff = system.products(w, x)
    residuals = system.residual(w, lam, x)
    left = system.left_eigenvectors(w, lam, x)
    rounding, from_residual = error_bounds(
        system, w, lam, x, residuals, left, conservative=False, products=(mass_x, vel, stiff)
    )
    n_rigid = int(modes.is_rigid_body.sum())
    order = np.argsort(np.abs(lam), kind="stable")

    def merged(a: Any, b: Any, axis: int = 0) -> Any:
        if a is None:
            return None
        cut = [slice(None)] * np.ndim(a)
        head, tail = list(cut), list(cut)
        head[axis], tail[axis] = slice(0, n_rigid), slice(n_rigid, None)
        return np.concatenate([a[tuple(head)], b, a[tuple(tail)]], axis=axis)

    return replace(
        modes,
        eigenvalues=merged(modes.eigenvalues, lam[order]),
        shapes=merged(modes.shapes, x[:, order], 1),
        residuals=merged(modes.residuals, residuals[order]),
        is_rigid_body=merged(modes.is_rigid_body, np.zeros(len(lam), dtype=bool)),
        left_shapes=merged(modes.left_shapes, left[:, order], 1),
        error_bounds=merged(modes.error_bounds, (rounding + from_residual)[order]),
        rounding_bounds=merged(modes.rounding_bounds, rounding[order]),
        mass_shapes=merged(modes.mass_shapes, mass_x[:, order], 1),
        velocity_shapes=merged(modes.velocity_shapes, vel[:, order], 1),
        energy_signs=merged(
            modes.energy_signs,
            signs_of(lam, x, mass_x, vel, np.zeros(len(lam), dtype=bool))[order],
        ),
        complete_below_hz=math.nan,
    )


@dataclass(frozen=True)
class HeadsState:
    """What the heads' paths keep for a sweep: the reduced basis (eq. H.7, made once per
    system and number of modes) and the head-free model's certified modes at the sweep's
    speeds (one sweep of its chain)."""

    basis: HeadsBasis
    free_modes: dict[float, ModeSet]


class HeadsReducedSolver(PerSpeedPath):
    """Solver path ``heads-reduced`` (eqs. H.7-H.10), applicable to models with heads; with
    ``refine=False`` the path ``heads-basis`` (the reduced basis' modes unrefined: on a damped
    model the second path whose agreement settles a mode that only the pessimistic residual
    bound of eq. S.28 rejects). Both go before a chain (``HEAD_PATHS``, ``sweep_modes(...,
    first=HEAD_PATHS)``); the chain runner falls back from them. Its speeds are independent
    given the basis: a sweep shares them out to forked processes (many small dense problems,
    GIL-bound as the cyclic blocks are; the runner gives each one BLAS thread)."""

    def __init__(self, refine: bool = True) -> None:
        self.refine = refine
        self.name = NAME if refine else BASIS_NAME

    def parallelism(self, system: SpinningSystem, request: Request | None = None) -> Parallelism:
        return "processes"

    def prepare(
        self,
        system: SpinningSystem,
        spin_speeds_rad_s: list[float],
        request: Request,
        n_workers: int = 1,
    ) -> HeadsState | NotApplicable:
        if not head_parts(system):
            return NotApplicable("the model has no heads")
        if system.speed_terms:
            return NotApplicable("speed-dependent bearing terms are not projected")
        with blas_threads(1):
            basis = remember(
                system.memo,
                ("heads-basis", request.n_modes),
                lambda: build_basis(system, request.n_modes),
            )
            free = basis.head_free_modes(list(spin_speeds_rad_s), n_workers)
        return HeadsState(basis, dict(zip(spin_speeds_rad_s, free, strict=True)))

    def solve(
        self, system: SpinningSystem, spin_speed_rad_s: float, request: Request, state: HeadsState
    ) -> ModeSet:
        return reduced_modes(
            system,
            spin_speed_rad_s,
            state.basis,
            request.n_modes,
            self.refine,
            state.free_modes.get(spin_speed_rad_s),
        )


HEAD_PATHS = (HeadsReducedSolver(), HeadsReducedSolver(refine=False))
"""The heads' paths, tried before a chain's (``sweep_modes(..., first=HEAD_PATHS)``)."""


def paths_before(system: SpinningSystem, solver: str) -> tuple[HeadsReducedSolver, ...]:
    """The analyses' own paths to try before the chain ``solver`` on ``system``: the heads'
    where it has heads and the chain is ``auto`` (the fastest applicable; a named chain is
    the user's choice), else none."""
    return HEAD_PATHS if solver == "auto" and head_parts(system) else ()


def sweep_head_modes(
    system: SpinningSystem,
    spin_speeds_rad_s: Sequence[float],
    n_modes: int,
    solver: str = "auto",
    *,
    n_workers: int = 1,
    progress: Callable[[int, int], None] | None = None,
) -> list[ModeSet]:
    """Certified modes at every speed [rad/s]: the heads' paths first (eqs. H.7-H.10), then
    the chain ``solver`` for a speed they do not certify (``sweep_modes``, the one chain
    runner; every ModeSet records the paths tried, ``ModeSet.attempts``). A model without
    heads goes to the chain directly."""
    return sweep_modes(
        system,
        spin_speeds_rad_s,
        n_modes,
        solver,
        n_workers=n_workers,
        progress=progress,
        first=HEAD_PATHS,
    )
