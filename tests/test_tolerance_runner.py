"""Studies on Dask equal the serial loop bit for bit, and a resumed study recomputes nothing.

The serial reference is itself a resumed run (50 samples, then extended to 80), so the file
runs 80 + 80 + 10 + 30 samples of a coarse 3-disk spindle (0.06-0.3 s each) and two
LocalClusters. On two workers the 80 samples are 40 tasks of two (``runner._chunk_size``), so
the order in which they finish varies as it does in a long study.
"""

from __future__ import annotations

import shutil

import numpy as np
import pandas as pd
import pytest

from spindyn.analyses.tolerance import evaluate, load_study, read_results, run_study
from spindyn.analyses.tolerance.results import PARTS_DIR, RESULTS_FILE
from spindyn.analyses.tolerance.runner import dask_client
from tolerance_helpers import hdd_study

N = 80
FIRST = 50
"""Samples of the first serial run, which the second extends to N (a resume)."""


@pytest.fixture(scope="module")
def study_files(tmp_path_factory):
    root = tmp_path_factory.mktemp("study")
    return {
        "first": hdd_study(root / "first.toml", FIRST),
        "full": hdd_study(root / "full.toml", N),
        "root": root,
    }


@pytest.fixture(scope="module")
def serial(study_files, monkeypatch_module):
    """Serial run of FIRST samples, then extended to N in the same out dir (a resume)."""
    out = study_files["root"] / "serial-out"
    first = run_study(study_files["first"], out, serial=True, batch_rows=40)
    assert list(first["sample_id"]) == list(range(FIRST))
    calls: list[int] = []
    original = evaluate.evaluate_sample

    def counting(context, sample_id, values):
        calls.append(sample_id)
        return original(context, sample_id, values)

    monkeypatch_module.setattr(evaluate, "evaluate_sample", counting)
    full = run_study(study_files["full"], out, serial=True, batch_rows=40)
    monkeypatch_module.undo()
    return {"frame": full, "resumed_calls": calls, "out": out}


@pytest.fixture(scope="module")
def monkeypatch_module():
    with pytest.MonkeyPatch.context() as mp:
        yield mp


@pytest.fixture(scope="module")
def two_workers():
    with dask_client(workers=2) as client:
        yield client
    # leaving the context closed the client and the LocalCluster's worker processes


def _assert_bitwise_equal(a: pd.DataFrame, b: pd.DataFrame) -> None:
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    for column in a.columns:
        if a[column].dtype == np.float64:
            assert a[column].to_numpy().tobytes() == b[column].to_numpy().tobytes(), column


def test_resume_recomputes_only_the_missing_samples(serial):
    frame = serial["frame"]
    assert serial["resumed_calls"] == list(range(FIRST, N))
    assert list(frame["sample_id"]) == list(range(N))
    assert frame["error"].isna().all()
    assert np.isfinite(frame["U(0,1)b_hz@0rpm"]).all()
    # what is on disk is what was returned
    on_disk = read_results(serial["out"], load_study(serial["out"].parent / "full.toml"))
    _assert_bitwise_equal(on_disk, frame)
    assert (serial["out"] / RESULTS_FILE).is_file()


def test_two_workers_equal_the_serial_run_bit_for_bit(serial, study_files, two_workers, tmp_path):
    evaluations_before = sum(two_workers.run(lambda: evaluate.EVALUATIONS[0]).values())
    on_dask = run_study(study_files["full"], tmp_path / "dask-out", client=two_workers)
    _assert_bitwise_equal(on_dask, serial["frame"])
    per_worker = two_workers.run(lambda: evaluate.EVALUATIONS[0])
    assert len(per_worker) == 2 and sum(per_worker.values()) - evaluations_before == N
    # resume on the cluster: drop the finished results, keep N - 10 rows -> only 10 recomputed
    out = tmp_path / "resume-out"
    shutil.copytree(serial["out"], out)
    (out / RESULTS_FILE).unlink()
    kept = on_dask.iloc[: N - 10]
    assert not (out / PARTS_DIR).exists()  # a finished study removes its parts folder
    (out / PARTS_DIR).mkdir()
    kept.to_parquet(out / PARTS_DIR / "part-000000.parquet", index=False)
    before = sum(two_workers.run(lambda: evaluate.EVALUATIONS[0]).values())
    resumed = run_study(study_files["full"], out, client=two_workers)
    after = sum(two_workers.run(lambda: evaluate.EVALUATIONS[0]).values())
    assert after - before == 10
    _assert_bitwise_equal(resumed, serial["frame"])


def test_one_worker_equals_the_serial_run(serial, study_files, tmp_path):
    spec_30 = hdd_study(tmp_path / "thirty.toml", 30)
    on_one = run_study(spec_30, workers=1)
    _assert_bitwise_equal(on_one, serial["frame"].iloc[:30].reset_index(drop=True))


def test_a_different_study_is_not_resumed(serial, study_files, tmp_path):
    other = hdd_study(tmp_path / "other.toml", N, seed=8)
    from spindyn.infra.errors import InputError

    with pytest.raises(InputError, match="different study"):
        run_study(other, serial["out"], serial=True)
