"""Modes at many spin speeds: the one chain runner of the solver layer (docs/theory.md,
sec. 9, eq. S.32).

For the chain of the requested name (``registry.CHAINS``) the sweep prepares the first
applicable path once for the whole sweep and solves every speed with it (in forked processes,
threads or serially, as the path says). Each speed whose modes fail the certification
(``checks.certify``) goes on down the chain, where it is: every later path is prepared for that
speed alone. Every returned ModeSet has passed the certification and records the paths tried
(``ModeSet.attempts``); if no path certifies some speeds, ``SolverError`` says how many, names
the first and gives each path's reason. An analysis with paths of its own (the heads' reduced
basis) puts them before the chain's (``first``): the same runner falls back from them.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Callable, Generator, Iterator, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from spindyn.harmonics.block_pencil import full_modes
from spindyn.infra import streamed
from spindyn.infra.errors import ModelError, SolverError
from spindyn.infra.streamed import in_order
from spindyn.infra.units import rad_s_to_rpm
from spindyn.modeset import Attempt, ModeSet
from spindyn.solvers import registry
from spindyn.solvers.checks import EIGENVALUE_TOLERANCE, agreement, certify, stiff_part
from spindyn.solvers.protocol import NotApplicable, Request, Solver
from spindyn.solvers.registry import SOLVER_NAMES
from spindyn.system import SpinningSystem

__all__ = ["SOLVER_NAMES", "Progress", "iter_sweep_modes", "sweep_modes"]

Progress = Callable[[int, int], None]
"""progress(n_done, n_total), called as speeds are certified."""

FMAX_WINDOW_MIN_SPEEDS = 64
"""Fewest speeds per window of a ``max_frequency_hz`` sweep (each window re-does the
solver's once-per-sweep set-up for its passes with more modes)."""

LIBRARY_ERRORS = (np.linalg.LinAlgError, ValueError, ZeroDivisionError, FloatingPointError)
"""What a numerical library raises for a singular or non-finite problem: a path's failure."""


@dataclass(frozen=True)
class Failed:
    """A speed no path of the chain certified: the attempts, in order."""

    spin_speed_rad_s: float
    attempts: tuple[Attempt, ...]


def sweep_modes(
    system: SpinningSystem,
    spin_speeds_rad_s: Sequence[float],
    n_modes: int,
    solver: str = "auto",
    *,
    n_workers: int = 2,
    progress: Progress | None = None,
    max_frequency_hz: float | None = None,
    first: Sequence[Solver] = (),
) -> list[ModeSet]:
    """The lowest ``n_modes`` certified modes at each speed [rad/s], or, with
    ``max_frequency_hz``, every mode below that frequency: ``iter_sweep_modes`` as a list.

    Raises
    ------
    ValueError for an unknown solver name; SolverError if no path of the chain certifies
    some speed (the message counts them, names the first and each path's reason).
    """
    with contextlib.closing(
        iter_sweep_modes(
            system,
            spin_speeds_rad_s,
            n_modes,
            solver,
            n_workers=n_workers,
            progress=progress,
            max_frequency_hz=max_frequency_hz,
            first=first,
        )
    ) as stream:
        return list(stream)


def iter_sweep_modes(
    system: SpinningSystem,
    spin_speeds_rad_s: Sequence[float],
    n_modes: int,
    solver: str = "auto",
    *,
    n_workers: int = 2,
    progress: Progress | None = None,
    max_frequency_hz: float | None = None,
    finish: Callable[[ModeSet], Any] | None = None,
    harmonic_shapes: bool = False,
    n_accurate: int | None = None,
    first: Sequence[Solver] = (),
) -> Generator[Any, None, None]:
    """The certified ModeSet of each speed [rad/s], in the order of the speeds, as soon as it
    and every speed before it are certified (eq. S.32).

    The workers run ahead of the caller by at most ``streamed.WINDOW_BYTES`` of shapes, so that
    memory does not grow with the number of speeds and the caller's post-processing of one
    speed overlaps the solving of the next.

    Parameters
    ----------
    system : the assembled model.
    spin_speeds_rad_s : spin speeds Omega [rad/s].
    n_modes : modes per speed (rigid-body modes first); with ``max_frequency_hz`` the first
        guess of how many that takes.
    solver : one of ``SOLVER_NAMES``: the chain of ``registry.CHAINS`` tried in order.
    n_workers : parallel workers, BLAS limited to one thread each.
    progress : called as progress(n_done, n_total) as speeds are handed over.
    max_frequency_hz : if given, each speed is solved again with twice the modes until its
        highest mode lies above this frequency [Hz] (or every mode of the model is found),
        and the modes above it are dropped: no line starts or stops inside the band. The
        speeds are then solved in windows of at least ``FMAX_WINDOW_MIN_SPEEDS``.
    finish : applied to each speed's certified ModeSet where it was solved (in the worker),
        e.g. the caller's per-speed post-processing, so that it runs in parallel; what it
        returns is yielded instead of the ModeSet.
    harmonic_shapes : the ModeSets of a path that finds them in harmonic coordinates stay
        there (``ModeSet.coordinates``, eq. S.34); speeds that other paths solve, and
        ``max_frequency_hz`` sweeps, are in q.
    first : paths tried before the chain's, in order (an analysis' own paths: the heads'
        reduced basis, docs/heads.md); the chain takes over a speed they do not certify.

    Raises
    ------
    ValueError for an unknown solver name; SolverError if no path of the chain certifies
    some speed.
    """
    if solver not in registry.CHAINS:
        raise ValueError(f"unknown solver {solver!r}; choose one of {SOLVER_NAMES}")
    speeds = [float(w) for w in spin_speeds_rad_s]
    system.check_solvable(speeds)
    if max_frequency_hz is None:
        request = Request(
            n_modes=int(n_modes), harmonic_shapes=harmonic_shapes, n_accurate=n_accurate
        )
        yield from _stream(system, speeds, request, solver, n_workers, progress, finish, first)
        return
    per_speed = shape_bytes(system, n_modes)
    size = max(FMAX_WINDOW_MIN_SPEEDS, streamed.WINDOW_BYTES // per_speed)
    for start in range(0, len(speeds), size):
        window = speeds[start : start + size]
        for j, modes in enumerate(
            _fmax_sweep(system, window, n_modes, solver, n_workers, max_frequency_hz, first)
        ):
            if progress is not None:
                progress(start + j + 1, len(speeds))
            yield modes if finish is None else finish(modes)


def shape_bytes(system: SpinningSystem, n_modes: int) -> int:
    """Bytes of one speed's complex mode shapes."""
    return 16 * max(system.n_dofs, 1) * max(int(n_modes), 1)


def _fmax_sweep(
    system: SpinningSystem,
    speeds: list[float],
    n_modes: int,
    solver: str,
    n_workers: int,
    max_frequency_hz: float,
    first: Sequence[Solver] = (),
) -> list[ModeSet]:
    """Every certified mode below ``max_frequency_hz`` [Hz] at each speed, by passes with
    twice the modes for the speeds whose highest mode is still below it."""
    found: dict[int, ModeSet] = {}
    pending = list(range(len(speeds)))
    n = max(1, min(int(n_modes), system.n_dofs))
    while pending:
        request = Request(n_modes=n)
        sets = list(
            _stream(system, [speeds[i] for i in pending], request, solver, n_workers, first=first)
        )
        for i, modes in zip(pending, sets, strict=True):
            top = float(modes.frequencies_hz.max(initial=0.0))
            if top > max_frequency_hz or modes.n_modes < n or n >= system.n_dofs:
                keep = np.flatnonzero(modes.frequencies_hz <= max_frequency_hz)
                found[i] = replace(
                    modes.subset(keep),
                    complete_below_hz=max_frequency_hz if top > max_frequency_hz else math.inf,
                )
        pending = [i for i in pending if i not in found]
        n = min(2 * n, system.n_dofs)
    return [found[i] for i in range(len(speeds))]


class Chain:
    """The chain of one solver name for one sweep (eq. S.32), after the paths ``first``: the
    first applicable path, prepared for every speed, and ``solve``, which takes one speed
    down the chain from it."""

    def __init__(
        self,
        system: SpinningSystem,
        speeds: list[float],
        request: Request,
        solver: str,
        n_workers: int,
        first: Sequence[Solver] = (),
    ) -> None:
        self.system, self.request, self.n_speeds = system, request, len(speeds)
        named = [(registry.SOLVERS[name], condition) for name, condition in registry.CHAINS[solver]]
        self.entries: list[tuple[Solver, registry.Condition]] = [
            *((path, registry.always) for path in first),
            *named,
        ]
        self.before: list[Attempt] = []
        self.position, self.path, self.state = len(self.entries), None, None
        for position, (path, condition) in enumerate(self.entries):
            name = path.name
            if not condition(system, request, len(speeds)):
                continue
            state = _prepared(path, system, speeds, request, n_workers)
            if isinstance(state, NotApplicable):
                self.before.append(Attempt(name, False, f"not applicable: {state.reason}"))
                continue
            self.position, self.path, self.state = position, path, state
            break

    def solve(self, w: float) -> ModeSet | Failed:
        """The modes of one speed from the first path that certifies them, or why none did;
        a path whose modes failed only the residual bound is confirmed by the agreement of
        the next path's (eq. S.28)."""
        attempts = list(self.before)
        candidate: tuple[str, ModeSet] | None = None
        for position in range(self.position, len(self.entries)):
            path, condition = self.entries[position]
            name = path.name
            if position == self.position:
                state = self.state
            elif not condition(self.system, self.request, 1):
                continue
            else:
                state = _prepared(path, self.system, [w], self.request, 1)
                if isinstance(state, NotApplicable):
                    attempts.append(Attempt(name, False, f"not applicable: {state.reason}"))
                    continue
            modes, reason = _attempt(path.solve, self.system, w, self.request, state)
            if modes is None:
                attempts.append(Attempt(name, False, reason))
                continue
            verdict = certify(modes, self.request.n_accurate)
            if verdict.ok:
                return replace(modes, attempts=(*attempts, Attempt(name, True, "certified")))
            if verdict.settle_by_agreement and candidate is not None:
                other_path, other = candidate
                diff = agreement(other, modes)
                if diff <= EIGENVALUE_TOLERANCE:
                    attempts.append(Attempt(name, False, f"confirms {other_path}"))
                    why = f"eigenvalues agree with {name} to {diff:.2g}"
                    return replace(other, attempts=(*attempts, Attempt(other_path, True, why)))
                why = f"{verdict.reason}; disagrees with {other_path} by {diff:.2g}"
                attempts.append(Attempt(name, False, why))
                continue
            reason = verdict.reason
            if verdict.by_rounding:
                reason += ": " + stiff_part(self.system, full_modes(self.system, modes))
            attempts.append(Attempt(name, False, reason))
            if verdict.settle_by_agreement:
                candidate = (name, modes)
        return Failed(w, tuple(attempts))


def _attempt(step: Callable[..., Any], *args: Any) -> tuple[Any, str]:
    """(what one step of a path returns, ""), or (None, the reason it failed): a singular or
    non-finite problem is the path's failure, not an escape; bad input (a speed outside a
    bearing's table) is raised, since no other path helps."""
    try:
        with np.errstate(all="ignore"):  # an overflow is caught by the certification
            return step(*args), ""
    except SolverError as exc:
        return None, str(exc)
    except ModelError:
        raise
    except LIBRARY_ERRORS as exc:
        return None, f"{type(exc).__name__}: {exc}"


def _prepared(
    path: Solver, system: SpinningSystem, speeds: list[float], request: Request, n_workers: int
) -> Any:
    """The path's per-sweep state, or ``NotApplicable`` with the reason it failed."""
    state, reason = _attempt(path.prepare, system, speeds, request, n_workers)
    return NotApplicable(reason) if reason else state


def _stream(
    system: SpinningSystem,
    speeds: list[float],
    request: Request,
    solver: str,
    n_workers: int,
    progress: Progress | None = None,
    finish: Callable[[ModeSet], Any] | None = None,
    first: Sequence[Solver] = (),
) -> Iterator[Any]:
    """Every speed down the chain (after the paths ``first``), in order; a failed speed stops
    the yielding, the rest are still solved so that the error counts them."""
    chain = Chain(system, speeds, request, solver, n_workers, first)

    def one(w: float) -> Any:
        modes = chain.solve(w)
        return modes if finish is None or isinstance(modes, Failed) else finish(modes)

    how = chain.path.parallelism(system, request) if chain.path is not None else "serial"
    failed: list[Failed] = []
    per_speed = shape_bytes(system, request.n_modes)
    for i, result in enumerate(in_order(how, one, speeds, n_workers, per_speed, _for_pipe)):
        if isinstance(result, Failed):
            failed.append(result)
        elif not failed:
            yield result
        if progress is not None:
            progress(i + 1, len(speeds))
    if failed:
        first_failed = failed[0]
        reasons = "; ".join(f"{a.solver}: {a.reason}" for a in first_failed.attempts)
        raise SolverError(
            "no solver path certified the modes at "
            f"{rad_s_to_rpm(first_failed.spin_speed_rad_s):.6g} rpm ({len(failed)} of "
            f"{len(speeds)} speeds failed): {reasons}"
        )


def _for_pipe(modes: Any) -> Any:
    """What a forked worker sends back of a speed: the modes without D x where their energy
    signs are kept (the parent does not need it)."""
    if isinstance(modes, ModeSet) and modes.energy_signs is not None:
        return replace(modes, velocity_shapes=None)
    return modes
