"""Modes kept in harmonic coordinates y (eqs. S.34, N.7): every quantity named, resolved and
tracked from y equals the one computed from the expanded shapes x = Q y in the system's DOFs,
which the rest of the suite verifies against closed forms and measurements."""

from __future__ import annotations

import functools

import numpy as np
import pytest

import spindyn.analyses.campbell as analysis
from factories import HDD_EXAMPLE
from spindyn.harmonics.block_pencil import expanded, full_modes, mass_and_gyroscopic, pencil_of
from spindyn.harmonics.decomposition import harmonic_transformation
from spindyn.modal import harmonic_naming
from spindyn.modal.degenerate import resolve_degenerate_mode_sets
from spindyn.modal.naming import describe_mode_sets
from spindyn.modal.stacked import stacked_parts
from spindyn.modal.tracking import ModeTracker
from spindyn.model import load_model
from spindyn.model.overrides import load_model_with_overrides
from spindyn.pencil import _commutes, scaled_residuals
from spindyn.solvers import cyclic_blocks, kernel
from spindyn.solvers.checks import RESIDUAL_TOLERANCE
from spindyn.solvers.cyclic import CyclicSolver
from spindyn.solvers.cyclic_blocks import DENSE_BLOCK_MAX_DOFS, block_modes
from spindyn.solvers.protocol import Request
from spindyn.solvers.sweep import iter_sweep_modes, sweep_modes

SPEEDS_RAD_S = [0.0, 150.0, 420.0, 800.0, 1047.0]


@functools.lru_cache(maxsize=1)
def _example():
    system = load_model(HDD_EXAMPLE).build_system()
    sets = list(iter_sweep_modes(system, SPEEDS_RAD_S, 45, n_workers=1, harmonic_shapes=True))
    return system, sets


def _resolved(system, modes):
    return resolve_degenerate_mode_sets(system, [modes], operators=mass_and_gyroscopic)[0]


def test_the_cyclic_path_returns_harmonic_modes_only_when_asked():
    system, sets = _example()
    assert all(m.coordinates is not None for m in sets)
    (plain,) = iter_sweep_modes(system, [420.0], 45, n_workers=1)
    assert plain.coordinates is None and plain.shapes.shape[0] == system.n_dofs
    assert sets[2].shapes.shape[0] == len(sets[2].coordinates.rows) < system.n_dofs


def test_expanded_modes_are_the_modes_of_the_full_model():
    system, sets = _example()
    plain = list(iter_sweep_modes(system, SPEEDS_RAD_S, 45, n_workers=1))
    for modes, direct in zip(sets, plain, strict=True):
        full = full_modes(system, modes)
        assert full.coordinates is None and full.shapes.shape == direct.shapes.shape
        np.testing.assert_array_equal(full.eigenvalues, direct.eigenvalues)
        np.testing.assert_allclose(
            full.shapes, direct.shapes, atol=1e-12 * np.abs(direct.shapes).max()
        )
        # and they solve the full model (eq. S.10), with x^H M x = 1
        m, d, k = system.at(modes.spin_speed_rad_s)
        x = full.shapes
        rho = scaled_residuals(system.jacobi_weights, full.eigenvalues, x, m @ x, d @ x, k @ x)
        assert rho.max() <= RESIDUAL_TOLERANCE
        np.testing.assert_allclose(np.einsum("ij,ij->j", x.conj(), m @ x).real, 1.0, rtol=1e-10)
        np.testing.assert_allclose(full.mass_shapes, m @ x, atol=1e-9 * np.abs(m @ x).max())


def test_names_and_energies_in_harmonic_coordinates_equal_those_of_the_expanded_shapes():
    system, sets = _example()
    for modes in sets:
        resolved = _resolved(system, modes)
        ((energy_y, labels_y),) = describe_mode_sets(system, [resolved])
        ((energy_x, labels_x),) = describe_mode_sets(system, [full_modes(system, resolved)])
        assert [lab.label for lab in labels_y] == [lab.label for lab in labels_x]
        # the stiff hub's strain energy is a difference of large numbers: ~1e-7 of the total
        np.testing.assert_allclose(energy_y.by_category, energy_x.by_category, atol=2e-6)
        np.testing.assert_allclose(energy_y.kind_kinetic, energy_x.kind_kinetic, atol=1e-10)


