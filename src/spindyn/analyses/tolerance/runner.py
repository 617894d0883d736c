"""Run a study: a serial loop, or Dask distributed (a LocalCluster, or a scheduler by address).

The runner only schedules: the design (``sampling``) fixes every sample's values from (seed, id)
before anything runs, each worker evaluates with BLAS limited to one thread, and the rows are
sorted by sample id at the end, so the results do not depend on the worker count or the order in
which samples finish. With an output directory the finished rows are written in Parquet parts as
they arrive; a rerun skips every sample already on disk (``results.ResultStore``).
"""

from __future__ import annotations

import contextlib
import logging
import os
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import pandas as pd

from spindyn.analyses.tolerance.evaluate import StudyContext, evaluate_batch
from spindyn.analyses.tolerance.results import ResultStore, to_frame
from spindyn.analyses.tolerance.sampling import sample_values
from spindyn.analyses.tolerance.spec import StudySpec, load_study
from spindyn.infra.errors import InputError
from spindyn.infra.processes import interrupts_deferred

ONE_THREAD_ENV = {
    "OPENBLAS_NUM_THREADS": "1",
    "OMP_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "MPLBACKEND": "Agg",
}
"""Environment of each LocalCluster worker process (BLAS/OpenMP at one thread per worker)."""

WORKER_PRELOAD = "spindyn.analyses.tolerance.quiet_worker"
"""The module every LocalCluster worker runs as it starts (Dask's ``preload``): it leaves
Ctrl-C to this process."""

DEFAULT_BATCH_ROWS = 50
"""Rows per Parquet part (a crash loses at most this many finished samples)."""

MAX_CHUNK = 16
"""Most samples in one Dask task."""


def _as_spec(study: str | os.PathLike[str] | StudySpec) -> StudySpec:
    return study if isinstance(study, StudySpec) else load_study(study)


def default_workers() -> int:
    return max(1, os.cpu_count() or 1)


@contextmanager
def dask_client(
    scheduler: str | None = None, workers: int | None = None, client: Any = None
) -> Iterator[Any]:
    """A distributed ``Client``: the one given, one connected to ``scheduler`` (an address such
    as ``tcp://10.0.0.1:8786``), or one on a new LocalCluster of ``workers`` single-threaded
    worker processes, closed on exit."""
    if client is not None:
        yield client
        return
    import dask
    from distributed import Client, LocalCluster

    if scheduler:
        with Client(scheduler) as connected:
            yield connected
        return
    n = default_workers() if workers is None else int(workers)
    if n < 1:
        raise InputError("--workers must be >= 1; fix: give a whole number of worker processes")
    disabled = logging.root.manager.disable
    try:
        with contextlib.ExitStack() as stack:
            # a Ctrl-C while the cluster starts is handled once it has started (and is then
            # closed by the stack), not inside LocalCluster, whose half-made state fails at exit
            with (
                interrupts_deferred(),
                dask.config.set({"distributed.nanny.pre-spawn-environ": ONE_THREAD_ENV}),
            ):
                cluster = stack.enter_context(
                    LocalCluster(
                        n_workers=n,
                        threads_per_worker=1,
                        processes=True,
                        dashboard_address=":0",  # a free port: never clash with another cluster
                        silence_logs=logging.ERROR,
                        env=ONE_THREAD_ENV,
                        preload=[WORKER_PRELOAD],
                    )
                )
                local = stack.enter_context(Client(cluster))
            try:
                yield local
            except KeyboardInterrupt:
                # the user stopped the study: what the cluster logs as it is torn down (cancelled
                # tasks, closed connections; distributed.client has a handler of its own, which
                # silence_logs leaves alone) is not news, and the command says it in one line
                logging.disable(logging.CRITICAL)
                raise
    finally:
        logging.disable(disabled)


def _serial_batches(context: StudyContext, pending: list[int]) -> Iterator[list[dict[str, Any]]]:
    for i in pending:
        yield evaluate_batch(context, [(i, sample_values(context.spec, i))])


