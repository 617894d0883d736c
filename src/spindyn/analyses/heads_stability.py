"""Instability zones of spinning disks under heads: divergence and flutter, their onsets and
ends found by root finding (docs/heads.md, eqs. H.10-H.12).

- Divergence (eq. H.11): lambda = 0 is an eigenvalue exactly where K(Omega) is singular, and
  wherever K(Omega) has an odd number of negative eigenvalues, det P(0) = det K < 0 while
  det P(lambda) > 0 for lambda -> +inf (M > 0): a real positive eigenvalue exists, whatever
  the damping and gyroscopic terms. The zones' ends are the zeros of the eigenvalues mu of
  K(Omega) v = mu M v that cross zero, each followed between two grid speeds by its mass
  MAC and located by Brent's method.
- Flutter (eq. H.12): a line whose damping ratio is negative on the grid. With damping its
  onset is a zero of the most unstable mode's -zeta near the line's frequency; a conservative
  model's flutter is a collision of two waves of opposite energy sign, where
  Re (lambda_1 - lambda_2)^2 goes from -(omega_1 - omega_2)^2 < 0 to (2 sigma)^2 > 0: its zero,
  smooth through the collision, is located instead.

Every function value is a new certified eigen-solution at that speed
(``heads_reduced.sweep_head_modes``, the sweep's basis reused from the system's memo).
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray
from scipy.optimize import brentq, linear_sum_assignment

from spindyn.analyses.campbell import campbell, modes_to_solve
from spindyn.analyses.heads_reduced import HEAD_PATHS, sweep_head_modes
from spindyn.infra.blas import blas_threads
from spindyn.infra.units import rpm_to_rad_s
from spindyn.modal.disk_descriptors import disk_mode_descriptor
from spindyn.modeset import RIGID_BODY_FREQUENCY_HZ, ModeSet
from spindyn.results import CampbellResult, ModalResult, write_csv_atomic
from spindyn.solvers.kernel import negative_eigenvalues
from spindyn.substructures.disk import DiskSubstructure
from spindyn.system import SpinningSystem

DIVERGENCE, FLUTTER = "divergence", "flutter"

ZETA_NOISE = 1e-9
"""|zeta| below this is numerically zero (``analyses.stability.ZETA_NOISE``) [-]."""

STATIC_EIGENVALUES = 8
"""Eigenvalues of K(Omega) v = mu M v nearest zero followed between grid speeds."""

STATIC_MAC = 0.5
"""Two static eigenvectors at consecutive speeds are one branch above this mass MAC."""

FLUTTER_BAND = 0.9
"""The flutter indicator takes the modes below this fraction of the lowest of the sweep's
highest reported frequencies (every such mode is solved at every speed)."""


ROOT_RTOL = 1e-7
"""Relative tolerance of the located speeds [-]."""

ONSET_OFFSET = 1e-5
"""A zone's onset frequency is solved this fraction of the speed past the onset [-]."""

MAX_INERTIA_DOFS = 4000
"""The inertia of K is counted densely up to this size."""

ZONE_COLUMNS = ("kind", "start_rpm", "end_rpm", "label", "freq_hz", "max_growth_rate_1_s")
"""Columns of heads_zones.csv."""


@dataclass(frozen=True)
class InstabilityZone:
    """A speed interval in which a mode grows.

    kind : ``"divergence"`` (a real positive eigenvalue) or ``"flutter"`` (a growing
        oscillation). start_rpm, end_rpm : its ends [rpm], located by root finding; NaN where
        the zone reaches beyond the sweep. label : the line (flutter) or the nodal pattern
        (m,n) of the static mode (divergence). frequency_hz : at the onset (0 for divergence).
    max_growth_rate_1_s : the largest Re(lambda) seen in the zone [1/s].
    """

    kind: str
    start_rpm: float
    end_rpm: float
    label: str
    frequency_hz: float
    max_growth_rate_1_s: float

    def row(self) -> dict[str, object]:
        return dict(
            zip(
                ZONE_COLUMNS,
                (
                    self.kind,
                    self.start_rpm,
                    self.end_rpm,
                    self.label,
                    self.frequency_hz,
                    self.max_growth_rate_1_s,
                ),
                strict=True,
            )
        )


