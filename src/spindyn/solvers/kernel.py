"""The one dense eigen-kernel every solver path ends in (docs/theory.md, eqs. S.4, S.6-S.7,
S.11, S.31).

Whatever a path does first (nothing for a small model, a Krylov or a reduced basis, a harmonic
block or its complex whirl half), what it solves is a small dense quadratic problem
(lambda^2 M + lambda D + K) y = 0, and it solves it here:

- conservative (D = G skew, M and K Hermitian positive definite): the inverted Hermitian form
  T = L^H (i A)^-1 L of the Hermitian-definite linearisation (eqs. S.6-S.7), on a stack of
  problems at once where the caller has many small ones (eq. S.26);
- otherwise (damping, a cross-coupled bearing, K singular or indefinite): the rigid-body null
  space of K (eq. S.4) and the inverted state matrix (eq. S.11), with every eigenvalue of a
  conservative problem that its quadratic Rayleigh quotient puts on the imaginary axis put
  there exactly (eq. S.31).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.linalg as sla
from numpy.typing import NDArray
from scipy.linalg import lapack

from spindyn.infra.errors import SolverError
from spindyn.modeset import RIGID_BODY_LIMIT_RAD_S
from spindyn.pencil import jacobi_weights

SUBSET_MIN_SIZE, TOP_SUBSET_MIN_SIZE = 400, 160
"""Hermitian forms (2m) from these sizes on are solved by LAPACK's subset driver when at most
a quarter is wanted: both ends (two calls, a whirl half), or the top end only (one call: 13
against 26 ms for the full eigh of a 282 x 282 complex form; more below ~140), measured."""

NULL_SPACE_RELATIVE_TOLERANCE = 1e-10
"""An eigenvalue of the Jacobi-scaled K below this fraction of its largest is numerically zero."""

NULL_SPACE_ROUNDING_TOLERANCE = 1e-13
"""A scaled eigenvalue of K below this fraction of the largest is rounding: a null vector
whatever its Rayleigh quotient (eq. S.4)."""

NULL_SPACE_REFINEMENT_SHIFT = 1e-12
"""Relative shift of the inverse-iteration step that refines the null vectors."""

STATE_SHIFT_RAD_S = -np.pi
"""Real shift sigma [rad/s] of the inverted state matrix (eq. S.11): small, so that the lowest
modes come first, and non-zero, so that Q(sigma) is regular for an unsupported model."""

Array = NDArray[np.complexfloating] | NDArray[np.floating]


def require_finite(*arrays: Array) -> None:
    """Raise SolverError unless every entry is finite: nothing else reaches LAPACK (whose
    error handler would print to stdout and whose results would be meaningless)."""
    for a in arrays:
        if not np.all(np.isfinite(a)):
            raise SolverError("a matrix of the eigenproblem holds a non-finite entry")


def _adjoint(a: Array) -> Array:
    return np.swapaxes(a, -1, -2).conj()


def _lower_solver(factor: Array) -> Callable[..., Array]:
    """B -> L^-1 B (``adjoint=True``: L^-H B) for a stack of lower-triangular L: triangular
    solves for a stack of one, the stack's inverses (batched) otherwise."""
    inv = np.linalg.inv(factor) if len(factor) > 1 else None

    def solve(b: Array, adjoint: bool = False) -> Array:
        if inv is None:
            trans = "C" if adjoint else "N"
            out = sla.solve_triangular(factor[0], b[0], lower=True, trans=trans, check_finite=False)
            out = out[None]
        else:
            out = (_adjoint(inv) if adjoint else inv) @ b
        require_finite(out)
        return out

    return solve


