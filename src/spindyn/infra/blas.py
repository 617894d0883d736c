"""One BLAS thread for many small dense problems, without re-scanning the loaded libraries.

``threadpoolctl.threadpool_limits`` inspects every loaded shared library on each call (about
1.5 ms here), which is as long as a small block solve; the controller is built once instead.
"""

from __future__ import annotations

from contextlib import AbstractContextManager
from functools import lru_cache

from threadpoolctl import ThreadpoolController


@lru_cache(maxsize=1)
def _controller() -> ThreadpoolController:
    return ThreadpoolController()


def blas_threads(limit: int | None) -> AbstractContextManager[object]:
    """Context manager limiting BLAS/OpenMP pools to ``limit`` threads (None: no change)."""
    return _controller().limit(limits=limit)
