"""The residual part of the eigenvalue error bound of a damped model (eq. S.28),
|y|^T |r| / (|lambda| |y^H P'(lambda) x|): it bounds the first-order error |y^H r| / d, is
never above the Jacobi-weighted ||W^-1 r|| ||W y|| / d, and bounds the actual error of
perturbed eigenpairs of a damped two-degree-of-freedom rotor to first order."""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from spindyn.pencil import ParametricPencil
from spindyn.solvers.checks import error_bounds


def _damped_rotor() -> ParametricPencil:
    """A Jeffcott-like rotor with anisotropic, cross-coupled supports and a stiff part: M,
    C, G1, K0 not symmetric (no pencil of this test is conservative)."""
    mass = np.diag([1.0, 1.0, 1e-3, 1e-3])
    damping = np.array([[4.0, 0.5, 0, 0], [0.3, 3.0, 0, 0], [0, 0, 0.01, 0], [0, 0, 0, 0.02]])
    gyro = np.array([[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 2e-3], [0, 0, -2e-3, 0]])
    k = np.array([[2e6, 3e5, -1e6, 0], [-2e5, 3e6, 0, -1e6], [-1e6, 0, 5e8, 0], [0, -1e6, 0, 5e8]])
    return ParametricPencil(
        mass=sp.csr_matrix(mass),
        damping=sp.csr_matrix(damping),
        gyroscopic_per_rad_s=sp.csr_matrix(gyro),
        stiffness=sp.csr_matrix(k),
        stiffness_per_rad_s2=sp.csr_matrix((4, 4)),
    )


def _exact(pencil: ParametricPencil, w: float):
    m, d, k = (a.toarray() for a in pencil.at(w))
    n = len(m)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-k, -d]])
    b = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), m]])
    lam, left, right = sla.eig(a, b, left=True)
    keep = lam.imag > 0
    return lam[keep], right[:n, keep], left[n:, keep], (m, d, k)


def test_the_componentwise_bound_lies_between_the_first_order_error_and_the_weighted_one():
    pencil, w = _damped_rotor(), 300.0
    lam, x, _, (m, d, k) = _exact(pencil, w)
    rng = np.random.default_rng(3)
    for scale in (1e-9, 1e-7, 1e-5):
        x_t = x + scale * (rng.standard_normal(x.shape) + 1j * rng.standard_normal(x.shape))
        lam_t = lam * (1 + scale * rng.standard_normal(len(lam)))
        y_t = pencil.left_eigenvectors(w, lam_t, x_t)
        rho = pencil.residual(w, lam_t, x_t)
        _, bound = error_bounds(pencil, w, lam_t, x_t, rho, y_t, conservative=False)
        r = lam_t**2 * (m @ x_t) + lam_t * (d @ x_t) + k @ x_t
        denom = np.abs(lam_t) * np.abs(
            np.einsum("ij,ij->j", y_t.conj(), 2 * lam_t * (m @ x_t) + d @ x_t)
        )
        first_order = np.abs(np.einsum("ij,ij->j", y_t.conj(), r)) / denom
        wts = pencil.jacobi_weights[:, None]
        weighted = np.linalg.norm(r / wts, axis=0) * np.linalg.norm(wts * y_t, axis=0) / denom
        assert np.all(first_order <= bound * (1 + 1e-12))
        assert np.all(bound <= weighted * (1 + 1e-12))
        # the actual error of the perturbed eigenvalues, to first order in the perturbation
        actual = np.abs(lam_t - lam) / np.abs(lam)
        assert np.all(actual <= bound)  # measured: 0.0006-0.002 of it