@dataclass(frozen=True)
class HeadsStabilityResult:
    """The Campbell diagram of a model with heads and its instability zones."""

    campbell: CampbellResult
    zones: tuple[InstabilityZone, ...]
    sweep: HeadSweep | None = None
    """The sweep that solved it (its basis), for more speeds (an FRF's modes)."""
    flutter_band_hz: float = math.nan
    """The flutter zones are those of the modes below this frequency (``flutter_band_top_hz``)."""

    def zone_rows(self) -> list[dict[str, object]]:
        return [z.row() for z in self.zones]

    def save_zones(self, path: str | os.PathLike[str]) -> Path:
        """heads_zones.csv (``ZONE_COLUMNS``), atomically."""
        return write_csv_atomic(Path(path), self.zone_rows(), ZONE_COLUMNS)


class HeadSweep:
    """The certified modes of a model with heads at any speed: the heads' paths before the
    chain ``solver`` (``heads_reduced.sweep_head_modes``; the reduced basis is made once per
    system), for every root finder's solve."""

    def __init__(self, system: SpinningSystem, n_modes: int, solver: str = "auto"):
        self.system, self.n_modes, self.solver = system, int(n_modes), solver

    def at(self, rpm: float) -> ModeSet:
        """The certified modes at one speed [rpm]."""
        (modes,) = sweep_head_modes(
            self.system, [float(rpm_to_rad_s(rpm))], self.n_modes, self.solver
        )
        return modes


def head_stability(
    model: object,
    spin_speed_rpm: Iterable[float],
    n_modes: int = 12,
    fallback_solver: str = "auto",
) -> HeadsStabilityResult:
    """Campbell diagram, divergence and flutter zones of a model with heads (eqs. H.10-H.12).

    Parameters
    ----------
    model : a model (``build_system()``) or a SpinningSystem.
    spin_speed_rpm : the sweep [rpm], ascending.
    n_modes : lines reported.
    fallback_solver : the solver chain of the speeds the reduced path does not certify.
    """
    system = model if isinstance(model, SpinningSystem) else model.build_system()  # type: ignore[attr-defined]
    speeds = np.asarray(list(spin_speed_rpm), dtype=float)
    with blas_threads(1):  # many small dense problems: one BLAS thread
        sweep = HeadSweep(system, modes_to_solve(n_modes), fallback_solver)
        result = campbell(
            model,
            speeds,
            n_modes=n_modes,
            solver=fallback_solver,
            keep_shapes=True,
            first_paths=HEAD_PATHS,
        )
        divergence = divergence_zones(system, speeds, sweep)
        ends = [r for z in divergence for r in (z.start_rpm, z.end_rpm) if not math.isnan(r)]
        zones = divergence + flutter_zones(system, result, sweep, ends)
    return HeadsStabilityResult(
        result, tuple(sorted(zones, key=lambda z: _start(z))), sweep, flutter_band_top_hz(result)
    )


def _start(zone: InstabilityZone) -> float:
    return -math.inf if math.isnan(zone.start_rpm) else zone.start_rpm


# ---- divergence: the zeros of the eigenvalues of K(Omega) (eq. H.11) ----


