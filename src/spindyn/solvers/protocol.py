"""What every eigen-solver path is: a ``Solver`` that, for a model and a request, prepares once
per sweep and then returns the modes at one spin speed (docs/theory.md, eq. S.32).

A solver path never certifies its own modes: ``spindyn.solvers.checks.certify`` does, once, for
every path, and ``spindyn.solvers.sweep`` falls back along the chain of ``registry.CHAINS``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

from spindyn.infra.streamed import How
from spindyn.modeset import ModeSet
from spindyn.system import SpinningSystem


@dataclass(frozen=True)
class Request:
    """What is asked for at every speed: the lowest ``n_modes`` modes (rigid-body modes
    first), of which the lowest ``n_accurate`` are reported; ``harmonic_shapes``: a path
    that finds them in harmonic coordinates may return them there (``ModeSet.coordinates``,
    eq. S.34) instead of mapping them to q."""

    n_modes: int
    harmonic_shapes: bool = False
    n_accurate: int | None = None
    """The modes reported; those above (a tracking margin) need only the looser eigenvalue
    accuracy ``checks.MARGIN_EIGENVALUE_TOLERANCE`` (None: all are reported)."""


@dataclass(frozen=True)
class NotApplicable:
    """A solver path that cannot run on this model, and why (recorded as an Attempt)."""

    reason: str


Parallelism = How
"""How the speeds of one path are shared out: forked processes (GIL-bound small blocks),
threads (sparse factorisations release the GIL), serial, or the path solves the whole sweep
itself in ``prepare`` (a reduced basis)."""


class Solver(Protocol):
    """One eigen-solver path.

    Attributes
    ----------
    name : the registry name (``--solver NAME``).
    """

    name: str

    def parallelism(self, system: SpinningSystem, request: Request | None = None) -> Parallelism:
        """How a sweep shares the speeds of this model out (``Parallelism``) for ``request``."""
        ...

    def prepare(
        self,
        system: SpinningSystem,
        spin_speeds_rad_s: list[float],
        request: Request,
        n_workers: int = 1,
    ) -> Any:
        """Per-sweep state (a decomposition, a basis, ...), or ``NotApplicable``."""
        ...

    def solve(
        self, system: SpinningSystem, spin_speed_rad_s: float, request: Request, state: Any
    ) -> ModeSet:
        """The modes at one speed [rad/s]; may raise SolverError (then the chain goes on)."""
        ...


class PerSpeedPath:
    """Defaults of a path that solves each speed on its own: the speeds shared out to threads
    (sparse and dense factorisations release the GIL), nothing prepared per sweep."""

    def parallelism(self, system: SpinningSystem, request: Request | None = None) -> Parallelism:
        return "threads"

    def prepare(
        self,
        system: SpinningSystem,
        spin_speeds_rad_s: list[float],
        request: Request,
        n_workers: int = 1,
    ) -> Any:
        return None