def test_ring_expansions_from_y_equal_the_fft_of_the_expanded_deflection():
    system, sets = _example()
    modes = sets[3]
    parts = stacked_parts(system)
    ops = harmonic_naming.harmonic_naming(system, parts, modes.coordinates)
    y = modes.shapes
    x = parts.expand(expanded(pencil_of(system, modes.coordinates)[1], y))
    for expansion, (disk, rows) in zip(ops.disks, parts.disks, strict=True):
        value, slope = disk.total_deflection(x[rows])
        nt = value.shape[1]
        bins = np.fft.fftfreq(nt, 1.0 / nt).round().astype(int)
        phase = np.exp(-1j * bins * disk.angle_offset_rad)[None, :, None]
        fft = np.fft.fft(value, axis=1) / nt * phase
        fft_slope = np.fft.fft(slope, axis=1) / nt * phase
        coef, coef_slope = expansion.coefficients(y)
        where = [int(np.flatnonzero(bins == k)[0]) for k in expansion.harmonics]
        top = np.abs(fft).max()
        np.testing.assert_allclose(coef, fft[:, where], atol=1e-11 * top)
        np.testing.assert_allclose(
            coef_slope, fft_slope[:, where], atol=1e-11 * np.abs(fft_slope).max()
        )
        others = np.setdiff1d(np.arange(nt), where)
        assert np.abs(fft[:, others]).max() <= 1e-11 * top  # nothing outside the bins


def test_the_total_deflection_matrix_is_the_total_deflection():
    system, _ = _example()
    disk, _rows = stacked_parts(system).disks[0]
    x = np.random.default_rng(3).standard_normal((disk.n_dofs, 4))
    value, slope = disk.total_deflection(x)
    both = disk.total_deflection_matrix() @ x
    n = value.shape[0] * value.shape[1]
    np.testing.assert_allclose(both[:n], value.reshape(n, -1).real, atol=1e-15)
    np.testing.assert_allclose(both[n:], slope.reshape(n, -1).real, atol=1e-15)


def test_a_deflection_outside_its_harmonics_is_refused_and_named_from_the_expansion(monkeypatch):
    system, sets = _example()
    modes = _resolved(system, sets[2])
    ((_, expected),) = describe_mode_sets(system, [full_modes(system, modes)])
    wrong = harmonic_naming._coordinate_harmonics

    def shifted(dec):
        k = wrong(dec)
        return np.where(k > 0, k + 1, k)  # every disk coordinate one harmonic off

    monkeypatch.setattr(harmonic_naming, "_coordinate_harmonics", shifted)
    system.memo.pop(harmonic_naming.CACHE_KEY, None)
    with pytest.raises(harmonic_naming.NotInHarmonicCoordinates):
        harmonic_naming.describe_in_harmonic_coordinates(system, modes)
    ((_, labels),) = describe_mode_sets(system, [modes])  # falls back to the expansion
    assert [lab.label for lab in labels] == [lab.label for lab in expected]
    system.memo.pop(harmonic_naming.CACHE_KEY, None)


def test_resolution_in_harmonic_coordinates_spans_the_same_modes():
    system, sets = _example()
    for modes in sets[1:]:
        in_y = full_modes(system, _resolved(system, modes))
        in_q = resolve_degenerate_mode_sets(system, [full_modes(system, modes)])[0]
        overlap = np.abs(in_y.shapes.conj().T @ in_q.mass_shapes) ** 2
        f = in_q.frequencies_hz
        same = np.abs(f[:, None] - f[None, :]) <= 1e-6 * f[None, :]
        # each resolved mode in q lies in the span of its cluster resolved in y (and back)
        np.testing.assert_allclose((overlap * same).sum(axis=0), 1.0, atol=1e-8)
        np.testing.assert_allclose((overlap * same).sum(axis=1), 1.0, atol=1e-8)
        np.testing.assert_array_equal(in_y.energy_signs, in_q.energy_signs)


