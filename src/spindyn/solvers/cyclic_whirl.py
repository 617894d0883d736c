"""Complex whirl coordinates for an isotropic lateral block (docs/theory.md, eq. S.21).

If a block commutes with the quarter-turn J about the spin axis (J e_a = s e_b, J e_b = -s e_a
on the pairs (u, v), (theta_x, theta_y) and (cos, sin) of each disk's k = 1 parts), the unitary
P = (e_a - i s e_b)/sqrt(2) splits it into two complex conjugate halves of half the size: one
half holds every mode (forward whirl at omega > 0, backward whirl at omega < 0 of the same
half). Anisotropic bearings break the commutation and the block is solved whole.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from numpy.typing import NDArray

WHIRL_SUBSET_MIN_SIZE = 200
"""Halves larger than this are solved for the two ends of the spectrum only (two subset
eigensolves instead of one full one)."""

COMMUTATION_TOLERANCE = 1e-12
"""J A J^T = A must hold to this fraction of max |A| for each of the five matrices."""


@dataclass(frozen=True)
class WhirlHalf:
    """One half of an isotropic block: x_block = P y (eq. S.21).

    Attributes
    ----------
    basis : (m, m/2) complex P with orthonormal columns.
    matrices : the five half matrices P^H A P (scaled, complex; M, K Hermitian, G1 skew-Hermitian).
    """

    basis: NDArray[np.complex128]
    matrices: tuple[NDArray[np.complex128], ...]


def whirl_half(
    scaled: tuple[sp.csr_matrix, ...],
    first: NDArray[np.int64],
    second: NDArray[np.int64],
    family: NDArray[np.int64],
) -> WhirlHalf | None:
    """The half block if the block commutes with a quarter turn (eq. S.21), else None.

    Parameters
    ----------
    scaled : the block's five (Jacobi-scaled) matrices.
    first, second : local indices of the pairs (a, b) covering every coordinate once.
    family : family of each pair (0: u-v, 1: tilts, 2: disk cos-sin); the relative signs of
        the families are found by trying the four combinations.
    """
    m = scaled[0].shape[0]
    if 2 * len(first) != m or len(np.unique(np.concatenate([first, second]))) != m:
        return None
    mats = [sp.csr_matrix(a) for a in scaled]
    for s_tilt in (1.0, -1.0):
        for s_disk in (1.0, -1.0):
            sign = np.array([1.0, s_tilt, s_disk])[family]
            # J is a signed permutation: J A J^T is sparse, as A is
            turn = sp.csr_matrix(
                (
                    np.concatenate([sign, -sign]),
                    (np.concatenate([second, first]), np.concatenate([first, second])),
                ),
                shape=(m, m),
            )
            if all(_commutes(turn, a) for a in mats):
                basis = np.zeros((m, len(first)), dtype=complex)
                cols = np.arange(len(first))
                basis[first, cols] = 1.0 / np.sqrt(2.0)
                basis[second, cols] = -1j * sign / np.sqrt(2.0)
                sparse_basis = sp.csc_matrix(basis)
                half = tuple(
                    np.asarray((sparse_basis.conj().T @ (a @ sparse_basis)).toarray()) for a in mats
                )
                return WhirlHalf(basis, half)
    return None


def _commutes(turn: sp.csr_matrix, a: sp.csr_matrix) -> bool:
    """J A J^T = A to ``COMMUTATION_TOLERANCE`` of max |A|."""
    if a.nnz == 0:
        return True
    diff = (turn @ a @ turn.T - a).tocoo()
    top = float(abs(a).max())
    return float(np.abs(diff.data).max(initial=0.0)) <= COMMUTATION_TOLERANCE * top


def whirl_modes(
    half: WhirlHalf, spin_speed_rad_s: float, n_modes: int
) -> tuple[NDArray[np.float64], NDArray[np.complex128]] | None:
    """Lowest ``n_modes`` frequencies omega > 0 [rad/s] and block shapes (m, k) of a
    conservative isotropic block from its half (eqs. S.7, S.21), or None if K is not
    positive definite.

    The complex Hermitian T = [[0, i B], [-i B^H, -i S]], B = (L_K^-1 L_M)^H,
    S = L_K^-1 G L_K^-H, has eigenvalues 1/omega of both signs: omega > 0 gives x = P y,
    omega < 0 the mode conj(P y) at frequency -omega.
    """
    found = whirl_eigenpairs(half, spin_speed_rad_s, n_modes)
    if found is None:
        return None
    mu, y = found
    x = half.basis @ y
    backward = mu < 0
    x[:, backward] = x[:, backward].conj()
    return np.abs(1.0 / mu), x


def whirl_eigenpairs(
    half: WhirlHalf, spin_speed_rad_s: float, n_modes: int, driver: str = "evr"
) -> tuple[NDArray[np.float64], NDArray[np.complex128]] | None:
    """The ``n_modes`` eigenvalues mu = 1/omega of the half's T (eq. S.7) of largest |mu|,
    signed (omega < 0: backward), ordered by ascending |omega|, and the half coordinates y
    (h, k) of the shapes, or None if M or K is not positive definite (eq. S.21).
    ``driver``: LAPACK driver of the Hermitian eigensolver ("evd" is faster below ~100)."""
    mass, _, gyro1, k0, k2 = half.matrices
    mass = 0.5 * (mass + mass.conj().T)
    stiff = k0 + spin_speed_rad_s**2 * k2
    stiff = 0.5 * (stiff + stiff.conj().T)
    gyro = spin_speed_rad_s * 0.5 * (gyro1 - gyro1.conj().T)
    h = mass.shape[0]
    try:
        l_m = sla.cholesky(mass, lower=True, check_finite=False)
        l_k = sla.cholesky(stiff, lower=True, check_finite=False)
    except sla.LinAlgError:
        return None
    b = sla.solve_triangular(l_k, l_m, lower=True, check_finite=False).conj().T
    lg = sla.solve_triangular(l_k, gyro, lower=True, check_finite=False)
    s = sla.solve_triangular(l_k, lg.conj().T, lower=True, check_finite=False).conj().T
    herm = np.zeros((2 * h, 2 * h), dtype=complex)
    herm[:h, h:] = 1j * b
    herm[h:, :h] = -1j * b.conj().T
    herm[h:, h:] = -1j * 0.5 * (s - s.conj().T)
    k = min(n_modes, 2 * h)
    if 4 * k < 2 * h and h > WHIRL_SUBSET_MIN_SIZE:
        # the k of largest |mu| are among the k lowest and the k highest: two subsets
        ends = [[0, k - 1], [2 * h - k, 2 * h - 1]]
        parts = [sla.eigh(herm, subset_by_index=e, check_finite=False, driver="evr") for e in ends]
        mu = np.concatenate([p[0] for p in parts])
        vec = np.hstack([p[1] for p in parts])
    else:
        mu, vec = sla.eigh(herm, check_finite=False, driver=driver)
    keep = np.argsort(-np.abs(mu), kind="stable")[:k]
    y = sla.solve_triangular(l_k.conj().T, vec[h:, keep], lower=False, check_finite=False)
    order = np.argsort(np.abs(1.0 / mu[keep]), kind="stable")
    return mu[keep][order], y[:, order]
