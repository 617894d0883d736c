"""Forced response with the model's own damping (docs/theory.md, eqs. X.12-X.13).

The steady response to f e^{i w t} of M q'' + D(Omega) q' + K(Omega) q = f e^{i w t} is
q = Re(X e^{i w t}) with the damped dynamic stiffness (eq. X.12)

    Z(i w) X = f,   Z(i w) = -w^2 M + i w D(Omega) + K(Omega),

D = C + Omega G1 + speed terms and K = K0 + Omega^2 K2 + speed terms: the bearings' damping and
cross-coupled stiffness as they are, no modal damping ratio. The modal version (eq. X.13)

    H(i w) = sum_k [ x_k y_k^H / (i w - lambda_k) + conj(x_k) conj(y_k)^H / (i w - conj(lambda_k)) ]

uses right and left eigenvectors x_k, y_k scaled to y_k^H (2 lambda_k M + D) x_k = 1 (eq. S.29);
it is exact when every mode is kept and cheap for many frequencies when a few are.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import ArrayLike, NDArray

from spindyn.pencil import ParametricPencil, dense

DENSE_LIMIT_DOFS = 400
"""Systems up to this size are solved with dense LU, larger ones with sparse LU."""


def phase_lag_deg(
    response: ArrayLike, excitation_phase_deg: ArrayLike = 0.0, sense: ArrayLike = 1.0
) -> NDArray[np.float64]:
    """The lag [deg] of y = Re(Y e^{i w t}) behind an excitation cos(w t + alpha), reduced to
    [0, 360): sign(w) (alpha - arg Y) (eq. X.16), the one phase convention of every response
    output; ``sense`` the sign of w (-1: the rotor turns the other way)."""
    lag = np.radians(np.asarray(excitation_phase_deg, dtype=float)) - np.angle(
        np.asarray(response, dtype=complex)
    )
    return np.degrees(np.mod(np.sign(sense) * lag + 1e-12, 2 * np.pi))


def dynamic_stiffness(
    system: ParametricPencil, spin_speed_rad_s: float, frequency_rad_s: float
) -> sp.csc_matrix:
    """Z(i w) = -w^2 M + i w D(Omega) + K(Omega) (eq. X.12) [N/m ...]."""
    mass, damping, stiffness = system.at(spin_speed_rad_s)
    w = float(frequency_rad_s)
    return sp.csc_matrix(-(w**2) * mass + 1j * w * damping + stiffness)


def solve_dynamic_stiffness(
    system: ParametricPencil,
    spin_speed_rad_s: float,
    frequency_rad_s: float,
    force: ArrayLike,
) -> NDArray[np.complex128]:
    """X with Z(i w) X = f (eq. X.12); ``force`` (n,) or (n, r) complex amplitudes."""
    z = dynamic_stiffness(system, spin_speed_rad_s, frequency_rad_s)
    f = np.asarray(force, dtype=complex)
    if z.shape[0] <= DENSE_LIMIT_DOFS:
        return np.asarray(np.linalg.solve(dense(z), f))
    return np.asarray(spla.splu(z).solve(f))


def direct_receptance(
    system: ParametricPencil,
    spin_speed_rad_s: float,
    force: ArrayLike,
    response: ArrayLike,
    frequency_hz: ArrayLike,
) -> NDArray[np.complex128]:
    """c^T Z(i w)^-1 f at every frequency [m/N] (eq. X.12)."""
    c = np.asarray(response, dtype=float)
    out = [
        complex(c @ solve_dynamic_stiffness(system, spin_speed_rad_s, 2 * np.pi * f, force))
        for f in np.asarray(frequency_hz, dtype=float)
    ]
    return np.asarray(out)


def modal_receptance_damped(
    system: ParametricPencil,
    spin_speed_rad_s: float,
    eigenvalues: ArrayLike,
    shapes: ArrayLike,
    force: ArrayLike,
    response: ArrayLike,
    frequency_hz: ArrayLike,
    left_shapes: ArrayLike | None = None,
) -> NDArray[np.complex128]:
    """c^T H(i w) f by the sum over modes and their mirror eigenvalues (eq. X.13) [m/N].

    Parameters
    ----------
    system : the pencil (its D and K at Omega, speed terms included).
    spin_speed_rad_s : Omega [rad/s].
    eigenvalues : (k,) lambda_k, Im >= 0 (one of each conjugate pair; no zero eigenvalues).
    shapes : (n, k) right eigenvectors x_k.
    force, response : (n,) f and c.
    frequency_hz : (n_f,) excitation frequencies [Hz].
    left_shapes : (n, k) left eigenvectors scaled by eq. S.29, or None to compute them.
    """
    lam = np.asarray(eigenvalues, dtype=complex)
    x = np.asarray(shapes, dtype=complex)
    if left_shapes is None:
        y = system.left_eigenvectors(spin_speed_rad_s, lam, x)
    else:
        y = np.asarray(left_shapes, dtype=complex)
    c = np.asarray(response, dtype=float)
    f = np.asarray(force, dtype=float)
    residue = (c @ x) * (y.conj().T @ f)
    s = 2j * np.pi * np.asarray(frequency_hz, dtype=float)[:, None]
    real_pole = np.abs(lam.imag) <= 1e-12 * np.abs(lam)
    mirror = np.where(real_pole, 0.0, residue.conj() / (s - lam.conj()))
    return np.asarray((residue / (s - lam) + mirror).sum(axis=1))
