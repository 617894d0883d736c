"""Rigid limit and invariants of the disk coupled to a spring-supported hub; bad input."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sl

from oracles.annular_plate import lowest_state_space_frequencies
from spindyn.dofs import INTERFACE_KINDS, RIGID_NODE, DofMap
from spindyn.elements.materials import Material
from spindyn.infra.errors import ModelError
from spindyn.substructures.base import make_substructure
from spindyn.substructures.disk import (
    DiskGeometry,
    DiskMesh,
    build_disk,
    check_resolves_nodal_diameters,
)
from spindyn.synthesis import disk_only_system, synthesize, tie_nodes

GEOMETRY = DiskGeometry(0.015, 0.0475, 0.8e-3)
MATERIAL = Material(72e9, 0.34, 2750.0)
K_LATERAL, K_AXIAL, K_TILT = 2.0e6, 1.0e6, 60.0  # N/m, N/m, N m/rad
SPIN = 10000 * 2 * np.pi / 60


def _spring_system(disk):
    springs = make_substructure(
        name="springs",
        category="bearing",
        dofs=DofMap.build("springs", 1, INTERFACE_KINDS),
        rotating=False,
        stiffness=np.diag([K_LATERAL, K_LATERAL, K_AXIAL, K_TILT, K_TILT]),
    )
    return synthesize([disk, springs], tie_nodes(disk.name, RIGID_NODE, "springs", 0))


def _lowest(system, spin, n_modes=40):
    """The n_modes roots nearest s = 0 by shift-invert Arnoldi (accurate for the low modes)."""
    return lowest_state_space_frequencies(
        system.mass, spin * system.gyroscopic_per_rad_s, system.stiffness_at(spin), n_modes
    )


def test_rigid_limit_matches_closed_form_rigid_disk():
    disk = build_disk("d", GEOMETRY, MATERIAL.scaled(1e4), DiskMesh(2, 16))
    rho_h = MATERIAL.density_kg_m3 * GEOMETRY.thickness_m
    a, b = GEOMETRY.outer_radius_m, GEOMETRY.inner_radius_m
    m = rho_h * np.pi * (a**2 - b**2)
    i_p = rho_h * np.pi * (a**4 - b**4) / 2
    i_d = i_p / 2
    f, _, _ = _lowest(_spring_system(disk), SPIN, 8)
    root = np.sqrt((i_p * SPIN) ** 2 + 4 * i_d * K_TILT)
    expected = np.sort(
        np.array(
            [
                np.sqrt(K_AXIAL / m),
                np.sqrt(K_LATERAL / m),
                np.sqrt(K_LATERAL / m),
                (i_p * SPIN + root) / (2 * i_d),  # forward tilt whirl
                (-i_p * SPIN + root) / (2 * i_d),  # backward tilt whirl
            ]
        )
        / (2 * np.pi)
    )
    # elastic modes are ~100x higher: the rigid-body ones are the five lowest
    print("rigid-limit relative errors:", f[:5] / expected - 1)
    np.testing.assert_allclose(f[:5], expected, rtol=2e-4)
    assert f[5] > 30 * expected[-1]


def test_forward_tilt_whirl_turns_with_the_spin():
    """The higher tilt mode's (theta_x, theta_y) ~ (cos wt, sin wt): theta_y = -i theta_x."""
    disk = build_disk("d", GEOMETRY, MATERIAL.scaled(1e4), DiskMesh(2, 16))
    system = _spring_system(disk)
    f, _, vec = _lowest(system, SPIN, 8)
    x = system.expand(vec, "d")
    rigid = x[disk.dofs.indices(node=RIGID_NODE), :5]  # the five rigid-body modes
    tx, ty = rigid[INTERFACE_KINDS.index("theta_x")], rigid[INTERFACE_KINDS.index("theta_y")]
    tilt = np.abs(tx) > 0.5 * np.max(np.abs(rigid), axis=0)
    assert np.count_nonzero(tilt) == 2
    f, tx, ty = f[:5], tx, ty
    ratios = ty[tilt] / tx[tilt]  # ~ -i forward, +i backward
    assert np.allclose(np.abs(ratios), 1.0, rtol=1e-3)
    by_freq = sorted(zip(f[tilt], ratios.imag, strict=True))
    assert by_freq[0][1] > 0.99 and by_freq[-1][1] < -0.99  # backward lower, forward higher


@pytest.fixture(scope="module")
def spring_disk():
    return build_disk("d", GEOMETRY, MATERIAL, DiskMesh(2, 16))


