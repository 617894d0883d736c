"""The process-parallel sweep returns exactly what the serial sweep returns."""

import numpy as np

from factories import small_spindle
from spindyn.infra import streamed
from spindyn.solvers import sweep


def test_forked_workers_match_serial_sweep_bit_for_bit():
    system = small_spindle(n_disks=2)
    speeds = np.linspace(0.0, 1000.0, 2 * streamed.PROCESS_MIN_ITEMS_PER_WORKER)
    calls = []
    parallel = sweep.sweep_modes(
        system, speeds, 12, n_workers=2, progress=lambda d, t: calls.append((d, t))
    )
    serial = sweep.sweep_modes(system, speeds, 12, n_workers=1)
    assert [m.solver for m in parallel] == ["cyclic"] * len(speeds)
    for a, b in zip(parallel, serial, strict=True):
        np.testing.assert_array_equal(a.eigenvalues, b.eigenvalues)
        np.testing.assert_array_equal(a.shapes, b.shapes)
    assert calls[-1] == (len(speeds), len(speeds))
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)