def _chunk_size(n_pending: int, n_workers: int) -> int:
    """About 16 tasks per worker, at most ``MAX_CHUNK`` samples each."""
    return max(1, min(MAX_CHUNK, n_pending // (16 * max(1, n_workers))))


def _dask_batches(
    context: StudyContext, pending: list[int], client: Any, chunk_size: int | None
) -> Iterator[list[dict[str, Any]]]:
    from distributed import as_completed

    n_workers = len(client.scheduler_info().get("workers", {}))
    chunk = chunk_size or _chunk_size(len(pending), n_workers)
    shared = client.scatter(context, broadcast=True, hash=False)
    futures = [
        client.submit(
            evaluate_batch,
            shared,
            [(i, sample_values(context.spec, i)) for i in pending[k : k + chunk]],
            pure=False,
        )
        for k in range(0, len(pending), chunk)
    ]
    try:
        for future in as_completed(futures):
            yield future.result()
    finally:
        client.cancel(futures)


def run_study(
    study: str | os.PathLike[str] | StudySpec,
    out_dir: str | os.PathLike[str] | None = None,
    *,
    serial: bool = False,
    workers: int | None = None,
    scheduler: str | None = None,
    client: Any = None,
    progress: bool | Callable[[int, int], None] = False,
    batch_rows: int = DEFAULT_BATCH_ROWS,
    chunk_size: int | None = None,
) -> pd.DataFrame:
    """Run a study; one row per sample (``sample_id``, parameters, outputs, ``error``).

    Parameters
    ----------
    study : a study file (TOML, docs/studies.md) or a validated ``StudySpec``.
    out_dir : where the Parquet results go; a rerun with the same directory resumes (finished
        samples are not recomputed). None: keep the rows in memory only.
    serial : evaluate in this process, one sample after the other (no Dask).
    workers : worker processes of the LocalCluster (default: the CPU count).
    scheduler : address of a running Dask scheduler (a real cluster) instead of a LocalCluster.
    client : an existing ``distributed.Client`` to use (neither created nor closed).
    progress : a tqdm bar on stderr (True), or a callback (samples done, samples) called
        as the rows arrive and last when the cluster is shut down and every row is on disk.
    batch_rows : finished rows per Parquet part.
    chunk_size : samples per Dask task (default: about 16 tasks per worker, at most 16).

    Returns
    -------
    pandas.DataFrame sorted by ``sample_id``; failed samples have NaN outputs and their message
    in ``error``.
    """
    spec = _as_spec(study)
    context = StudyContext.from_spec(spec)
    store = ResultStore(out_dir, spec, context.fingerprint()) if out_dir is not None else None
    finished = store.finished_ids() if store is not None else set()
    pending = [i for i in range(spec.n_samples) if i not in finished]
    rows: list[dict[str, Any]] = []
    report, close = _progress(progress, spec.name)
    done = spec.n_samples - len(pending)
    report(done, spec.n_samples)
    try:
        with _batches(context, pending, serial, workers, scheduler, client, chunk_size) as stream:
            for batch in stream:
                done += len(batch)
                report(min(done, spec.n_samples - 1), spec.n_samples)  # the end: below
                if store is None:
                    rows.extend(batch)
                    continue
                store.add(batch)
                if len(store.pending) >= batch_rows:
                    store.flush()
    except BaseException:
        close()
        if store is not None:
            store.flush()
        raise
    frame = store.consolidate() if store is not None else to_frame(rows, spec)
    report(spec.n_samples, spec.n_samples)  # the cluster is shut down, every row on disk
    close()
    return frame[frame["sample_id"] < spec.n_samples].reset_index(drop=True)


def _progress(
    progress: bool | Callable[[int, int], None], name: str
) -> tuple[Callable[[int, int], None], Callable[[], None]]:
    """(report(done, total), close()) of ``run_study``'s ``progress``."""
    if callable(progress):
        return progress, lambda: None
    if not progress:
        return (lambda done, total: None), lambda: None
    from tqdm import tqdm

    bar = tqdm(unit="sample", desc=name, file=sys.stderr)

    def report(done: int, total: int) -> None:
        bar.total, bar.n = total, done
        bar.refresh()

    return report, bar.close


@contextmanager
def _batches(
    context: StudyContext,
    pending: list[int],
    serial: bool,
    workers: int | None,
    scheduler: str | None,
    client: Any,
    chunk_size: int | None,
) -> Iterator[Iterator[list[dict[str, Any]]]]:
    if serial or not pending:
        yield _serial_batches(context, pending)
        return
    with dask_client(scheduler, workers, client) as connected:
        yield _dask_batches(context, pending, connected, chunk_size)
