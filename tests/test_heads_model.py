"""Heads in the model file: the substructure on the disk mesh, bad input (exit 2 naming the
field), and the cyclic path refusing a model whose symmetry a head breaks."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from heads_models import disk_text, head_text, model
from spindyn import cli
from spindyn.analyses.heads_basis import head_free_system
from spindyn.harmonics.decomposition import harmonic_transformation
from spindyn.solvers.sweep import sweep_modes
from spindyn.substructures.disk import DiskSubstructure
from spindyn.substructures.disk_surface import point_operators
from spindyn.substructures.head import HeadSubstructure


def test_head_is_a_point_of_the_disk_mesh():
    head_table = head_text(stiffness_n_m=1e4, angle_deg=10.0, pitch_stiffness_nm_rad=1.0)
    m = model(disk_text() + head_table)
    system = m.build_system()
    head, rows = system.part("h1")
    disk, disk_rows = system.part("disk1")
    assert isinstance(head, HeadSubstructure) and isinstance(disk, DiskSubstructure)
    # the head's copies of the disk DOFs are the disk's coordinates
    for copy, original in head.contact_ties():
        assert system.dof_index.of(copy.part, copy.node, copy.kind) == system.dof_index.of(
            original.part, original.node, original.kind
        )
    # w_P on the head equals the disk's interpolant at (r, theta) for any disk motion
    rng = np.random.default_rng(0)
    q = rng.standard_normal(system.n_dofs)
    value, radial, circ = point_operators(disk, [0.040], [np.radians(10.0)])
    x_disk = system.expand(q, "disk1")
    x_head = system.expand(q, "h1")
    assert head.value_row @ x_head == pytest.approx(float((value @ x_disk)[0]), rel=1e-13)
    assert head.pitch_row @ x_head == pytest.approx(float((circ @ x_disk)[0]), rel=1e-13)
    # one-level head: no DOFs of its own (the arm is ground)
    free, mapping = head_free_system(system)
    assert free.n_dofs == system.n_dofs and np.array_equal(np.sort(mapping), np.arange(free.n_dofs))


def test_point_slopes_are_derivatives_of_the_interpolant():
    system = model(disk_text()).build_system()
    disk, _ = system.part("disk1")
    q = np.random.default_rng(1).standard_normal(system.n_dofs)
    x = system.expand(q, "disk1")
    r, t, h = 0.0371, 0.4, 1e-6
    value, radial, circ = point_operators(disk, [r, r + h, r - h, r, r], [t, t, t, t + h, t - h])
    w = value @ x
    assert float((radial @ x)[0]) == pytest.approx((w[1] - w[2]) / (2 * h), rel=1e-6)
    assert float((circ @ x)[0]) == pytest.approx((w[3] - w[4]) / (2 * h * r), rel=1e-6)


def test_two_level_head_adds_the_slider_coordinate():
    slider = {"mass_kg": 2e-6, "air_bearing_stiffness_n_m": 5e5, "suspension_stiffness_n_m": 25.0}
    text = disk_text() + head_text(slider=slider) + head_text("h2", surface="down", slider=slider)
    system = model(text).build_system()
    free, mapping = head_free_system(system)
    assert system.n_dofs == free.n_dofs + 2
    head, _ = system.part("h2")
    assert head.surface == "down" and head.z_m == pytest.approx(-0.4e-3)


@pytest.mark.parametrize(
    ("fields", "field"),
    [
        ({"radius_m": 0.050}, "heads[0].radius_m"),  # off the disk
        ({"radius_m": 0.012}, "heads[0].radius_m"),  # inside the clamp
        ({"radius_m": 0.015}, "heads[0].radius_m"),  # on the clamp
        ({"stiffness_n_m": -10.0}, "heads[0].stiffness_n_m"),
        ({"damping_n_s_m": -1.0}, "heads[0].damping_n_s_m"),
        ({"disk": "disk9"}, "heads[0].disk"),
        ({"surface": "side"}, "heads[0].surface"),
        (
            {"slider": {"mass_kg": 1e-6, "air_bearing_stiffness_n_m": -5.0}},
            "heads[0].slider.air_bearing_stiffness_n_m",
        ),
    ],
)
def test_bad_head_exits_2_naming_the_field(
    fields: dict, field: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(disk_text() + head_text(**fields), encoding="utf-8")
    out_dir = tmp_path / "out"
    code = cli.main(["campbell", str(path), "--out", str(out_dir), "--modes", "2"])
    out, err = capsys.readouterr()
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and field in lines[0] and "fix" in lines[0], err
    assert "Traceback" not in err
    assert not out_dir.exists() or not any(out_dir.iterdir())


def test_duplicate_head_name_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]):
    path = tmp_path / "bad.toml"
    path.write_text(disk_text() + head_text("disk1"), encoding="utf-8")
    assert cli.main(["check", str(path)]) == 2
    assert "heads[0].name" in capsys.readouterr().err


def test_cyclic_path_refuses_a_model_with_a_head():
    system = model(disk_text() + head_text(stiffness_n_m=2e3, moving_mass_kg=1e-4)).build_system()
    assert harmonic_transformation(system) is None
    (modes,) = sweep_modes(system, [100.0], 6, "cyclic", n_workers=1)
    cyclic = modes.attempts[0]
    assert cyclic.solver == "cyclic" and not cyclic.accepted and "not applicable" in cyclic.reason
    # the head-free model keeps its harmonic blocks
    free, _ = head_free_system(system)
    assert harmonic_transformation(free) is not None


def test_a_disk_without_a_head_keeps_its_harmonic_blocks_beside_a_loaded_one():
    """The decomposition leaves out the disk a head touches and transforms the other: the
    cyclic path then solves the model exactly (its modes those of the dense solver)."""
    second = disk_text().split("[[disks]]")[1].replace('name = "disk1"', 'name = "disk2"')
    second = second.replace("z_m = 0.0", "z_m = 0.005")
    text = disk_text() + "[[disks]]" + second + head_text(stiffness_n_m=2e3, moving_mass_kg=1e-4)
    system = model(text).build_system()
    dec = harmonic_transformation(system)
    assert dec is not None and [d.name for d in dec.disks] == ["disk2"]
    speed = 300.0
    (cyclic,) = sweep_modes(system, [speed], 12, "cyclic", n_workers=1)
    (dense,) = sweep_modes(system, [speed], 12, "dense", n_workers=1)
    assert cyclic.solver == "cyclic"
    np.testing.assert_allclose(cyclic.frequencies_hz, dense.frequencies_hz, rtol=1e-9)
