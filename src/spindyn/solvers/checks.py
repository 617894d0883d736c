"""The modes of the system at one spin speed, and the bookkeeping every solver shares.

Each solver returns eigenvalues lambda and displacement shapes x of the quadratic problem
(lambda^2 M + lambda D + K) x = 0, D = C + Omega G1, K = K0 + Omega^2 K2
(docs/theory.md, eq. S.2); ``finalize_modes`` keeps one of each conjugate pair
(Im lambda > 0), names rigid-body modes, normalises and checks every mode (eq. S.10).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from spindyn.modeset import (
    RIGID_BODY_LIMIT_RAD_S,
    ModeSet,
    frequency_clusters,
    peak_phase,
    signs_of,
)
from spindyn.pencil import ParametricPencil, real_times, scaled_residuals
from spindyn.solvers.kernel import on_axis
from spindyn.system import SpinningSystem


def finalize_modes(
    system: ParametricPencil,
    spin_speed_rad_s: float,
    eigenvalues: NDArray[np.complex128],
    shapes: NDArray[np.complex128],
    n_modes: int | None,
    solver: str,
    rigid_shapes: NDArray[np.float64],
    *,
    left_shapes: NDArray[np.complex128] | None = None,
    complete_below_hz: float = math.nan,
) -> ModeSet:
    """Select, normalise, refine and check modes (eqs. S.3-S.5, S.10, S.28, S.31).

    ``eigenvalues``/``shapes`` may hold both members of each conjugate pair and any number of
    near-zero eigenvalues, which are dropped: the rigid-body modes are ``rigid_shapes`` (the
    null space of K, eq. S.4, which every path finds with its modes). On a
    conservative system every eigenvalue the quadratic Rayleigh quotient puts on the imaginary
    axis is replaced by that quotient (eq. S.31), so that undamped modes carry exactly zero
    damping whichever path found them. ``left_shapes`` (same columns as ``shapes``) are the
    left eigenvectors of a non-conservative system, used by the error bound (eq. S.28).
    """
    lam = np.asarray(eigenvalues, dtype=complex)
    x = np.asarray(shapes, dtype=complex)
    # the oscillatory modes: Im lambda > 0 and |lambda| not below the rigid-body limit
    kept = np.flatnonzero(~(np.abs(lam) < RIGID_BODY_LIMIT_RAD_S) & (lam.imag > 0.0))
    order = kept[np.argsort(lam[kept].imag, kind="stable")]
    lam_osc, x_osc = lam[order], x[:, order]
    y_osc = None if left_shapes is None else np.asarray(left_shapes, dtype=complex)[:, order]

    n_rigid = rigid_shapes.shape[1]

    x_all = np.hstack([rigid_shapes.astype(complex), x_osc])
    lam_all = np.concatenate([np.zeros(n_rigid, dtype=complex), lam_osc])
    y_all = None if y_osc is None else np.hstack([rigid_shapes.astype(complex), y_osc])
    if n_modes is not None:
        x_all, lam_all = x_all[:, :n_modes], lam_all[:n_modes]
        y_all = None if y_all is None else y_all[:, :n_modes]
    x_all = x_all * _normalising_factors(x_all, real_times(system.mass, x_all))
    mass_x, vel, stiff = system.products(spin_speed_rad_s, x_all)
    conservative = system.is_conservative
    if conservative:
        lam_all = _on_axis(lam_all, x_all, mass_x, vel, stiff, n_rigid)
        y_all = None
    elif y_all is None and 0 < system.n_dofs <= LEFT_VECTOR_MAX_DOFS and n_rigid < len(lam_all):
        left = system.left_eigenvectors(spin_speed_rad_s, lam_all[n_rigid:], x_all[:, n_rigid:])
        y_all = np.hstack([x_all[:, :n_rigid], left])
    if y_all is not None and not conservative:
        y_all = _dual_in_clusters(lam_all, y_all, 2.0 * lam_all * mass_x + vel, n_rigid)
    residuals = scaled_residuals(system.jacobi_weights, lam_all, x_all, mass_x, vel, stiff)
    rounding, from_residual = error_bounds(
        system,
        spin_speed_rad_s,
        lam_all,
        x_all,
        residuals,
        y_all,
        conservative=conservative,
        products=(mass_x, vel, stiff),
    )
    return ModeSet(
        spin_speed_rad_s=float(spin_speed_rad_s),
        eigenvalues=lam_all,
        shapes=x_all,
        residuals=residuals,
        is_rigid_body=np.arange(len(lam_all)) < n_rigid,
        solver=solver,
        left_shapes=y_all,
        error_bounds=rounding + from_residual,
        rounding_bounds=rounding,
        complete_below_hz=complete_below_hz,
        mass_shapes=mass_x,
        velocity_shapes=vel,
        energy_signs=signs_of(lam_all, x_all, mass_x, vel, np.arange(len(lam_all)) < n_rigid),
    )


LEFT_CLUSTER_RELATIVE_GAP = 1e-6
"""Eigenvalues closer than this (relative) share a left eigenspace whose basis is made dual
to the right one (``_dual_in_clusters``)."""


def _dual_in_clusters(
    lam: NDArray[np.complex128],
    left: NDArray[np.complex128],
    derivative_x: NDArray[np.complex128],
    n_rigid: int,
) -> NDArray[np.complex128]:
    """Left eigenvectors of every cluster of (numerically) equal eigenvalues made dual to
    the right ones, Y_c^H P'(lambda) X_c = I (eq. S.29): a semisimple multiple eigenvalue
    (an isotropic damped rotor at rest) has a left eigenspace, and inverse iteration returns
    some basis of it, whose vector may be nearly orthogonal to P'(lambda) x of its own column
    (then the first-order bound of eq. S.28 divides by ~0). ``derivative_x``: P'(lambda) x =
    (2 lambda M + D) x per column."""
    out = left.copy()
    lam_osc = lam[n_rigid:]
    frequencies_hz = np.abs(lam_osc.imag) / (2.0 * np.pi)
    for members in frequency_clusters(frequencies_hz, LEFT_CLUSTER_RELATIVE_GAP, lam_osc):
        cols = n_rigid + members
        gram = out[:, cols].conj().T @ derivative_x[:, cols]  # Y_c^H P' X_c
        try:
            out[:, cols] = out[:, cols] @ np.linalg.inv(gram).conj().T
        except np.linalg.LinAlgError:
            pass  # a defective cluster: the bound stays pessimistic and says so
    return out


def _on_axis(
    lam: NDArray[np.complex128],
    x: NDArray[np.complex128],
    mass_x: NDArray[np.complex128],
    velocity_x: NDArray[np.complex128],
    stiffness_x: NDArray[np.complex128],
    n_rigid: int,
) -> NDArray[np.complex128]:
    """Eigenvalues of a conservative system put on the imaginary axis by the quadratic
    Rayleigh quotient where its roots are real (eq. S.31); rigid-body zeros stay 0."""
    a = np.real(np.einsum("ij,ij->j", x.conj(), mass_x))
    g = np.imag(np.einsum("ij,ij->j", x.conj(), velocity_x))
    c = np.real(np.einsum("ij,ij->j", x.conj(), stiffness_x))
    a[:n_rigid] = 0.0  # no real root: the rigid-body zeros are kept
    return on_axis(lam, a, g, c)[0]


LEFT_VECTOR_MAX_DOFS = 20_000
"""Up to this size ``finalize_modes`` computes the left eigenvectors of a non-conservative
model (one sparse LU per mode, ``ParametricPencil.left_eigenvectors``); above it the error
bound takes y = x (eq. S.28)."""

RESIDUAL_TOLERANCE = 1e-6
"""Largest accepted scaled residual rho of eq. S.10. For the Rayleigh-quotient eigenvalues of
a conservative model the frequency error is of order rho^2 / relative gap (eq. S.14)."""

EIGENVALUE_TOLERANCE = 1e-5
"""Largest accepted bound on |delta lambda| / |lambda| (eq. S.28): 0.01 Hz at 1 kHz."""

MARGIN_EIGENVALUE_TOLERANCE = 1e-3
"""The same bound for the modes solved above those reported (a Campbell diagram's tracking
margin, ``Request.n_accurate``): they decide where a line leaves the band and are drawn to
their first point above it, to 1 Hz at 1 kHz, never reported as frequencies."""

ROUNDING = float(np.finfo(float).eps)
"""Relative rounding error of one assembled matrix entry."""


def error_bounds(
    system: ParametricPencil,
    spin_speed_rad_s: float,
    eigenvalues: NDArray[np.complex128],
    shapes: NDArray[np.complex128],
    residuals: NDArray[np.float64],
    left_shapes: NDArray[np.complex128] | None = None,
    *,
    conservative: bool = True,
    products: tuple[NDArray[np.complex128], ...] | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Bounds on the relative error |delta lambda| / |lambda| of each eigenvalue (eq. S.28):
    (from rounding the model's entries, from the residual). With y the left eigenvector (y = x
    on a conservative model), d = |lambda| |y^H (2 lambda M + D) x| and r = P(lambda) x:

    - rounding: eps (|lambda|^2 |y|^T|M||x| + |lambda| |y|^T|D||x| + |y|^T|K||x|) / d, the
      componentwise condition number times the rounding of an entry: what the assembled model
      itself allows, whichever path solves it (large where a mode moves a very stiff part);
    - residual: on a conservative model the eigenvalue is a Rayleigh quotient (eq. S.31) and
      its error rho^2 / relative gap (Kato-Temple in the Jacobi-scaled norm, eq. S.14), gap the
      distance to the nearest eigenvalue outside its cluster; on a non-conservative one the
      first-order bound |y|^T |r| / d of |y^H r| / d (Tisseur 2000 with the mode's best
      diagonal weighting: never above ||W^-1 r|| ||W y|| / d), an estimate where y = x
      (``left_shapes`` None). ``dense-qr`` is certified by agreement only (``certify``).

    ``products``: (M x, D x, K x) if the caller has them.
    """
    lam = np.asarray(eigenvalues, dtype=complex)
    x = np.asarray(shapes, dtype=complex).reshape(system.n_dofs, -1)
    if x.shape[1] == 0:
        return np.zeros(0), np.zeros(0)
    y = x if left_shapes is None else np.asarray(left_shapes, dtype=complex)
    mag = np.abs(lam)
    mass_x, vel, stiff = products or system.products(spin_speed_rad_s, x, not conservative)
    d = mag * np.abs(np.einsum("ij,ij->j", y.conj(), 2.0 * lam * mass_x + vel))
    safe_d = np.where(d > 0, d, np.inf)
    rounding = ROUNDING * system.rounding_forms(spin_speed_rad_s, x, y, mag) / safe_d
    if conservative:
        # Kato-Temple in the Jacobi-scaled norm (eq. S.14): rho^2 / relative gap
        rel_gap = _cluster_gaps(lam, residuals) / np.where(mag > 0, mag, 1.0)
        b = residuals**2 / rel_gap
    else:
        r = lam**2 * mass_x + lam * vel + stiff
        b = np.einsum("ij,ij->j", np.abs(y), np.abs(r)) / safe_d
    zero = mag == 0
    return np.where(zero, 0.0, rounding), np.where(zero, 0.0, b)