def static_eigenpairs(
    system: SpinningSystem, spin_speed_rad_s: float, k: int = STATIC_EIGENVALUES
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The k eigenvalues mu of K(Omega) v = mu M v nearest zero (Jacobi-scaled, eq. S.10),
    ascending, and their M-normalised vectors (in q)."""
    w = system.jacobi_weights
    inv = sp.diags(1.0 / w)
    k_hat = sp.csc_matrix(inv @ system.stiffness_at(spin_speed_rad_s) @ inv)
    m_hat = sp.csc_matrix(inv @ system.mass @ inv)
    k = min(k, system.n_dofs - 2)
    if system.n_dofs <= 4 * k + 20:
        mu, vec = sla.eigh(k_hat.toarray(), m_hat.toarray())
        pick = np.argsort(np.abs(mu))[:k]
        mu, vec = mu[pick], vec[:, pick]
    else:
        mu, vec = spla.eigsh(k_hat, k=k, M=m_hat, sigma=0.0, which="LM", tol=1e-12)
    order = np.argsort(mu)
    x = vec[:, order] / w[:, None]
    x /= np.sqrt(np.einsum("ij,ij->j", x, system.mass @ x))
    return mu[order], x


def negative_count(system: SpinningSystem, spin_speed_rad_s: float) -> int:
    """The number of negative eigenvalues of K(Omega), by the inertia of its dense LDL^T
    factorisation (Sylvester's law, ``kernel.negative_eigenvalues``)."""
    if system.n_dofs > MAX_INERTIA_DOFS:
        raise ValueError(f"{system.n_dofs} DOF: the inertia of K is counted densely only")
    w = system.jacobi_weights
    k_hat = system.stiffness_at(spin_speed_rad_s).toarray() / np.outer(w, w)
    return negative_eigenvalues(k_hat)


def divergence_zones(
    system: SpinningSystem, speeds_rpm: NDArray[np.float64], sweep: HeadSweep
) -> list[InstabilityZone]:
    """The intervals where K(Omega) has an odd number of negative eigenvalues (eq. H.11),
    their ends located where an eigenvalue of K crosses zero.

    The ends are where the inertia of K changes (counted densely, up to ``MAX_INERTIA_DOFS``),
    found by bisection on the count itself (an integer, exact), in every grid interval where
    the count differs or a followed eigenvalue branch changes sign (then first sampled at
    ``SAMPLES_PER_FLAG`` inner speeds, for two crossings in one interval)."""
    speeds = np.asarray(speeds_rpm, dtype=float)
    pairs = [static_eigenpairs(system, float(rpm_to_rad_s(r))) for r in speeds]
    sign_changes: set[int] = set()  # the grid intervals where a followed branch changes sign
    for s in range(len(speeds) - 1):
        (mu_a, x_a), (mu_b, x_b) = pairs[s], pairs[s + 1]
        mac = np.abs(x_a.T @ (system.mass @ x_b)) ** 2
        rows, cols = linear_sum_assignment(-mac)
        for i, j in zip(rows, cols, strict=True):
            if mac[i, j] < STATIC_MAC or np.sign(mu_a[i]) == np.sign(mu_b[j]):
                continue
            sign_changes.add(s)
    roots, negative = _inertia_roots(system, speeds, sign_changes)
    roots.sort(key=lambda r: r[0])
    zones = []
    start = math.nan if negative % 2 else None
    start_vec: NDArray[np.float64] | None = None
    for rpm, step, vec in roots:
        negative += step
        if negative % 2 and start is None:
            start, start_vec = rpm, vec
        elif not negative % 2 and start is not None:
            zones.append(
                _divergence_zone(
                    system, sweep, start, rpm, start_vec if start_vec is not None else vec
                )
            )
            start, start_vec = None, None
    if start is not None:
        last = roots[-1][2] if roots else pairs[-1][1][:, 0]
        zones.append(
            _divergence_zone(
                system, sweep, start, math.nan, start_vec if start_vec is not None else last
            )
        )
    return zones


SAMPLES_PER_FLAG = 8
"""Inner speeds at which the inertia of K is counted in a grid interval where a followed
eigenvalue branch changes sign but the count at its ends does not."""


def _inertia_roots(
    system: SpinningSystem, speeds: NDArray[np.float64], flagged: set[int]
) -> tuple[list[tuple[float, int, NDArray[np.float64]]], int]:
    """(rpm, change of the negative count, the static vector there) of every change of the
    inertia of K in the sweep, each located by bisection to ``ROOT_RTOL``, and the count at
    the sweep's first speed."""

    def count(rpm: float) -> int:
        return negative_count(system, float(rpm_to_rad_s(rpm)))

    def changes(a: float, b: float, ca: int, cb: int) -> list[tuple[float, int]]:
        if ca == cb:
            return []
        if b - a <= ROOT_RTOL * b:
            return [(b, cb - ca)]
        m = 0.5 * (a + b)
        cm = count(m)
        return changes(a, m, ca, cm) + changes(m, b, cm, cb)

    counts = [count(float(r)) for r in speeds]
    found: list[tuple[float, int]] = []
    for s in range(len(speeds) - 1):
        a, b = float(speeds[s]), float(speeds[s + 1])
        if s in flagged and counts[s] == counts[s + 1]:
            inner = np.linspace(a, b, SAMPLES_PER_FLAG + 2)
            c = [counts[s], *(count(float(r)) for r in inner[1:-1]), counts[s + 1]]
            for k in range(len(inner) - 1):
                found += changes(float(inner[k]), float(inner[k + 1]), c[k], c[k + 1])
        else:
            found += changes(a, b, counts[s], counts[s + 1])
    out = []
    for rpm, step in found:
        mu, x = static_eigenpairs(system, float(rpm_to_rad_s(rpm)))
        out.append((rpm, step, x[:, int(np.argmin(np.abs(mu)))]))
    return out, counts[0]


def _divergence_zone(
    system: SpinningSystem,
    sweep: HeadSweep,
    start: float,
    end: float,
    vector: NDArray[np.float64],
) -> InstabilityZone:
    """The zone, its static mode's nodal pattern, and the growth rate at its middle."""
    ends = [r for r in (start, end) if not math.isnan(r)]
    middle = float(np.mean(ends)) if len(ends) == 2 else ends[0] if ends else 0.0
    modes = sweep.at(middle)
    real = np.abs(modes.eigenvalues.imag) <= 1e-9 * np.abs(modes.eigenvalues)
    growth = float(np.max(modes.eigenvalues.real[real & ~modes.is_rigid_body], initial=0.0))
    return InstabilityZone(DIVERGENCE, start, end, _nodal_pattern(system, vector), 0.0, growth)


def _nodal_pattern(system: SpinningSystem, vector: NDArray[np.float64]) -> str:
    """(m,n) of the disk that deflects most in a static mode."""
    best, label = -1.0, "static"
    for sub in system.substructures:
        if isinstance(sub, DiskSubstructure):
            x = system.expand(vector, sub.name)
            size = float(sub.deflection_norms(np.asarray(x, dtype=complex)[:, None])[0])
            if size > best:
                d = disk_mode_descriptor(sub, x)
                best, label = size, f"({d.nodal_circles},{d.nodal_diameters})"
    return label


# ---- flutter: lines that grow (eq. H.12) ----


def _eigenvalues(result: ModalResult) -> NDArray[np.complex128]:
    """lambda of the modes of a ModalResult from their frequency and damping ratio."""
    omega = 2.0 * np.pi * np.asarray(result.frequency_hz, dtype=float)
    zeta = np.clip(np.asarray(result.damping_ratio, dtype=float), -0.999999, 0.999999)
    return omega * (-zeta / np.sqrt(1.0 - zeta**2) + 1j)


def _indicator(
    eigenvalues: NDArray[np.complex128], band_hz: tuple[float, float], conservative: bool
) -> float:
    """The flutter indicator of the modes in a band (eq. H.12): > 0 where one grows."""
    f = np.abs(eigenvalues.imag) / (2.0 * np.pi)
    lam = eigenvalues[(f >= band_hz[0]) & (f <= band_hz[1]) & (f > RIGID_BODY_FREQUENCY_HZ)]
    if not len(lam):
        return -1.0
    if not conservative:
        return float(np.max(lam.real / np.abs(lam)))
    if len(lam) < 2:
        return -1.0
    i, j = np.triu_indices(len(lam), 1)
    scale = np.abs(lam).mean() ** 2
    return float(np.max(((lam[i] - lam[j]) ** 2).real) / scale)


def flutter_band_top_hz(result: CampbellResult) -> float:
    """``FLUTTER_BAND`` of the lowest of the sweep's highest reported frequencies [Hz]: every
    mode below it is solved at every speed. It follows the sweep: a speed where the reported
    modes all lie low (near several critical speeds) lowers it for the whole sweep."""
    highest = [float(np.max(r.frequency_hz, initial=0.0)) for r in result.modal_results]
    return FLUTTER_BAND * min(highest)


def flutter_zones(
    system: SpinningSystem,
    result: CampbellResult,
    sweep: HeadSweep,
    divergence_ends_rpm: Iterable[float] = (),
) -> list[InstabilityZone]:
    """The speed intervals in which an oscillation grows (eq. H.12): where the flutter
    indicator of every oscillating mode below the band's top is positive, its zeros located
    between grid speeds (at a divergence zone's end where the growing wave leaves it: the
    indicator jumps there). The band's top is ``FLUTTER_BAND`` of the lowest of the sweep's
    highest reported frequencies, so that every mode below it is solved at every speed."""
    speeds = np.asarray(result.spin_speed_rpm, dtype=float)
    results = result.modal_results
    top = flutter_band_top_hz(result)
    band = (RIGID_BODY_FREQUENCY_HZ, top)
    conservative = system.is_conservative
    values = [_indicator(_eigenvalues(r), band, conservative) for r in results]
    growing = [v > (0.0 if conservative else ZETA_NOISE) for v in values]
    known = sorted(divergence_ends_rpm)
    zones = []
    s = 0
    while s < len(speeds):
        if not growing[s]:
            s += 1
            continue
        e = s
        while e + 1 < len(speeds) and growing[e + 1]:
            e += 1
        start = (
            math.nan
            if s == 0
            else _flutter_edge(sweep, speeds, values, s - 1, band, conservative, known)
        )
        end = (
            math.nan
            if e == len(speeds) - 1
            else _flutter_edge(sweep, speeds, values, e, band, conservative, known)
        )
        worst, label, onset_hz = -math.inf, "", math.nan
        for i in range(s, e + 1):
            lam = _eigenvalues(results[i])
            f = np.abs(lam.imag) / (2 * np.pi)
            inside = np.flatnonzero((f > band[0]) & (f <= band[1]))
            j = int(inside[np.argmax(lam.real[inside])])
            if lam.real[j] > worst:
                worst, label = float(lam.real[j]), results[i].labels[j].label
            if i == s:
                onset_hz = float(f[j])
        if not math.isnan(start):
            onset_hz = _frequency_at(sweep, start, band, onset_hz)
        zones.append(InstabilityZone(FLUTTER, start, end, label, onset_hz, worst))
        s = e + 1
    return zones


def _flutter_edge(
    sweep: HeadSweep,
    speeds: NDArray[np.float64],
    values: list[float],
    a: int,
    band: tuple[float, float],
    conservative: bool,
    divergence_ends_rpm: list[float],
) -> float:
    """The speed [rpm] between grid speeds a and a + 1 where the flutter indicator crosses
    zero: a divergence boundary in between where the indicator changes sign across it (a
    wave leaving or entering a divergence zone), else Brent's method."""
    lo, hi = float(speeds[a]), float(speeds[a + 1])
    noise = 0.0 if conservative else ZETA_NOISE

    def g(rpm: float) -> float:
        if rpm == lo:
            return values[a] - noise
        if rpm == hi:
            return values[a + 1] - noise
        return _indicator(sweep.at(rpm).eigenvalues, band, conservative) - noise

    for r in (r for r in divergence_ends_rpm if lo < r < hi):
        before, after = g(r * (1.0 - ONSET_OFFSET)), g(r * (1.0 + ONSET_OFFSET))
        if np.sign(before) != np.sign(after):
            return r
    return float(brentq(g, lo, hi, xtol=ROOT_RTOL * hi, rtol=ROOT_RTOL))


def _frequency_at(
    sweep: HeadSweep, rpm: float, band: tuple[float, float], fallback_hz: float
) -> float:
    """The frequency of the mode of the band that grows fastest just past ``rpm`` [Hz]."""
    # just inside the zone: at a divergence zone's end, where the wave leaves it, lambda = 0
    # is a double (defective) eigenvalue
    lam = sweep.at(rpm * (1.0 + ONSET_OFFSET)).eigenvalues
    f = np.abs(lam.imag) / (2 * np.pi)
    inside = np.flatnonzero((f >= band[0]) & (f <= band[1]))
    if not len(inside):
        return fallback_hz
    return float(f[inside[np.argmax(lam.real[inside])]])
