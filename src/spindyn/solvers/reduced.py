"""Speed-parametric reduced bases (docs/theory.md, eqs. S.12, S.23-S.25): a pencil projected on
the span of modes computed in full at a few training speeds, its modes at every other speed
checked on the pencil it came from.

Because the pencil is affine in the speed, the projection is made once (eq. S.12), and each
speed costs one small dense solve by the kernel. The same strategy serves the whole model (the
``reduced`` path below: Krylov solves at the lowest and highest speed, greedy enrichment at the
worst speed) and the isotropic lateral block of a cyclic sweep (``spindyn.solvers.cyclic``:
its whirl half, trained by full block solves, every Ritz mode checked by its residual on the
full half and by an inertia count that no mode below the cut-off is missing, eq. S.24).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from spindyn.infra.blas import blas_threads
from spindyn.infra.errors import SolverError
from spindyn.modeset import ModeSet
from spindyn.pencil import ParametricPencil, dense
from spindyn.solvers.checks import certify, finalize_modes
from spindyn.solvers.kernel import dense_modes, hermitian_modes, negative_eigenvalues
from spindyn.solvers.protocol import NotApplicable, Parallelism, Request
from spindyn.solvers.sparse import KrylovModes, krylov_modes
from spindyn.system import SpinningSystem

SINGULAR_CUTOFF = 1e-13
"""Snapshot directions with singular value below this fraction of the largest are dropped."""


@dataclass(frozen=True)
class ReducedBasis:
    """A pencil and its projection on an orthonormal basis V of snapshots (eq. S.12).

    Attributes
    ----------
    full : the pencil the snapshots live in (the Jacobi-scaled model, or the whirl half of a
        scaled block).
    reduced : ``full.project(V)``; ``reduced.basis`` is V.
    """

    full: ParametricPencil
    reduced: ParametricPencil

    @classmethod
    def spanning(cls, full: ParametricPencil, snapshots: NDArray[Any]) -> ReducedBasis:
        """The basis of the span of ``snapshots`` (columns; rank-revealing SVD)."""
        norms = np.linalg.norm(snapshots, axis=0)
        cols = snapshots[:, norms > 0] / norms[norms > 0]
        u, s, _ = np.linalg.svd(cols, full_matrices=False)
        return cls(full, full.project(u[:, s > SINGULAR_CUTOFF * s[0]]))

    def enriched(self, snapshots: NDArray[Any]) -> ReducedBasis:
        """The basis with ``snapshots`` added."""
        return ReducedBasis.spanning(self.full, np.hstack([self.reduced.basis, snapshots]))

    @property
    def size(self) -> int:
        return self.reduced.n_dofs

    def modes(
        self, spin_speed_rad_s: float, n_modes: int, conservative: bool
    ) -> tuple[NDArray[np.complex128], NDArray[np.complex128], NDArray[np.float64]]:
        """The Ritz modes at one speed (kernel, eq. S.12): (lambda, shapes in ``full``'s
        coordinates, rigid-body shapes)."""
        m_r, d_r, k_r = self.reduced.at(spin_speed_rad_s)
        lam, y, rigid = dense_modes(m_r, d_r, k_r, n_modes, conservative)
        v = self.reduced.basis
        return lam, v @ y, v @ rigid

    def half_modes(
        self, spin_speed_rad_s: float
    ) -> tuple[NDArray[np.float64], NDArray[np.complex128]] | None:
        """Every Ritz pair of a projected whirl half (eqs. S.7, S.21): signed omega [rad/s]
        (< 0: backward) by ascending |omega|, and unit shapes in ``full``'s coordinates;
        None if the projected M or K is not positive definite."""
        mass, gyro, stiffness = self.reduced.at(spin_speed_rad_s)
        found = hermitian_modes(mass, gyro, stiffness, 2 * self.size, both_signs=True)
        if found is None:
            return None
        mu, c = found
        c = c / np.linalg.norm(c, axis=0)
        return 1.0 / mu, self.reduced.basis @ c


def count_below(half: ParametricPencil, spin_speed_rad_s: float, omega_c_rad_s: float) -> int:
    """Number of modes of a conservative whirl half with |omega| < omega_c (eq. S.24):
    neg P(omega_c) + neg P(-omega_c), P(w) = K(Omega) - w^2 M + i w G(Omega) (Hermitian), by
    the inertia of its Bunch-Kaufman LDL^H factorisation (Sylvester's law)."""
    mass, gyro, stiff = (dense(a) for a in half.at(spin_speed_rad_s))
    total = 0
    for w in (omega_c_rad_s, -omega_c_rad_s):
        p = stiff - w**2 * mass + 1j * w * gyro
        total += negative_eigenvalues(0.5 * (p + p.conj().T))
    return total


GUARD_MODES = 6
"""Modes beyond ``n_modes`` kept from every training solve of the ``reduced`` path."""

MAX_ENRICHMENTS = 6
"""Greedy enrichment rounds before the remaining speeds are left to the next path."""

MIN_SPEEDS = 3
"""The ``reduced`` path pays from this many speeds on (two of them are training solves)."""


def _snapshots(found: KrylovModes) -> NDArray[np.float64]:
    lam, shapes, rigid = found
    return np.hstack([shapes.real, shapes.imag, rigid])


def _mode_set(
    system: SpinningSystem, w: float, found: KrylovModes, n_modes: int, solver: str
) -> ModeSet:
    lam, shapes, rigid = found
    back = system.scaled().basis
    return finalize_modes(
        system, w, lam, back @ shapes, n_modes, solver=solver, rigid_shapes=back @ rigid
    )


def sweep_reduced(
    system: SpinningSystem,
    spin_speeds_rad_s: Sequence[float],
    n_modes: int,
    *,
    training_speeds_rad_s: Sequence[float] | None = None,
    max_enrichments: int = MAX_ENRICHMENTS,
) -> dict[int, ModeSet | str]:
    """The certified modes of each speed by the reduced basis of the whole model (eq. S.12),
    or why not: {index of the speed: ModeSet or reason}.

    The ``training_speeds_rad_s`` (default: the lowest and highest) are solved in full
    (Krylov, eqs. S.8-S.9) and train the basis; every other speed's Ritz modes are kept where
    they pass the one certification (``checks.certify``); while some fail, the worst is solved
    in full and its modes enrich the basis, at most ``max_enrichments`` times.
    """
    speeds = [float(w) for w in spin_speeds_rad_s]
    scaled = system.scaled()
    conservative = system.is_conservative
    n_train = min(n_modes + GUARD_MODES, system.n_dofs // 2)
    out: dict[int, ModeSet | str] = {}
    with blas_threads(1):
        train = sorted(
            {min(speeds), max(speeds)}
            if training_speeds_rad_s is None
            else {float(w) for w in training_speeds_rad_s}
        )
        trained = [krylov_modes(scaled, w, n_train) for w in train]
        for w, found in zip(train, trained, strict=True):
            for i, s in enumerate(speeds):
                if s == w and i not in out:
                    out[i] = _mode_set(system, w, found, n_modes, "sparse")
        basis = ReducedBasis.spanning(scaled, np.hstack([_snapshots(f) for f in trained]))
        pending = [i for i in range(len(speeds)) if i not in out]
        for round_ in range(max_enrichments + 1):
            failed: list[tuple[float, int]] = []
            for i in pending:
                modes = _mode_set(
                    system,
                    speeds[i],
                    basis.modes(speeds[i], n_modes, conservative),
                    n_modes,
                    "reduced",
                )
                verdict = certify(modes)
                if verdict.ok:
                    out[i] = modes
                else:
                    failed.append((float(np.max(modes.residuals, initial=np.inf)), i))
                    out[i] = f"not certified on the reduced basis: {verdict.reason}"
            pending = [i for _, i in failed]
            if not failed or round_ == max_enrichments:
                break
            worst = max(failed, key=lambda f: (f[0], -f[1]))[1]
            found = krylov_modes(scaled, speeds[worst], n_train)
            out[worst] = _mode_set(system, speeds[worst], found, n_modes, "sparse")
            basis = basis.enriched(_snapshots(found))
            pending.remove(worst)
    return out


class ReducedSolver:
    """Registry entry ``reduced``: a speed-parametric reduced basis of the whole model for a
    sweep (eq. S.12); a speed whose Ritz modes fail the certification goes on down the chain."""

    name = "reduced"

    def parallelism(self, system: SpinningSystem, request: Request | None = None) -> Parallelism:
        return "sweep"

    def prepare(
        self,
        system: SpinningSystem,
        spin_speeds_rad_s: list[float],
        request: Request,
        n_workers: int = 1,
    ) -> dict[float, ModeSet | str] | NotApplicable:
        if len(spin_speeds_rad_s) < MIN_SPEEDS:
            return NotApplicable(f"fewer than {MIN_SPEEDS} speeds")
        if system.speed_terms:
            return NotApplicable("speed-dependent bearing terms are not projected")
        if system.n_dofs < 2 * request.n_modes + 2:
            return NotApplicable(f"{system.n_dofs} DOF is too few for a reduced basis")
        try:
            found = sweep_reduced(system, spin_speeds_rad_s, request.n_modes)
        except SolverError as exc:
            return NotApplicable(f"training failed: {exc}")
        return {spin_speeds_rad_s[i]: value for i, value in found.items()}

    def solve(
        self,
        system: SpinningSystem,
        spin_speed_rad_s: float,
        request: Request,
        state: dict[float, ModeSet | str],
    ) -> ModeSet:
        found = state[spin_speed_rad_s]
        if isinstance(found, str):
            raise SolverError(f"reduced: {found}")
        return found
