"""Issue 26: an ordinary stiffness contrast is certified, and right.

The new user's FDB drive (an Euler hub, a steel sleeve r 1.5 ... 10 mm and 7.5 mm long, on
films solved from 500 rpm) was refused at every speed: a mode that rocks the stiff hub on the
soft low-speed film is, in the hub's nodal coordinates, a small difference of large stiffness
entries, and the rounding bound (eq. S.28) rightly said the digits were lost (the paths
disagreed by 1e-7 ... 1e-5). A free beam is now assembled in floating-frame coordinates
(docs/theory.md, eq. Y.3), where its stiffness acts on its deformation only: the model is
certified at every speed and agrees with tests/oracles/floating_frame.py (the same coordinates
built from the parts and ties alone, solved by its own dense eigensolver) to 1e-9. The rigid
rotor's closed form at contrasts of 1e8 ... 1e10 is in test_solver_acceptance_degenerate.py.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from factories import EXAMPLES
from oracles.floating_frame import floating_frame_eigenvalues
from solver_acceptance import certification_failures
from spindyn import cli
from spindyn.elements.materials import Material
from spindyn.floating_frame import floating_frames, frame_shift
from spindyn.infra.units import rpm_to_rad_s
from spindyn.model.build import load_model
from spindyn.solvers.sweep import sweep_modes
from spindyn.substructures.beam import BeamSection, build_beam

EPS = float(np.finfo(float).eps)
AGREEMENT = 1e-9
"""Two implementations of the same formulation, two eigensolvers: measured 4e-13."""
FILM_SPEEDS_RPM = "[500.0, 10000.0]"
SWEEP_RPM = (500.0, 1000.0, 2500.0, 5400.0, 10000.0)


def user_model_text() -> str:
    """examples/fdb_spindle.toml as the issue's user built it: the hub an Euler beam 7.5 mm
    long (z = 1 ... 8.5 mm), the films' speed grid from 500 rpm."""
    text = Path(EXAMPLES / "fdb_spindle.toml").read_text(encoding="utf-8")
    edits = [
        ('theory = "timoshenko"', 'theory = "euler"'),
        ("z_start_m = 1.0e-3, z_end_m = 9.0e-3", "z_start_m = 1.0e-3, z_end_m = 8.5e-3"),
        (
            "speed_rpm = [1000.0, 2500.0, 4000.0, 5400.0, 7200.0, 9000.0, 12000.0, 15000.0]",
            f"speed_rpm = {FILM_SPEEDS_RPM}",
        ),
        (
            "start_rpm = 1000.0\nstop_rpm = 15000.0\ncount = 15",
            "start_rpm = 500.0\nstop_rpm = 10000.0\ncount = 6",
        ),
    ]
    for old, new in edits:
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    return text


@pytest.fixture(scope="module")
def user_model(tmp_path_factory):
    path = tmp_path_factory.mktemp("user") / "euler_hub_fdb.toml"
    path.write_text(user_model_text(), encoding="utf-8")
    return path


def test_the_user_model_is_certified_at_every_speed_and_right(user_model):
    system = load_model(user_model).build_system()
    speeds = [float(w) for w in rpm_to_rad_s(SWEEP_RPM)]
    found = sweep_modes(system, speeds, 12, n_workers=1)
    assert len(found) == len(speeds)
    for w, modes in zip(speeds, found, strict=True):
        assert certification_failures(modes) == []
        reference = floating_frame_eigenvalues(system, "hub", w)
        for lam in modes.eigenvalues:
            off = np.min(np.abs(reference - lam)) / abs(lam)
            assert off <= AGREEMENT, (w, lam, off)
        # the hub's rocking on the film is among them: a soft mode of a 1e9-stiff part
        assert modes.frequencies_hz[0] < 100.0


def test_the_cli_runs_the_user_model(user_model, tmp_path, capsys):
    code = cli.main(["campbell", str(user_model), "--out", str(tmp_path), "--progress", "never"])
    err = capsys.readouterr().err
    assert code == 0, err
    assert (tmp_path / "campbell.csv").exists()


def test_a_free_beam_floats_and_a_clamped_one_does_not():
    """The hub (on bearings) gets a floating frame (eq. Y.3), the shaft (clamped at the base)
    keeps its coordinates; the coordinates of the hub's first node carry its rigid motion."""
    system = load_model(EXAMPLES / "hdd_3disk.toml").build_system()
    parts = load_model(EXAMPLES / "hdd_3disk.toml").build_parts()
    offsets = np.cumsum([0] + [s.n_dofs for s in parts.substructures])
    frames = floating_frames(parts.substructures, offsets, system.ties)
    assert [f.part for f in frames] == ["hub"]
    hub, rows = system.part("hub")
    t = system.transformation[rows]
    # a unit rigid turn theta_y at the first node moves node i by its arm in u
    q = np.zeros(system.n_dofs)
    q[system.coordinate("hub", 0, "theta_y")] = 1.0
    x = t @ q
    u = hub.dofs.indices(kind="u")
    np.testing.assert_allclose(x[u], hub.node_z_m - hub.node_z_m[0], rtol=1e-15, atol=1e-18)


@pytest.mark.parametrize("theory", ["euler", "rayleigh", "timoshenko"])
def test_the_frame_is_the_beams_null_space(theory):
    """S's rigid motions (``frame_shift``) are the null space of the beam's K0: K0 T S on the
    first node's coordinates vanishes to rounding, so dropping it (eq. Y.3) changes nothing
    but rounding."""
    beam = build_beam(
        "hub",
        [1e-3, 1.7e-3, 2.9e-3, 4.0e-3, 6.5e-3, 8.5e-3],
        [
            BeamSection(10e-3, 1.5e-3),
            BeamSection(10e-3, 1.5e-3),
            BeamSection(6e-3, 1.5e-3),
            BeamSection(6e-3, 1.5e-3),
            BeamSection(4e-3),
        ],
        Material(200e9, 0.3, 7900.0),
        rotating=True,
        theory=theory,
    )
    ties = sp.identity(beam.n_dofs, format="csr")
    (frame,) = floating_frames([beam], np.array([0, beam.n_dofs]), ties)
    s = sp.identity(beam.n_dofs, format="csr") + frame_shift([frame], beam.n_dofs)
    first = frame.coordinates[0]
    rigid = (s @ sp.identity(beam.n_dofs, format="csr")[:, first]).toarray()
    k = beam.stiffness
    assert np.all(np.abs(k @ rigid) <= 64 * EPS * (np.abs(k) @ np.abs(rigid)) + 1e-300)
    assert np.linalg.matrix_rank(rigid) == 4


def test_a_model_beyond_double_precision_is_refused_naming_the_dofs():
    """Every modulus 1e300 Pa: the Jacobi weights (eq. S.10) span 1e298, the floor would
    replace real weights, and the scaled residual could not see the error: refused before
    any path runs, one line naming the two DOFs and the fix."""
    from factories import small_spindle
    from spindyn.infra.errors import SolverError
    from spindyn.substructures.disk import DiskMesh

    e = 1e300
    system = small_spindle(
        n_disks=1,
        disk_mesh=DiskMesh(1, 8),
        shaft_stiffness_factor=e / 200e9,
        hub_stiffness_factor=e / 72e9,
        disk_stiffness_factor=e / 72e9,
    )
    with pytest.raises(SolverError) as err:
        sweep_modes(system, [0.0, 100.0], 6, n_workers=1)
    message = str(err.value)
    assert "\n" not in message and "times those of" in message and "fix:" in message
    assert "0 ... 954.93 rpm" in message
