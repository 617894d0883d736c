"""Frequency response: closed forms (1 DOF, rigid rotor), disk point evaluation, peaks, CLI."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from factories import COARSE_DISK_OVERRIDES, point_rotor
from spindyn.analyses.frf import (
    DiskPoint,
    disk_point_vector,
    frequency_response,
    modal_receptance,
    parse_disk_point,
)
from spindyn.cli import main
from spindyn.dofs import DISK_NODAL_KINDS, RIGID_NODE, THETA_X, THETA_Y, DofMap, W, Z
from spindyn.elements.materials import Material
from spindyn.infra.errors import ModelError
from spindyn.solvers.dense import solve_state_space
from spindyn.substructures.base import make_substructure
from spindyn.substructures.disk import DiskGeometry, DiskMesh, build_disk
from spindyn.synthesis import disk_only_system, synthesize

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
ALUMINIUM = Material(72e9, 0.34, 2750.0, "aluminium")
GEOMETRY = DiskGeometry(0.015, 0.0475, 0.8e-3)


def _direct(system, spin, force, response, freq_hz):
    """c^T (-w^2 M + i w G + K)^-1 f by dense solves (no modes)."""
    m, g, k = (
        a.toarray() for a in (system.mass, system.gyroscopic(spin), system.stiffness_at(spin))
    )
    out = []
    for f in freq_hz:
        w = 2 * np.pi * f
        out.append(response @ np.linalg.solve(-(w**2) * m + 1j * w * g + k, force))
    return np.array(out)


@pytest.mark.parametrize("zeta", [0.0, 0.01, 0.2])
def test_single_dof_matches_the_viscous_closed_form(zeta):
    mass, stiffness = 2.5, 4.0e6
    sub = make_substructure(
        name="m",
        category="rigid",
        dofs=DofMap.build("m", 0, (), (Z,)),
        rotating=False,
        mass=np.array([[mass]]),
        stiffness=np.array([[stiffness]]),
    )
    system = synthesize([sub])
    modes = solve_state_space(system, 0.0)
    wn = math.sqrt(stiffness / mass)
    freq = np.linspace(1.0, 3 * wn / (2 * np.pi), 301)
    h = modal_receptance(system, 0.0, modes.eigenvalues, modes.shapes, [1.0], [1.0], freq, zeta)
    w = 2 * np.pi * freq
    closed = 1.0 / (stiffness - mass * w**2 + 2j * zeta * wn * mass * w)
    np.testing.assert_allclose(h, closed, rtol=1e-10)


@pytest.mark.parametrize("spin_rad_s", [0.0, 300.0, 3000.0])
def test_gyroscopic_rigid_rotor_matches_the_inverse_dynamic_stiffness(spin_rad_s):
    """Left eigenvectors y = conj(x) (eq. F.2); at rest the tilt pair is degenerate (F.4)."""
    system = synthesize([point_rotor(stiffness=(1e6, 1e6, 4e6, 1e3, 1e3))])
    modes = solve_state_space(system, spin_rad_s)
    freq = np.array([1.0, 7.0, 45.0, 140.0, 600.0])
    unit = np.eye(5)
    for i, j in [(3, 3), (3, 4), (4, 3), (0, 0), (0, 2), (2, 2)]:
        h = modal_receptance(
            system, spin_rad_s, modes.eigenvalues, modes.shapes, unit[i], unit[j], freq, 0.0
        )
        exact = _direct(system, spin_rad_s, unit[i], unit[j], freq)
        np.testing.assert_allclose(h, exact, rtol=1e-9, atol=1e-14 * np.abs(exact).max())


def test_full_modal_sum_equals_direct_solve_on_a_spinning_disk():
    disk = build_disk("d", GEOMETRY, ALUMINIUM, DiskMesh(1, 8))
    system = disk_only_system([disk])
    spin = 2 * np.pi * 7000 / 60
    modes = solve_state_space(system, spin)  # all modes: no truncation
    f = disk_point_vector(system, DiskPoint("d", 0.045, 0.3))
    c = disk_point_vector(system, DiskPoint("d", 0.04, 2.0))
    freq = np.array([50.0, 333.0, 1234.0])
    h = modal_receptance(system, spin, modes.eigenvalues, modes.shapes, f, c, freq, 0.0)
    np.testing.assert_allclose(h, _direct(system, spin, f, c, freq), rtol=1e-8)


def test_point_vector_at_a_node_picks_its_w_dof_and_the_rigid_motion():
    disk = build_disk("d", GEOMETRY, ALUMINIUM, DiskMesh(2, 8), angle_offset_rad=0.1)
    system = synthesize([disk])  # rigid DOFs free: x = q
    k = 8 + 3  # ring 2, column 3
    r, t = float(disk.node_radius_m[k]), float(disk.node_angle_rad[k])
    c = disk_point_vector(system, DiskPoint("d", r, t))
    expected = np.zeros(disk.n_dofs)
    expected[disk.dofs.index(k, W)] = 1.0
    expected[disk.dofs.index(RIGID_NODE, Z)] = 1.0
    expected[disk.dofs.index(RIGID_NODE, THETA_X)] = r * math.sin(t)
    expected[disk.dofs.index(RIGID_NODE, THETA_Y)] = -r * math.cos(t)
    np.testing.assert_allclose(c, expected, atol=1e-14)


def _interpolation_error(n_theta: int, angular: bool = True) -> float:
    """Max error of the Hermite interpolant of w = (r - b)^3 cos(2 theta) at element centres;
    ``angular=False``: of w = (r - b)^3, a cubic in r that the basis holds exactly."""
    disk = build_disk("d", GEOMETRY, ALUMINIUM, DiskMesh(2, n_theta))
    system = disk_only_system([disk])
    b = GEOMETRY.inner_radius_m
    index = system.dof_index
    q = np.zeros(system.n_dofs)
    for node, (r, t) in enumerate(zip(disk.node_radius_m, disk.node_angle_rad, strict=True)):
        cos, sin = (math.cos(2 * t), -2 * math.sin(2 * t)) if angular else (1.0, 0.0)
        values = {
            "w": (r - b) ** 3 * cos,
            "w_r": 3 * (r - b) ** 2 * cos,
            "w_theta": (r - b) ** 3 * sin,
            "w_r_theta": 3 * (r - b) ** 2 * sin,
        }
        for kind in DISK_NODAL_KINDS:
            q[index.of("d", node, kind)] = values[kind]
    radii = disk.mesh.radial_nodes_m(GEOMETRY)
    errors = []
    for ring in range(2):
        for col in range(n_theta):
            r = 0.5 * (radii[ring] + radii[ring + 1])
            t = (col + 0.5) * 2 * np.pi / n_theta
            w = disk_point_vector(system, DiskPoint("d", r, t)) @ q
            exact = (r - b) ** 3 * (math.cos(2 * t) if angular else 1.0)
            errors.append(abs(w - exact))
    return max(errors)


def test_point_evaluation_is_exact_in_r_and_converges_as_h4_in_theta():
    assert _interpolation_error(8, angular=False) < 1e-18  # w itself is ~ 3e-5 m^3
    counts = np.array([16, 32, 64, 128])  # asymptotic range (8 -> 16 gives a slope of 3.6)
    errors = np.array([_interpolation_error(int(n)) for n in counts])
    slope = np.polyfit(np.log(1.0 / counts), np.log(errors), 1)[0]
    assert slope == pytest.approx(4.0, abs=0.15)


def test_bad_points_are_clear_errors():
    system = disk_only_system([build_disk("d", GEOMETRY, ALUMINIUM, DiskMesh(1, 8))])
    with pytest.raises(ModelError, match="outside"):
        disk_point_vector(system, DiskPoint("d", 0.06, 0.0))
    with pytest.raises(ModelError, match="no disk named"):
        disk_point_vector(system, DiskPoint("e", 0.04, 0.0))
    with pytest.raises(ModelError, match="DISK:R_M:THETA_DEG"):
        parse_disk_point("d:0.04")
    p = parse_disk_point("d:0.04:90")
    assert p.radius_m == 0.04 and p.angle_rad == pytest.approx(math.pi / 2)


def test_peaks_sit_at_the_natural_frequencies_of_a_spinning_disk():
    disk = build_disk("d", GEOMETRY, ALUMINIUM, DiskMesh(2, 16))
    system = disk_only_system([disk])
    rpm = 5400.0
    point = DiskPoint("d", 0.045, 0.2)
    zeta = 1e-3
    frf = frequency_response(
        system,
        rpm,
        point,
        point,
        damping_ratio=zeta,
        max_frequency_hz=1000,
        n_modes=12,
        solver="dense",
    )
    peaks = frf.peaks()
    found = np.array([f for _, f, _ in peaks])
    nat = np.unique(np.round(frf.natural_frequency_hz[frf.natural_frequency_hz < 1000], 6))
    # a driving point off every nodal line excites each (n, m) wave: one peak per frequency
    assert len(found) == len(nat)
    np.testing.assert_allclose(np.sort(found), nat, rtol=zeta)
    # with n f_spin splitting, forward and backward waves differ by 2 n f_spin
    labels = {lab for lab, _, _ in peaks}
    assert {"B(0,0)", "B(0,1)b", "B(0,1)f"} <= labels


def test_cli_frf_writes_csv_and_png_and_names_peaks(tmp_path, capsys):
    out = tmp_path / "frf"
    code = main(
        [
            "frf",
            str(EXAMPLES / "disk_only.toml"),
            "--rpm",
            "5400",
            "--modes",
            "9",
            "--fmax",
            "800",
            "--force",
            "disk2:0.045:10",
            "--out",
            str(out),
            *[arg for o in COARSE_DISK_OVERRIDES for arg in ("--set", o)],
        ]
    )
    assert code == 0
    text = capsys.readouterr().out
    assert "B(0,0)" in text
    with open(out / "frf.csv", newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(r for r in handle if not r.startswith("#")))
    assert float(rows[-1]["freq_hz"]) == pytest.approx(800.0)
    assert (out / "frf.png").stat().st_size > 1000


@pytest.mark.parametrize(
    "extra", [["--damping", "1.5"], ["--fmax", "-3"], ["--force", "disk9:0.04:0"]]
)
def test_cli_frf_bad_input_exits_2_without_outputs(tmp_path, capsys, extra):
    out = tmp_path / "bad"
    code = main(["frf", str(EXAMPLES / "disk_only.toml"), "--rpm", "0", "--out", str(out), *extra])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err
    assert not out.exists()
