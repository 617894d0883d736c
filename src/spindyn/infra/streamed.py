"""A function of every item of a list, results in order, computed serially, in threads or in
forked processes, at most a bounded window of results ahead of the caller (docs/theory.md,
sec. 9, eq. S.22; docs/reliability.md, "Worker processes").

Forked workers inherit the function (set in the parent just before forking), so nothing but
the items and the results goes through the pipes; the items go in contiguous chunks, large at
the start and small at the end (guided self-scheduling).
"""

from __future__ import annotations

import contextlib
import math
import multiprocessing
from collections import deque
from collections.abc import Callable, Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Any, Literal

from spindyn.infra.blas import blas_threads
from spindyn.infra.processes import worker_pool

How = Literal["serial", "threads", "processes", "sweep"]
"""How the items may be computed; "sweep": one call of the function already did them all
(the caller computes them serially, each a look-up)."""

PROCESS_MIN_ITEMS_PER_WORKER = 8
"""Below this many items per worker a process pool costs more than it saves."""

WINDOW_BYTES = 64 * 2**20
"""Results (bytes) computed ahead of the item handed over: at most 2 n_workers + 1 chunks in
flight, each of at most this / (2 n_workers + 1)."""

_WORKER_FUNCTION: Callable[[Any], Any] | None = None
"""The per-item function a forked worker inherits (set in the parent just before forking)."""


def in_order(
    how: How,
    one: Callable[[Any], Any],
    items: list[Any],
    n_workers: int,
    item_bytes: int,
    for_pipe: Callable[[Any], Any] | None = None,
) -> Iterator[Any]:
    """``one(item)`` of every item, in order, computed as ``how`` says, at most
    ``WINDOW_BYTES`` of results (``item_bytes`` each) ahead of the caller; ``for_pipe``: what
    a forked worker sends back of a result (all of it if None). Processes need the "fork"
    start method and ``PROCESS_MIN_ITEMS_PER_WORKER`` items per worker, else the items are
    computed serially; BLAS runs on one thread except serially outside "processes"."""
    processes = how == "processes" and n_workers >= 2 and _fork_available()
    processes = processes and len(items) >= PROCESS_MIN_ITEMS_PER_WORKER * n_workers
    threads = how == "threads" and n_workers >= 2 and len(items) > 1
    if not (processes or threads):
        # small problems: multi-threaded BLAS only adds overhead on them
        with blas_threads(1 if how == "processes" else None):
            for item in items:
                yield one(item)
        return
    in_flight = 2 * n_workers + 1
    cap = max(1, WINDOW_BYTES // (in_flight * max(item_bytes, 1)))
    chunks = _chunks(items, n_workers, cap) if processes else [[item] for item in items]
    with contextlib.ExitStack() as stack:
        stack.enter_context(blas_threads(1))
        submit: Callable[[list[Any]], Future[list[Any]]]
        if processes:
            global _WORKER_FUNCTION
            _WORKER_FUNCTION = one if for_pipe is None else lambda item: for_pipe(one(item))
            stack.callback(_forget_worker_function)
            pool = stack.enter_context(worker_pool(n_workers))
            submit = lambda c: pool.submit(_in_worker, c)  # noqa: E731
        else:
            threads_pool = stack.enter_context(ThreadPoolExecutor(n_workers))
            submit = lambda c: threads_pool.submit(lambda: [one(item) for item in c])  # noqa: E731
        pending = deque(submit(c) for c in chunks[:in_flight])
        # a caller that stops early (an error, Ctrl-C) waits for no item not yet started
        stack.callback(lambda: [future.cancel() for future in pending])
        queued = iter(chunks[in_flight:])
        while pending:
            results = pending.popleft().result()
            following = next(queued, None)
            if following is not None:
                pending.append(submit(following))
            yield from results


def _chunks(items: list[Any], n_workers: int, cap: int) -> list[list[Any]]:
    """Contiguous chunks of ``items``, each a quarter of the items left per worker pair, at
    most ``cap`` and at least 2 (guided self-scheduling): few round trips at the start, and a
    last chunk small enough that the caller's work after it is short."""
    out, at = [], 0
    while at < len(items):
        left = len(items) - at
        size = max(min(cap, math.ceil(left / (2 * n_workers))), min(2, left))
        out.append(items[at : at + size])
        at += size
    return out


def _forget_worker_function() -> None:
    global _WORKER_FUNCTION
    _WORKER_FUNCTION = None


def _fork_available() -> bool:
    return "fork" in multiprocessing.get_all_start_methods()


def _in_worker(chunk: list[Any]) -> list[Any]:
    assert _WORKER_FUNCTION is not None
    return [_WORKER_FUNCTION(item) for item in chunk]