def test_resolution_of_harmonic_modes_without_their_operators_is_refused():
    system, sets = _example()
    with pytest.raises(ValueError, match="operators"):
        resolve_degenerate_mode_sets(system, [_without_products(sets[1])])


def _without_products(modes):
    from dataclasses import replace

    return replace(modes, velocity_shapes=None, mass_shapes=None)


def test_tracking_in_harmonic_coordinates_gives_the_ids_of_tracking_in_q():
    system, sets = _example()
    resolved = [_resolved(system, m) for m in sets]
    in_q = [full_modes(system, m) for m in resolved]
    mixed = [m if i % 2 else full_modes(system, m) for i, m in enumerate(resolved)]
    ids = {}
    for name, series in (("y", resolved), ("q", in_q), ("mixed", mixed)):
        tracker = ModeTracker(system.mass, system=system)
        ids[name] = [i for i, _ in tracker.add_many(series)]
    for a, b, c in zip(ids["y"], ids["q"], ids["mixed"], strict=True):
        np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(a, c)


def test_campbell_from_harmonic_coordinates_equals_campbell_in_q(monkeypatch):
    model = load_model(HDD_EXAMPLE)
    speeds = np.linspace(0.0, 10000.0, 11)
    fast = analysis.campbell(model, speeds, n_modes=20)
    original = analysis._resolved_stream

    def in_q(*args, **kwargs):
        kwargs.pop("harmonic_shapes", None)
        return original(*args[:7], harmonic_shapes=False)

    monkeypatch.setattr(analysis, "_resolved_stream", in_q)
    slow = analysis.campbell(model, speeds, n_modes=20)
    assert fast.track_labels == slow.track_labels
    for a, b in zip(fast.modal_results, slow.modal_results, strict=True):
        np.testing.assert_array_equal(a.frequency_hz, b.frequency_hz)
        assert [lab.label for lab in a.labels] == [lab.label for lab in b.labels]
    for a, b in zip(fast.mode_tracks, slow.mode_tracks, strict=True):
        np.testing.assert_array_equal(a, b)


def test_modes_in_harmonic_coordinates_run_in_processes():
    system, _ = _example()
    solver = CyclicSolver()
    assert solver.parallelism(system, Request(10, harmonic_shapes=True)) == "processes"


def test_a_large_isotropic_lateral_block_has_its_whirl_half_and_its_modes(monkeypatch):
    """Its half (eq. S.21) gives the modes of the whole block, and each pair at rest exactly
    double; it is what the block's reduced basis (eq. S.23) is built on."""
    model = load_model_with_overrides(HDD_EXAMPLE, ["disks.*.mesh.n_radial=14"])
    system = model.build_system()
    dec = harmonic_transformation(system)
    lateral = next(b for b in dec.blocks if b.disk < 0 and b.whirl is not None)
    assert lateral.size > DENSE_BLOCK_MAX_DOFS
    whole = type(lateral)(**{**lateral.__dict__, "whirl": None})
    for w in (0.0, 700.0):
        certified = sweep_modes(system, [w], 45, n_workers=1)[0]
        omega, _ = cyclic_blocks.half_modes(lateral.whirl, w, 20)
        lam_half = 1j * omega
        with monkeypatch.context() as patch:  # the whole block, dense (eq. S.7)
            patch.setattr(cyclic_blocks, "DENSE_BLOCK_MAX_DOFS", 10**4)
            lam_whole, _, _, _ = block_modes(whole, w, 20)
        # both within the model's certified accuracy of these modes (eq. S.28): stiff
        # bearings make it ~1e-6 for the lateral modes
        f_half, f_whole = lam_half.imag / (2 * np.pi), lam_whole.imag / (2 * np.pi)
        inside = f_half < certified.frequencies_hz.max()
        nearest = np.abs(certified.frequencies_hz[None, :] - f_half[inside, None]).argmin(axis=1)
        bound = certified.error_bounds[nearest]
        assert np.all(bound < 1e-5)
        assert np.all(np.abs(f_half[inside] - f_whole[inside]) <= 2 * bound * f_half[inside])
        assert np.all(
            np.abs(f_half[inside] - certified.frequencies_hz[nearest]) <= bound * f_half[inside]
        )
    # at rest the half gives each forward/backward pair as one double frequency
    omega_rest, _ = cyclic_blocks.half_modes(lateral.whirl, 0.0, 20)
    f = np.sort(omega_rest)
    np.testing.assert_allclose(f[0::2][:9], f[1::2][:9], rtol=1e-12)


