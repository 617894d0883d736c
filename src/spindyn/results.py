"""Result objects: the modes at one speed and the Campbell diagram over a speed range.

Plain frozen containers with ``to_dataframe()`` and ``save()``; plotting lives in
``spindyn.plotting`` and never in here.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from spindyn.infra import atomic
from spindyn.modeset import Attempt
from spindyn.substructures.base import CATEGORIES

ENERGY_COLUMNS = tuple(f"energy_{c}" for c in CATEGORIES)
"""CSV columns of the energy fractions, in ``CATEGORIES`` order."""

CSV_COLUMNS = (
    "speed_rpm",
    "track",
    "label",
    "freq_hz",
    "nodal_diameters",
    "nodal_circles",
    "family",
    "direction",
    "reflected",
    *ENERGY_COLUMNS,
    "damping_ratio",
    "log_decrement",
    "residual",
)


@dataclass(frozen=True)
class ModeLabel:
    """The field's name of one mode (docs/theory.md, section 10).

    label : e.g. ``"B(0,2)b"``, ``"U(0,1)f"``, ``"hub rocking f"``, ``"rigid body"``.
    family : ``"B"`` (balanced disk mode), ``"U"`` (unbalanced disk mode), or the spindle/shaft
        kind: ``"rocking"``, ``"axial"``, ``"translation"``, ``"bending"``, ``"rigid"``.
    nodal_diameters, nodal_circles : n and m of disk modes, -1 where not a disk mode.
    direction : ``"f"`` forward, ``"b"`` backward (relative to the spin, fixed frame), or ``""``;
        a reflected wave keeps its backward identity ``"b"``.
    reflected : True for a backward disk wave past its critical speed: its rotating-frame
        wave is backward but it travels forward in the fixed frame (docs/theory.md, eq. C.4).
    """

    label: str
    family: str
    nodal_diameters: int
    nodal_circles: int
    direction: str
    reflected: bool = False


@dataclass(frozen=True)
class ModalResult:
    """Named modes at one spin speed (k modes)."""

    spin_speed_rpm: float
    frequency_hz: NDArray[np.float64]
    damping_ratio: NDArray[np.float64]
    labels: tuple[ModeLabel, ...]
    energy_fractions: NDArray[np.float64]
    """(k, len(CATEGORIES)) fraction of each mode's energy in disks, hub, shaft, bearings,
    rigid parts; rows sum to 1."""
    residuals: NDArray[np.float64]
    shapes: NDArray[np.complex128] | None
    """(n_dofs, k) mode shapes in the system's independent coordinates; None where they were
    not kept (``campbell(..., keep_shapes=False)``, the default for sweeps)."""

    attempts: tuple[Attempt, ...] = ()
    """The solver paths tried for this speed, the accepted one last (``ModeSet.attempts``)."""
    error_bounds: NDArray[np.float64] | None = None
    """Bound on each eigenvalue's relative error (``ModeSet.error_bounds``, eq. S.28)."""

    @property
    def solver_path(self) -> str:
        """The paths tried, in words: ``"cyclic"``, or ``"sparse -> dense"``."""
        return " -> ".join(a.solver for a in self.attempts)

    @property
    def log_decrement(self) -> NDArray[np.float64]:
        """delta = 2 pi zeta / sqrt(1 - zeta^2) = -2 pi Re(lambda) / Im(lambda) (eq. X.5);
        0 where the mode does not oscillate (|zeta| >= 1) [-]."""
        zeta = np.asarray(self.damping_ratio, dtype=float)
        ok = np.abs(zeta) < 1.0
        root = np.sqrt(np.where(ok, 1.0 - zeta**2, 1.0))
        return np.where(ok, 2.0 * np.pi * zeta / root, 0.0)

    def subset(self, keep: NDArray[np.int64]) -> ModalResult:
        """The modes with indices ``keep``, in that order."""
        keep = np.asarray(keep, dtype=np.int64)
        return replace(
            self,
            frequency_hz=np.asarray(self.frequency_hz)[keep],
            damping_ratio=np.asarray(self.damping_ratio)[keep],
            labels=tuple(self.labels[i] for i in keep.tolist()),
            energy_fractions=np.asarray(self.energy_fractions)[keep],
            residuals=np.asarray(self.residuals)[keep],
            shapes=None if self.shapes is None else self.shapes[:, keep],
            error_bounds=None if self.error_bounds is None else self.error_bounds[keep],
        )

    def require_shapes(self) -> NDArray[np.complex128]:
        """The mode shapes; a ValueError says how to keep them where they were not kept."""
        if self.shapes is None:
            raise ValueError(
                "mode shapes were not kept; use modes(...) or campbell(..., keep_shapes=True)"
            )
        return self.shapes

    def rows(self, track: NDArray[np.int64] | None = None) -> list[dict[str, object]]:
        """One CSV row per mode (columns ``CSV_COLUMNS``)."""
        tracks = (np.arange(len(self.labels)) if track is None else np.asarray(track)).tolist()
        freq, damping = self.frequency_hz.tolist(), self.damping_ratio.tolist()
        log_dec = self.log_decrement.tolist()
        residual, energy = self.residuals.tolist(), np.asarray(self.energy_fractions).tolist()
        speed = float(self.spin_speed_rpm)
        out = []
        for i, lab in enumerate(self.labels):
            row: dict[str, object] = {
                "speed_rpm": speed,
                "track": int(tracks[i]),
                "label": lab.label,
                "freq_hz": freq[i],
                "nodal_diameters": lab.nodal_diameters,
                "nodal_circles": lab.nodal_circles,
                "family": lab.family,
                "direction": lab.direction,
                "reflected": bool(lab.reflected),
            }
            row.update(zip(ENERGY_COLUMNS, energy[i], strict=True))
            row["damping_ratio"] = damping[i]
            row["log_decrement"] = log_dec[i]
            row["residual"] = residual[i]
            out.append(row)
        return out

    def to_dataframe(self):  # type: ignore[no-untyped-def]
        """A pandas DataFrame with the columns ``CSV_COLUMNS``."""
        import pandas as pd

        return pd.DataFrame(self.rows(), columns=list(CSV_COLUMNS))

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the CSV atomically (temporary file, then rename)."""
        return write_csv_atomic(Path(path), self.rows())


@dataclass(frozen=True)
class CampbellResult:
    """Tracked modes over a speed range.

    ``modal_results[s]`` holds the modes solved at speed s (ascending frequency) and
    ``mode_tracks[s][i]`` the line (track) that mode i belongs to; line t of the diagram is
    ``frequency_hz[:, t]``, NaN where track t has no mode at that speed.
    """

    spin_speed_rpm: NDArray[np.float64]
    modal_results: tuple[ModalResult, ...]
    mode_tracks: tuple[NDArray[np.int64], ...]
    track_labels: tuple[str, ...]
    """The name of each line (its most frequent label)."""
    model_name: str = ""
    lines_hz: NDArray[np.float64] | None = None
    """(n_speeds, n_tracks) line frequencies [Hz] when ``modal_results`` were not kept
    (``campbell(..., keep_modal_results=False)``); None otherwise."""
    lines_damping_ratio: NDArray[np.float64] | None = None
    """(n_speeds, n_tracks) damping ratio of each line [-] beside ``lines_hz``."""
    complete_below_hz: float = math.inf
    """Every mode below this frequency [Hz] at every speed is in the result, and no mode
    above it: the band in which every line is complete (docs/theory.md, eq. N.8)."""
    exits_hz: NDArray[np.float64] | None = None
    """(n_speeds, n_tracks) a line's frequency [Hz] at the speeds next to its points in the
    band where its mode lies above ``complete_below_hz`` (where it enters or leaves the band),
    NaN elsewhere: a picture draws each line through them to the band's edge."""

    @property
    def n_tracks(self) -> int:
        return len(self.track_labels)

    @property
    def frequency_hz(self) -> NDArray[np.float64]:
        """(n_speeds, n_tracks) frequency of each line [Hz], NaN where absent."""
        if self.lines_hz is not None:
            return np.array(self.lines_hz)
        out = np.full((len(self.spin_speed_rpm), self.n_tracks), np.nan)
        for s, (result, tracks) in enumerate(
            zip(self.modal_results, self.mode_tracks, strict=True)
        ):
            out[s, tracks] = result.frequency_hz
        return out

    @property
    def damping_ratio(self) -> NDArray[np.float64]:
        """(n_speeds, n_tracks) damping ratio zeta of each line [-] (eq. X.4), NaN where
        absent; < 0 is unstable."""
        if self.lines_damping_ratio is not None:
            return np.array(self.lines_damping_ratio)
        out = np.full((len(self.spin_speed_rpm), self.n_tracks), np.nan)
        for s, (result, tracks) in enumerate(
            zip(self.modal_results, self.mode_tracks, strict=True)
        ):
            out[s, tracks] = result.damping_ratio
        return out

    def lines_only(self) -> CampbellResult:
        """This result without its per-speed modes: the lines' frequencies and damping
        ratios alone (what a picture needs, a few kB instead of the modes' shapes)."""
        return replace(
            self,
            modal_results=(),
            mode_tracks=(),
            lines_hz=self.frequency_hz,
            lines_damping_ratio=self.damping_ratio,
        )

    @property
    def log_decrement(self) -> NDArray[np.float64]:
        """(n_speeds, n_tracks) logarithmic decrement of each line [-] (eq. X.5)."""
        zeta = self.damping_ratio
        ok = np.abs(zeta) < 1.0
        root = np.sqrt(np.where(ok, 1.0 - zeta**2, 1.0))
        return np.where(ok, 2.0 * np.pi * zeta / root, np.where(np.isnan(zeta), np.nan, 0.0))

    def rows(self) -> list[dict[str, object]]:
        """One CSV row per speed and mode (columns ``CSV_COLUMNS``)."""
        if self.lines_hz is not None and not self.modal_results:
            raise ValueError(
                "this CampbellResult keeps only its lines; run campbell(..., csv_path=...) or "
                "keep_modal_results=True for the per-mode rows"
            )
        out: list[dict[str, object]] = []
        for result, tracks in zip(self.modal_results, self.mode_tracks, strict=True):
            out.extend(result.rows(tracks))
        return out

    def to_dataframe(self):  # type: ignore[no-untyped-def]
        """Long format: one row per speed and mode, columns ``CSV_COLUMNS``."""
        import pandas as pd

        return pd.DataFrame(self.rows(), columns=list(CSV_COLUMNS))

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write ``campbell.csv``-style long-format CSV atomically."""
        return write_csv_atomic(Path(path), self.rows())


class CsvStream:
    """A CSV written row by row and put onto ``path`` only by ``commit()``: no partial outputs.

    The rows go to an unnamed temporary file (``tempfile.TemporaryFile``, O_TMPFILE on Linux),
    which no signal, not even SIGKILL, can leave behind in the output folder; ``commit()``
    copies it through ``spindyn.infra.atomic`` (a booked temporary renamed onto ``path``).
    ``discard()`` (safe after commit) drops it. Floats are written with 10 significant digits
    under the header ``columns``, after the lines of ``comment`` each prefixed "# " if given
    (read with ``pandas.read_csv(path, comment="#")``).
    """

    def __init__(
        self, path: Path, columns: Sequence[str] = CSV_COLUMNS, comment: str | None = None
    ) -> None:
        import csv
        import io
        import tempfile

        self.path = Path(path)
        self.columns = list(columns)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._raw = tempfile.TemporaryFile("w+b", dir=self.path.parent)
        self._handle = io.TextIOWrapper(self._raw, encoding="utf-8", newline="")
        self._writer = csv.writer(self._handle)
        for line in (comment or "").splitlines():
            self._handle.write(f"# {line}\n")
        self._writer.writerow(self.columns)

    def write(self, rows: Sequence[Mapping[str, object]]) -> None:
        """Append rows (mappings with the columns as keys; missing keys are empty)."""
        cols = self.columns
        self._writer.writerows(
            [
                [(f"{v:.10g}" if isinstance(v, float) else v) for v in (r.get(c, "") for c in cols)]
                for r in rows
            ]
        )

    def commit(self, path: Path | None = None) -> Path:
        """Copy the rows onto ``path`` (default: the stream's own) atomically and close: the
        file's bytes as written (UTF-8), in buffers of ``io.DEFAULT_BUFFER_SIZE``, so that the
        copy holds a few kB whatever the file's size (a text copy decodes 64 k characters at a
        time, ~0.2 MB)."""
        import io
        import shutil

        target = self.path if path is None else Path(path)
        self._handle.flush()
        self._raw.seek(0)
        with atomic.atomic_path(target) as tmp, tmp.open("wb") as out:
            shutil.copyfileobj(self._raw, out, io.DEFAULT_BUFFER_SIZE)
        self._handle.close()
        return target

    def discard(self) -> None:
        """Drop the rows if they were not committed."""
        if not self._handle.closed:
            self._handle.close()


def write_csv_atomic(
    path: Path,
    rows: Sequence[Mapping[str, object]],
    columns: Sequence[str] = CSV_COLUMNS,
    comment: str | None = None,
) -> Path:
    """Write rows (floats with 10 significant digits) under the header ``columns`` (after the
    ``comment`` lines, "# " each) to a temporary file in the same folder, then rename it onto
    ``path``: no partial outputs (``spindyn.infra.atomic``, which also removes the temporary
    on Ctrl-C/SIGTERM)."""
    stream = CsvStream(Path(path), columns, comment)
    try:
        stream.write(rows)
        return stream.commit()
    finally:
        stream.discard()
