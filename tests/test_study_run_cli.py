"""``spindyn study-run`` as a new user meets it (issue 26): every output with the mode a plain
``open`` gives, no empty ``parts/`` left, progress bars that end with their stage, and Ctrl-C at
the terminal (SIGINT to the whole foreground group, Dask's workers too) answered by one line."""

from __future__ import annotations

import contextlib
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from spindyn import cli
from spindyn.infra import atomic
from tolerance_helpers import hdd_study

ROOT = Path(__file__).resolve().parents[1]


@contextlib.contextmanager
def _umask(mask: int):
    previous = os.umask(mask)
    try:
        yield
    finally:
        os.umask(previous)


def test_a_temporary_has_the_mode_of_a_plain_open(tmp_path: Path) -> None:
    with _umask(0o027):
        assert atomic.plain_file_mode() == 0o640
        with atomic.atomic_path(tmp_path / "out.txt") as tmp:
            assert tmp.stat().st_mode & 0o777 == 0o640  # already while it is written
            tmp.write_text("x", encoding="utf-8")
        plain = tmp_path / "plain.txt"
        plain.write_text("x", encoding="utf-8")
    assert (tmp_path / "out.txt").stat().st_mode & 0o777 == plain.stat().st_mode & 0o777


def test_every_study_output_has_one_mode_and_no_parts_folder_is_left(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    study = hdd_study(tmp_path / "study.toml", samples=3)
    out = tmp_path / "out"
    with _umask(0o027):
        argv = ["study-run", str(study), "--serial", "--no-plots", "--out", str(out)]
        assert cli.main([*argv, "--progress", "always"]) == 0
    err = capsys.readouterr().err
    files = sorted(p for p in out.rglob("*") if p.is_file())
    assert {p.name for p in files} >= {"study.json", "results.parquet", "percentiles.csv"}
    assert {oct(p.stat().st_mode & 0o777) for p in files} == {oct(0o640)}
    assert not (out / "parts").exists()
    # each stage's bar reaches its end, and only then
    samples = re.findall(r"hdd_test: samples: +(\d+)%\|[^|]*\| (\d+)/(\d+)", err)
    summary = re.findall(r"hdd_test: summary: +(\d+)%\|[^|]*\| (\d+)/(\d+)", err)
    assert samples[-1] == ("100", "3", "3") and summary[-1] == ("100", "2", "2")
    assert all(int(done) < 3 for _, done, _ in samples[:-2])  # the end is reported at the end


def _descendants(pid: int) -> list[int]:
    """Every process below ``pid`` (the children of each of its threads, recursively)."""
    out, todo = [], [pid]
    while todo:
        parent = todo.pop()
        for task in Path(f"/proc/{parent}/task").glob("*"):
            with contextlib.suppress(OSError):
                for child in (task / "children").read_text().split():
                    out.append(int(child))
                    todo.append(int(child))
    return out


def _ignores_sigint(pid: int) -> bool:
    with contextlib.suppress(OSError):
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("SigIgn:"):
                return bool(int(line.split()[1], 16) & (1 << (signal.SIGINT - 1)))
    return False


def _workers_ready(pid: int, n: int) -> bool:
    """``n`` Dask worker processes under ``pid`` that have run their preload (SIGINT
    ignored)."""
    workers = []
    for child in _descendants(pid):
        with contextlib.suppress(OSError):
            if b"spawn_main" in Path(f"/proc/{child}/cmdline").read_bytes():
                workers.append(child)
    return len(workers) >= n and all(_ignores_sigint(w) for w in workers)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_ctrl_c_at_the_terminal_prints_one_line(tmp_path: Path) -> None:
    study = hdd_study(tmp_path / "study.toml", samples=5000)  # minutes of work: never done
    out = tmp_path / "out"
    run = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "spindyn.cli",
            "study-run",
            str(study),
            "--workers",
            "2",
            "--no-plots",
            "--out",
            str(out),
        ],  # fmt: skip
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=ROOT,
        start_new_session=True,  # its own foreground group, as a terminal makes
    )
    try:
        deadline = time.monotonic() + 300
        while not _workers_ready(run.pid, 2):
            assert run.poll() is None, run.communicate()
            assert time.monotonic() < deadline, "the workers did not start"
            time.sleep(0.2)
        os.killpg(run.pid, signal.SIGINT)  # what Ctrl-C does: the whole group
        stdout, stderr = run.communicate(timeout=120)
    finally:
        if run.poll() is None:
            os.killpg(run.pid, signal.SIGKILL)
            run.wait()
    assert run.returncode == 130, (run.returncode, stderr[-2000:])
    assert stderr.strip().splitlines() == ["spindyn: interrupted (Ctrl-C)"], stderr
    assert stdout == ""


def test_an_interrupt_in_a_deferred_block_is_raised_when_the_block_ends() -> None:
    from spindyn.infra.processes import interrupts_deferred

    reached = []
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)  # as the CLI runs
    try:
        with pytest.raises(KeyboardInterrupt):
            with interrupts_deferred():
                signal.raise_signal(signal.SIGINT)
                reached.append("end of the block")
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # restored
    finally:
        signal.signal(signal.SIGINT, previous)
    assert reached == ["end of the block"]


def test_an_interrupt_in_a_study_quiets_the_cluster_teardown_and_then_restores_logging(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    import logging

    from distributed import Client

    from spindyn.analyses.tolerance.runner import dask_client

    close = Client.close

    def noisy_close(self, *args, **kwargs):  # type: ignore[no-untyped-def]
        logging.getLogger("distributed.client").warning("a message of the teardown")
        return close(self, *args, **kwargs)

    monkeypatch.setattr(Client, "close", noisy_close)

    messages: list[str] = []

    class Kept(logging.Handler):
        def emit(self, record: logging.LogRecord) -> None:
            messages.append(record.getMessage())

    client_log = logging.getLogger("distributed.client")  # its own handler, not silenced
    kept = Kept()
    client_log.addHandler(kept)
    try:
        with pytest.raises(KeyboardInterrupt), dask_client(workers=1):
            raise KeyboardInterrupt
        assert logging.root.manager.disable == logging.NOTSET  # restored for the next study
        client_log.warning("a later warning")
    finally:
        client_log.removeHandler(kept)
    assert messages == ["a later warning"]  # nothing from the teardown, the rest as before