def hermitian_modes(
    mass: Array,
    gyroscopic: Array,
    stiffness: Array,
    n_modes: int,
    *,
    both_signs: bool = False,
) -> tuple[NDArray[np.float64], NDArray[np.complex128]] | None:
    """The lowest modes of conservative problems (-omega^2 M + i omega G + K) y = 0 by the
    inverted Hermitian form of eq. S.7, for one problem (m, m) or a stack (b, m, m).

    With L_M L_M^H = M, L_K L_K^H = K and X = L_K^-1, T = [[0, i B], [-i B^H, -i S]],
    B = (X L_M)^H, S = X G X^H, has the eigenvalues mu = 1/omega and the shapes y = X^H w_2
    (w_2: the lower half of its eigenvector). A real problem's eigenvalues come in pairs
    +-mu and its positive ones are kept; the complex half of an isotropic block (eq. S.21)
    keeps both signs (``both_signs``: mu < 0 is a backward whirl at -omega). Without gyroscopic
    coupling (G = 0) the m x m Hermitian X M X^H with eigenvalues 1/omega^2 is solved instead.

    Parameters
    ----------
    mass, gyroscopic, stiffness : Hermitian M, skew-Hermitian G = Omega G1 and Hermitian K,
        real or complex, (m, m) or (b, m, m), in consistent (e.g. Jacobi-scaled) units.
    n_modes : modes wanted per problem.
    both_signs : keep the largest |mu| of both signs (a whirl half).

    Returns
    -------
    (mu [s/rad], signed, by ascending |1/mu|; shapes y, (m, k) or (b, m, k)), or None if M or
    K of some problem is not positive definite.
    """
    require_finite(mass, gyroscopic, stiffness)
    single = mass.ndim == 2
    m_s, g_s, k_s = (a[None] if single else a for a in (mass, gyroscopic, stiffness))
    m = m_s.shape[-1]
    try:
        l_m = np.linalg.cholesky(0.5 * (m_s + _adjoint(m_s)))
        l_k = np.linalg.cholesky(0.5 * (k_s + _adjoint(k_s)))
    except np.linalg.LinAlgError:
        return None
    solve = _lower_solver(l_k)
    c = solve(l_m)  # X L_M
    if not both_signs and not np.any(g_s):
        k = min(n_modes, m)
        nu, vec = _top(c @ _adjoint(c), k)  # 1/omega^2, descending
        mu = np.sqrt(np.maximum(nu, 0.0))
    else:
        s = _adjoint(solve(_adjoint(solve(0.5 * (g_s - _adjoint(g_s))))))
        herm = np.zeros((len(m_s), 2 * m, 2 * m), dtype=complex)
        herm[:, :m, m:] = 1j * _adjoint(c)
        herm[:, m:, :m] = -1j * c
        herm[:, m:, m:] = -0.5j * (s - _adjoint(s))
        require_finite(herm)
        k = min(n_modes, 2 * m if both_signs else m)
        mu, vec = _ends(herm, k) if both_signs else _top(herm, k)
        vec = vec[:, m:, :]
    y = solve(vec, adjoint=True)  # X^H w
    order = np.argsort(np.abs(1.0 / np.where(mu == 0, np.inf, mu)), axis=1, kind="stable")
    mu = np.take_along_axis(mu, order, axis=1)
    shapes = np.take_along_axis(y, order[:, None, :], axis=2).astype(complex, copy=False)
    return (mu[0], shapes[0]) if single else (mu, shapes)


def _top(herm: Array, k: int) -> tuple[NDArray[np.float64], Array]:
    """The k largest eigenpairs of each Hermitian matrix of a stack, descending."""
    n = herm.shape[-1]
    if len(herm) == 1 and n >= TOP_SUBSET_MIN_SIZE and 4 * k < n:
        mu, vec = sla.eigh(herm[0], subset_by_index=[n - k, n - 1], check_finite=False)
        return mu[None, ::-1], vec[None, :, ::-1]
    mu, vec = np.linalg.eigh(herm)
    return mu[:, ::-1][:, :k], vec[:, :, ::-1][:, :, :k]


def _ends(herm: Array, k: int) -> tuple[NDArray[np.float64], Array]:
    """The k eigenpairs of largest |mu| of each Hermitian matrix of a stack, by descending
    |mu| (they lie among the k lowest and the k highest)."""
    n = herm.shape[-1]
    if len(herm) == 1 and n > SUBSET_MIN_SIZE and 4 * k < n:
        parts = [
            sla.eigh(herm[0], subset_by_index=e, check_finite=False)
            for e in ([0, k - 1], [n - k, n - 1])
        ]
        mu = np.concatenate([p[0] for p in parts])[None]
        vec = np.hstack([p[1] for p in parts])[None]
    else:
        mu, vec = np.linalg.eigh(herm)
    keep = np.argsort(-np.abs(mu), axis=1, kind="stable")[:, :k]
    return np.take_along_axis(mu, keep, axis=1), np.take_along_axis(vec, keep[:, None, :], axis=2)


