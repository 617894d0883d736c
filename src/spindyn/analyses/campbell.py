"""The analyses a user runs: modes at one speed, and the Campbell diagram over a range.

Both take a model (anything with ``build_system()``, ``name`` and ``default_speeds_rpm``, such
as the object ``spindyn.load_model`` returns) or an assembled ``SpinningSystem``.
"""

from __future__ import annotations

import contextlib
import functools
from array import array
from collections import Counter
from collections.abc import Callable, Generator, Iterator, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from spindyn.analyses.heads_reduced import paths_before
from spindyn.harmonics.block_pencil import block_of_rows, full_modes, mass_and_gyroscopic
from spindyn.infra.errors import ModelError
from spindyn.infra.units import rpm_to_rad_s
from spindyn.modal.band import CLUSTER_TOLERANCE, BandedSweep
from spindyn.modal.degenerate import frequency_clusters, resolve_degenerate_mode_sets
from spindyn.modal.naming import describe_mode_sets, most_frequent_label
from spindyn.modal.signature import energy_signs
from spindyn.modal.tracking import ModeTracker
from spindyn.modeset import ModeSet
from spindyn.results import CampbellResult, CsvStream, ModalResult, ModeLabel
from spindyn.solvers.protocol import Solver
from spindyn.solvers.sweep import iter_sweep_modes, shape_bytes
from spindyn.system import SpinningSystem

DEFAULT_SPEEDS_RPM = np.linspace(0.0, 10_000.0, 51)

TRACKING_MARGIN_MODES = 6
"""Modes solved beyond those reported, so that lines keep their identity where modes enter and
leave the reported window."""


