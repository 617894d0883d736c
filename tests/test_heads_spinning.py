"""The paper's disk (clamped, stiffened) spinning under a stationary spring, mass and dashpot at
r = 40 mm, against the modal expansion of the spinning plate in its rotating-frame modes,
written in the fixed frame with the load coupling them (tests/oracles/stationary_load.py;
Iwan & Moeller 1976, Ono, Chen & Bogy 1991, Chen & Bogy 1992): frequencies and growth rates,
and the onsets and ends of the divergence and flutter zones above the critical speeds."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from heads_models import A_M, B_M, E_PA, H_M, NU, RHO, disk_text, head_text, model
from oracles.stationary_load import (
    Load,
    SpinningPlate,
    divergence_boundaries_rpm,
    flutter_zone_edges_rpm,
    loaded_modes,
)
from spindyn.analyses.heads_stability import DIVERGENCE, FLUTTER, HeadSweep, head_stability

K_N_M, MASS_KG, DAMPING_N_S_M, R0_M = 1.0e4, 1.0e-3, 0.2, 0.040
PLATE = SpinningPlate(B_M, A_M, H_M, E_PA, NU, RHO)
LOAD = Load(R0_M, 0.0, mass_kg=MASS_KG, stiffness_n_m=K_N_M, damping_n_s_m=DAMPING_N_S_M)
TRUNCATION = dict(n_keep=10, m_keep=3, n_tail=80)
ROOTS = dict(n_keep=8, m_keep=2, n_tail=48)
"""The root finders' truncation: the modes kept matter little to the speeds (the tail enters
statically, exactly so for the divergence boundaries); checked against TRUNCATION below."""
HEAD = head_text(stiffness_n_m=K_N_M, moving_mass_kg=MASS_KG, damping_n_s_m=DAMPING_N_S_M)


def _matched(lam: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """The reference eigenvalue paired with each of ``lam`` (least total distance)."""
    rows, cols = linear_sum_assignment(np.abs(lam[:, None] - ref[None, :]))
    return ref[cols[np.argsort(rows)]]


def test_the_reference_is_converged_in_its_truncation():
    for rpm in (15_000.0, 32_500.0):
        w = rpm * math.pi / 30
        a = loaded_modes(PLATE, LOAD, w, **TRUNCATION).eigenvalues
        b = loaded_modes(PLATE, LOAD, w, n_keep=14, m_keep=5, n_tail=140).eigenvalues
        c = loaded_modes(PLATE, LOAD, w, **ROOTS).eigenvalues
        low = a[np.abs(a) < 2 * math.pi * 1500]
        np.testing.assert_allclose(low, _matched(low, b), rtol=1e-5)  # 300 x below the test's
        slow = c[np.abs(c) < 2 * math.pi * 200]  # the waves of the zones
        np.testing.assert_allclose(slow, _matched(slow, b), rtol=1e-4)


@pytest.mark.parametrize("rpm", [0.0, 15_000.0, 29_000.0, 32_500.0])
def test_frequencies_and_growth_rates_match_the_spinning_plate(rpm: float) -> None:
    # a fine mesh: a backward wave near its critical speed is f_r - n f_spin, a small
    # difference of two large frequencies (docs/theory.md E.7: the 8 x 48 mesh's f_r ~1e-4)
    system = model(disk_text(8, 48) + HEAD).build_system()
    modes = HeadSweep(system, 8).at(rpm)
    assert modes.attempts[-1].accepted
    lam = modes.eigenvalues[~modes.is_rigid_body]
    ref = _matched(lam, loaded_modes(PLATE, LOAD, rpm * math.pi / 30, **TRUNCATION).eigenvalues)
    np.testing.assert_allclose(lam.imag, ref.imag, rtol=3e-3)  # 0.3 % in frequency
    # growth (decay) rates -c phi^2 / 2-like: 2 % of themselves (the nodal pattern at the point)
    np.testing.assert_allclose(lam.real, ref.real, rtol=2e-2, atol=1e-6 * np.abs(ref).max())
    if rpm == 32_500.0:  # between the zones of n = 3 and n = 2: a reflected wave grows
        assert np.any(lam.real > 0.1) and np.any(ref.real > 0.1)


GRID_RPM = np.linspace(29_500.0, 36_000.0, 14)


@pytest.fixture(scope="module")
def damped():
    return head_stability(model(disk_text(6, 32) + HEAD), GRID_RPM, n_modes=8)


@pytest.fixture(scope="module")
def undamped():
    text = disk_text(6, 32) + head_text(stiffness_n_m=K_N_M, moving_mass_kg=MASS_KG)
    return head_stability(model(text), GRID_RPM, n_modes=8)


def _edges(result, kind):
    return [
        r
        for z in result.zones
        if z.kind == kind
        for r in (z.start_rpm, z.end_rpm)
        if not math.isnan(r)
    ]


def _flutter_top_hz(result) -> float:
    # the band of spindyn's flutter indicator (heads_stability.FLUTTER_BAND)
    return 0.9 * min(float(np.max(r.frequency_hz)) for r in result.campbell.modal_results)


def test_divergence_zones_match_the_spinning_plate(damped):
    reference = divergence_boundaries_rpm(PLATE, LOAD, GRID_RPM, **ROOTS)
    found = _edges(damped, DIVERGENCE)
    # just above each critical speed (n = 3, 2, 4): the mode whose nodal line passes through
    # the spring goes static at the free disk's critical speed, the other one later
    assert len(found) == len(reference) == 6, (found, reference)
    np.testing.assert_allclose(found, reference, rtol=3e-3)


def test_damped_waves_flutter_from_the_first_divergence_zone_on(damped):
    # a stationary dashpot destabilises the reflected (negative-energy) waves: the disk
    # flutters from where the n = 3 wave leaves its divergence zone to the end of the sweep
    reference = flutter_zone_edges_rpm(PLATE, LOAD, GRID_RPM, _flutter_top_hz(damped), **ROOTS)
    found = _edges(damped, FLUTTER)
    assert len(found) == len(reference) == 1, (found, reference)
    np.testing.assert_allclose(found, reference, rtol=3e-3)
    assert max(z.max_growth_rate_1_s for z in damped.zones if z.kind == FLUTTER) > 1.0


def test_flutter_zones_of_colliding_waves_match_the_spinning_plate(undamped):
    # without the dashpot only waves of opposite energy sign that meet grow (Krein collisions)
    load = Load(R0_M, 0.0, mass_kg=MASS_KG, stiffness_n_m=K_N_M)
    reference = flutter_zone_edges_rpm(PLATE, load, GRID_RPM, _flutter_top_hz(undamped), **ROOTS)
    found = _edges(undamped, FLUTTER)
    assert len(found) == len(reference) >= 4, (found, reference)
    np.testing.assert_allclose(found, reference, rtol=3e-3)
    divergence = divergence_boundaries_rpm(PLATE, load, GRID_RPM, **ROOTS)
    np.testing.assert_allclose(_edges(undamped, DIVERGENCE), divergence, rtol=3e-3)
