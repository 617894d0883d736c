"""``spindyn heads``: the files it writes, its JSON, and its one-line errors (exit 2)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from heads_models import disk_text, head_text
from spindyn import cli

HEAD = head_text(stiffness_n_m=1e4, moving_mass_kg=1e-3, damping_n_s_m=0.2)


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "model.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_heads_command_writes_the_zones_campbell_and_frf(tmp_path, capsys):
    path = _write(tmp_path, disk_text(2, 16) + HEAD)
    out = tmp_path / "out"
    code = cli.main(
        [
            "heads",
            str(path),
            "--rpm",
            "20000:40000:9",
            "--modes",
            "6",
            "--out",
            str(out),
            "--frf-max-hz",
            "800",
            "--json",
        ]
    )
    captured = capsys.readouterr()
    assert code == 0, captured.err
    payload = json.loads(captured.out)
    names = {Path(f).name for f in payload["files"]}
    assert names == {
        "heads_campbell.csv",
        "heads_zones.csv",
        "heads_campbell.png",
        "heads_frf.csv",
        "heads_frf.png",
    }
    kinds = {z["kind"] for z in payload["zones"]}
    assert kinds == {"divergence", "flutter"}  # above the critical speeds, with a dashpot
    zones = (out / "heads_zones.csv").read_text().splitlines()
    assert zones[0] == "kind,start_rpm,end_rpm,label,freq_hz,max_growth_rate_1_s"
    assert len(zones) == 1 + len(payload["zones"])
    # a point dashpot is the modes' only damping: at a resonance the mobility at the dashpot
    # is 1 / c (the dashpot takes the whole force), the same for every peak the head feels
    frf = pd.read_csv(out / "heads_frf.csv", comment="#")  # after the phase convention
    peaks = [p["freq_hz"] for p in payload["frf_peaks"]]
    assert len(peaks) >= 2
    for f in peaks:
        i = int(np.argmin(np.abs(frf["freq_hz"].to_numpy() - f)))
        assert frf["mobility_abs_m_s_n"][i] == pytest.approx(1.0 / 0.2, rel=2e-2)


@pytest.mark.parametrize(("argv", "expected"), [([], 600.0), (["--frf-rpm", "300"], 300.0)])
def test_the_frf_is_taken_at_the_operating_speed(tmp_path, capsys, argv, expected):
    """``operating_rpm`` of ``[speed_range]`` is where the FRF is taken (not the sweep's first
    speed); ``--frf-rpm`` overrides it; the JSON says which."""
    speeds = "[speed_range]\nstart_rpm = 0.0\nstop_rpm = 1000.0\ncount = 3\noperating_rpm = 600.0\n"
    path = _write(tmp_path, disk_text(2, 16) + HEAD + speeds)
    out = tmp_path / "out"
    code = cli.main(
        ["heads", str(path), "--modes", "6", "--out", str(out), "--frf-max-hz", "800", "--json"]
        + argv
    )
    captured = capsys.readouterr()
    assert code == 0, captured.err
    payload = json.loads(captured.out)
    assert payload["speed_rpm"] == [0.0, 500.0, 1000.0]
    assert payload["frf_rpm"] == expected


@pytest.mark.parametrize(
    ("text", "argv", "field"),
    [
        (disk_text(2, 16), [], "[[heads]]"),
        (disk_text(2, 16) + HEAD, ["--frf-head", "h9"], "h9"),
        (disk_text(2, 16) + HEAD, ["--frf-rpm", "1:2:3"], "--frf-rpm"),
        (disk_text(2, 16) + HEAD, ["--frf-max-hz", "-5"], "--frf-max-hz"),
    ],
)
def test_heads_command_bad_input_exits_2(tmp_path, capsys, text, argv, field):
    path = _write(tmp_path, text)
    out = tmp_path / "out"
    code = cli.main(["heads", str(path), "--rpm", "0:1000:2", "--out", str(out), *argv])
    captured = capsys.readouterr()
    assert code == 2
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and field in lines[0] and "fix" in lines[0], captured.err
    assert not out.exists() or not any(out.iterdir())