def modes_to_solve(n_modes: int) -> int:
    """The modes solved at each speed to report ``n_modes`` lines: n plus a tracking margin of
    ``TRACKING_MARGIN_MODES`` or n/2, whichever is larger."""
    return n_modes + max(TRACKING_MARGIN_MODES, n_modes // 2)


FMAX_TRACKING_MARGIN = 0.15
"""With ``max_frequency_hz`` the modes up to this fraction above it are solved too, so that
lines keep their identity where they leave the band through its top edge."""


def _lowest(modes: ModeSet, n_modes: int) -> NDArray[np.int64]:
    """Indices of the lowest ``n_modes`` modes, plus any mode degenerate with the last one."""
    if modes.n_modes <= n_modes:
        return np.arange(modes.n_modes)
    cutoff = modes.frequencies_hz[n_modes - 1] * (1.0 + CLUSTER_TOLERANCE)
    return np.flatnonzero(modes.frequencies_hz <= cutoff)


def _system_of(model: Any) -> SpinningSystem:
    if isinstance(model, SpinningSystem):
        return model
    return model.build_system()  # type: ignore[no-any-return]


def _speeds_of(model: Any, spin_speed_rpm: ArrayLike | None) -> np.ndarray:
    if spin_speed_rpm is None:
        default = getattr(model, "default_speeds_rpm", None)
        speeds = DEFAULT_SPEEDS_RPM if default is None else np.asarray(default, dtype=float)
    else:
        speeds = np.atleast_1d(np.asarray(spin_speed_rpm, dtype=float))
    if speeds.size == 0 or not np.all(np.isfinite(speeds)) or np.any(speeds < 0):
        raise ModelError("spin_speed_rpm: give finite speeds >= 0 rpm")
    return speeds


def modal_result(
    system: SpinningSystem, modes: ModeSet, spin_speed_rpm: float, keep_shapes: bool = True
) -> ModalResult:
    """Name the modes of one ModeSet and book their energies (the shapes kept if asked)."""
    (result,) = modal_results(system, [modes], [spin_speed_rpm], keep_shapes)
    return result


def modal_results(
    system: SpinningSystem,
    mode_sets: Sequence[ModeSet],
    spin_speeds_rpm: Sequence[float],
    keep_shapes: bool = True,
) -> list[ModalResult]:
    """``modal_result`` for several speeds, named and booked together."""
    described = describe_mode_sets(system, mode_sets)
    return [
        _modal_result(modes, float(rpm), energy.by_category, labels, keep_shapes)
        for modes, rpm, (energy, labels) in zip(mode_sets, spin_speeds_rpm, described, strict=True)
    ]


def _modal_result(
    modes: ModeSet,
    spin_speed_rpm: float,
    energy_fractions: NDArray[np.float64],
    labels: Sequence[ModeLabel],
    keep_shapes: bool,
) -> ModalResult:
    return ModalResult(
        spin_speed_rpm=spin_speed_rpm,
        frequency_hz=modes.frequencies_hz,
        damping_ratio=modes.damping_ratios,
        labels=tuple(labels),
        energy_fractions=energy_fractions,
        residuals=modes.residuals,
        shapes=modes.shapes if keep_shapes else None,
        attempts=modes.attempts,
        error_bounds=modes.error_bounds,
    )


@dataclass(frozen=True)
class _Named:
    """One speed's modes, degenerate clusters resolved, and the names and energy fractions of
    the ``reported`` ones, as the solver's worker made them (eqs. N.1, N.3)."""

    modes: ModeSet
    reported: NDArray[np.int64]
    energy_fractions: NDArray[np.float64]
    labels: list[ModeLabel]


def _names_survive_alignment(
    modes: ModeSet, labels: Sequence[ModeLabel], relative_gap: float
) -> bool:
    """True if the tracker's alignment (eq. N.5), which turns the modes of one cluster of
    equal frequencies into each other, cannot have changed the names the workers gave before
    it: every cluster's modes carry one name (identical disks). Where modes of different
    names meet (a crossing), the set is named again after the alignment."""
    for cluster in frequency_clusters(modes.frequencies_hz, relative_gap, modes.eigenvalues):
        if len({labels[i].label for i in cluster.tolist()}) > 1:
            return False
    return True


def _resolved_and_named(
    system: SpinningSystem,
    reported: Callable[[ModeSet], NDArray[np.int64]],
    modes: ModeSet,
    keep_mass_shapes: bool = True,
) -> _Named:
    """``_resolved`` and the names of the modes ``reported`` picks: the per-speed part of a
    Campbell sweep's post-processing, done where the speed was solved. Without
    ``keep_mass_shapes`` the M x of modes in harmonic coordinates is left out: it is half of
    what a worker sends back, and the tracker forms it again from the block-diagonal pencil
    in a tenth of the time its pickling and transfer take."""
    resolved = _resolved(system, modes)
    keep = reported(resolved)
    ((energy, labels),) = describe_mode_sets(system, [resolved.subset(keep)])
    if not keep_mass_shapes and resolved.coordinates is not None:
        resolved = replace(resolved, mass_shapes=None)
    return _Named(resolved, keep, energy.by_category, labels)


def solve_named_modes(
    system: SpinningSystem,
    spin_speeds_rpm: Sequence[float],
    n_modes: int,
    solver: str = "auto",
    progress: Callable[[int, int], None] | None = None,
    max_frequency_hz: float | None = None,
) -> list[ModeSet]:
    """Modes at every speed (the lowest ``n_modes``, or every mode below
    ``max_frequency_hz`` [Hz]), with degenerate clusters resolved by the spin direction."""
    stream = _resolved_stream(system, spin_speeds_rpm, n_modes, solver, progress, max_frequency_hz)
    with contextlib.closing(stream):
        return list(stream)


def _resolved_stream(
    system: SpinningSystem,
    spin_speeds_rpm: Sequence[float],
    n_modes: int,
    solver: str,
    progress: Callable[[int, int], None] | None,
    max_frequency_hz: float | None,
    finish: Callable[[ModeSet], Any] | None = None,
    harmonic_shapes: bool = False,
    n_accurate: int | None = None,
    first_paths: Sequence[Solver] | None = None,
) -> Generator[Any, None, None]:
    """The streamed sweep (``iter_sweep_modes``) with each speed's degenerate clusters
    resolved by the solver's workers (eq. N.3), or ``finish`` applied there instead;
    ``harmonic_shapes``, ``n_accurate`` and ``first_paths`` (its ``first``; None: the
    model's own, ``heads_reduced.paths_before``) as there."""
    if first_paths is None:
        first_paths = paths_before(system, solver)
    return iter_sweep_modes(
        system,
        list(rpm_to_rad_s(spin_speeds_rpm)),
        n_modes,
        solver=solver,
        progress=progress,
        max_frequency_hz=max_frequency_hz,
        finish=functools.partial(_resolved, system) if finish is None else finish,
        harmonic_shapes=harmonic_shapes,
        n_accurate=n_accurate,
        first=first_paths,
    )


def modes(
    model: Any,
    spin_speed_rpm: float,
    n_modes: int = 20,
    solver: str = "auto",
    *,
    keep_shapes: bool = True,
    max_frequency_hz: float | None = None,
) -> ModalResult:
    """The lowest ``n_modes`` named modes at ``spin_speed_rpm`` [rpm], or with
    ``max_frequency_hz`` [Hz] every mode below that frequency (with their shapes, which
    pictures and FRFs need, unless ``keep_shapes`` is False)."""
    system = _system_of(model)
    speed = float(_speeds_of(model, [spin_speed_rpm])[0])
    (mode_set,) = solve_named_modes(
        system, [speed], n_modes, solver, max_frequency_hz=max_frequency_hz
    )
    return modal_result(system, mode_set, speed, keep_shapes)


POSTPROCESS_BATCH_BYTES = 8 * 2**20
"""Mode shapes (bytes) tracked, named and written together (one sparse product for all)."""

POSTPROCESS_BATCH_MAX_SPEEDS = 32
"""Most speeds post-processed together."""


def _streamed_batches(
    system: SpinningSystem,
    speeds_rpm: NDArray[np.float64],
    n_modes: int,
    solver: str,
    progress: Callable[[int, int], None] | None,
    max_frequency_hz: float | None,
    reported: Callable[[ModeSet], NDArray[np.int64]],
    keep_mass_shapes: bool = True,
    n_accurate: int | None = None,
    first_paths: Sequence[Solver] | None = None,
) -> Iterator[list[_Named]]:
    """Every speed's ``_Named`` modes in order (resolved and named by the solver's workers),
    in batches of consecutive speeds of at most ``POSTPROCESS_BATCH_BYTES`` of shapes (one
    speed where its modes are in harmonic coordinates), taken
    from the streamed sweep (``iter_sweep_modes``) as they are certified: only the batch in
    hand and what the solver runs ahead are alive."""
    per_speed = shape_bytes(system, n_modes)
    size = max(1, min(POSTPROCESS_BATCH_MAX_SPEEDS, POSTPROCESS_BATCH_BYTES // per_speed))
    finish = functools.partial(
        _resolved_and_named, system, reported, keep_mass_shapes=keep_mass_shapes
    )
    stream = _resolved_stream(
        system,
        list(speeds_rpm),
        n_modes,
        solver,
        progress,
        max_frequency_hz,
        finish,
        True,
        n_accurate,
        first_paths,
    )
    with contextlib.closing(stream):
        batch: list[_Named] = []
        for named in stream:
            batch.append(named)
            # modes in harmonic coordinates are tracked one set at a time anyway: a batch of
            # them would only hold the speeds back (after the last one, the whole batch)
            if len(batch) == size or named.modes.coordinates is not None:
                yield batch
                batch = []
        if batch:
            yield batch


def _resolved(system: SpinningSystem, modes: ModeSet) -> ModeSet:
    """One fresh ModeSet with its degenerate clusters resolved in place (eq. N.3), without
    D x, which nothing after it needs (its energy signs are kept)."""
    resolved = resolve_degenerate_mode_sets(
        system,
        [modes],
        overwrite=True,
        operators=mass_and_gyroscopic,
        block_of_rows=block_of_rows,
    )[0]
    if resolved.energy_signs is None:
        return resolved
    return replace(resolved, velocity_shapes=None)


class _CampbellLines:
    """What a streamed Campbell sweep keeps: line numbers in order of first appearance, label
    counts per line, every reported mode's (speed, line, frequency) as 24 packed bytes, and
    optionally the ModalResults; rows go to an optional CSV stream as they come."""

    def __init__(self, keep_modal_results: bool, stream: CsvStream | None) -> None:
        self.keep = keep_modal_results
        self.stream = stream
        self.public: dict[int, int] = {}  # tracker id -> line number
        self.label_counts: list[Counter[str]] = []
        self.results: list[ModalResult] = []
        self.tracks: list[NDArray[np.int64]] = []
        self.n_speeds = 0
        self.speed, self.line, self.hz = array("q"), array("q"), array("d")
        self.zeta = array("d")

    def add(self, result: ModalResult, tracker_ids: NDArray[np.int64]) -> None:
        lines = np.array(
            [self.public.setdefault(int(t), len(self.public)) for t in tracker_ids.tolist()],
            dtype=np.int64,
        )
        self.label_counts.extend(
            Counter() for _ in range(len(self.public) - len(self.label_counts))
        )
        for lab, t in zip(result.labels, lines.tolist(), strict=True):
            self.label_counts[t][lab.label] += 1
        if self.stream is not None:
            self.stream.write(result.rows(lines))
        if self.keep:
            self.results.append(result)
            self.tracks.append(lines)
        self.speed.frombytes(np.full(len(lines), self.n_speeds, dtype=np.int64).tobytes())
        self.line.frombytes(lines.tobytes())
        self.hz.frombytes(np.ascontiguousarray(result.frequency_hz, dtype=float).tobytes())
        self.zeta.frombytes(np.ascontiguousarray(result.damping_ratio, dtype=float).tobytes())
        self.n_speeds += 1

    def per_line(self, values: array) -> NDArray[np.float64]:
        """(n_speeds, n_lines) of the packed per-mode ``values``, NaN where a line is absent."""
        out = np.full((self.n_speeds, len(self.public)), np.nan)
        out[np.frombuffer(self.speed, np.int64), np.frombuffer(self.line, np.int64)] = (
            np.frombuffer(values, float)
        )
        return out


def campbell(
    model: Any,
    spin_speed_rpm: ArrayLike | None = None,
    n_modes: int = 20,
    solver: str = "auto",
    progress: Callable[[int, int], None] | None = None,
    *,
    keep_shapes: bool = False,
    keep_modal_results: bool = True,
    csv_path: str | Path | None = None,
    max_frequency_hz: float | None = None,
    csv_stream: CsvStream | None = None,
    first_paths: Sequence[Solver] | None = None,
) -> CampbellResult:
    """Campbell diagram: every mode below the band's top at each speed [rpm], tracked and
    named; the top is the ``n_modes``-th lowest frequency at the speed where that is lowest
    (eq. N.8), so that every line inside the band is complete (``complete_below_hz``).

    The sweep is streamed: each batch of speeds is tracked against the previous speed and
    named, and only what the result keeps stays; once the last speed is in, the modes inside
    the band are reported (and written to ``csv_path``, if given, atomically).

    Parameters
    ----------
    model : a model or SpinningSystem.
    spin_speed_rpm : speeds [rpm] (default the model's speed range).
    n_modes : modes at the speed where the n-th frequency is lowest (fewer at others: the
        modes below that frequency).
    solver : eigen-solver name.
    progress : progress(n_done, n_total), once per solved speed.
    keep_shapes : keep every speed's mode shapes in ``modal_results`` (n_dofs x n_modes complex
        per speed: 2.4 GB for 51 speeds of 30 modes on a 10^5-DOF model).
    keep_modal_results : keep the per-speed ModalResults (labels, energies, residuals); False
        keeps only the lines (``frequency_hz``, ``track_labels``), e.g. when the rows go to
        ``csv_path``: memory then grows by ~24 bytes per mode and speed.
    csv_path : write the long-format CSV (``CSV_COLUMNS``) here while solving.
    csv_stream : or write the rows to this open stream, which the caller commits (the command
        line does so with its other outputs, after the sweep).
    max_frequency_hz : every mode below this frequency [Hz] at every speed instead of the
        lowest ``n_modes`` (then only the first guess), so that no line starts or stops inside
        the band; modes up to ``FMAX_TRACKING_MARGIN`` above it are solved and tracked too.
    first_paths : solver paths tried before the chain ``solver`` (an analysis' own, e.g.
        ``heads_reduced.HEAD_PATHS``); the chain takes over a speed they do not certify.
        None: the model's own (``heads_reduced.paths_before``: the heads' paths on a model
        with heads and the ``auto`` chain).
    """
    if n_modes < 1:
        raise ModelError("n_modes: ask for at least 1 mode")
    system = _system_of(model)
    speeds = _speeds_of(model, spin_speed_rpm)
    speeds = speeds[np.argsort(speeds, kind="stable")]
    n_solved = modes_to_solve(n_modes)
    band = None if max_frequency_hz is None else max_frequency_hz * (1.0 + FMAX_TRACKING_MARGIN)

    def reported(ms: ModeSet) -> NDArray[np.int64]:
        if max_frequency_hz is None:
            return _lowest(ms, n_modes)
        return np.flatnonzero(ms.frequencies_hz <= max_frequency_hz)

    tracker = ModeTracker(system.mass, system=system)
    stream = CsvStream(Path(csv_path)) if csv_path is not None else csv_stream
    lines = _CampbellLines(keep_modal_results or keep_shapes, stream)
    banded = BandedSweep(
        None if max_frequency_hz else n_modes, n_solved, max_frequency_hz, lines.keep
    )
    try:
        done = 0
        batches = _streamed_batches(
            system,
            speeds,
            n_solved,
            solver,
            progress,
            band,
            reported,
            keep_shapes,
            None if max_frequency_hz else n_modes,
            first_paths,
        )
        for batch in batches:
            sets = [named.modes for named in batch]
            signs = [energy_signs(system, ms) for ms in sets]
            tracked = tracker.add_many(sets, overwrite=True, signs=signs)
            del sets
            for (ids, ms), named in zip(tracked, batch, strict=True):
                k = named.reported
                subset = ms.subset(k)
                fractions, labels = named.energy_fractions, named.labels
                if not _names_survive_alignment(subset, labels, tracker.relative_gap):
                    ((energy, labels),) = describe_mode_sets(system, [subset])
                    fractions = energy.by_category
                if keep_shapes:
                    subset = full_modes(system, subset)
                result = _modal_result(subset, float(speeds[done]), fractions, labels, keep_shapes)
                banded.add(result, ids[k], ids, ms.frequencies_hz)
                done += 1
            del tracked, batch
        # the band is known once every speed is in (eq. N.8): only then are lines reported
        for result, ids in banded.in_band():
            lines.add(result, ids)
        if csv_path is not None and stream is not None:
            stream.commit()
    finally:
        if csv_path is not None and stream is not None:
            stream.discard()
    return CampbellResult(
        spin_speed_rpm=speeds,
        modal_results=tuple(lines.results),
        mode_tracks=tuple(lines.tracks),
        track_labels=tuple(most_frequent_label(c) for c in lines.label_counts),
        model_name=str(getattr(model, "name", "")),
        lines_hz=None if lines.keep else lines.per_line(lines.hz),
        lines_damping_ratio=None if lines.keep else lines.per_line(lines.zeta),
        complete_below_hz=banded.top_hz,
        exits_hz=banded.exits(lines.public, len(lines.public)),
    )
