"""Disk mode descriptors on analytic travelling waves and on modes of the disk model."""

from __future__ import annotations

import numpy as np
import pytest

from oracles.annular_plate import lowest_state_space_frequencies
from spindyn.dofs import RIGID_NODE, THETA_X, THETA_Y, W_R, W_R_THETA, W_THETA, W
from spindyn.elements.materials import Material
from spindyn.modal.disk_descriptors import disk_mode_descriptor
from spindyn.substructures.disk import DiskGeometry, DiskMesh, build_disk
from spindyn.synthesis import disk_only_system

GEOMETRY = DiskGeometry(0.015, 0.0475, 0.8e-3)
DISK = build_disk(
    "d", GEOMETRY, Material(72e9, 0.34, 2750.0), DiskMesh(3, 24), angle_offset_rad=0.1
)


def _wave(n: int, radial, radial_slope, direction: int) -> np.ndarray:
    """Nodal DOFs of w = R(r) e^{-i direction n theta} (direction +1 forward, -1 backward)."""
    x = np.zeros(DISK.n_dofs, complex)
    r, t = DISK.node_radius_m, DISK.node_angle_rad
    phase = np.exp(-1j * direction * n * t)
    x[DISK.dofs.indices(W)] = radial(r) * phase
    x[DISK.dofs.indices(W_R)] = radial_slope(r) * phase
    x[DISK.dofs.indices(W_THETA)] = -1j * direction * n * radial(r) * phase
    x[DISK.dofs.indices(W_R_THETA)] = -1j * direction * n * radial_slope(r) * phase
    return x


B, A = GEOMETRY.inner_radius_m, GEOMETRY.outer_radius_m
R0 = (lambda r: (r - B) ** 2, lambda r: 2 * (r - B))  # no nodal circle
MID = 0.5 * (A + B)
R1 = (lambda r: (r - B) ** 2 * (r - MID), lambda r: 2 * (r - B) * (r - MID) + (r - B) ** 2)


@pytest.mark.parametrize("n", [0, 1, 2, 3, 5])
@pytest.mark.parametrize("direction", [1, -1])
@pytest.mark.parametrize("profile, m", [(R0, 0), (R1, 1)])
def test_synthetic_travelling_waves(n, direction, profile, m):
    d = disk_mode_descriptor(DISK, 3.7 * np.exp(0.4j) * _wave(n, *profile, direction))
    assert d.nodal_diameters == n
    assert d.nodal_circles == m
    assert d.direction == ("" if n == 0 else ("f" if direction > 0 else "b"))
    assert d.harmonic_fraction == pytest.approx(1.0, abs=1e-12)


def test_standing_wave_has_no_direction_and_rigid_tilt_is_one_diameter():
    standing = _wave(2, *R0, 1) + _wave(2, *R0, -1)
    assert disk_mode_descriptor(DISK, standing).direction == ""
    # forward rigid rocking (theta_x, theta_y) = Re((1, -i) e^{i w t}) = (cos, sin): (0,1)f
    x = np.zeros(DISK.n_dofs, complex)
    x[DISK.dofs.index(RIGID_NODE, THETA_X)] = 1.0
    x[DISK.dofs.index(RIGID_NODE, THETA_Y)] = -1.0j
    d = disk_mode_descriptor(DISK, x)
    assert (d.nodal_diameters, d.nodal_circles, d.direction) == (1, 0, "f")
    # deflection theta_x r sin - theta_y r cos: RMS over the ring-weighted nodes ~ r_rms
    assert 0.03 < d.deflection_norm < 0.04


def test_labels_of_spinning_disk_modes():
    """Hub fixed, 10 000 rpm: the wave with the higher frequency of each pair travels forward."""
    system = disk_only_system([DISK])
    spin = 10000 * 2 * np.pi / 60
    f, _, vec = lowest_state_space_frequencies(
        system.mass, spin * system.gyroscopic_per_rad_s, system.stiffness_at(spin), 12
    )
    labels = [disk_mode_descriptor(DISK, system.transformation @ v) for v in vec.T]
    seen: dict[int, list[tuple[float, str]]] = {}
    for fi, d in zip(f, labels, strict=True):
        assert d.harmonic_fraction > 0.99
        if d.nodal_circles == 0:
            seen.setdefault(d.nodal_diameters, []).append((fi, d.direction))
    assert seen[0][0][1] == ""
    for n in (1, 2, 3):
        (f_low, d_low), (f_high, d_high) = seen[n][:2]
        assert (d_low, d_high) == ("b", "f")
        assert f_high - f_low == pytest.approx(2 * n * spin / (2 * np.pi), rel=1e-3)