def _cluster_gaps(lam: NDArray[np.complex128], bound: NDArray[np.float64]) -> NDArray[np.float64]:
    """Distance from each eigenvalue to the nearest one outside its cluster (eigenvalues
    closer than their first-order bounds are one cluster); inf if there is none."""
    n = len(lam)
    dist = np.abs(lam[:, None] - lam[None, :])
    radius = np.minimum(bound, 1.0)[:, None] * np.abs(lam)[:, None]
    same = dist <= radius + radius.T
    dist = np.where(same | np.eye(n, dtype=bool), np.inf, dist)
    return dist.min(axis=1, initial=np.inf)


@dataclass(frozen=True)
class Verdict:
    """The certification of one ModeSet (eq. S.28).

    ok : every mode passes. reason : why not, in words. settle_by_agreement : only the
    (pessimistic) residual bound failed; a second path whose eigenvalues agree within
    ``EIGENVALUE_TOLERANCE`` certifies both. (A failed rounding bound is not settled by
    agreement: the model itself does not determine the eigenvalue to the tolerance.)
    """

    ok: bool
    reason: str = "certified"
    settle_by_agreement: bool = False
    by_rounding: bool = False
    """The model's own rounding (not the path) is what the mode failed: see ``stiff_part``."""


AGREEMENT_ONLY_PATHS = frozenset({"dense-qr"})
"""Paths whose modes are certified only by the agreement of a second path (eq. S.28)."""