def test_matrix_symmetries(spring_disk):
    d = spring_disk
    m, g, k0, k2 = (
        x.toarray() for x in (d.mass, d.gyroscopic_per_rad_s, d.stiffness, d.stiffness_per_rad_s2)
    )
    for mat in (m, k0, k2):
        assert np.max(np.abs(mat - mat.T)) <= 1e-12 * np.max(np.abs(mat))
    assert np.max(np.abs(g + g.T)) <= 1e-12 * np.max(np.abs(g))
    # the disk alone has no stiffness on its rigid DOFs: M > 0 on all of them
    np.linalg.cholesky(m)
    assert np.all(sl.eigvalsh(disk_only_system([d]).stiffness.toarray()) > 0)


def test_conservative_eigenvalues_are_imaginary(spring_disk):
    _, s, _ = _lowest(_spring_system(spring_disk), SPIN)
    s = s[:20]  # the best-converged half of the 40 Arnoldi roots (|Re s|/|s| ~ 1e-10 seen)
    assert np.max(np.abs(s.real) / np.abs(s)) < 5e-9
    # Exactly: s [[K, 0], [0, M]] y = [[0, K], [-K, -G]] y with y = (x, s x), a skew matrix
    # against an SPD one, so s is imaginary whenever K > 0 (here K0 + Omega^2 K2 with springs).
    np.linalg.cholesky(_spring_system(spring_disk).stiffness_at(SPIN).toarray())


def test_frequencies_independent_of_mesh_angle_origin():
    """Rotating the mesh by alpha is a rotation of the (u, v) and (theta_x, theta_y) pairs:
    M_alpha = Q^T M_0 Q exactly (same for G1, K0, K2), so the spectrum cannot change."""
    alpha = 0.3
    d0 = build_disk("d", GEOMETRY, MATERIAL, DiskMesh(2, 16))
    d1 = build_disk("d", GEOMETRY, MATERIAL, DiskMesh(2, 16), angle_offset_rad=alpha)
    q = np.eye(d0.n_dofs)
    c, s = np.cos(alpha), np.sin(alpha)
    for kx, ky in (("u", "v"), ("theta_x", "theta_y")):
        ij = [d0.dofs.index(RIGID_NODE, kx), d0.dofs.index(RIGID_NODE, ky)]
        q[np.ix_(ij, ij)] = [[c, s], [-s, c]]
    for name in ("mass", "gyroscopic_per_rad_s", "stiffness", "stiffness_per_rad_s2"):
        a0, a1 = getattr(d0, name).toarray(), getattr(d1, name).toarray()
        assert np.max(np.abs(q.T @ a0 @ q - a1)) < 1e-13 * np.max(np.abs(a0)), name
    f0 = _lowest(_spring_system(d0), SPIN)[0][:20]
    f1 = _lowest(_spring_system(d1), SPIN)[0][:20]
    # Arnoldi accuracy; a double root (a +-n pair) is compared by its mean, which is better
    # conditioned than the split of the pair (seen 1.3e-8 between two start vectors)
    np.testing.assert_allclose(_cluster_means(f1), _cluster_means(f0), rtol=1e-8)


def _cluster_means(f, relative_gap=1e-7):
    """Each of the sorted values replaced by the mean of its cluster of near-equal values."""
    out = np.array(f, dtype=float)
    start = 0
    for i in range(1, len(out) + 1):
        if i == len(out) or out[i] - out[i - 1] > relative_gap * out[i]:
            out[start:i] = out[start:i].mean()
            start = i
    return out


def test_no_spin_squared_tilt_stiffness(spring_disk):
    """K2 has no entry on the rigid DOFs (eq. D.10)."""
    k2 = spring_disk.stiffness_per_rad_s2.toarray()
    rigid = spring_disk.dofs.indices(node=RIGID_NODE)
    assert not np.any(k2[rigid])


@pytest.mark.parametrize(
    "make, text",
    [
        (lambda: DiskGeometry(0.05, 0.04, 1e-3), "0.05"),
        (lambda: DiskGeometry(0.0, 0.04, 1e-3), "inner_radius_m = 0.0"),
        (lambda: DiskGeometry(0.01, 0.04, -1e-3), "thickness_m = -0.001"),
        (lambda: DiskMesh(0, 16), "n_radial = 0"),
        (lambda: DiskMesh(2, 3), "n_circumferential = 3"),
        (lambda: DiskMesh(2, 16, 0.0), "radial_grading = 0.0"),
        (lambda: Material(-1.0, 0.3, 2750.0), "youngs_modulus_pa = -1.0"),
    ],
)
def test_bad_input_raises_model_error_naming_the_value(make, text):
    with pytest.raises(ModelError, match=text.replace(".", r"\.")):
        make()


def test_nodal_diameter_resolution_check(spring_disk):
    check_resolves_nodal_diameters(spring_disk, 4)  # 16 >= 4 * 4
    with pytest.raises(ModelError, match="n_circumferential = 16"):
        check_resolves_nodal_diameters(spring_disk, 5)
