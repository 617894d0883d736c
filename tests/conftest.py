"""Shared fixtures and settings for the test suite."""

import os

# Two cores, many small dense problems: one BLAS thread per process avoids oversubscription.
# The variables reach the worker and command subprocesses; the limit reaches the BLAS of NumPy
# and of SciPy (SciPy's own OpenBLAS is loaded by scipy.linalg, so it is imported first).
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

import scipy.linalg  # noqa: E402, F401
from threadpoolctl import threadpool_limits  # noqa: E402

threadpool_limits(1)


import pytest  # noqa: E402


@pytest.fixture(autouse=True, scope="session")
def _film_cache_in_a_temporary_folder(tmp_path_factory):
    """Film results cached on disk (spindyn.infra.cache) go to a folder of this test run, not
    the user's cache; the run's xdist workers share it, as a user's commands share theirs
    (the FDB example's films cost 28 s cold on the 2-core machine, and seven files use them;
    the cache writes each entry atomically)."""
    root = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        root = root.parent  # this run's folder, above each worker's own
    folder = root / "spindyn-cache"
    folder.mkdir(exist_ok=True)
    os.environ["SPINDYN_CACHE_DIR"] = str(folder)
    yield


@pytest.fixture(autouse=True)
def _signal_handlers_left_as_found():
    """No test leaves this process' SIGINT or SIGTERM disposition changed: the tests run after
    it in the same worker (pytest-xdist) would see it (gmsh.initialize() sets SIGINT to its
    default action unless told not to, which made the Ctrl-C tests fail by chance)."""
    import signal

    before = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM)}
    yield
    changed = {sig.name for sig, h in before.items() if signal.getsignal(sig) is not h}
    for sig, handler in before.items():
        signal.signal(sig, handler)
    assert not changed, f"the test left the handler of {sorted(changed)} changed"
