"""NumPy's ``f2py`` and ``testing`` packages loaded on first use (imported by the command
line after ``blas_env``, before SciPy).

SciPy's array-API shim (``scipy._lib.array_api_compat.numpy``, imported by ``scipy.sparse``)
star-imports NumPy, whose ``__all__`` names the two packages: importing them costs ~0.05 s of
every command's start-up, for code no command runs. They are registered here as lazy modules
(``importlib.util.LazyLoader``, the standard library's): the names exist, and a package runs
the first time one of its attributes is used, as any import would have run it. Nothing is
done if NumPy has already imported either, or if anything about this fails.
"""

from __future__ import annotations

import contextlib
import importlib.util
import sys

LAZY_PACKAGES = ("numpy.f2py", "numpy.testing")
"""The packages loaded on first use."""


def load_on_first_use(name: str) -> bool:
    """Register the not yet imported module ``name`` (a submodule) as lazy; True if done."""
    if name in sys.modules:
        return False
    spec = importlib.util.find_spec(name)
    if spec is None or spec.loader is None:
        return False
    loader = importlib.util.LazyLoader(spec.loader)
    spec.loader = loader
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    loader.exec_module(module)
    parent, _, child = name.rpartition(".")
    setattr(sys.modules[parent], child, module)  # so that the parent's __getattr__ is not asked
    return True


with contextlib.suppress(Exception):
    for _name in LAZY_PACKAGES:
        load_on_first_use(_name)
