"""Plots: the Campbell diagram's lines, labels and speed lines; mode-shape surfaces."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp
from threadpoolctl import threadpool_limits

from spindyn.analyses.campbell import campbell, modes
from spindyn.dofs import RIGID_NODE, THETA_X, W
from spindyn.model import load_model
from spindyn.plotting import new_figure, plot_campbell, plot_mode_shape
from spindyn.substructures.disk_surface import total_deflection
from test_cli import png_size
from test_model_factories import tiny_model, write_model


@pytest.fixture(autouse=True)
def _one_blas_thread():
    with threadpool_limits(limits=1):
        yield


@pytest.fixture(scope="module")
def tiny_result(tmp_path_factory: pytest.TempPathFactory):
    path = write_model(tmp_path_factory.mktemp("m") / "tiny.toml", tiny_model())
    model = load_model(path)
    with threadpool_limits(limits=1):
        return model, campbell(model, [0.0, 3000.0, 6000.0], n_modes=4)


def test_campbell_axes_lines_and_speed_lines(tiny_result) -> None:
    _, result = tiny_result
    measured = {"speed_rpm": np.array([3000.0]), "freq_hz": np.array([2000.0])}
    ax = plot_campbell(result, measured=measured)
    assert "rpm" in ax.get_xlabel() and "Hz" in ax.get_ylabel()
    lines = ax.get_lines()
    tracks = lines[: result.n_tracks]
    drawn = np.where(np.isnan(result.frequency_hz), result.exits_hz, result.frequency_hz)
    for t, line in enumerate(tracks):
        np.testing.assert_array_equal(line.get_xdata(), result.spin_speed_rpm)
        np.testing.assert_array_equal(line.get_ydata(), drawn[:, t])  # to the band's edge
    dashed = [ln for ln in lines if ln.get_linestyle() == "--"]
    assert len(dashed) == 4
    for n, line in enumerate(dashed, start=1):  # f = n rpm / 60
        x, y = np.asarray(line.get_xdata()), np.asarray(line.get_ydata())
        np.testing.assert_allclose(y, n * x / 60.0, rtol=1e-12)
    (points,) = [ln for ln in lines if ln.get_label() == "measured"]
    np.testing.assert_array_equal(points.get_xdata(), [3000.0])
    np.testing.assert_array_equal(points.get_ydata(), [2000.0])
    legend = {t.get_text() for t in ax.get_legend().get_texts()}
    assert set(result.track_labels) <= legend


def test_campbell_draws_into_a_given_axes_and_saves_a_real_png(tiny_result, tmp_path: Path) -> None:
    _, result = tiny_result
    fig = new_figure(6.0, 4.0)
    ax = fig.add_subplot()
    assert plot_campbell(result, ax=ax) is ax
    fig.savefig(tmp_path / "c.png", dpi=100)
    assert png_size(tmp_path / "c.png") == (600, 400)


def _coordinate_of(system, part: str, node: int, kind: str) -> int:
    """Column j of T0 that x[part, node, kind] names (eq. Y.3: for a DOF tied to a free
    beam's node, that node's deformation, which moves it alone)."""
    sub, rows = system.part(part)
    row = rows.start + sub.dofs.index(node, kind)
    cols = system.naming[row].indices
    assert len(cols) == 1
    return int(cols[0])


def test_disk_surface_of_a_rigid_tilt_is_the_plane_y(tiny_result) -> None:
    """theta_x = 1 tilts the disk: w = theta_x y (eq. C.2) everywhere, the clamp included."""
    model, _ = tiny_result
    system = model.build_system()
    q = np.zeros(system.n_dofs, dtype=complex)
    q[_coordinate_of(system, "d1", RIGID_NODE, THETA_X)] = 1.0
    disk, _ = system.part("d1")
    r = np.linspace(0.015, disk.geometry.outer_radius_m, 7)
    theta = np.linspace(-1.0, 7.0, 7)
    w = total_deflection(disk, system.expand(q, "d1"), r, theta)
    np.testing.assert_allclose(w, r * np.sin(theta), atol=1e-15)


def test_disk_surface_returns_the_elastic_deflection_at_the_nodes(tiny_result) -> None:
    """A nodal field w = cos(2 theta) r^2 put on the disk's w DOFs comes back at its nodes,
    and w = 0 on the clamped ring."""
    model, _ = tiny_result
    system = model.build_system()
    disk, rows = system.part("d1")
    q = np.zeros(system.n_dofs, dtype=complex)
    idx = disk.dofs.indices(kind=W)
    field = np.cos(2 * disk.node_angle_rad) * disk.node_radius_m**2
    for i, value in zip(idx, field, strict=True):
        q[_coordinate_of(system, "d1", disk.dofs.nodes[i], W)] = value
    x_disk = system.expand(q, "d1")
    w = total_deflection(disk, x_disk, disk.node_radius_m, disk.node_angle_rad)
    np.testing.assert_allclose(w, field, rtol=1e-12)
    clamp = total_deflection(disk, x_disk, np.full(5, 0.015), np.linspace(0, 6, 5))
    np.testing.assert_allclose(clamp, 0.0, atol=1e-15)
    assert isinstance(system.transformation, sp.csr_matrix | sp.csr_array)


def test_mode_shape_figure_has_a_panel_per_disk_and_one_for_the_beams(
    tiny_result, tmp_path: Path
) -> None:
    model, _ = tiny_result
    system = model.build_system()
    result = modes(model, 3000.0, n_modes=3)
    fig = plot_mode_shape(system, result, 0)
    titles = [ax.get_title() for ax in fig.axes]
    assert "hub / shaft" in titles
    assert any(ax.name == "3d" for ax in fig.axes)
    assert "Hz" in fig._suptitle.get_text()
    fig.savefig(tmp_path / "m.png", dpi=80)
    assert png_size(tmp_path / "m.png")[0] > 300
