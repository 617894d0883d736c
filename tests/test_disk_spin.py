"""Spinning disk on a fixed hub: Lame membrane forces, rotating-frame frequencies vs a 1-D Ritz
oracle, fixed-frame split n f_spin, backward critical speeds."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import optimize

from oracles.annular_plate import (
    lame_membrane_forces,
    lowest_state_space_frequencies,
    ritz_rotating_frequencies_hz,
)
from spindyn.elements.materials import Material
from spindyn.elements.membrane import membrane_forces
from spindyn.modal.disk_descriptors import disk_mode_descriptor
from spindyn.substructures.disk import DiskGeometry, DiskMesh, build_disk
from spindyn.synthesis import disk_only_system

B, A, H = 0.015, 0.0475, 0.8e-3
E, NU, RHO = 72e9, 0.34, 2750.0
GEOMETRY = DiskGeometry(B, A, H)
MATERIAL = Material(E, NU, RHO)
RPM = 2 * np.pi / 60


@pytest.fixture(scope="module")
def disk():
    return build_disk("d", GEOMETRY, MATERIAL, DiskMesh(4, 24, 2.0))


def test_membrane_forces_match_lame_and_converge_at_rate_h2():
    r = np.linspace(B, A, 41)
    qr_ex, qt_ex = lame_membrane_forces(B, A, H, E, NU, RHO, r)
    scale = np.max(np.abs(qr_ex))
    qr, qt = membrane_forces(B, A, H, E, NU, RHO, r)
    assert np.max(np.abs(qr - qr_ex)) < 3e-4 * scale
    assert np.max(np.abs(qt - qt_ex)) < 3e-4 * scale
    errs = []
    sizes = (8, 16, 32, 64)
    for n in sizes:
        qr, qt = membrane_forces(B, A, H, E, NU, RHO, r, n_elements=n)
        errs.append(max(np.max(np.abs(qr - qr_ex)), np.max(np.abs(qt - qt_ex))))
    rate = np.polyfit(np.log(1.0 / np.array(sizes)), np.log(errs), 1)[0]
    assert 1.8 < rate < 2.3, f"rate {rate:.2f}"  # quadratic elements: stresses O(h^2)


def _signed_frequencies(disk, spin_rad_s):
    """{n: signed fixed-frame frequencies of the two lowest (m = 0, n) modes}; backward < 0."""
    system = disk_only_system([disk])
    f, _, vec = lowest_state_space_frequencies(
        system.mass, spin_rad_s * system.gyroscopic_per_rad_s, system.stiffness_at(spin_rad_s), 40
    )
    shapes = system.transformation @ vec
    out: dict[int, list[float]] = {}
    for f_i, x in zip(f, shapes.T, strict=True):
        d = disk_mode_descriptor(disk, x)
        if d.nodal_circles == 0 and d.nodal_diameters <= 5:
            sign = -1.0 if d.direction == "b" else 1.0
            pair = out.setdefault(d.nodal_diameters, [])
            if len(pair) < (1 if d.nodal_diameters == 0 else 2):
                pair.append(sign * f_i)
    return {n: sorted(v) for n, v in out.items()}


@pytest.mark.parametrize("rpm", [5400.0, 10000.0, 20000.0])
def test_fixed_frame_frequencies_are_rotating_frequency_plus_minus_n_spin(disk, rpm):
    spin = rpm * RPM
    f_spin = spin / (2 * np.pi)
    signed = _signed_frequencies(disk, spin)
    for n in range(6):
        f_r = ritz_rotating_frequencies_hz(B, A, H, E, NU, RHO, n, spin, n_modes=1)[0]
        if n == 0:
            fe = signed[0][0]
            assert abs(fe / f_r - 1) < 3e-3, (n, fe, f_r)
            continue
        low, high = signed[n][0], signed[n][-1]
        fe_rot = (high - low) / 2  # signed: n f_s + f_r and n f_s - f_r
        split = (high + low) / 2
        assert abs(fe_rot / f_r - 1) < 3e-3, (n, fe_rot, f_r)
        print(
            f"{rpm:.0f} rpm n={n}: f_r err {fe_rot / f_r - 1:+.2e}, "
            f"split/(n f_s) - 1 = {split / (n * f_spin) - 1:+.2e}"
        )
        assert abs(split / (n * f_spin) - 1) < 2e-3


def test_linear_model_keeps_only_softening_and_coriolis(disk):
    """nonlinear=False: f_r from the Ritz oracle without membrane stress (spin-softened)."""
    lin = build_disk("d", GEOMETRY, MATERIAL, DiskMesh(4, 24, 2.0), nonlinear=False)
    spin = 10000 * RPM
    signed = _signed_frequencies(lin, spin)
    for n in (1, 2, 3):
        # Rotating frame, no membrane stress: omega_r^2 = omega_0^2 (the Coriolis/softening
        # terms of the fixed frame only shift the fixed-frame pair by +-n Omega).
        f_r = ritz_rotating_frequencies_hz(B, A, H, E, NU, RHO, n, spin, n_modes=1, membrane=False)
        fe_rot = (signed[n][-1] - signed[n][0]) / 2
        assert abs(fe_rot / f_r[0] - 1) < 3e-3


def test_backward_critical_speeds(disk):
    """Omega_c: f_r(Omega) = n Omega / 2 pi. FE: K0 + Omega^2 K2 singular (s = 0 root)."""
    system = disk_only_system([disk])
    k0, k2 = system.stiffness.toarray(), system.stiffness_per_rad_s2.toarray()
    lam, vec = np.linalg.eig(np.linalg.solve(-k2, k0))
    good = np.isfinite(lam) & (np.abs(lam.imag) < 1e-9 * np.abs(lam)) & (lam.real > 0)
    omega_c = np.sqrt(lam.real[good])
    shapes = (system.transformation @ vec[:, good]).real
    found: dict[int, float] = {}
    for w, x in sorted(zip(omega_c, shapes.T, strict=True), key=lambda t: t[0]):
        d = disk_mode_descriptor(disk, x)
        if d.nodal_circles == 0:
            found.setdefault(d.nodal_diameters, w)
    for n in range(2, 6):
        exact = optimize.brentq(
            lambda s, n=n: (
                ritz_rotating_frequencies_hz(B, A, H, E, NU, RHO, n, s, n_modes=1)[0]
                - n * s / (2 * np.pi)
            ),
            100.0,
            1e5,
        )
        print(f"n={n}: critical {found[n] / RPM:.0f} rpm, oracle {exact / RPM:.0f} rpm")
        assert abs(found[n] / exact - 1) < 5e-3
