"""Dense solvers: every eigenpair of the full model, for small models and as the reference.

``dense`` (default): in Jacobi-scaled coordinates (eq. S.10), the Hermitian-definite inverted
form of eq. S.7 where the model is conservative with K(Omega) > 0 (purely imaginary
eigenvalues, the lowest ones accurate relative to themselves however ill-conditioned M is),
else the inverted state matrix of eq. S.11 with, on a conservative model, the eigenvalues put
on the axis by the quadratic Rayleigh quotient (eq. S.31). ``dense-qr``: the paper's method
(section 5.1), QR on the state-space matrix

    A = [[0, I], [-M^-1 K, -M^-1 D]],  A z = lambda z,  z = [x; lambda x]   (eq. S.3),

kept as the reference it was; it loses the low modes of models with a wide spectrum (a light,
stiff part), which the certification (eq. S.28) then rejects.
Cubic in the model size: use them for small models and to verify the fast solvers.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np
import scipy.linalg as sla
from numpy.typing import NDArray

from spindyn.infra.errors import SolverError
from spindyn.modeset import ModeSet
from spindyn.pencil import dense
from spindyn.solvers.checks import finalize_modes
from spindyn.solvers.kernel import (
    dense_modes,
    rayleigh_on_axis,
    require_finite,
    stiffness_null_space,
)
from spindyn.solvers.protocol import NotApplicable, PerSpeedPath, Request
from spindyn.system import SpinningSystem

DENSE_MAX_DOFS = 4000
"""Largest model the dense solvers take: the 2n x 2n complex state matrix of 4000 DOF needs
~1 GB, its QR ~40 s on one core."""


def solve_dense(
    system: SpinningSystem, spin_speed_rad_s: float, n_modes: int | None = None
) -> ModeSet:
    """Lowest ``n_modes`` modes (all if None) at ``spin_speed_rad_s`` [rad/s], every eigenpair
    computed (eqs. S.7, S.11, S.31 in scaled coordinates)."""
    scaled = system.scaled()
    mass, vel, stiff = (dense(a) for a in scaled.at(spin_speed_rad_s))
    lam, shapes, rigid = dense_modes(mass, vel, stiff, system.n_dofs, system.is_conservative)
    lam, shapes = refine_modes(mass, vel, stiff, lam, shapes, system.is_conservative)
    n_found = rigid.shape[1] + len(lam)
    top = n_found if n_modes is None else min(n_modes, n_found)
    complete = (
        math.inf
        if top >= n_found
        else float(np.abs(lam[top - rigid.shape[1]].imag)) / (2.0 * np.pi)
    )
    return finalize_modes(
        system,
        spin_speed_rad_s,
        lam,
        scaled.basis @ shapes,
        n_modes,
        solver="dense",
        rigid_shapes=scaled.basis @ rigid,
        complete_below_hz=complete,
    )


REFINE_RESIDUAL = 1e-10
"""Modes of ``solve_dense`` whose scaled residual exceeds this are refined (eq. S.33)."""

REFINE_MAX_DOFS = 600
"""Refinement factorises P(lambda) once per mode: only up to this size."""


def refine_modes(
    mass: NDArray[np.float64],
    velocity: NDArray[np.float64],
    stiffness: NDArray[np.float64],
    eigenvalues: NDArray[np.complex128],
    shapes: NDArray[np.complex128],
    conservative: bool,
    steps: int = 2,
) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """Inverse iteration on the modes the inverted forms leave inaccurate (eq. S.33).

    The inverted forms of eqs. S.7/S.11 compute the lowest modes to full relative accuracy and
    the highest ones (a very stiff, light part's, at 1e12 Hz) only relative to the lowest.
    For each mode with a scaled residual above ``REFINE_RESIDUAL``: x <- P(lambda)^-1 P'(lambda)
    x, then lambda <- the Rayleigh quotient (quadratic, eq. S.31, on a conservative problem;
    a Newton step lambda - x^H P x / x^H P' x otherwise); ``steps`` times. Matrices are the
    Jacobi-scaled ones, so the residual is that of eq. S.10.
    """
    lam, x = np.array(eigenvalues, dtype=complex), np.array(shapes, dtype=complex)
    if mass.shape[0] > REFINE_MAX_DOFS or lam.size == 0:
        return lam, x

    def residual(k: int) -> float:
        r = (lam[k] ** 2 * mass + lam[k] * velocity + stiffness) @ x[:, k]
        return float(np.linalg.norm(r)) / max(float(np.linalg.norm(x[:, k])), 1e-300)

    gyro = 0.5 * (velocity - velocity.T)
    for k in range(lam.size):
        for _ in range(steps):
            if residual(k) <= REFINE_RESIDUAL:
                break
            pencil = lam[k] ** 2 * mass + lam[k] * velocity + stiffness
            derivative = 2.0 * lam[k] * mass + velocity
            try:
                # near-singular P(lambda) is the point here: an LU without the condition
                # estimate (sla.solve warns from it, and warning filters are not thread-safe)
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", sla.LinAlgWarning)
                    factor = sla.lu_factor(pencil, check_finite=False)
                y = sla.lu_solve(factor, derivative @ x[:, k], check_finite=False)
            except (sla.LinAlgError, ValueError):
                break
            if not np.all(np.isfinite(y)) or not np.any(y):
                break
            y /= np.linalg.norm(y)
            if conservative:
                new = rayleigh_on_axis(mass, gyro, stiffness, lam[k : k + 1], y[:, None])[0][0]
            else:
                p_y = (lam[k] ** 2 * mass + lam[k] * velocity + stiffness) @ y
                new = lam[k] - (y.conj() @ p_y) / (y.conj() @ (derivative @ y))
            lam[k], x[:, k] = new, y
    return lam, x


def solve_state_space(
    system: SpinningSystem, spin_speed_rad_s: float, n_modes: int | None = None
) -> ModeSet:
    """Lowest ``n_modes`` modes (all if None) by QR on the state-space matrix (eq. S.3)."""
    n = system.n_dofs
    mass = system.mass.toarray()
    vel = system.velocity_matrix(spin_speed_rad_s).toarray()
    stiff = system.stiffness_at(spin_speed_rad_s).toarray()
    require_finite(mass, vel, stiff)
    factor = sla.cho_factor(mass)
    state = np.zeros((2 * n, 2 * n))
    state[:n, n:] = np.eye(n)
    state[n:, :n] = -sla.cho_solve(factor, stiff)
    state[n:, n:] = -sla.cho_solve(factor, vel)
    require_finite(state)
    eigenvalues, vectors = sla.eig(state, check_finite=False)
    rigid = stiffness_null_space(stiff, mass)
    return finalize_modes(
        system,
        spin_speed_rad_s,
        eigenvalues,
        vectors[:n],
        n_modes,
        solver="dense-qr",
        rigid_shapes=rigid,
    )


class DenseSolver(PerSpeedPath):
    """Registry entry ``dense`` (``solve_dense``)."""

    name = "dense"

    def prepare(
        self,
        system: SpinningSystem,
        spin_speeds_rad_s: list[float],
        request: Request,
        n_workers: int = 1,
    ) -> NotApplicable | None:
        if system.n_dofs > DENSE_MAX_DOFS:
            return NotApplicable(
                f"{system.n_dofs} DOF is above the dense limit of {DENSE_MAX_DOFS} DOF "
                "(use 'cyclic', 'reduced' or 'sparse')"
            )
        return None

    def solve(
        self, system: SpinningSystem, spin_speed_rad_s: float, request: Request, state: Any
    ) -> ModeSet:
        return solve_dense(system, spin_speed_rad_s, request.n_modes)


class DenseQRSolver(DenseSolver):
    """Registry entry ``dense-qr`` (``solve_state_space``, the paper's method)."""

    name = "dense-qr"

    def prepare(
        self,
        system: SpinningSystem,
        spin_speeds_rad_s: list[float],
        request: Request,
        n_workers: int = 1,
    ) -> NotApplicable | None:
        if np.any(system.mass.diagonal() <= 0):
            return NotApplicable("M is singular (a massless DOF): QR needs M^-1")
        return super().prepare(system, spin_speeds_rad_s, request, n_workers)

    def solve(
        self, system: SpinningSystem, spin_speed_rad_s: float, request: Request, state: Any
    ) -> ModeSet:
        try:
            return solve_state_space(system, spin_speed_rad_s, request.n_modes)
        except (np.linalg.LinAlgError, sla.LinAlgError) as exc:
            raise SolverError(f"dense-qr: {exc}") from None
