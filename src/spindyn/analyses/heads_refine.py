"""Exact inverse iteration on a model with heads (docs/heads.md, eq. H.9): the reduced basis'
modes refined cluster by cluster with the exact resolvent of ``heads_resolvent``.

A damped model is certified by the first-order error bound of eq. S.28, |y|^T |r| /
|lambda y^H P' x|; on the HDD model the reduced basis leaves it at 1e-7 to 7e-6 (the actual
errors are 1e-14 to 1e-11), close enough to the tolerance of 1e-5 that some clusters must be
refined at some speeds. Block inverse iteration X <- P(sigma)^-1 P'(sigma) X at one shift per
cluster of (nearly) equal eigenvalues, each solve refined once on the full pencil, then a
Rayleigh-Ritz step in the cluster's span (Jacobi-scaled), does it in one to three steps.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.linalg as sla
from numpy.typing import NDArray

from spindyn.analyses.heads_resolvent import ExactHeadOperator
from spindyn.pencil import scaled_residuals
from spindyn.solvers.checks import EIGENVALUE_TOLERANCE
from spindyn.system import SpinningSystem

CLUSTER_RELATIVE_GAP = 1e-6
"""Eigenvalues closer than this (relative) are refined together, at one shift (identical
disks' modes; a model's accuracy, eq. S.28, does not separate them further)."""

REFINE_STEPS = 4
"""Most inverse-iteration steps of a cluster."""

REFINE_ABOVE = 0.5 * EIGENVALUE_TOLERANCE
"""A cluster is refined where the first-order error bound |y|^T |r| / d of some mode (eq.
S.28) is above this, half the tolerance: the reduced basis' eigenvalues are two-sided
(Petrov-Galerkin) Ritz values, whose actual error is quadratic in the basis' (1e-14 to 1e-11
against the dense solution at 5400 rpm, where the bound says 1e-7 to 7e-6), so refining
serves the bound, and only where the bound needs it."""

REFINED_BOUND = 1e-7
"""A cluster, once refined, is refined until the bound of each of its modes is below this,
two decades under the tolerance..."""

RESIDUAL_FLOOR = 1e-15
"""... or its scaled residuals (eq. S.10) reach rounding."""

LINEAR_REFINEMENTS = 1
"""Steps of iterative refinement of each solve with the full pencil's residual."""

ACCEPTED_MOVE = 1e-4
"""A refinement step that moves an eigenvalue by more than this (relative) has found another
one: the step is dropped."""

SHIFT_OFFSET = 1e-6
"""The shift of a cluster is its mean eigenvalue plus this fraction of |lambda| (real)."""

INVERTED_BLOCK_MAX_DOFS = 64
"""Harmonic blocks up to this size are inverted (batched), larger ones LU-factored."""


def _clusters(lam: NDArray[np.complex128]) -> list[NDArray[np.int64]]:
    """Groups of eigenvalues within ``CLUSTER_RELATIVE_GAP`` of each other (chained)."""
    order = np.argsort(lam.imag + 1e-9 * lam.real, kind="stable")
    groups: list[list[int]] = []
    for i in order:
        if groups and abs(lam[i] - lam[groups[-1][-1]]) <= CLUSTER_RELATIVE_GAP * abs(lam[i]):
            groups[-1].append(int(i))
        else:
            groups.append([int(i)])
    return [np.asarray(g) for g in groups]


