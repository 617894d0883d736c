"""The solver chain: a path that cannot certify a speed hands it to the next one, and the
ModeSet records, as data, every path tried and why."""

import numpy as np
import pytest

from factories import small_spindle
from spindyn.infra.errors import SolverError
from spindyn.solvers import registry, sparse
from spindyn.solvers.dense import solve_state_space
from spindyn.solvers.sweep import sweep_modes


def test_a_sparse_solve_that_cannot_converge_falls_back_to_dense(monkeypatch):
    system = small_spindle(n_disks=3)

    def never(*args, **kwargs):
        raise SolverError("sparse solver: did not converge (forced)")

    monkeypatch.setattr(sparse, "krylov_modes", never)
    (modes,) = sweep_modes(system, [500.0], 6, solver="sparse")
    assert [(a.solver, a.accepted) for a in modes.attempts] == [
        ("sparse", False),
        ("dense", True),
    ]
    assert "forced" in modes.attempts[0].reason
    assert modes.path == "sparse -> dense"
    reference = solve_state_space(system, 500.0, 6)
    np.testing.assert_allclose(modes.frequencies_hz, reference.frequencies_hz, rtol=1e-9)


def test_no_certified_path_is_an_error_naming_the_speed(monkeypatch):
    system = small_spindle(n_disks=1)
    monkeypatch.setattr(
        registry, "CHAINS", {**registry.CHAINS, "sparse": (("sparse", registry.always),)}
    )

    def never(*args, **kwargs):
        raise SolverError("did not converge (forced)")

    monkeypatch.setattr(sparse, "krylov_modes", never)
    with pytest.raises(SolverError, match=r"at 4774.65 rpm .*sparse: did not converge"):
        sweep_modes(system, [500.0], 6, solver="sparse")


class _OnlyBelow:
    """A path of an analysis' own (``first``): the dense path's modes below a speed, a
    SolverError above it."""

    name = "analysis-path"

    def __init__(self, limit_rad_s: float):
        self.limit = limit_rad_s
        self.prepared: list[list[float]] = []

    def parallelism(self, system, request=None):
        return "serial"

    def prepare(self, system, speeds, request, n_workers=1):
        self.prepared.append(list(speeds))
        return "state"

    def solve(self, system, w, request, state):
        assert state == "state"
        if w > self.limit:
            raise SolverError("above the path's range (forced)")
        return registry.SOLVERS["dense"].solve(system, w, request, None)


class _NotHere:
    name = "not-here"

    def parallelism(self, system, request=None):
        return "serial"

    def prepare(self, system, speeds, request, n_workers=1):
        from spindyn.solvers.protocol import NotApplicable

        return NotApplicable("no such parts (forced)")

    def solve(self, system, w, request, state):  # pragma: no cover - never prepared
        raise AssertionError("an inapplicable path was solved")


def test_paths_before_the_chain_are_run_certified_and_fallen_back_from():
    """``first`` paths go before the named chain: the first applicable one is prepared once
    for the sweep, its certified speeds are returned, a speed it fails goes on down the
    chain (sparse, then dense), and an inapplicable one is recorded as such."""
    system = small_spindle(n_disks=2)
    own = _OnlyBelow(600.0)
    speeds = [100.0, 500.0, 900.0]
    found = sweep_modes(system, speeds, 6, solver="sparse", first=(_NotHere(), own), n_workers=1)
    assert own.prepared == [speeds]
    for w, modes in zip(speeds, found, strict=True):
        reference = solve_state_space(system, w, 6)
        np.testing.assert_allclose(modes.frequencies_hz, reference.frequencies_hz, rtol=1e-8)
        assert modes.attempts[0].solver == "not-here"
        assert "no such parts" in modes.attempts[0].reason
    assert [a.solver for a in found[0].attempts if a.accepted] == ["analysis-path"]
    assert [(a.solver, a.accepted) for a in found[2].attempts[1:]] == [
        ("analysis-path", False),
        ("sparse", True),
    ]
    assert "above the path's range" in found[2].attempts[1].reason