def quadratic_modes(
    mass: Array, velocity: Array, stiffness: Array, shift: float = STATE_SHIFT_RAD_S
) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """Every eigenpair of (lambda^2 M + lambda D + K) y = 0 by QR on the inverted state matrix.

    With nu = lambda - sigma and mu = 1/nu the problem becomes
    mu^2 Q(sigma) + mu (D + 2 sigma M) + M = 0, Q(sigma) = K + sigma D + sigma^2 M (eq. S.11),
    whose state matrix [[0, I], [-Q^-1 M, -Q^-1 (D + 2 sigma M)]] has the lowest modes as its
    largest eigenvalues, computed to full relative accuracy however ill-conditioned M is.

    Returns
    -------
    eigenvalues lambda [1/s] (2m,), inf where mu = 0, and displacement shapes (m, 2m).
    """
    state, _ = _inverted_state(mass, velocity, stiffness, shift)
    mu, vectors = sla.eig(state, check_finite=False)
    return _eigenvalues(mu, shift), vectors[: mass.shape[0]]


def quadratic_triples(
    mass: Array, velocity: Array, stiffness: Array, shift: float = STATE_SHIFT_RAD_S
) -> tuple[NDArray[np.complex128], NDArray[np.complex128], NDArray[np.complex128]]:
    """``quadratic_modes`` with the left eigenvectors y, y^H P(lambda) = 0 (eq. S.29): a left
    eigenvector u = [u1; u2] of the state matrix of eq. S.11 (u^H S = mu u^H) gives
    y = Q(sigma)^-H u2, since then y^H (mu^2 Q + mu (D + 2 sigma M) + M) = 0."""
    state, factor = _inverted_state(mass, velocity, stiffness, shift)
    mu, left, right = sla.eig(state, left=True, check_finite=False)
    m = mass.shape[0]
    y = sla.lu_solve(factor, left[m:], trans=2, check_finite=False)
    return _eigenvalues(mu, shift), right[:m], y


def _inverted_state(
    mass: Array, velocity: Array, stiffness: Array, shift: float
) -> tuple[Array, tuple[Array, Array]]:
    """The state matrix of eq. S.11 and the LU of Q(sigma)."""
    require_finite(mass, velocity, stiffness)
    m = mass.shape[0]
    q = stiffness + shift * velocity + shift**2 * mass
    factor = sla.lu_factor(q, check_finite=False)
    state = np.zeros((2 * m, 2 * m), dtype=np.result_type(mass, velocity, stiffness))
    state[:m, m:] = np.eye(m)
    state[m:, :m] = -sla.lu_solve(factor, mass, check_finite=False)
    state[m:, m:] = -sla.lu_solve(factor, velocity + 2.0 * shift * mass, check_finite=False)
    require_finite(state)
    return state, factor


def _eigenvalues(mu: NDArray[np.complex128], shift: float) -> NDArray[np.complex128]:
    """lambda = sigma + 1/mu, inf where mu = 0 (eq. S.11)."""
    finite = np.abs(mu) > 0
    lam = np.full(len(mu), np.inf, dtype=complex)
    lam[finite] = shift + 1.0 / mu[finite]
    return lam


def on_axis(
    lam: NDArray[np.complex128],
    modal_mass: NDArray[np.float64],
    modal_gyroscopic: NDArray[np.float64],
    modal_stiffness: NDArray[np.float64],
) -> tuple[NDArray[np.complex128], NDArray[np.bool_]]:
    """Eigenvalues of a conservative problem put on the imaginary axis by their quadratic
    Rayleigh quotient (eq. S.31), and the mask of those it puts there.

    For x with (-omega^2 M + i omega G + K) x = 0, a = x^H M x > 0, g = Im x^H G x and
    c = x^H K x are real and -a omega^2 - g omega + c = 0; its roots are real (g^2 + 4 a c >= 0)
    exactly when the eigenvalue is on the axis, and the root nearest Im lambda is returned. The
    root is stationary in x: its error is quadratic in the shape's.
    """
    a, g, c = modal_mass, modal_gyroscopic, modal_stiffness
    disc = g**2 + 4.0 * a * c
    real = (disc >= 0.0) & (a > 0.0)
    root = np.sqrt(np.where(real, disc, 0.0))
    safe_a = np.where(a > 0, a, 1.0)
    plus, minus = (-g + root) / (2.0 * safe_a), (-g - root) / (2.0 * safe_a)
    estimate = lam.imag
    nearest = np.where(np.abs(plus - estimate) <= np.abs(minus - estimate), plus, minus)
    return np.where(real, 1j * nearest, lam), real