def refine_exactly(
    system: SpinningSystem,
    operator: ExactHeadOperator,
    spin_speed_rad_s: float,
    eigenvalues: NDArray[np.complex128],
    shapes: NDArray[np.complex128],
    left_shapes: NDArray[np.complex128],
) -> tuple[NDArray[np.complex128], NDArray[np.complex128], NDArray[np.complex128]]:
    """Eigenvalues, right and left eigenvectors refined by block inverse iteration with the
    exact resolvent (eq. H.9), cluster by cluster at the cluster's mean eigenvalue: each step
    a Rayleigh-Ritz in the cluster's span (Jacobi-scaled coordinates), until every scaled
    residual is below ``REFINED_RESIDUAL`` or ``REFINE_STEPS`` were made; then one step on
    the left vectors (P^-H P'^H y) and the cluster's left vectors made dual to its right
    ones, Y^H P'(lambda) X = I (eq. S.29)."""
    w = spin_speed_rad_s
    lam = np.array(eigenvalues, dtype=complex)
    x = np.array(shapes, dtype=complex)
    y = np.array(left_shapes, dtype=complex)
    mass, damping, stiffness = system.at(w)
    weights = system.jacobi_weights[:, None]

    def products(z: NDArray[np.complex128]) -> tuple[NDArray[np.complex128], ...]:
        return mass @ z, damping @ z, stiffness @ z

    # the first-order bound |y|^T |r| / (|lambda| |y^H P' x|) of eq. S.28, every mode at once
    all_mx, all_dx, all_kx = products(x)
    denominator = np.maximum(
        np.abs(lam) * np.abs(np.einsum("ij,ij->j", y.conj(), 2.0 * lam * all_mx + all_dx)),
        1e-300,
    )

    def bounds(
        members: NDArray[np.int64], lam_c: NDArray[np.complex128], *xs: Any
    ) -> NDArray[np.float64]:
        _, mx, dx, kx = xs
        r = lam_c**2 * mx + lam_c * dx + kx
        return np.einsum("ij,ij->j", np.abs(y[:, members]), np.abs(r)) / denominator[members]

    for members in _clusters(lam):
        xc, lam_c = x[:, members], lam[members]
        mx, dx, kx = all_mx[:, members], all_dx[:, members], all_kx[:, members]
        if np.all(bounds(members, lam_c, xc, mx, dx, kx) <= REFINE_ABOVE):
            continue  # the reduced model's modes are accurate enough already
        rho = scaled_residuals(weights[:, 0], lam_c, xc, mx, dx, kx)
        # the shift a little off the eigenvalues, to the right: a mode the heads barely move
        # is also an eigenvalue of the head-free P0, and P0(sigma)^-1 must stay well
        # conditioned for the Woodbury identity (eq. H.9)
        sigma = complex(lam_c.mean())
        sigma += SHIFT_OFFSET * abs(sigma)
        resolvent = operator.at(system.n_dofs, w, sigma)
        best = (float(rho.max()), lam_c, xc, mx, dx)
        for _ in range(REFINE_STEPS):
            rhs = 2.0 * sigma * mx + dx  # P'(sigma) x
            z = resolvent.solve(rhs)
            for _ in range(LINEAR_REFINEMENTS):  # iterative refinement on the full pencil
                mz, dz, kz = products(z)
                z = z + resolvent.solve(rhs - (sigma**2 * mz + sigma * dz + kz))
            # Ritz step in the span of z, in the scaled coordinates x_hat = W x (eq. S.10)
            basis, _ = np.linalg.qr(weights * z)
            xb = basis / weights
            mb, db, kb = products(xb)
            new_lam, coef = _galerkin(xb, mb, db, kb, len(members), sigma)
            if np.any(np.abs(new_lam - lam_c) > ACCEPTED_MOVE * np.abs(lam_c)):
                break  # not the same eigenvalues: keep the best so far
            lam_c, xc = new_lam, xb @ coef
            mx, dx, kx = mb @ coef, db @ coef, kb @ coef
            rho = scaled_residuals(weights[:, 0], lam_c, xc, mx, dx, kx)
            if float(rho.max()) < best[0]:
                best = (float(rho.max()), lam_c, xc, mx, dx)
            refined_enough = bounds(members, lam_c, xc, mx, dx, kx) <= REFINED_BOUND
            if np.all(refined_enough) or rho.max() < RESIDUAL_FLOOR:
                break
        _, lam_c, xc, mx, dx = best
        # the left vectors (of the reduced model: the first-order bound needs them to first
        # order only) made dual to the refined right ones, Y^H P'(lambda) X = I (eq. S.29)
        yc = y[:, members]
        yc = yc @ np.linalg.inv(yc.conj().T @ (2.0 * mx * lam_c + dx)).conj().T
        lam[members], x[:, members], y[:, members] = lam_c, xc, yc
    return lam, x, y


def _galerkin(
    basis: NDArray[np.complex128],
    mass_x: NDArray[np.complex128],
    damping_x: NDArray[np.complex128],
    stiffness_x: NDArray[np.complex128],
    k: int,
    sigma: complex,
) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """The k eigenvalues nearest sigma of the Galerkin projection X^H P(lambda) X (from the
    products A X) and their coefficient vectors z: the Ritz pairs (lambda, X z)."""
    # lambda = |sigma| mu balances the companion form: sigma^2 M, sigma D and K alike in size
    scale = abs(sigma)
    m, d, kk = (basis.conj().T @ a for a in (mass_x, damping_x, stiffness_x))
    m, d = m * scale**2, d * scale
    top = max(float(np.abs(a).max(initial=0.0)) for a in (m, d, kk)) or 1.0
    m, d, kk = m / top, d / top, kk / top
    n = m.shape[0]
    z, eye = np.zeros((n, n), dtype=complex), np.eye(n)
    mu, vec = sla.eig(
        np.block([[z, eye], [-kk, -d]]), np.block([[eye, z], [z, m]]), check_finite=False
    )
    lam = scale * mu
    pick = np.argsort(np.abs(lam - sigma))[:k]
    return lam[pick], vec[:n, pick]


def _nearest(a: NDArray[np.complex128], b: NDArray[np.complex128]) -> NDArray[np.int64]:
    """For each a_i the index of the b_j assigned to it (minimum total distance)."""
    from scipy.optimize import linear_sum_assignment

    rows, cols = linear_sum_assignment(np.abs(a[:, None] - b[None, :]))
    return cols[np.argsort(rows)]
