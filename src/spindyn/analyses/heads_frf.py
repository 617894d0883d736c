"""Frequency response at a head: a force on the head, the head's displacement (what the servo
sees), with the model's own damping, the heads' included (docs/heads.md, eq. H.13).

The head's displacement is u = c^T q (the slider's in the two-level form, else the disk point's
w_P, eqs. H.1, H.5), and a unit force on it does the virtual work c^T delta q: f = c. The
steady response to f e^{i w t} is (eq. X.12)

    H(i w) = c_r^T Z(i w)^-1 c_f,   Z(i w) = -w^2 M + i w D(Omega) + K(Omega),

solved directly at every frequency: with the exact resolvent of eq. H.9 where the head-free
model is cyclic (one refinement step on the full pencil), else by sparse LU
(``spindyn.analyses.forced.direct_receptance``). No modal truncation, no modal damping.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from spindyn.analyses.forced import direct_receptance
from spindyn.analyses.frf import FrequencyResponse
from spindyn.analyses.heads_basis import head_free_system, head_parts
from spindyn.analyses.heads_resolvent import exact_operator
from spindyn.infra.blas import blas_threads
from spindyn.infra.errors import ModelError
from spindyn.infra.streamed import in_order
from spindyn.infra.units import rpm_to_rad_s
from spindyn.system import SpinningSystem

DEFAULT_POINTS = 800
"""Frequencies of the FRF grid (each natural frequency added)."""

PEAK_OFFSET = 1e-7
"""A natural frequency enters the grid this fraction above itself [-]."""


def head_vector(system: SpinningSystem, head: str) -> NDArray[np.float64]:
    """c with the head's transverse displacement c^T q (eq. H.13) [m per unit q]."""
    for sub, rows in head_parts(system):
        if sub.name == head:
            t = system.transformation.tocsr()[rows]
            return np.asarray(t.T @ sub.displacement_row).ravel()
    names = [sub.name for sub, _ in head_parts(system)]
    raise ModelError(f"no head named '{head}'; fix: use one of {names}")


def head_receptance(
    system: SpinningSystem,
    spin_speed_rad_s: float,
    force: NDArray[np.float64],
    response: NDArray[np.float64],
    frequency_hz: NDArray[np.float64],
    n_workers: int = 2,
) -> NDArray[np.complex128]:
    """c_r^T Z(i w)^-1 c_f at every frequency [m/N] (eqs. X.12, H.9, H.13); the frequencies
    are independent solves, shared out to ``n_workers`` forked processes."""
    heads = head_parts(system)
    op = None
    if heads:
        free, mapping = head_free_system(system)
        op = exact_operator(system, free, mapping, heads)
    if op is None:
        return direct_receptance(system, spin_speed_rad_s, force, response, frequency_hz)
    mass, damping, stiffness = system.at(spin_speed_rad_s)

    def at(f_hz: float) -> complex:
        s = 2j * math.pi * f_hz
        resolvent = op.at(system.n_dofs, spin_speed_rad_s, s)
        x = resolvent.solve(force)
        r = force[:, None] - (s**2 * (mass @ x) + s * (damping @ x) + stiffness @ x)
        x = x + resolvent.solve(r)  # iterative refinement on the full pencil
        return complex(response @ x[:, 0])

    frequencies = [float(f) for f in np.asarray(frequency_hz, dtype=float)]
    with blas_threads(1):
        values = list(in_order("processes", at, frequencies, n_workers, item_bytes=16))
    return np.asarray(values, dtype=complex)


def head_frequency_response(
    model: Any,
    spin_speed_rpm: float,
    head: str,
    *,
    response_head: str | None = None,
    max_frequency_hz: float = 5000.0,
    n_points: int = DEFAULT_POINTS,
    natural_frequency_hz: NDArray[np.float64] | None = None,
    mode_labels: tuple[str, ...] = (),
) -> FrequencyResponse:
    """Mobility (velocity / force) from a force on ``head`` to the displacement of
    ``response_head`` (default the same head) at one speed, with the model's damping
    (eq. H.13).

    Parameters
    ----------
    model : a model (``build_system()``) or a SpinningSystem.
    spin_speed_rpm : spin speed [rpm].
    head, response_head : head names.
    max_frequency_hz : top of the frequency axis [Hz] (the grid starts above 0 Hz).
    n_points : frequencies.
    natural_frequency_hz, mode_labels : the modes at this speed, for naming the peaks.
    """
    if not (math.isfinite(max_frequency_hz) and max_frequency_hz > 0):
        raise ModelError(f"--fmax {max_frequency_hz}: fix: give a frequency > 0 Hz")
    system = model if isinstance(model, SpinningSystem) else model.build_system()
    force = head_vector(system, head)
    response = head_vector(system, response_head or head)
    natural = (
        np.zeros(0) if natural_frequency_hz is None else np.asarray(natural_frequency_hz, float)
    )
    # every peak sampled (just above its natural frequency: an undamped mode's own frequency
    # would make Z singular)
    grid = np.linspace(max_frequency_hz / n_points, max_frequency_hz, n_points)
    grid = np.unique(
        np.concatenate(
            [grid, natural[(natural > 0) & (natural < max_frequency_hz)] * (1.0 + PEAK_OFFSET)]
        )
    )
    spin = float(rpm_to_rad_s(spin_speed_rpm))
    receptance = head_receptance(system, spin, force, response, grid)
    return FrequencyResponse(
        frequency_hz=grid,
        mobility_m_s_n=2j * np.pi * grid * receptance,
        natural_frequency_hz=natural,
        mode_labels=tuple(mode_labels),
        damping_ratio=0.0,
        spin_speed_rpm=float(spin_speed_rpm),
    )