def test_the_two_end_subsets_of_a_whirl_half_equal_its_full_spectrum(monkeypatch):
    model = load_model_with_overrides(HDD_EXAMPLE, ["disks.*.mesh.n_radial=14"])
    dec = harmonic_transformation(model.build_system())
    half = next(b for b in dec.blocks if b.disk < 0 and b.whirl is not None).whirl
    assert 2 * half.basis.shape[1] > kernel.SUBSET_MIN_SIZE
    mass, _, gyro1, k0, k2 = half.fixed_parts
    problem = (mass, 600.0 * gyro1, k0 + 600.0**2 * k2)
    mu_ends, y_ends = kernel.hermitian_modes(*problem, 24, both_signs=True)
    monkeypatch.setattr(kernel, "SUBSET_MIN_SIZE", 10**9)
    mu_all, y_all = kernel.hermitian_modes(*problem, 24, both_signs=True)
    np.testing.assert_allclose(mu_ends, mu_all, rtol=1e-12)
    overlap = np.abs(np.einsum("ij,ij->j", y_ends.conj(), y_all))
    norms = np.linalg.norm(y_ends, axis=0) * np.linalg.norm(y_all, axis=0)
    np.testing.assert_allclose(overlap / norms, 1.0, atol=1e-9)


def test_the_quarter_turn_test_tells_an_isotropic_block_from_an_anisotropic_one():
    import scipy.sparse as sp

    system, _ = _example()
    dec = harmonic_transformation(system)
    lateral = next(b for b in dec.blocks if b.disk < 0 and b.whirl is not None)
    basis = lateral.whirl.basis  # column j: e_a / sqrt 2 - i s e_b / sqrt 2
    cols = np.arange(basis.shape[1])
    a = np.argmax(np.abs(basis.real), axis=0)
    b = np.argmax(np.abs(basis.imag), axis=0)
    sign = np.round((1j * np.sqrt(2.0) * basis[b, cols]).real)
    m = basis.shape[0]
    turn = sp.csr_matrix(
        (np.concatenate([sign, -sign]), (np.concatenate([b, a]), np.concatenate([a, b]))),
        shape=(m, m),
    )
    assert all(_commutes(turn, sp.csr_matrix(x)) for x in lateral.scaled.fixed_parts)
    skewed = lateral.scaled.stiffness.tolil()
    skewed[a[0], a[0]] *= 1.01  # one direction stiffer than the other
    assert not _commutes(turn, skewed.tocsr())


def test_the_assignment_is_the_hungarian_methods_optimum():
    from scipy.optimize import linear_sum_assignment

    from spindyn.modal.tracking import best_assignment

    rng = np.random.default_rng(7)
    for trial in range(300):
        a, b = rng.integers(1, 12, 2)
        mac = rng.random((a, b))
        if trial % 2:  # near-diagonal, as between consecutive speeds: the direct path
            mac = 0.05 * mac
            if a <= b:
                mac[np.arange(a), rng.permutation(b)[:a]] = 0.99
            else:
                mac[rng.permutation(a)[:b], np.arange(b)] = 0.99
        rows, cols = best_assignment(mac)
        ref_rows, ref_cols = linear_sum_assignment(-mac)
        order = np.argsort(rows)
        np.testing.assert_array_equal(rows[order], ref_rows)
        np.testing.assert_array_equal(cols[order], ref_cols)
