"""The heads' paths in the one chain runner: which commands try them, and that what they
return on the ``auto`` chain is what an independent path (dense, on the whole pencil) finds."""

from __future__ import annotations

import json

import numpy as np
import pytest

from heads_models import disk_text, head_text, model
from spindyn import cli
from spindyn.analyses.campbell import campbell, modes
from spindyn.analyses.heads_reduced import HEAD_PATHS, paths_before
from spindyn.infra.units import rpm_to_rad_s
from spindyn.solvers.sweep import sweep_modes

HEAD = head_text(stiffness_n_m=1e4, moving_mass_kg=1e-3, damping_n_s_m=0.2)


def test_the_heads_paths_go_first_on_the_auto_chain_of_a_model_with_heads_only():
    loaded = model(disk_text(2, 16) + HEAD).build_system()
    free = model(disk_text(2, 16)).build_system()
    assert paths_before(loaded, "auto") == HEAD_PATHS
    assert paths_before(loaded, "dense") == ()  # a named chain runs as named
    assert paths_before(free, "auto") == ()


def test_modes_and_campbell_of_a_model_with_heads_are_the_dense_paths_modes():
    """``modes`` and ``campbell`` on the auto chain accept the heads' paths' modes, and those
    equal the dense path's (the whole pencil, Jacobi-scaled QR, no reduced basis) to 1e-8."""
    m = model(disk_text(2, 16) + HEAD)
    system = m.build_system()
    rpm = 6000.0
    found = modes(m, rpm, n_modes=8)
    assert found.attempts[-1].accepted
    assert found.attempts[-1].solver.startswith("heads")
    (reference,) = sweep_modes(system, [float(rpm_to_rad_s(rpm))], 8, "dense", n_workers=1)
    np.testing.assert_allclose(found.frequency_hz, reference.frequencies_hz, rtol=1e-8)
    sweep = campbell(m, [0.0, rpm], n_modes=6)
    assert all(r.attempts[-1].solver.startswith("heads") for r in sweep.modal_results)
    np.testing.assert_allclose(
        sweep.modal_results[1].frequency_hz, reference.frequencies_hz[:6], rtol=1e-8
    )


def test_check_certifies_the_ends_of_a_model_with_heads_as_the_dense_path(tmp_path, capsys):
    """``spindyn check`` on a model with heads: the ends' certified frequency range equals the
    dense path's on the whole pencil."""
    text = disk_text(2, 16) + HEAD
    path = tmp_path / "model.toml"
    path.write_text(text, encoding="utf-8")
    code = cli.main(["check", str(path), "--rpm", "0:6000:3", "--modes", "6", "--json"])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    ends = json.loads(captured.out)["certified"]
    system = model(text).build_system()
    for end in ends:
        w = float(rpm_to_rad_s(end["speed_rpm"]))
        (reference,) = sweep_modes(system, [w], end["n_modes"], "dense", n_workers=1)
        assert end["min_freq_hz"] == pytest.approx(reference.frequencies_hz.min(), rel=1e-8)
        assert end["max_freq_hz"] == pytest.approx(reference.frequencies_hz.max(), rel=1e-8)
