"""Issue 9, "Done when" (item 1 of "What to build"): invariants of the parametric pencil
P(lambda, Omega) = lambda^2 M + lambda (C + Omega G1 + ...) + K0 + Omega^2 K2 + ...
(src/spindyn/pencil.py, docs/theory.md eqs. S.2, S.10, S.12), checked by hand-written
formulas and an eigen-solution independent of the package's solvers."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp

from factories import HDD_EXAMPLE, point_rotor, small_spindle
from solver_acceptance import hdd_variant
from spindyn.model import load_model
from spindyn.pencil import ParametricPencil, SpeedTerm
from spindyn.solvers.sweep import sweep_modes
from spindyn.synthesis import synthesize

RPM = np.pi / 30.0


def full(a) -> np.ndarray:
    """A sparse or dense matrix as a dense array."""
    return a.toarray() if sp.issparse(a) else np.asarray(a)


def companion_eigenvalues(mass, damping, stiffness) -> np.ndarray:
    """All eigenvalues (Im >= 0) of the plain first-order pencil by QZ, ascending in |.|."""
    m, d, k = (np.asarray(full(a), float) for a in (mass, damping, stiffness))
    n = m.shape[0]
    lam = sla.eig(
        np.block([[np.zeros((n, n)), np.eye(n)], [-k, -d]]),
        sla.block_diag(np.eye(n), m),
        right=False,
    )
    lam = lam[np.isfinite(lam) & (lam.imag >= 0)]
    return lam[np.argsort(np.abs(lam))]


def hand_weights(pencil: ParametricPencil) -> np.ndarray:
    """w_i = sqrt(|K0_ii| + pi^2 M_ii) (eq. S.10), written out."""
    return np.sqrt(np.abs(pencil.stiffness.diagonal()) + np.pi**2 * pencil.mass.diagonal())


@pytest.fixture(scope="module")
def example():
    return load_model(HDD_EXAMPLE).build_system()


def test_example_mass_spd_gyroscopic_skew_stiffness_symmetric(example):
    m = full(example.mass)
    assert np.abs(m - m.T).max() <= 1e-13 * np.abs(m).max()
    np.linalg.cholesky(m)  # positive definite (raises otherwise)
    for name, a, sign in [
        ("G1", example.gyroscopic_per_rad_s, -1.0),
        ("K0", example.stiffness, 1.0),
        ("K2", example.stiffness_per_rad_s2, 1.0),
        ("C", example.damping, 1.0),
    ]:
        dense = full(a)
        scale = max(np.abs(dense).max(), 1e-300)
        assert np.abs(dense - sign * dense.T).max() <= 1e-13 * scale, name
    assert example.gyroscopic_per_rad_s.nnz > 0 and example.stiffness_per_rad_s2.nnz > 0
    assert example.is_conservative and example.is_speed_affine


def test_at_is_the_affine_combination(example):
    w = 7200 * RPM
    m, d, k = example.at(w)
    assert (m != example.mass).nnz == 0
    ref_d = example.damping + w * example.gyroscopic_per_rad_s
    ref_k = example.stiffness + w**2 * example.stiffness_per_rad_s2
    assert abs(d - ref_d).max() <= 1e-15 * abs(ref_d).max()
    assert abs(k - ref_k).max() <= 1e-15 * abs(ref_k).max()


@pytest.fixture(scope="module")
def small():
    return small_spindle(n_disks=1, rigid_disks=True)


def test_scaled_is_the_congruence_and_keeps_the_eigenvalues(small):
    w = 10000 * RPM
    weights = hand_weights(small)
    assert np.allclose(small.jacobi_weights, weights, rtol=1e-15)
    scaled = small.scaled()
    inv = sp.diags(1 / weights)
    for a, b in zip(scaled.at(w), small.at(w), strict=True):
        ref = full(inv @ b @ inv)
        assert np.allclose(full(a), ref, rtol=1e-14, atol=1e-14 * np.abs(ref).max())
    assert np.all(scaled.stiffness.diagonal() <= 1.0 + 1e-14)


def test_scaled_keeps_the_eigenvalues_of_a_spinning_rotor():
    """On a 5-DOF rotor (QZ accurate to ~1e-14 on both) every eigenvalue, gyroscopic split
    included, survives the scaling: the same W on M, D and K."""
    rotor = synthesize([point_rotor("rotor", 0.3, 2e-4, 3.5e-4, (1e6, 2e6, 4e6, 30.0, 50.0))])
    w = 20000 * RPM
    lam = companion_eigenvalues(*rotor.at(w))
    lam_scaled = companion_eigenvalues(*rotor.scaled().at(w))
    assert len(lam) == 5 and np.all(np.abs(lam.real) < 1e-9 * np.abs(lam))
    assert np.max(np.abs(lam_scaled - lam) / np.abs(lam)) < 1e-12


def test_project_on_the_identity_is_the_pencil(small):
    same = small.project(np.eye(small.n_dofs))
    for field in ("mass", "damping", "gyroscopic_per_rad_s", "stiffness", "stiffness_per_rad_s2"):
        a, b = full(getattr(same, field)), full(getattr(small, field))
        assert np.allclose(a, b, rtol=0, atol=1e-15 * max(np.abs(b).max(), 1e-300)), field


def test_project_is_the_galerkin_projection(small):
    rng = np.random.default_rng(9)
    v = rng.standard_normal((small.n_dofs, 7))
    p = small.project(v)
    w = 5000 * RPM
    for a, b in zip(p.at(w), small.at(w), strict=True):
        ref = v.T @ full(b) @ v
        assert np.allclose(full(a), ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())


def test_residual_is_the_scaled_relative_residual(small):
    rng = np.random.default_rng(10)
    w = 8000 * RPM
    lam = np.array([1e3j - 5.0, 2e3j, 3.0 + 0.5j])
    x = rng.standard_normal((small.n_dofs, 3)) + 1j * rng.standard_normal((small.n_dofs, 3))
    m, d, k = (full(a) for a in small.at(w))
    weights = hand_weights(small)
    expected = [
        np.linalg.norm((l**2 * m @ x[:, j] + l * d @ x[:, j] + k @ x[:, j]) / weights)
        / np.linalg.norm(weights * x[:, j])
        for j, l in enumerate(lam)
    ]
    assert np.allclose(small.residual(w, lam, x), expected, rtol=1e-12)
    # an exact eigenpair of the independent QZ (on the pencil scaled by the test's own
    # weights, so that its backward error is relative to the scaled entries) has a residual
    # at rounding level
    scale = 1.0 / weights
    mass, damping, stiffness = (scale[:, None] * full(a) * scale[None, :] for a in small.at(w))
    n = small.n_dofs
    vals, vecs = sla.eig(
        np.block([[np.zeros((n, n)), np.eye(n)], [-stiffness, -damping]]),
        sla.block_diag(np.eye(n), mass),
    )
    i = int(np.argmin(np.where(vals.imag > 1, np.abs(vals), np.inf)))
    lam_i, x_i = vals[i], vecs[:n, i]
    for _ in range(2):  # inverse iteration with a Newton step: an eigenpair to rounding
        p_lam = lam_i**2 * mass + lam_i * damping + stiffness
        dp = 2 * lam_i * mass + damping
        x_i = np.linalg.solve(p_lam, dp @ x_i)
        x_i /= np.linalg.norm(x_i)
        lam_i -= (x_i.conj() @ (lam_i**2 * mass + lam_i * damping + stiffness) @ x_i) / (
            x_i.conj() @ dp @ x_i
        )
    shape = scale[:, None] * x_i[:, None]
    assert small.residual(w, np.array([lam_i]), shape)[0] < 1e-8


def test_is_conservative_false_with_damping_or_a_non_symmetric_bearing():
    assert hdd_variant("none").is_conservative
    assert hdd_variant("anisotropic").is_conservative
    assert not hdd_variant("damped").is_conservative
    assert not hdd_variant("cross").is_conservative
    base = small_spindle(n_disks=1, rigid_disks=True)
    n = base.n_dofs
    damped = replace(base, damping=sp.csr_matrix(sp.eye(n) * 1.0))
    skew = sp.csr_matrix(([1e3, -1e3], ([0, 1], [1, 0])), shape=(n, n))
    circulatory = replace(base, stiffness=sp.csr_matrix(base.stiffness + skew))
    assert base.is_conservative
    assert not damped.is_conservative
    assert not circulatory.is_conservative


def test_speed_term_equals_the_stiffness_it_adds_at_that_speed():
    """A point rotor with k(Omega) = K0 + c(Omega) A equals the rotor with K0 + c(Omega0) A at
    Omega0: same (M, D, K) and the same eigenvalues."""
    omega0 = 6000 * RPM

    def c(omega: float) -> float:
        return 1.0 + (omega / 500.0) ** 2

    base = np.array([1e6, 1e6, 4e6, 1e3, 1e3])
    extra = np.array([5e5, 2e5, 0.0, 4e2, 1e2])  # anisotropic: only some entries change

    def rotor(stiffness):
        return synthesize([point_rotor("rotor", stiffness=tuple(stiffness))])

    with_term = rotor(base)
    term = SpeedTerm(sp.csr_matrix(np.diag(extra)), "stiffness", c)
    with_term = replace(with_term, speed_terms=(term,))
    frozen = rotor(base + c(omega0) * extra)
    assert not with_term.is_speed_affine
    for a, b in zip(with_term.at(omega0), frozen.at(omega0), strict=True):
        assert abs(a - b).max() <= 1e-12 * max(abs(b).max(), 1.0)
    got = sweep_modes(with_term, [omega0], 5, solver="dense", n_workers=1)[0]
    ref = sweep_modes(frozen, [omega0], 5, solver="dense", n_workers=1)[0]
    assert np.allclose(got.eigenvalues, ref.eigenvalues, rtol=1e-12)
    # and not at another speed (the term does depend on the speed)
    other = 2 * omega0
    assert abs(with_term.stiffness_at(other) - frozen.stiffness_at(other)).max() > 1.0
