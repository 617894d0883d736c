"""The one dense eigen-kernel (docs/theory.md, eqs. S.4, S.7, S.11, S.21, S.26, S.31) against
closed forms and against an independent solution: the eigenvalues of the textbook companion
linearisation, computed here with NumPy's general eigensolver."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla

from factories import closed_form_tilt_whirl_rad_s
from spindyn.solvers import kernel


def _companion_frequencies(mass, velocity, stiffness, every=False):
    """Im lambda > 0 (``every``: all lambda) of [[0, I], [-M^-1 K, -M^-1 D]], sorted by Im
    (an independent reference)."""
    m = len(mass)
    a = np.zeros((2 * m, 2 * m), dtype=complex)
    a[:m, m:] = np.eye(m)
    a[m:, :m] = -np.linalg.solve(mass, stiffness)
    a[m:, m:] = -np.linalg.solve(mass, velocity)
    lam = np.linalg.eigvals(a)
    if every:
        return lam[np.argsort(lam.imag)]
    return lam[lam.imag > 0][np.argsort(lam[lam.imag > 0].imag)]


def _random_gyroscopic(m, seed, complex_=False):
    rng = np.random.default_rng(seed)
    shape = (m, m)
    a = rng.standard_normal(shape) + (1j * rng.standard_normal(shape) if complex_ else 0)
    b = rng.standard_normal(shape) + (1j * rng.standard_normal(shape) if complex_ else 0)
    g = rng.standard_normal(shape) + (1j * rng.standard_normal(shape) if complex_ else 0)
    mass = a @ a.conj().T + m * np.eye(m)
    stiffness = b @ b.conj().T + m * np.eye(m)
    return mass, 0.5 * (g - g.conj().T), stiffness


def test_tilt_whirl_of_a_rigid_rotor_matches_its_closed_form():
    """I_d w^2 -/+ I_p Omega w - k = 0: both roots, to rounding (eq. S.7)."""
    i_d, i_p, k, spin = 0.01, 0.02, 1e3, 400.0
    mass = np.diag([i_d, i_d])
    gyro = spin * np.array([[0.0, i_p], [-i_p, 0.0]])
    mu, _ = kernel.hermitian_modes(mass, gyro, np.diag([k, k]), 2)
    np.testing.assert_allclose(1 / mu, closed_form_tilt_whirl_rad_s(i_d, i_p, k, spin), rtol=1e-13)


def test_the_whirl_half_of_the_rigid_rotor_gives_both_whirls_with_their_signs():
    """The complex half (eq. S.21) of the isotropic rotor: one coordinate, mu of both signs."""
    i_d, i_p, k, spin = 0.01, 0.02, 1e3, 400.0
    # P = (e_x - i e_y)/sqrt(2): M+ = I_d, K+ = k, G+ = P^H G P = -i I_p Omega
    mu, shapes = kernel.hermitian_modes(
        np.array([[i_d]], complex),
        np.array([[-1j * i_p * spin]]),
        np.array([[k]], complex),
        2,
        both_signs=True,
    )
    backward, forward = closed_form_tilt_whirl_rad_s(i_d, i_p, k, spin)
    np.testing.assert_allclose(np.abs(1 / mu), [backward, forward], rtol=1e-13)
    assert np.sign(mu[0]) != np.sign(mu[1]) and shapes.shape == (1, 2)


@pytest.mark.parametrize("complex_", [False, True])
def test_random_gyroscopic_problems_match_the_companion_linearisation(complex_):
    mass, gyro, stiffness = _random_gyroscopic(7, 3, complex_)
    n = 14 if complex_ else 7
    mu, y = kernel.hermitian_modes(mass, gyro, stiffness, n, both_signs=complex_)
    reference = _companion_frequencies(mass, gyro, stiffness, every=complex_)
    if complex_:  # a complex problem's frequencies of both signs: the signed omega = 1/mu
        np.testing.assert_allclose(np.sort(1 / mu), np.sort(reference.imag), rtol=1e-10)
    else:
        np.testing.assert_allclose(1 / mu, reference.imag, rtol=1e-10)
    omega = 1 / mu
    residual = -(omega**2) * (mass @ y) + 1j * omega * (gyro @ y) + stiffness @ y
    assert np.linalg.norm(residual) <= 1e-9 * np.linalg.norm(stiffness) * np.linalg.norm(y)


def test_a_stack_gives_what_each_problem_gives_alone():
    problems = [_random_gyroscopic(5, seed) for seed in range(4)]
    stacked = [np.stack(parts) for parts in zip(*problems, strict=True)]
    mu, y = kernel.hermitian_modes(*stacked, 3)
    for j, problem in enumerate(problems):
        mu_j, y_j = kernel.hermitian_modes(*problem, 3)
        np.testing.assert_allclose(mu[j], mu_j, rtol=1e-12)
        overlap = np.abs(np.einsum("ij,ij->j", y[j].conj(), y_j))
        norms = np.linalg.norm(y[j], axis=0) * np.linalg.norm(y_j, axis=0)
        np.testing.assert_allclose(overlap / norms, 1.0, atol=1e-9)


def test_without_gyroscopic_coupling_the_half_size_form_gives_the_undamped_frequencies():
    mass, _, stiffness = _random_gyroscopic(6, 11)
    mu, _ = kernel.hermitian_modes(mass, np.zeros((6, 6)), stiffness, 6)
    expected = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(mass, stiffness)).real))
    np.testing.assert_allclose(1 / mu, expected, rtol=1e-11)


def test_an_indefinite_stiffness_is_refused_by_the_hermitian_form():
    mass, gyro, stiffness = _random_gyroscopic(4, 5)
    assert kernel.hermitian_modes(mass, gyro, stiffness - 100 * np.eye(4), 4) is None


def test_the_inverted_state_matrix_gives_every_eigenvalue_of_a_damped_problem():
    mass, gyro, stiffness = _random_gyroscopic(5, 7)
    rng = np.random.default_rng(1)
    c = rng.standard_normal((5, 5))
    velocity = gyro + 0.1 * c @ c.T
    lam, shapes = kernel.quadratic_modes(mass, velocity, stiffness)
    reference = _companion_frequencies(mass, velocity, stiffness)
    upper = lam[lam.imag > 0]
    np.testing.assert_allclose(np.sort_complex(upper), np.sort_complex(reference), rtol=1e-10)


def test_the_left_eigenvectors_of_a_damped_problem_annihilate_the_pencil():
    """y of ``quadratic_triples`` (eq. S.29): y^H P(lambda) = 0 to rounding, against scipy's
    left eigenvectors of the companion pencil of P^H (QZ, not the kernel's inverted form), up
    to a factor: the same one-dimensional left eigenspace."""
    mass, gyro, stiffness = _random_gyroscopic(5, 7)
    rng = np.random.default_rng(2)
    c = rng.standard_normal((5, 5))
    velocity = gyro + 0.1 * c @ c.T
    stiffness = stiffness + 0.3 * rng.standard_normal((5, 5))  # a cross-coupled K
    lam, x, y = kernel.quadratic_triples(mass, velocity, stiffness)
    n = len(mass)
    for j in np.flatnonzero(np.isfinite(lam) & (lam.imag > 0)):
        p = lam[j] ** 2 * mass + lam[j] * velocity + stiffness
        scale = np.abs(p).max() * np.linalg.norm(y[:, j])
        assert np.linalg.norm(y[:, j].conj() @ p) <= 1e-12 * scale
        # P(lambda)^H z = 0 by QZ on the companion form of the conjugate pencil
        a = np.block([[np.zeros((n, n)), np.eye(n)], [-stiffness.T, -velocity.T]])
        b = sla.block_diag(np.eye(n), mass.T)
        mu, vectors = sla.eig(a, b)
        k = int(np.argmin(np.abs(mu - lam[j].conj())))
        z = vectors[:n, k]
        cos = abs(np.vdot(z, y[:, j])) / np.linalg.norm(z) / np.linalg.norm(y[:, j])
        assert cos > 1 - 1e-10


def test_the_rayleigh_quotient_puts_a_conservative_eigenvalue_exactly_on_the_axis():
    """Eq. S.31 of a perturbed eigenvalue: the root of the quadratic form, real part 0."""
    i_d, i_p, k, spin = 0.01, 0.02, 1e3, 400.0
    mass, gyro = np.diag([i_d, i_d]), spin * np.array([[0.0, i_p], [-i_p, 0.0]])
    stiffness = np.diag([k, k])
    mu, y = kernel.hermitian_modes(mass, gyro, stiffness, 2)
    rough = 1j / mu * (1 + 1e-6) + 1e-3
    lam, real = kernel.rayleigh_on_axis(mass, gyro, stiffness, rough, y)
    assert np.all(real) and np.all(lam.real == 0)
    np.testing.assert_allclose(lam.imag, 1 / mu, rtol=1e-13)


def test_the_null_space_of_a_free_free_chain_is_its_rigid_translation():
    """Two masses on one spring, free: the null space is the common translation."""
    mass = np.diag([1.0, 3.0])
    stiffness = 5.0 * np.array([[1.0, -1.0], [-1.0, 1.0]])
    null = kernel.stiffness_null_space(stiffness, mass)
    assert null.shape == (2, 1)
    np.testing.assert_allclose(null[:, 0] / null[0, 0], [1.0, 1.0], rtol=1e-12)
    np.testing.assert_allclose(null.T @ mass @ null, [[1.0]], rtol=1e-12)
    lam, _, rigid = kernel.dense_modes(mass, np.zeros((2, 2)), stiffness, 2, True)
    np.testing.assert_allclose(lam.imag, [np.sqrt(5.0 * (1 + 1 / 3))], rtol=1e-12)
    assert rigid.shape == (2, 1)


@pytest.mark.parametrize("smallest", [0.0, 1e-14, 1e-11, 1e-9, 1e-6])
def test_the_null_space_counts_exactly_the_numerically_zero_stiffnesses(smallest):
    """A stiffness with planted eigenvalues (Jacobi-scaled already: unit diagonal mass, K's
    diagonal ~1) keeps as null vectors those below NULL_SPACE_RELATIVE_TOLERANCE of the
    largest (1e-10) with a Rayleigh quotient below the rigid-body limit, whichever way the
    kernel decides that none is (the inertia count) or finds them (eigh): two directions at
    ``smallest`` times the largest, the rest between 0.5 and 2."""
    rng = np.random.default_rng(7)
    n = 40
    q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    values = np.concatenate([[smallest, smallest], rng.uniform(0.5, 2.0, n - 2)])
    stiffness = (q * values) @ q.T
    mass = np.eye(n) * 1e6  # the planted directions' frequencies far below the limit
    null = kernel.stiffness_null_space(stiffness, mass)
    expected = 2 if smallest <= kernel.NULL_SPACE_RELATIVE_TOLERANCE * values.max() else 0
    assert null.shape == (n, expected)
    if expected:
        np.testing.assert_allclose(null.T @ mass @ null, np.eye(2), atol=1e-10)
        np.testing.assert_allclose(np.linalg.norm(stiffness @ null), 0.0, atol=1e-8)