def certify(modes: ModeSet, n_accurate: int | None = None) -> Verdict:
    """The one certification every returned mode passes (eqs. S.10, S.28); the modes from
    ``n_accurate`` on (a tracking margin) to ``MARGIN_EIGENVALUE_TOLERANCE``."""
    if modes.n_modes == 0:
        return Verdict(True)
    if modes.error_bounds is None or modes.rounding_bounds is None:
        return Verdict(False, "no eigenvalue error bound (not finalized by checks)")
    if not (np.all(np.isfinite(modes.eigenvalues)) and np.all(np.isfinite(modes.residuals))):
        return Verdict(False, "non-finite eigenvalue or residual")
    worst = int(np.argmax(modes.residuals))
    if modes.residuals[worst] > RESIDUAL_TOLERANCE:
        return Verdict(
            False,
            f"residual {modes.residuals[worst]:.2g} > {RESIDUAL_TOLERANCE:g} "
            f"(mode {worst + 1}, {modes.frequencies_hz[worst]:.6g} Hz)",
        )
    if modes.rounding_bounds is not None and modes.rounding_bounds.size:
        accepted = np.full(modes.n_modes, EIGENVALUE_TOLERANCE)
        if n_accurate is not None:
            by_frequency = np.argsort(modes.frequencies_hz, kind="stable")
            accepted[by_frequency[n_accurate:]] = MARGIN_EIGENVALUE_TOLERANCE
        worst = int(np.argmax(modes.rounding_bounds / accepted))
        if not modes.rounding_bounds[worst] <= accepted[worst]:
            return Verdict(
                False,
                f"the model allows an eigenvalue accuracy of {modes.rounding_bounds[worst]:.2g} "
                f"only (> {accepted[worst]:g}; mode {worst + 1}, "
                f"{modes.frequencies_hz[worst]:.6g} Hz)",
                by_rounding=True,
            )
    if modes.solver in AGREEMENT_ONLY_PATHS:
        return Verdict(
            False, f"{modes.solver} is certified by agreement only", settle_by_agreement=True
        )
    if modes.error_bounds is not None:
        worst = int(np.argmax(modes.error_bounds))
        if not modes.error_bounds[worst] <= EIGENVALUE_TOLERANCE:
            return Verdict(
                False,
                f"eigenvalue error bound {modes.error_bounds[worst]:.2g} > "
                f"{EIGENVALUE_TOLERANCE:g} (mode {worst + 1}, "
                f"{modes.frequencies_hz[worst]:.6g} Hz)",
                settle_by_agreement=True,
            )
    return Verdict(True)


