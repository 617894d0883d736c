"""The paths that keep commands fast and lean: lazy imports at start-up, the streamed sweep
(no earlier chunk's mode shapes alive, memory flat in the number of speeds), the streamed CSV."""

from __future__ import annotations

import gc
import subprocess
import sys
import tracemalloc
import weakref

import numpy as np
import pytest

import spindyn.analyses.campbell as analysis
from factories import point_rotor
from spindyn.results import CsvStream
from spindyn.synthesis import synthesize

HEAVY = ("scipy", "matplotlib", "pandas", "pydantic")


def _modules_after(code: str) -> set[str]:
    out = subprocess.run(
        [sys.executable, "-c", f"{code}\nimport sys\nprint(' '.join(sys.modules))"],
        capture_output=True,
        text=True,
        check=True,
    )
    return set(out.stdout.split())


def test_import_spindyn_and_the_cli_parser_load_no_heavy_library():
    loaded = _modules_after("import spindyn, spindyn.cli\nspindyn.cli.build_parser()")
    assert not {m.split(".")[0] for m in loaded} & set(HEAVY)


def test_lazy_names_resolve_to_their_modules():
    import spindyn

    assert spindyn.campbell is analysis.campbell
    assert set(spindyn.__all__) <= set(dir(spindyn))
    with pytest.raises(AttributeError):
        _ = spindyn.no_such_name  # type: ignore[attr-defined]


def test_cli_solver_choices_are_the_solver_names():
    from spindyn.cli.common import SOLVER_CHOICES
    from spindyn.solvers.sweep import SOLVER_NAMES

    assert tuple(SOLVER_CHOICES) == tuple(SOLVER_NAMES)


@pytest.fixture
def small_chunks(monkeypatch):
    monkeypatch.setattr(analysis, "POSTPROCESS_BATCH_MAX_SPEEDS", 4)


def test_no_earlier_batch_of_mode_sets_survives(monkeypatch, small_chunks):
    """While the sweep streams, every ModeSet of the batches already post-processed is gone
    but the last speed's shapes, which the tracker keeps to continue the lines: what is alive
    is bounded by the batch in hand, not by the number of speeds."""
    stream = analysis.iter_sweep_modes
    alive: list[weakref.ref] = []
    counts = []

    def watching(*args, **kwargs):
        for item in stream(*args, **kwargs):  # the ModeSet, named by the workers
            gc.collect()
            counts.append(sum(r() is not None for r in alive))
            alive.append(weakref.ref(item.modes.shapes))
            yield item

    monkeypatch.setattr(analysis, "iter_sweep_modes", watching)
    system = synthesize([point_rotor()])
    result = analysis.campbell(system, np.linspace(0.0, 3000.0, 50), n_modes=3)
    assert len(counts) == 50
    assert max(counts) <= 4 + 1  # the batch being gathered and the tracker's last speed
    assert all(r.shapes is None for r in result.modal_results)


def test_streamed_sweep_runs_ahead_by_a_bounded_window(monkeypatch):
    """The workers run ahead of the caller by at most two chunks per worker of at most
    streamed.WINDOW_BYTES / (4 n_workers) each; the ModeSets come in the order of the speeds and
    agree with the ones of the list sweep within their certified bounds."""
    from factories import small_spindle
    from spindyn.infra import streamed
    from spindyn.solvers import sweep

    system = small_spindle(n_disks=2)
    per_speed = 16 * system.n_dofs * 8
    monkeypatch.setattr(streamed, "WINDOW_BYTES", 4 * 2 * per_speed * 3)  # chunks of 3
    speeds = np.linspace(0.0, 1000.0, 40)
    handed, solved = [], []
    attempt = sweep._attempt

    def counting(step, *args):
        if step.__name__ == "solve":
            solved.append(args[1])
        return attempt(step, *args)

    monkeypatch.setattr(sweep, "_attempt", counting)
    streamed = sweep.iter_sweep_modes(system, speeds, 8, n_workers=2, solver="sparse")
    for modes in streamed:
        handed.append(modes.spin_speed_rad_s)
        assert len(solved) - len(handed) <= 2 * 2 * 3  # threads: the counter sees every solve
    np.testing.assert_array_equal(handed, speeds)
    listed = sweep.sweep_modes(system, speeds[:5], 8, n_workers=1, solver="sparse")
    again = list(sweep.iter_sweep_modes(system, speeds[:5], 8, n_workers=2, solver="sparse"))
    for a, b in zip(listed, again, strict=True):
        # the same certified eigenvalues: within the two runs' error bounds (eq. S.28; the
        # threads may round differently, a degenerate pair by ~1e-11)
        bound_hz = (a.error_bounds + b.error_bounds) * np.abs(a.eigenvalues) / (2 * np.pi)
        assert np.all(np.abs(a.frequencies_hz - b.frequencies_hz) <= bound_hz)


def test_memory_is_flat_in_the_number_of_speeds(tmp_path, small_chunks):
    """Beyond one chunk of speeds, a streamed sweep's peak traced memory grows only by what the
    result keeps per speed: the lines (24 bytes per mode), the frequency tables (8 bytes per
    line) and, until the band is known (eq. N.8), each named mode's record for its CSV row
    (80 bytes: frequency, damping, residual, 5 energies, label, line) and each solved mode's
    line and frequency (16 bytes): here under 2 kB per speed (about 1.1 kB measured, with the
    CSV committed in 8 kB buffers; its text copy's 64 k-character buffer added ~0.7 kB here and
    made it flaky at 1.9-2.0 kB; one ModeSet of this model kept alive would add ~4 kB, and is
    caught directly by test_no_earlier_chunk_of_mode_sets_survives)."""
    system = synthesize([point_rotor()])

    def peak(n_speeds: int) -> int:
        gc.collect()
        tracemalloc.start()
        analysis.campbell(
            system,
            np.linspace(0.0, 3000.0, n_speeds),
            n_modes=5,
            keep_modal_results=False,
            csv_path=tmp_path / f"c{n_speeds}.csv",
        )
        top = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        return top

    peak(20)  # caches and first imports out of the way
    short, long = peak(60), peak(240)
    assert (long - short) / 180 <= 2000


def test_csv_stream_is_atomic(tmp_path):
    path = tmp_path / "out.csv"
    stream = CsvStream(path, ("a", "b"))
    stream.write([{"a": 1.0, "b": "x"}])
    assert not path.exists()
    stream.commit()
    stream.discard()
    assert path.read_text().splitlines() == ["a,b", "1,x"]
    failed = CsvStream(tmp_path / "never.csv", ("a",))
    failed.write([{"a": 2}])
    failed.discard()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv"]
