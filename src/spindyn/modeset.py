"""The modes of the system at one spin speed: the type every solver returns and everything
downstream (naming, tracking, results, pictures) passes around.

A mode is an eigenpair of the quadratic problem (lambda^2 M + lambda D(Omega) + K(Omega)) x = 0
(docs/theory.md, eq. S.2), kept once per conjugate pair (Im lambda >= 0). Every ModeSet that
leaves the solver layer has passed ``spindyn.solvers.checks.certify`` (eq. S.27): its
``residuals`` are below ``RESIDUAL_TOLERANCE`` and, where the path could decide it, every mode
below ``complete_below_hz`` is in the set. ``attempts`` records, as data, which solver paths
ran, in which order, and why each was accepted or rejected.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class Attempt:
    """One solver path tried for one request: its registry name, whether its modes were
    accepted, and the reason in words (``"certified"``, ``"residual 3e-6 > 1e-8"``, ...)."""

    solver: str
    accepted: bool
    reason: str


@dataclass(frozen=True)
class HarmonicRows:
    """The rows of mode shapes kept in harmonic coordinates y (docs/theory.md, eq. S.34).

    Attributes
    ----------
    blocks : the harmonic blocks (indices into ``HarmonicDecomposition.blocks`` of the
        system's decomposition) whose coordinates the rows are, in this order.
    rows : (m,) the y index of each row, the blocks' coordinates one after another; the
        shapes are zero in every other coordinate of y.
    """

    blocks: tuple[int, ...]
    rows: NDArray[np.int64]

    def same_rows(self, other: HarmonicRows) -> bool:
        return self.blocks == other.blocks


@dataclass(frozen=True)
class ModeSet:
    """Modes at one spin speed, rigid-body modes first, then by ascending frequency.

    Attributes
    ----------
    spin_speed_rad_s : Omega [rad/s].
    eigenvalues : lambda = sigma + i omega_d [1/s], omega_d >= 0; 0 for rigid-body modes.
    shapes : (n_dofs, k) complex right eigenvectors x in q = Re(x e^{lambda t}), x^H M x = 1.
    residuals : scaled relative eigen-residual of each mode (eq. S.10).
    is_rigid_body : True for the zero eigenvalues of the quadratic problem (eq. S.4).
    solver : registry name of the solver path whose modes these are.
    left_shapes : (n_dofs, k) left eigenvectors y, y^H (lambda^2 M + lambda D + K) = 0, scaled
        to y^H (2 lambda M + D) x = 1 (eq. S.29); None where the path did not compute them
        (for a conservative gyroscopic system y = conj(x) up to scale).
    error_bounds : bound on |delta lambda| / |lambda| of each eigenvalue (eq. S.28): from the
        rounding of the model's entries plus from the residual; None where not computed.
    rounding_bounds : the part of ``error_bounds`` the assembled model itself allows (its
        componentwise condition number times the rounding of an entry, eq. S.28).
    complete_below_hz : every mode of the model below this frequency [Hz] is in the set
        (inertia count or spectrum bound, eq. S.24); NaN where the path could not decide.
    attempts : every solver path tried for this speed, in order, the accepted one last.
    mass_shapes, velocity_shapes : M x and D(Omega) x, same columns as ``shapes``, as the
        certification formed them (eq. S.10), so that mode identification does not multiply
        by the model again; None where not kept. Whoever changes ``shapes`` changes or drops
        them.
    energy_signs : (k,) int8 energy sign (Krein signature) of each mode (eq. C.5), from the
        same products; None where not computed.
    coordinates : None where ``shapes`` (and the other (n, k) arrays) are in the system's DOFs
        q; else the harmonic coordinates y they are in (eq. S.34): the modes of the cyclic
        path before they are expanded, q = Q y (``spindyn.solvers.harmonic_modes.full_modes``).
    """

    spin_speed_rad_s: float
    eigenvalues: NDArray[np.complex128]
    shapes: NDArray[np.complex128]
    residuals: NDArray[np.float64]
    is_rigid_body: NDArray[np.bool_]
    solver: str
    left_shapes: NDArray[np.complex128] | None = None
    error_bounds: NDArray[np.float64] | None = None
    rounding_bounds: NDArray[np.float64] | None = None
    complete_below_hz: float = math.nan
    attempts: tuple[Attempt, ...] = field(default=())
    mass_shapes: NDArray[np.complex128] | None = field(default=None, repr=False)
    velocity_shapes: NDArray[np.complex128] | None = field(default=None, repr=False)
    energy_signs: NDArray[np.int8] | None = field(default=None, repr=False)
    coordinates: HarmonicRows | None = field(default=None, repr=False)

    def __getstate__(self) -> dict[str, object]:
        """Pickled with each (n, k) array as column bands (``ColumnBands``): a mode kept in
        harmonic coordinates is zero outside its block, ~90 % of the array, which then does
        not go through a worker's pipe."""
        state = dict(self.__dict__)
        for name in BANDED_FIELDS:
            state[name] = ColumnBands.of(state[name])
        return state

    def __setstate__(self, state: dict[str, object]) -> None:
        for name in BANDED_FIELDS:
            value = state[name]
            if isinstance(value, ColumnBands):
                state[name] = value.array()
        self.__dict__.update(state)

    @property
    def n_modes(self) -> int:
        return len(self.eigenvalues)

    @property
    def frequencies_hz(self) -> NDArray[np.float64]:
        """Damped natural frequencies |Im lambda| / 2 pi [Hz]."""
        return np.abs(self.eigenvalues.imag) / (2.0 * np.pi)

    @property
    def damping_ratios(self) -> NDArray[np.float64]:
        """zeta = -Re(lambda) / |lambda| [-] (0 for rigid-body modes; < 0 is unstable)."""
        mag = np.abs(self.eigenvalues)
        return np.where(mag > 0, -self.eigenvalues.real / np.where(mag > 0, mag, 1.0), 0.0)

    @property
    def log_decrements(self) -> NDArray[np.float64]:
        """delta = -2 pi Re(lambda) / Im(lambda) [-] (eq. S.30); 0 for rigid-body and
        non-oscillating modes."""
        im = np.abs(self.eigenvalues.imag)
        safe = np.where(im > 0, im, 1.0)
        return np.where(im > 0, -2.0 * np.pi * self.eigenvalues.real / safe, 0.0)

    @property
    def path(self) -> str:
        """The solver paths tried, in words: ``"cyclic"``, or ``"sparse -> dense"``."""
        return " -> ".join(a.solver for a in self.attempts) or self.solver

    def subset(self, keep: NDArray[np.int64]) -> ModeSet:
        """The modes with indices ``keep``, in that order (views of the shapes where ``keep``
        is a range)."""
        keep = np.asarray(keep, dtype=np.int64)
        if len(keep) and np.all(np.diff(keep) == 1):
            keep = slice(int(keep[0]), int(keep[-1]) + 1)  # type: ignore[assignment]
        return replace(
            self,
            eigenvalues=self.eigenvalues[keep],
            shapes=self.shapes[:, keep],
            residuals=self.residuals[keep],
            is_rigid_body=self.is_rigid_body[keep],
            left_shapes=None if self.left_shapes is None else self.left_shapes[:, keep],
            error_bounds=None if self.error_bounds is None else self.error_bounds[keep],
            rounding_bounds=None if self.rounding_bounds is None else self.rounding_bounds[keep],
            mass_shapes=None if self.mass_shapes is None else self.mass_shapes[:, keep],
            velocity_shapes=None if self.velocity_shapes is None else self.velocity_shapes[:, keep],
            energy_signs=None if self.energy_signs is None else self.energy_signs[keep],
        )


BANDED_FIELDS = ("shapes", "left_shapes", "mass_shapes", "velocity_shapes")
"""The (n, k) arrays of a ModeSet, pickled as ``ColumnBands`` where that is smaller."""


@dataclass(frozen=True)
class ColumnBands:
    """An (n, k) array as the band of rows from each column's first to its last non-zero
    entry: ``values`` holds the bands one after another, column j from ``start[j]`` to
    ``stop[j]``. ``array()`` restores the array, in its dtype and memory order: the values
    in the bands bit for bit, the zeros outside them as +0.0 (a zero of a mode outside its
    block can carry the sign of the factor that scaled the mode, -0.0, which no computation
    of spindyn reads)."""

    shape: tuple[int, int]
    dtype: np.dtype  # type: ignore[type-arg]
    fortran: bool
    start: NDArray[np.int64]
    stop: NDArray[np.int64]
    values: NDArray[np.generic]

    @staticmethod
    def of(a: object) -> object:
        """``a`` as bands if it is an (n, k) array whose bands hold less than half of it,
        else ``a`` itself."""
        if not isinstance(a, np.ndarray) or a.ndim != 2 or a.size == 0:
            return a
        nonzero = a != 0
        n = a.shape[0]
        start = np.where(nonzero.any(axis=0), np.argmax(nonzero, axis=0), 0)
        stop = np.where(nonzero.any(axis=0), n - np.argmax(nonzero[::-1], axis=0), 0)
        if 2 * int((stop - start).sum()) >= a.size:
            return a
        fortran = bool(a.flags.f_contiguous and not a.flags.c_contiguous)
        inside = _band_mask(n, start, stop)
        return ColumnBands((n, a.shape[1]), a.dtype, fortran, start, stop, a.T[inside])

    def array(self) -> NDArray[np.generic]:
        out = np.zeros(self.shape, dtype=self.dtype, order="F" if self.fortran else "C")
        out.T[_band_mask(self.shape[0], self.start, self.stop)] = self.values
        return out


def _band_mask(n: int, start: NDArray[np.int64], stop: NDArray[np.int64]) -> NDArray[np.bool_]:
    """(k, n): True on the rows of each column's band (the transposed array's order)."""
    rows = np.arange(n)
    return (rows >= start[:, None]) & (rows < stop[:, None])
