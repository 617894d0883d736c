"""Issue 9, "Done when" 1: a clamped paper disk past its critical speeds.

The paper disk (examples/disk_only.toml: b = 15 mm clamped to a fixed hub, a = 47.5 mm,
h = 0.8 mm, aluminium) on a 3 x 32 mesh, at 32 000, 35 000 and 40 000 rpm, stiffened and
linear. Between 31 000 and 41 000 rpm the backward waves n = 2...5 (stiffened) and n = 1...5
(linear) pass their critical speeds: K0 + Omega^2 K2 is indefinite there.

Reference (independent of the package's FE code): the 1-D Ritz solution of the spinning
Kirchhoff plate per nodal-diameter count n with the exact Lame membrane stresses
(tests/oracles/annular_plate.py, ``ritz_rotating_frequencies_hz``; ``membrane=False`` for the
linear model). A wave R(r) e^{i(omega t - n theta)} seen in the fixed frame with signed
frequency s (s > 0 forward, s < 0 backward) has the rotating-frame frequency
f_r = |s - n f_spin|: forward f_r = f - n f_s, backward f_r = f + n f_s below its critical
speed, and f_r = n f_s - f for a reflected backward wave past it (now travelling forward in
the fixed frame, still backward relative to the disk).
"""

from __future__ import annotations

import numpy as np
import pytest

from oracles.annular_plate import ritz_rotating_frequencies_hz
from solver_acceptance import certification_failures, relative_difference
from spindyn.elements.materials import Material
from spindyn.modal.disk_descriptors import disk_mode_descriptor
from spindyn.solvers.sweep import sweep_modes
from spindyn.substructures.disk import DiskGeometry, DiskMesh, build_disk
from spindyn.synthesis import disk_only_system

B, A, H = 15e-3, 47.5e-3, 0.8e-3
E, NU, RHO = 72e9, 0.34, 2750.0
RPM = np.pi / 30.0
SPEEDS_RPM = (32000.0, 35000.0, 40000.0)
MAX_NODAL_DIAMETERS = 6
N_MODES = 40  # every (0, n <= 6) wave lies among the lowest 40 at these speeds
FREQUENCY_TOLERANCE = 3e-3  # issue 9: 0.3 % of the rotating-frame frequency
AGREEMENT_TOLERANCE = 1e-6  # auto, dense and sparse: relative frequency difference
SOLVERS = ("auto", "dense", "sparse")


@pytest.fixture(scope="module", params=[True, False], ids=["stiffened", "linear"])
def disk_model(request):
    disk = build_disk(
        "d", DiskGeometry(B, A, H), Material(E, NU, RHO), DiskMesh(3, 32), nonlinear=request.param
    )
    system = disk_only_system([disk])
    solved = {
        (rpm, name): sweep_modes(system, [rpm * RPM], N_MODES, solver=name, n_workers=1)[0]
        for rpm in SPEEDS_RPM
        for name in SOLVERS
    }
    return request.param, disk, system, solved


@pytest.mark.parametrize("rpm", SPEEDS_RPM)
@pytest.mark.parametrize("solver", SOLVERS)
def test_every_m0_wave_matches_the_ritz_plate_in_the_rotating_frame(disk_model, solver, rpm):
    stiffened, disk, system, solved = disk_model
    modes = solved[(rpm, solver)]
    assert certification_failures(modes) == []
    assert not modes.is_rigid_body.any(), modes.path
    assert np.all(modes.frequencies_hz > 0.5), modes.frequencies_hz.min()
    spin = rpm * RPM
    f_spin = spin / (2 * np.pi)
    x = system.expand(modes.shapes, "d")
    labels = [disk_mode_descriptor(disk, x[:, i]) for i in range(modes.n_modes)]
    n_reflected = 0
    for n in range(MAX_NODAL_DIAMETERS + 1):
        f_r = ritz_rotating_frequencies_hz(B, A, H, E, NU, RHO, n, spin, membrane=stiffened)[0]
        waves = [
            (f, d)
            for f, d in zip(modes.frequencies_hz, labels, strict=True)
            if d.nodal_circles == 0 and d.nodal_diameters == n
        ]
        assert len(waves) == (1 if n == 0 else 2), (n, [(f, d.label) for f, d in waves])
        signed = np.array([f if d.direction == "f" else -f for f, d in waves])
        rotating = signed - n * f_spin
        assert np.all(np.abs(np.abs(rotating) / f_r - 1) < FREQUENCY_TOLERANCE), (n, rotating, f_r)
        if n == 0:
            continue
        # one wave forward, one backward relative to the disk; the backward one is seen
        # backward in the fixed frame below its critical speed and forward (reflected) past it
        assert sorted(np.sign(rotating)) == [-1.0, 1.0], (n, rotating)
        backward = int(np.argmin(rotating))
        supercritical = n * f_spin > f_r
        n_reflected += supercritical
        assert waves[backward][1].direction == ("f" if supercritical else "b"), (
            n,
            waves[backward][1].label,
            f_r,
            n * f_spin,
        )
    assert n_reflected >= 1  # every speed tests at least one reflected wave


@pytest.mark.parametrize("rpm", SPEEDS_RPM)
def test_auto_dense_and_sparse_agree(disk_model, rpm):
    _, _, _, solved = disk_model
    ref = solved[(rpm, "dense")].frequencies_hz
    for name in ("auto", "sparse"):
        diff = relative_difference(solved[(rpm, name)].frequencies_hz, ref)
        assert diff < AGREEMENT_TOLERANCE, (name, rpm, diff)
