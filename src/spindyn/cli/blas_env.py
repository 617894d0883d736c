"""One BLAS thread from the start, unless the command asks for more (imported by the command
line before anything that loads NumPy).

The command line runs BLAS on one thread by default (``--threads``, ``$SPINDYN_THREADS``):
its dense problems are small, and its sweeps run their speeds in parallel processes. OpenBLAS
starts its thread pool when NumPy is imported, and its idle threads spin for a while after
each call; limiting the pool afterwards (threadpoolctl) still costs ~0.25 s of CPU per command
that the solver's workers would otherwise have. So where neither the environment nor the
arguments ask for more threads, the usual variables are set to 1 before NumPy loads. An
explicit ``OPENBLAS_NUM_THREADS`` (or the like) is left as it is.
"""

from __future__ import annotations

import os
import sys

BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
"""The variables BLAS libraries read their thread count from when they load."""


def threads_asked(argv: list[str], environ: dict[str, str] | os._Environ[str]) -> int:
    """The BLAS threads the command line asks for: ``--threads N`` (or ``--threads=N``), else
    ``$SPINDYN_THREADS``, else 1 (anything unreadable counts as 1: the parser reports it)."""
    text = environ.get("SPINDYN_THREADS", "1")
    for i, arg in enumerate(argv):
        if arg == "--threads" and i + 1 < len(argv):
            text = argv[i + 1]
        elif arg.startswith("--threads="):
            text = arg.split("=", 1)[1]
    try:
        return max(1, int(text))
    except ValueError:
        return 1


def one_blas_thread_unless_asked(argv: list[str]) -> None:
    """Set ``BLAS_THREAD_VARIABLES`` to 1 if NumPy is not loaded yet, none of them is set and
    the command asks for one thread."""
    if "numpy" in sys.modules or any(v in os.environ for v in BLAS_THREAD_VARIABLES):
        return
    if threads_asked(argv, os.environ) == 1:
        for variable in BLAS_THREAD_VARIABLES:
            os.environ[variable] = "1"


one_blas_thread_unless_asked(sys.argv[1:])
