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

RIGID_BODY_FREQUENCY_HZ = 0.05
"""Modes below this frequency are rigid-body modes (reported at exactly 0 Hz, eq. S.4)."""

RIGID_BODY_LIMIT_RAD_S = 2.0 * math.pi * RIGID_BODY_FREQUENCY_HZ
"""|lambda| below which an eigenvalue is a rigid-body zero [rad/s]."""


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
        path before they are expanded, q = Q y (``spindyn.harmonics.block_pencil.full_modes``).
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


def frequency_clusters(
    frequencies_hz: np.ndarray, relative_gap: float, eigenvalues: np.ndarray | None = None
) -> list[np.ndarray]:
    """Index groups of consecutive (sorted) frequencies closer than ``relative_gap``: mode i
    joins mode i - 1's group when |f_i - f_(i-1)| <= relative_gap max(f_i, 1e-300).

    With ``eigenvalues`` a group is further split by the complex eigenvalue: in a damped or
    cross-coupled system two modes can share Im(lambda) exactly and differ in Re(lambda)
    (forward and backward whirl of a rotor on cross-coupled bearings, eq. X.6); those are
    distinct eigenvalues and must not be mixed (docs/theory.md §14)."""
    f = np.asarray(frequencies_hz, dtype=float)
    if f.size < 2:
        return []
    close = np.abs(np.diff(f)) <= relative_gap * np.maximum(f[1:], 1e-300)
    starts = np.flatnonzero(np.diff(np.concatenate([[0], close.astype(np.int8), [0]])) == 1)
    ends = np.flatnonzero(np.diff(np.concatenate([[0], close.astype(np.int8), [0]])) == -1)
    clusters = [np.arange(a, b + 1) for a, b in zip(starts, ends, strict=True)]
    if eigenvalues is None:
        return clusters
    lam = np.asarray(eigenvalues)
    split: list[np.ndarray] = []
    for c in clusters:
        groups: list[list[int]] = []
        for i in c.tolist():
            for g in groups:
                if abs(lam[i] - lam[g[0]]) <= relative_gap * max(abs(lam[g[0]]), 1e-300):
                    g.append(i)
                    break
            else:
                groups.append([i])
        split.extend(np.asarray(g) for g in groups if len(g) > 1)
    return split


def signs_of(
    eigenvalues: NDArray[np.complex128],
    x: NDArray[np.complex128],
    mass_x: NDArray[np.complex128],
    velocity_x: NDArray[np.complex128],
    is_rigid_body: NDArray[np.bool_],
) -> NDArray[np.int8]:
    """kappa of eq. C.5 from the shapes x and their products M x, D(Omega) x."""
    # Im(conj(x) y) = Re x Im y - Im x Re y, on real views: no conjugated copy of x
    y = 2.0 * eigenvalues * mass_x + velocity_x
    value = np.einsum("ij,ij->j", x.real, y.imag) - np.einsum("ij,ij->j", x.imag, y.real)
    signs = np.where(value < 0, -1, 1).astype(np.int8)
    signs[np.asarray(is_rigid_body, dtype=bool)] = 1
    return signs


def peak_phase(x: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """Per column the unit factor c that makes the largest entry of c x real > 0."""
    if x.shape[1] == 0:
        return np.ones(0, dtype=complex)
    peak = x[np.argmax(np.abs(x), axis=0), np.arange(x.shape[1])]
    return np.abs(peak) / np.where(peak == 0, 1.0, peak)