def agreement(a: ModeSet, b: ModeSet) -> float:
    """Largest relative difference of the eigenvalues of two ModeSets of the same request,
    matched one to one by nearness (equal frequencies can differ in their damping: the
    forward and backward whirls on cross-coupled bearings); inf if they differ in number or
    in rigid-body modes."""
    from scipy.optimize import linear_sum_assignment

    if a.n_modes != b.n_modes or int(a.is_rigid_body.sum()) != int(b.is_rigid_body.sum()):
        return np.inf
    la, lb = a.eigenvalues[~a.is_rigid_body], b.eigenvalues[~b.is_rigid_body]
    if la.size == 0:
        return 0.0
    scale = np.maximum(np.abs(la)[:, None], np.abs(lb)[None, :])
    diff = np.abs(la[:, None] - lb[None, :]) / np.where(scale > 0, scale, 1.0)
    rows, cols = linear_sum_assignment(diff)
    return float(diff[rows, cols].max(initial=0.0))


def _normalising_factors(
    x: NDArray[np.complex128], mass_x: NDArray[np.complex128]
) -> NDArray[np.complex128]:
    """Per column c with (c x)^H M (c x) = 1 and the largest entry of c x real > 0."""
    if x.shape[1] == 0:
        return np.ones(0, dtype=complex)
    modal_mass = np.real(np.einsum("ij,ij->j", x.conj(), mass_x))
    scale = 1.0 / np.sqrt(np.where(modal_mass > 0, modal_mass, 1.0))
    return scale * peak_phase(x)


def stiff_part(system: SpinningSystem, modes: ModeSet) -> str:
    """Which part makes the rounding bound of the worst mode of ``modes`` (in q, eq. S.28), in
    words, with the fix (``SpinningSystem.stiffest_part``)."""
    assert modes.rounding_bounds is not None
    j = int(np.argmax(modes.rounding_bounds))
    name, ratio = system.stiffest_part(
        modes.spin_speed_rad_s, modes.eigenvalues[j], modes.shapes[:, j]
    )
    return (
        f"part '{name}' is {ratio:.1g} times stiffer than the mode it moves; fix: make it "
        "less stiff (a modulus 1e4 x its support's is rigid enough) or lighter"
    )
