"""Identical disks' harmonic blocks (twins, eq. S.35): solved once, their modes resolved and
named once. Each shortcut is checked against the full computation it replaces, and the
copies against the physics: every copy is an eigenpair of the pencil it lives on."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from factories import HDD_EXAMPLE
from spindyn.harmonics.block_pencil import block_of_rows, mass_and_gyroscopic, pencil_of
from spindyn.modal import degenerate, harmonic_naming
from spindyn.modal.degenerate import resolve_degenerate_mode_sets
from spindyn.modal.naming import describe_mode_sets
from spindyn.model import load_model
from spindyn.pencil import scaled_residuals
from spindyn.solvers import cyclic
from spindyn.solvers.checks import RESIDUAL_TOLERANCE

SPEEDS_RAD_S = [0.0, 150.0, 800.0]


@functools.lru_cache(maxsize=1)
def _system():
    return load_model(HDD_EXAMPLE).build_system()


def _solved(speed: float, monkeypatch: pytest.MonkeyPatch | None = None):
    return cyclic.solve_cyclic(_system(), speed, 45, harmonic=True)


@pytest.mark.parametrize("speed", SPEEDS_RAD_S)
def test_every_copy_is_an_eigenpair_of_its_pencil(speed, monkeypatch) -> None:
    """A twin block's modes are bit-for-bit copies of its twin's (what naming once relies
    on), and their residuals recomputed from scratch on the block-diagonal pencil are the
    residuals the set reports, and certified."""
    modes = _solved(speed)
    source = harmonic_naming.twin_copy_sources(_system(), modes)
    assert np.sum(source != np.arange(modes.n_modes)) >= 10  # three disks: exact copies
    pencil, _ = pencil_of(_system(), modes.coordinates)
    mass_x, vel, stiff = pencil.products(speed, modes.shapes)
    rho = scaled_residuals(
        pencil.jacobi_weights, modes.eigenvalues, modes.shapes, mass_x, vel, stiff
    )
    elastic = ~modes.is_rigid_body
    assert np.all(rho[elastic] <= RESIDUAL_TOLERANCE)
    np.testing.assert_allclose(rho[elastic], modes.residuals[elastic], rtol=1e-6, atol=1e-15)
    modal_mass = np.real(np.einsum("ij,ij->j", modes.shapes.conj(), mass_x))
    np.testing.assert_allclose(modal_mass, 1.0, rtol=1e-12)


@pytest.mark.parametrize("speed", SPEEDS_RAD_S)
def test_clusters_of_distinct_blocks_are_left_as_they_are(speed, monkeypatch) -> None:
    """Leaving a cluster whose modes lie in distinct blocks alone gives the modes the full
    resolution (eq. N.3) gives, up to the order of equal modes within their cluster: each
    mode of one is a mode of the other (|x^H M x'| = 1), with the same energy sign."""
    system = _system()
    modes = _solved(speed)
    full = resolve_degenerate_mode_sets(system, [modes], operators=mass_and_gyroscopic)[0]
    short = resolve_degenerate_mode_sets(
        system, [modes], operators=mass_and_gyroscopic, block_of_rows=block_of_rows
    )[0]
    mass, _ = mass_and_gyroscopic(system, modes)
    overlap = np.abs(short.shapes.conj().T @ (mass @ full.shapes))
    match = np.argmax(overlap, axis=1)
    np.testing.assert_allclose(overlap[np.arange(modes.n_modes), match], 1.0, rtol=1e-9)
    assert sorted(match.tolist()) == list(range(modes.n_modes))  # a permutation
    np.testing.assert_allclose(full.eigenvalues[match], short.eigenvalues, rtol=1e-14)
    np.testing.assert_array_equal(full.energy_signs[match], short.energy_signs)
    elastic = np.flatnonzero(~modes.is_rigid_body)
    clusters = [
        elastic[c]
        for c in degenerate.frequency_clusters(
            modes.frequencies_hz[elastic],
            degenerate.DEGENERATE_RELATIVE_GAP,
            modes.eigenvalues[elastic],
        )
    ]
    kept = degenerate.coupled_clusters(modes.shapes, clusters, block_of_rows(system, modes))
    if speed == 0.0:
        # at rest each disk's forward and backward waves share a block: all are resolved
        assert len(kept) == len(clusters) and any(len(c) == 6 for c in kept)
    else:
        assert len(kept) < len(clusters) - 5  # the copies' clusters are left alone


@pytest.mark.parametrize("speed", SPEEDS_RAD_S)
def test_copies_named_once_get_the_names_of_copies_named_each(speed, monkeypatch) -> None:
    system = _system()
    modes = _solved(speed)
    ((energy, labels),) = describe_mode_sets(system, [modes])
    monkeypatch.setattr(
        harmonic_naming, "twin_copy_sources", lambda system, modes: np.arange(modes.n_modes)
    )
    ((energy_each, labels_each),) = describe_mode_sets(system, [modes])
    assert labels == labels_each
    np.testing.assert_allclose(energy.by_category, energy_each.by_category, atol=1e-13)
    np.testing.assert_allclose(
        energy.strain_by_category, energy_each.strain_by_category, atol=1e-13
    )


def test_the_naming_cache_keeps_the_latest_sets_only(monkeypatch) -> None:
    """Naming operators are kept per set of blocks, at most ``NAMING_CACHE_MAX_SETS`` of them
    (the oldest dropped first), so that a long session's memory does not grow with them."""
    system = load_model(HDD_EXAMPLE).build_system()
    monkeypatch.setattr(harmonic_naming, "NAMING_CACHE_MAX_SETS", 2)
    sets = [
        cyclic.solve_cyclic(system, w, n, harmonic=True)
        for w, n in ((0.0, 45), (800.0, 12), (800.0, 45))
    ]
    assert len({m.coordinates.blocks for m in sets}) == 3
    for modes in sets:
        describe_mode_sets(system, [modes])
    kept = system.memo[harmonic_naming.CACHE_KEY]["sets"]
    assert list(kept) == [sets[1].coordinates.blocks, sets[2].coordinates.blocks]
    ((_, labels),) = describe_mode_sets(system, [sets[0]])  # made again when asked again
    assert labels and list(kept)[-1] == sets[0].coordinates.blocks and len(kept) == 2