def rayleigh_on_axis(
    mass: Array, gyroscopic: Array, stiffness: Array, lam: NDArray[np.complex128], x: Array
) -> tuple[NDArray[np.complex128], NDArray[np.bool_]]:
    """``on_axis`` from the matrices of the problem and the shapes (eq. S.31)."""
    a = np.real(np.einsum("ij,ij->j", x.conj(), mass @ x))
    g = np.imag(np.einsum("ij,ij->j", x.conj(), gyroscopic @ x))
    c = np.real(np.einsum("ij,ij->j", x.conj(), stiffness @ x))
    return on_axis(lam, a, g, c)


def negative_eigenvalues(a: Array) -> int:
    """The number of negative eigenvalues of a real symmetric or complex Hermitian matrix,
    from the inertia of its Bunch-Kaufman LDL^H factorisation (Sylvester's law; dsytrf or
    zhetrf, lower): the signs of D's 1 x 1 pivots and of each 2 x 2 pivot's eigenvalues."""
    factorise = lapack.zhetrf if np.iscomplexobj(a) else lapack.dsytrf
    lu, ipiv, info = factorise(a, lower=1)
    if info < 0:
        raise SolverError(f"LDL^H factorisation: illegal argument {-info}")
    diag = lu.diagonal().real
    two = ipiv < 0
    if not two.any():
        return int(np.count_nonzero(diag < 0))
    # 2 x 2 pivots occupy pairs of consecutive negative ipiv entries, paired from the start
    # of each run of negatives
    idx = np.arange(len(diag))
    run_start = np.maximum.accumulate(np.where(two & ~np.r_[False, two[:-1]], idx, 0))
    first = two & ((idx - run_start) % 2 == 0)
    i = np.flatnonzero(first)
    a11, a22, b = diag[i], diag[i + 1], np.abs(lu.diagonal(-1)[i])
    det = a11 * a22 - b**2
    neg2 = np.where(det < 0, 1, np.where(a11 + a22 < 0, 2, 0))
    return int(np.count_nonzero(diag[~two] < 0) + neg2.sum())


def stiffness_null_space(
    stiffness: NDArray[np.float64], mass: NDArray[np.float64]
) -> NDArray[np.float64]:
    """M-orthonormal basis of the null space of K: the rigid-body modes (eq. S.4).

    Decided by the numerical rank of K in Jacobi-scaled coordinates (every diagonal entry ~1),
    not by a frequency threshold on (K, M): the stiffnesses of a spindle model span many
    decades, which puts the rounding error of tiny eigenvalues of (K, M) far above zero.
    """
    require_finite(stiffness, mass)
    k = 0.5 * (stiffness + stiffness.T)
    weights = jacobi_weights(np.diag(k), np.diag(mass))
    scaled = k / np.outer(weights, weights)
    # no eigenvalue within twice the tolerance of any bound on the largest (the infinity
    # norm): none is small, by the inertia of scaled -/+ t I (Sylvester), without the eigh
    t = 2.0 * NULL_SPACE_RELATIVE_TOLERANCE * float(np.abs(scaled).sum(axis=1).max(initial=0))
    shift = t * np.eye(len(k))
    if t > 0 and negative_eigenvalues(scaled - shift) == negative_eigenvalues(scaled + shift):
        return np.zeros((len(k), 0))
    values, vectors = sla.eigh(scaled, check_finite=False)
    # |values|: past a critical speed K(Omega) is indefinite, and its negative eigenvalues are
    # softened waves, not rigid-body modes
    top = float(np.abs(values).max(initial=0.0))
    small = np.abs(values) <= NULL_SPACE_RELATIVE_TOLERANCE * top
    # a rigid-body mode is a zero eigenvalue of the quadratic problem, not only a small
    # stiffness: a candidate above the rounding level of K must also have a Rayleigh quotient
    # x^T K x / x^T M x below the rigid-body limit (a light, soft DOF such as a shaft-top tilt
    # has a scaled stiffness of 3e-11 and still vibrates at 55 Hz); at the rounding level the
    # quotient itself is rounding (a free rotor's tilt over its small inertia)
    above_rounding = np.abs(values) > NULL_SPACE_ROUNDING_TOLERANCE * top
    for j in np.flatnonzero(small & above_rounding):
        x_j = vectors[:, j] / weights
        inertia = float(x_j @ mass @ x_j)
        if inertia <= 0 or abs(float(x_j @ k @ x_j)) >= RIGID_BODY_LIMIT_RAD_S**2 * inertia:
            small[j] = False
    null = vectors[:, small]
    if null.shape[1] == 0:
        return null
    # one step of inverse iteration with a tiny shift removes the soft modes' admixture
    # (of order eps/gap) from the computed null vectors
    shifted = scaled + NULL_SPACE_REFINEMENT_SHIFT * top * np.eye(len(k))
    try:
        null, _ = np.linalg.qr(sla.solve(shifted, null, assume_a="sym", check_finite=False))
    except sla.LinAlgError:
        pass  # the shift is exactly singular: the computed null vectors are kept
    x = null / weights[:, None]
    column_mass = np.einsum("ij,ij->j", x, mass @ x)
    x = x / np.sqrt(np.where(column_mass > 0, column_mass, 1.0))
    gram_values, gram_vectors = sla.eigh(x.T @ mass @ x, check_finite=False)
    keep = gram_values > NULL_SPACE_RELATIVE_TOLERANCE * max(gram_values.max(), 0.0)
    if not np.all(keep):
        # null vectors that are M-dependent: directions with neither stiffness nor mass, in
        # which the quadratic problem is singular (a projection that does not resolve the
        # rigid-body modes); no eigenpair of it is to be trusted
        raise SolverError(
            f"{int(np.sum(~keep))} direction(s) of the problem have neither stiffness nor "
            "mass (the rigid-body modes are not resolved)"
        )
    return (x @ gram_vectors[:, keep]) / np.sqrt(gram_values[keep])


