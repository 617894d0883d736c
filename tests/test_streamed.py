"""``infra.streamed.in_order``: every item's result in the order of the items, however they
are computed, and what a forked worker sends back is what ``for_pipe`` keeps."""

from __future__ import annotations

import os

import pytest

from spindyn.infra import streamed

ITEMS = list(range(40))


def _square(x: int) -> tuple[int, int]:
    return x * x, os.getpid()


@pytest.mark.parametrize("how", ["serial", "threads", "processes", "sweep"])
def test_results_come_in_the_order_of_the_items(how: str) -> None:
    out = list(streamed.in_order(how, _square, ITEMS, n_workers=2, item_bytes=8))
    assert [value for value, _ in out] == [x * x for x in ITEMS]


def test_processes_compute_in_forked_workers_and_send_what_for_pipe_keeps() -> None:
    out = list(
        streamed.in_order(
            "processes", _square, ITEMS, n_workers=2, item_bytes=8, for_pipe=lambda r: r[0]
        )
    )
    assert out == [x * x for x in ITEMS]
    pids = list(streamed.in_order("processes", _square, ITEMS, n_workers=2, item_bytes=8))
    assert all(pid != os.getpid() for _, pid in pids)


def test_too_few_items_per_worker_run_serially_in_the_caller() -> None:
    few = ITEMS[: 2 * streamed.PROCESS_MIN_ITEMS_PER_WORKER - 1]
    out = list(streamed.in_order("processes", _square, few, n_workers=2, item_bytes=8))
    assert {pid for _, pid in out} == {os.getpid()}


def test_chunks_cover_the_items_in_order_and_shrink_to_the_end() -> None:
    chunks = streamed._chunks(ITEMS, 2, cap=6)
    assert [x for c in chunks for x in c] == ITEMS
    assert max(len(c) for c in chunks) <= 6
    assert len(chunks[-1]) <= len(chunks[0])


def test_a_caller_that_stops_early_shuts_the_workers_down() -> None:
    """Closing the generator after the first result runs its clean-up: the pool is stopped
    (its workers are gone) and the inherited function is forgotten."""
    import multiprocessing

    stream = streamed.in_order("processes", _square, ITEMS, n_workers=2, item_bytes=8)
    assert next(stream)[0] == 0
    assert streamed._WORKER_FUNCTION is not None
    stream.close()
    assert streamed._WORKER_FUNCTION is None
    assert not multiprocessing.active_children()
