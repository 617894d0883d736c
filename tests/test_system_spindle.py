"""The disk-spindle-bearing-shaft system (issue 3, tests 2-4) against independent models."""

import numpy as np
import pytest

from factories import small_spindle
from spindyn.analyses.campbell import campbell, modes
from spindyn.solvers.dense import solve_state_space

SPIN_RAD_S = 600.0  # 5730 rpm


@pytest.mark.parametrize("spin", [0.0, SPIN_RAD_S])
def test_rigid_disks_agree_with_independent_rigid_disk_rotor(spin):
    """E_D x 1e4: the lowest (spindle) modes equal those of disks modelled as rigid bodies,
    and the difference vanishes like 1/E_D (the disks' compliance)."""
    # the five spindle modes below 3 kHz, far under the stiffened disks' own modes (> 60 kHz)
    rigid = solve_state_space(small_spindle(rigid_disks=True), spin, 5).frequencies_hz
    errors = []
    from spindyn.substructures.disk import DiskMesh

    coarse = DiskMesh(1, 8)  # the limit concerns the disks' rigid-body inertia, not the mesh
    for factor in (1e4, 1e5):
        stiff = solve_state_space(
            small_spindle(disk_stiffness_factor=factor, disk_mesh=coarse), spin, 5
        )
        errors.append(np.abs(stiff.frequencies_hz / rigid - 1.0))
    assert np.all(errors[1] < 1e-3)
    np.testing.assert_allclose(errors[0] / errors[1], 10.0, rtol=0.05)


@pytest.fixture(scope="module")
def spindle_modes():
    system = small_spindle()
    return system, modes(system, SPIN_RAD_S * 60 / (2 * np.pi), n_modes=40, solver="dense")


@pytest.fixture(scope="module")
def clamped_disk_modes():
    """One disk clamped to a fixed hub: the frequencies balanced modes must fall on."""
    from factories import ALUMINIUM
    from spindyn.elements.materials import Material
    from spindyn.substructures.disk import DiskGeometry, DiskMesh, build_disk
    from spindyn.synthesis import disk_only_system

    disk = build_disk(
        "d", DiskGeometry(15e-3, 47.5e-3, 0.8e-3), Material(**ALUMINIUM), DiskMesh(2, 16)
    )
    return solve_state_space(disk_only_system([disk]), SPIN_RAD_S, 30).frequencies_hz


def _balanced_offsets(result, clamped):
    """(n, relative offset from the nearest clamped-disk frequency, non-disk energy)."""
    out = []
    for i, lab in enumerate(result.labels):
        if lab.family == "B":
            f = result.frequency_hz[i]
            nearest = clamped[np.argmin(np.abs(clamped - f))]
            out.append(
                (lab.nodal_diameters, abs(f / nearest - 1), result.energy_fractions[i, 1:].sum())
            )
    return out


def test_balanced_modes_fall_on_clamped_disk_frequencies(spindle_modes, clamped_disk_modes):
    """n = 0 and n >= 2 balanced modes are exactly clamped-disk modes (the hub is axially
    rigid, and n >= 2 exerts no net force or moment). n = 1 balanced modes cancel their moments
    on a hub that is flexible in bending: close, and exact in the rigid-hub limit."""
    _, result = spindle_modes
    offsets = _balanced_offsets(result, clamped_disk_modes)
    assert {n for n, _, _ in offsets} >= {0, 1, 2, 3}
    for n, offset, outside in offsets:
        if n != 1:
            assert offset < 1e-7 and outside < 1e-10, n
        else:
            assert offset < 1e-3 and outside < 1e-2
    rigid_hub = modes(
        small_spindle(hub_stiffness_factor=1e4),
        SPIN_RAD_S * 60 / (2 * np.pi),
        n_modes=40,
        solver="dense",
    )
    for n, offset, outside in _balanced_offsets(rigid_hub, clamped_disk_modes):
        assert offset < 1e-6 and outside < 1e-6, n


def test_unbalanced_modes_exist_and_move_with_the_bearings(spindle_modes):
    _, result = spindle_modes
    names = [lab.label for lab in result.labels]
    for name in ("U(0,0)", "U(0,1)f", "U(0,1)b"):
        assert name in names, names
    stiffer = modes(
        small_spindle(bearing_radial_n_m=3e7, bearing_axial_n_m=1.4e7),
        SPIN_RAD_S * 60 / (2 * np.pi),
        n_modes=40,
        solver="dense",
    )
    for name in ("U(0,0)", "U(0,1)f", "U(0,1)b"):
        before = result.frequency_hz[names.index(name)]
        after = stiffer.frequency_hz[[lab.label for lab in stiffer.labels].index(name)]
        assert after > before * 1.005, name


def test_modes_with_two_or_more_nodal_diameters_ignore_the_spindle(spindle_modes):
    _, result = spindle_modes
    other = modes(
        small_spindle(bearing_radial_n_m=5e6, shaft_stiffness_factor=0.3, hub_stiffness_factor=3.0),
        SPIN_RAD_S * 60 / (2 * np.pi),
        n_modes=40,
        solver="dense",
    )
    high = [
        f
        for f, lab in zip(result.frequency_hz, result.labels, strict=True)
        if lab.nodal_diameters >= 2
    ]
    high_other = [
        f
        for f, lab in zip(other.frequency_hz, other.labels, strict=True)
        if lab.nodal_diameters >= 2
    ]
    assert len(high) >= 6
    np.testing.assert_allclose(sorted(high)[:6], sorted(high_other)[:6], rtol=1e-9)


def test_anisotropic_bearings_split_and_whirl_elliptically():
    iso = solve_state_space(small_spindle(rigid_disks=True), 0.0, 4)
    aniso = solve_state_space(small_spindle(rigid_disks=True, anisotropy=2.0), SPIN_RAD_S, 4)
    # QR's backward error is normwise (eps times the stiff hub's entries, everywhere); the
    # scaled residual of eq. S.10 divides it by the small weights of the hub's rigid-motion
    # coordinates (eq. Y.3), where the nodal coordinates had large ones: ~1e-10 here
    assert np.all(np.isfinite(aniso.frequencies_hz)) and np.all(aniso.residuals < 1e-8)
    # the degenerate rocking pair of the isotropic rotor at rest splits
    assert iso.frequencies_hz[1] - iso.frequencies_hz[0] < 1e-6 * iso.frequencies_hz[0]
    assert aniso.frequencies_hz[1] - aniso.frequencies_hz[0] > 1e-3 * aniso.frequencies_hz[0]


def test_system_invariants_and_imaginary_eigenvalues():
    system = small_spindle(n_disks=2)
    for mat in (system.mass, system.stiffness, system.stiffness_per_rad_s2):
        assert abs(mat - mat.T).max() <= 1e-12 * abs(mat).max()
    g = system.gyroscopic_per_rad_s
    assert abs(g + g.T).max() <= 1e-12 * abs(g).max()
    assert np.linalg.eigvalsh(system.mass.toarray()).min() > 0
    result = solve_state_space(system, SPIN_RAD_S, 30)
    assert np.all(np.abs(result.eigenvalues.real) <= 1e-8 * np.abs(result.eigenvalues))
    assert np.all(result.residuals < 1e-8)  # QR's, in the scaled norm: ~4e-11 (see above)


def test_campbell_sweep_names_every_line():
    result = campbell(
        small_spindle(n_disks=1), np.linspace(0, 10_000, 6), n_modes=12, solver="dense"
    )
    assert all(label for label in result.track_labels)
    assert np.all(np.isfinite(result.frequency_hz[:, :10]))