def dense_modes(
    mass: NDArray[np.float64],
    velocity: NDArray[np.float64],
    stiffness: NDArray[np.float64],
    n_modes: int,
    conservative: bool,
) -> tuple[NDArray[np.complex128], NDArray[np.complex128], NDArray[np.float64]]:
    """The lowest ``n_modes`` oscillatory modes (Im lambda > 0, ascending) and the rigid-body
    shapes of one small dense problem: eq. S.7 where it is conservative with K > 0 and no mode
    below the rigid-body limit, else eqs. S.4, S.11 and S.31.

    Returns
    -------
    (lambda, shapes (m, k), rigid-body shapes (m, r), M-orthonormal).
    """
    mass = 0.5 * (mass + mass.T)
    gyro = 0.5 * (velocity - velocity.T)
    if conservative:  # a cross-coupled bearing's K is not symmetric: keep it whole then
        stiffness = 0.5 * (stiffness + stiffness.T)
        found = hermitian_modes(mass, gyro, stiffness, min(n_modes, mass.shape[0]))
        if found is not None and 1.0 / found[0][0] >= RIGID_BODY_LIMIT_RAD_S:
            return np.asarray(1j / found[0], dtype=complex), found[1], np.zeros((len(mass), 0))
    rigid = stiffness_null_space(stiffness, mass)
    lam, shapes = quadratic_modes(mass, gyro if conservative else velocity, stiffness)
    upper = np.isfinite(lam) & (lam.imag > 0.0)
    lam, shapes = lam[upper], shapes[:, upper]
    if conservative:
        lam, _ = rayleigh_on_axis(mass, gyro, stiffness, lam, shapes)
    keep = _lowest(lam, n_modes)
    return lam[keep], shapes[:, keep], rigid


def damped_modes(
    mass: NDArray[np.float64],
    velocity: NDArray[np.float64],
    stiffness: NDArray[np.float64],
    n_modes: int,
) -> tuple[
    NDArray[np.complex128], NDArray[np.complex128], NDArray[np.float64], NDArray[np.complex128]
]:
    """``dense_modes`` of a non-conservative problem, with the left eigenvectors of its modes
    (``quadratic_triples``, eq. S.29): (lambda, shapes, rigid-body shapes, left shapes)."""
    mass = 0.5 * (mass + mass.T)
    rigid = stiffness_null_space(stiffness, mass)
    lam, shapes, left = quadratic_triples(mass, velocity, stiffness)
    keep = _lowest(lam, n_modes)
    return lam[keep], shapes[:, keep], rigid, left[:, keep]


def _lowest(lam: NDArray[np.complex128], n_modes: int) -> NDArray[np.int64]:
    """The lowest ``n_modes`` oscillatory modes: finite, Im lambda > 0, |lambda| not below
    the rigid-body limit, by Im lambda."""
    keep = np.flatnonzero(
        np.isfinite(lam) & (lam.imag > 0.0) & (np.abs(lam) >= RIGID_BODY_LIMIT_RAD_S)
    )
    return keep[np.argsort(lam[keep].imag, kind="stable")][:n_modes]
