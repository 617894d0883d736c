"""Disk at rest (Omega = 0): exact Bessel frequencies, convergence rate, element quadrature."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sl
from scipy import integrate

from oracles.annular_plate import bessel_frequencies_hz
from spindyn.elements import annular_sector as sector
from spindyn.elements.materials import Material
from spindyn.modal.disk_descriptors import disk_mode_descriptor
from spindyn.substructures.disk import DiskGeometry, DiskMesh, build_disk
from spindyn.synthesis import disk_only_system

A_M, H_M = 0.0475, 0.8e-3
ALUMINIUM = Material(72e9, 0.34, 2750.0, "disk aluminium")
ACCURATE_MESH = DiskMesh(4, 24, 2.0)
N_LOWEST = 60  # enough modes to contain every (n <= 6, m <= 1) mode


def _labelled_frequencies(disk):
    """{(n, m): lowest frequency [Hz]} of the disk clamped to a fixed hub."""
    system = disk_only_system([disk])
    lam, vec = sl.eigh(
        system.stiffness.toarray(), system.mass.toarray(), subset_by_index=[0, N_LOWEST - 1]
    )
    shapes = system.transformation @ vec
    out: dict[tuple[int, int], float] = {}
    for lam_i, x in zip(lam, shapes.T, strict=True):
        d = disk_mode_descriptor(disk, x)
        out.setdefault((d.nodal_diameters, d.nodal_circles), float(np.sqrt(lam_i) / (2 * np.pi)))
    return out


def _errors(b_m: float, mesh: DiskMesh) -> dict[tuple[int, int], float]:
    disk = build_disk("d", DiskGeometry(b_m, A_M, H_M), ALUMINIUM, mesh)
    fe = _labelled_frequencies(disk)
    e, nu, rho = ALUMINIUM.youngs_modulus_pa, ALUMINIUM.poisson_ratio, ALUMINIUM.density_kg_m3
    errors = {}
    for n in range(7):
        exact = bessel_frequencies_hz(b_m, A_M, H_M, e, nu, rho, n, 2)
        for m in range(2):
            errors[(n, m)] = fe[(n, m)] / exact[m] - 1.0
    return errors


@pytest.mark.parametrize("b_m", [0.1 * A_M, 0.3 * A_M, 0.5 * A_M, 0.015])
def test_frequencies_match_bessel_solution_within_half_percent(b_m):
    errors = _errors(b_m, ACCURATE_MESH)
    worst = max(errors.values())
    # Conforming element + exact-enough quadrature: Rayleigh-Ritz upper bounds.
    assert min(errors.values()) > -1e-6
    assert worst < 5e-3, f"b/a = {b_m / A_M:.2f}: worst error {worst:.3%}"


def test_paper_mesh_accuracy_is_as_documented():
    """The paper's 2 x 16 mesh (measured, docs E.7): m = 0, n <= 5 within 1.1 %; all m <= 1,
    n <= 6 within 3 %."""
    errors = _errors(0.015, DiskMesh(2, 16))
    assert max(errors[(n, 0)] for n in range(6)) < 1.1e-2
    assert max(errors.values()) < 3e-2


@pytest.mark.parametrize("m", [0, 1])
def test_frequency_error_converges_at_rate_h4(m):
    """Eigenvalue error of a C1 bicubic conforming element: O(h^{2(p-1)}) = O(h^4) in lambda.

    Radial refinement of the axisymmetric (m, 0) modes (the angular interpolation plays no
    part for n = 0); the rate is fitted on the three finest meshes.
    """
    b_m = 0.015
    exact = bessel_frequencies_hz(b_m, A_M, H_M, 72e9, 0.34, 2750.0, 0, 2)[m]
    h, err = [], []
    for nr in (4, 8, 16):
        disk = build_disk("d", DiskGeometry(b_m, A_M, H_M), ALUMINIUM, DiskMesh(nr, 8))
        f = _labelled_frequencies(disk)[(0, m)]
        h.append((A_M - b_m) / nr)
        err.append((f / exact) ** 2 - 1.0)  # error in lambda = omega^2
    rate = np.polyfit(np.log(h), np.log(err), 1)[0]
    assert 3.7 < rate < 4.3, f"rate {rate:.2f}"


def _hermite_by_definition(x0: float, x1: float):
    """Cubic polynomials with the Hermite nodal properties, from a Vandermonde solve."""
    vander = np.array(
        [
            [1, x0, x0**2, x0**3],
            [0, 1, 2 * x0, 3 * x0**2],
            [1, x1, x1**2, x1**3],
            [0, 1, 2 * x1, 3 * x1**2],
        ]
    )
    coeffs = np.linalg.solve(vander, np.eye(4))  # column k: function with unit k-th DOF
    return [np.polynomial.Polynomial(coeffs[:, k]) for k in range(4)]


def test_bending_stiffness_entries_match_adaptive_quadrature():
    """Element stiffness vs scipy dblquad of kappa^T D2 kappa with independently built functions.

    The radial Gauss rule converges exponentially (smooth rational integrand); 6 points are
    accurate to ~2e-7 relative, 8 points to ~1e-9.
    """
    r0, r1, t0, t1 = 0.015, 0.031, 0.2, 0.2 + np.pi / 8
    nu, d = 0.34, 1.0
    d2 = d * np.array([[1, nu, 0], [nu, 1, 0], [0, 0, (1 - nu) / 2]])
    hr, ht = _hermite_by_definition(r0, r1), _hermite_by_definition(t0, t1)
    ir, it = sector.RADIAL_FUNCTION, sector.ANGULAR_FUNCTION

    def kappa(a, r, t):
        f, g = hr[ir[a]], ht[it[a]]
        w_r, w_rr = f.deriv(1)(r) * g(t), f.deriv(2)(r) * g(t)
        w_t, w_tt = f(r) * g.deriv(1)(t), f(r) * g.deriv(2)(t)
        w_rt = f.deriv(1)(r) * g.deriv(1)(t)
        return np.array([w_rr, w_r / r + w_tt / r**2, 2 * (w_rt / r - w_t / r**2)])

    pairs = [(0, 0), (3, 7), (5, 10), (15, 15), (2, 13)]
    exact = [
        integrate.dblquad(
            lambda t, r, a=a, b=b: kappa(a, r, t) @ d2 @ kappa(b, r, t) * r,
            r0,
            r1,
            t0,
            t1,
            epsabs=0,
            epsrel=1e-12,
        )[0]
        for a, b in pairs
    ]
    scale = max(abs(v) for v in exact)
    errs = []
    for n_gauss in (2, 3, 4, 6, 8):
        k = sector.bending_stiffness_form(sector.sector_basis(r0, r1, t0, t1, n_gauss, 4), d2)[0]
        errs.append(max(abs(k[a, b] - v) for (a, b), v in zip(pairs, exact, strict=True)))
    print([f"{e / scale:.1e}" for e in errs])
    assert errs[3] < 1e-6 * scale  # the default rule, far below the discretisation error
    assert errs[4] < 1e-8 * scale
    assert all(e1 < e0 for e0, e1 in zip(errs, errs[1:], strict=False))
    # exponential from 4 points on: each extra point gains more than a factor 10
    assert errs[4] < 1e-2 * errs[3] < 1e-4 * errs[2]


def test_basis_interpolates_its_nodal_dofs():
    """N_a has unit value/derivative for DOF a at its node and zero for all others (eq. E.2)."""
    r0, r1, t0, t1 = 0.02, 0.03, 0.0, 0.4
    corners = {(0, 0): (r0, t0), (1, 0): (r1, t0), (1, 1): (r1, t1), (0, 1): (r0, t1)}
    hr, ht = _hermite_by_definition(r0, r1), _hermite_by_definition(t0, t1)
    for node, end in enumerate(sector.ELEMENT_CORNERS):
        r, t = corners[end]
        for kind, (dr, dt) in enumerate(((0, 0), (1, 0), (0, 1), (1, 1))):
            vals = [
                hr[sector.RADIAL_FUNCTION[a]].deriv(dr)(r)
                * ht[sector.ANGULAR_FUNCTION[a]].deriv(dt)(t)
                for a in range(16)
            ]
            expected = np.zeros(16)
            expected[4 * node + kind] = 1.0
            np.testing.assert_allclose(vals, expected, atol=1e-9)
