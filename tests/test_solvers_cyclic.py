"""Cyclic-symmetry solver (spindyn.solvers.cyclic) against the dense state-space QR reference
(spindyn.solvers.dense.solve_state_space, the paper's method) and exact invariants."""

from __future__ import annotations

import dataclasses
import pathlib

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp

from factories import point_rotor, small_spindle
from spindyn.dofs import INTERFACE_KINDS, RIGID_NODE
from spindyn.elements.materials import Material
from spindyn.harmonics.decomposition import (
    MATRIX_FIELDS,
    harmonic_transformation,
    real_fourier_matrix,
)
from spindyn.infra.errors import SolverError
from spindyn.model import load_model
from spindyn.solvers import cyclic, cyclic_blocks, kernel, reduced, sweep
from spindyn.solvers.cyclic import solve_cyclic
from spindyn.solvers.dense import solve_state_space
from spindyn.solvers.protocol import Request
from spindyn.solvers.sparse import CONVERGED_RESIDUAL
from spindyn.solvers.sweep import sweep_modes
from spindyn.substructures.disk import DiskGeometry, DiskMesh, build_disk
from spindyn.synthesis import disk_only_system, synthesize, tie_nodes

REPO = pathlib.Path(__file__).resolve().parents[1]
ALUMINIUM = Material(72e9, 0.34, 2750.0)
GEOMETRY = DiskGeometry(15e-3, 47.5e-3, 0.8e-3)
RPM = np.pi / 30.0


@pytest.fixture(scope="module")
def paper_system():
    # the paper's own 2 x 16 disk mesh (the bundled example uses the finer default 4 x 24)
    return load_model(REPO / "examples" / "hdd_3disk_paper_mesh.toml").build_system()


def _clusters(freqs, rel=1e-6):
    """Index groups of (numerically) equal frequencies."""
    groups, start = [], 0
    for i in range(1, len(freqs) + 1):
        if i == len(freqs) or freqs[i] - freqs[i - 1] > rel * max(freqs[i], 1.0):
            groups.append(np.arange(start, i))
            start = i
    return groups


def _compare(system, spin, n_modes, rel_freq, *, damped=False):
    """Cyclic vs dense QR: eigenvalues, MAC of isolated modes, angles of degenerate clusters."""
    fast = solve_cyclic(system, spin, n_modes)
    ref = solve_state_space(system, spin, n_modes)
    assert fast.solver == "cyclic"
    assert fast.n_modes == ref.n_modes == n_modes
    np.testing.assert_array_equal(fast.is_rigid_body, ref.is_rigid_body)
    osc = ~ref.is_rigid_body
    lam_f, lam_d = fast.eigenvalues[osc], ref.eigenvalues[osc]
    err = np.max(np.abs(lam_f - lam_d) / np.abs(lam_d))
    assert err < rel_freq, err
    if damped:
        assert np.max(np.abs(fast.damping_ratios - ref.damping_ratios)) < 1e-7
    mass = system.mass
    for idx in _clusters(ref.frequencies_hz):
        if ref.is_rigid_body[idx[0]] or idx[-1] == n_modes - 1:
            continue  # the last cluster may be cut by n_modes (its partners not computed)
        a, b = fast.shapes[:, idx], ref.shapes[:, idx]
        if len(idx) == 1:
            num = abs(a[:, 0].conj() @ (mass @ b[:, 0])) ** 2
            den = np.real(a[:, 0].conj() @ (mass @ a[:, 0])) * np.real(
                b[:, 0].conj() @ (mass @ b[:, 0])
            )
            assert num / den > 1 - 1e-8
        else:
            assert np.max(sla.subspace_angles(a, b)) < 1e-5
    # rigid-body subspace
    rig = ref.is_rigid_body
    if rig.any():
        assert np.max(sla.subspace_angles(fast.shapes[:, rig], ref.shapes[:, rig])) < 1e-6
    # every mode meets the fast solvers' documented acceptance residual (eq. S.10, S.14);
    # the frequencies and shapes above are the accuracy checks against the reference
    assert np.max(fast.residuals) < CONVERGED_RESIDUAL
    return fast, ref, err


def test_real_fourier_matrix_orthogonal_and_harmonic():
    for n in (5, 8, 16, 17):
        f, k = real_fourier_matrix(n)
        np.testing.assert_allclose(f @ f.T, np.eye(n), atol=1e-14)
        # a pure harmonic cos(k phi + 0.3) has Fourier content only in its own k
        phi = 2 * np.pi * np.arange(n) / n
        for h in range(n // 2 + 1):
            c = f @ np.cos(h * phi + (0.3 if 2 * h != n else 0.0))
            assert np.all(np.abs(c[k != h]) < 1e-12)


def test_basis_orthogonal_and_blocks_exact(paper_system):
    """Q orthogonal; the dense product Q^T A Q vanishes outside the blocks and equals the
    stored block matrices (checks the circulant shortcut of eq. S.17 independently)."""
    dec = harmonic_transformation(paper_system)
    assert dec is not None
    q = dec.basis().toarray()
    np.testing.assert_allclose(q.T @ q, np.eye(paper_system.n_dofs), atol=1e-13)
    label = np.empty(paper_system.n_dofs, dtype=int)
    for i, b in enumerate(dec.blocks):
        label[b.coordinates] = i
    same = label[:, None] == label[None, :]
    transformed = {f: q.T @ getattr(paper_system, f).toarray() @ q for f in MATRIX_FIELDS}
    # inertial matrices (M, G1 ~ M k, K2 ~ M k^2) are measured against M, K0 and C themselves
    reference = {"mass": "mass", "gyroscopic_per_rad_s": "mass", "stiffness_per_rad_s2": "mass"}
    for f_i, field in enumerate(MATRIX_FIELDS):
        t = transformed[field]
        r = np.abs(transformed[reference.get(field, field)]).max(axis=1)
        r = np.where(r > 0, r, 1.0)
        assert np.max(np.abs(t[~same]) / np.sqrt(np.outer(r, r))[~same]) < 1e-11, field
        for b in dec.blocks:
            c = b.coordinates
            diff = b.pencil.fixed_parts[f_i].toarray() - t[np.ix_(c, c)]
            assert np.max(np.abs(diff) / np.sqrt(np.outer(r[c], r[c]))) < 1e-11, field
    assert dec.coupling_error < 1e-10
    # structure: 3 identical disks -> each disk-harmonic block has 2 twins
    kinds = {b.twin for b in dec.blocks}
    assert len(kinds) < len(dec.blocks)
    for b in dec.blocks:
        if b.disk >= 0:
            assert dec.blocks[b.twin].harmonic == b.harmonic
    mixed = [b for b in dec.blocks if b.disk < 0]
    assert len(mixed) == 2  # axial (k = 0 with z) and lateral (k = 1 with u, v, tilts)
    # isotropic model: the lateral block has the complex whirl half (eq. S.21)
    assert sorted(b.whirl is not None for b in mixed) == [False, True]
    lateral = next(b for b in mixed if b.whirl is not None)
    p = lateral.whirl.basis
    np.testing.assert_allclose(p.conj().T @ p, np.eye(p.shape[1]), atol=1e-14)
    for scaled, half in zip(lateral.scaled.fixed_parts, lateral.whirl.fixed_parts, strict=True):
        a = scaled.toarray()  # A = P A+ P^H + conj(P A+ P^H): the two halves are the block
        rebuilt = p @ half @ p.conj().T
        assert np.max(np.abs(rebuilt + rebuilt.conj() - a)) <= 1e-12 * np.abs(a).max()


def test_one_disk_on_fixed_hub_matches_dense():
    disk = build_disk("d", GEOMETRY, ALUMINIUM, DiskMesh(2, 16))
    system = disk_only_system([disk])
    dec = harmonic_transformation(system)
    assert dec is not None and all(b.disk == 0 for b in dec.blocks)
    for spin in (0.0, 7200 * RPM, 20000 * RPM):
        _compare(system, spin, 24, 1e-8)


def test_paper_model_matches_dense(paper_system):
    # The model's stiffness diagonal spans 17 decades: four dense algorithms disagree by up to
    # 4e-7 on its spindle modes (docs/theory.md sec. 9, "Attainable accuracy"), so 1e-6 here.
    for spin in (0.0, 10000 * RPM):
        _compare(paper_system, spin, 30, 1e-6)


@pytest.mark.parametrize("spin", [0.0, 9000 * RPM])
def test_anisotropic_bearings_match_dense(spin):
    system = small_spindle(n_disks=2, anisotropy=2.0)
    dec = harmonic_transformation(system)
    assert dec is not None and len(dec.blocks) > 2
    # anisotropy: no quarter-turn symmetry of the spindle blocks (disk blocks keep theirs)
    assert all(b.whirl is None for b in dec.blocks if b.disk < 0)
    _compare(system, spin, 24, 1e-8)


def test_damped_bearings_match_dense():
    system = small_spindle(n_disks=1)
    lateral = np.array(
        [i for i, d in enumerate(system.dofs) if d.part == "hub" and d.kind in ("u", "v")]
    )
    c = np.zeros(system.n_dofs)
    c[lateral[:4]] = 30.0  # N s/m on a few hub nodes
    damped = dataclasses.replace(system, damping=sp.diags(c).tocsr())
    assert not damped.is_conservative
    _compare(damped, 8000 * RPM, 20, 1e-8, damped=True)


def _free_rotor_with_disks(meshes):
    """A free rigid hub (no springs) carrying one flexible disk per mesh: rigid-body modes."""
    hub = point_rotor("hub", 0.05, 2e-6, 3e-6, stiffness=None)
    parts, ties = [hub], []
    for i, mesh in enumerate(meshes):
        parts.append(build_disk(f"disk{i}", GEOMETRY, ALUMINIUM, mesh))
        ties += tie_nodes("hub", RIGID_NODE, f"disk{i}", RIGID_NODE, INTERFACE_KINDS)
    return synthesize(parts, ties, ())


def test_free_model_rigid_body_modes_match_dense():
    system = _free_rotor_with_disks([DiskMesh(2, 12)])
    for spin in (0.0, 6000 * RPM):
        fast, ref, _ = _compare(system, spin, 20, 1e-8)
        assert fast.is_rigid_body.sum() >= 3


def test_two_different_disk_meshes_match_dense():
    hub = point_rotor("hub", 0.05, 2e-6, 3e-6, stiffness=(1e7, 1e7, 5e6, 40.0, 40.0))
    parts = [hub, build_disk("a", GEOMETRY, ALUMINIUM, DiskMesh(2, 16))]
    parts.append(build_disk("b", DiskGeometry(12e-3, 42e-3, 0.6e-3), ALUMINIUM, DiskMesh(3, 10)))
    ties = tie_nodes("hub", RIGID_NODE, "a", RIGID_NODE, INTERFACE_KINDS)
    ties += tie_nodes("hub", RIGID_NODE, "b", RIGID_NODE, INTERFACE_KINDS)
    system = synthesize(parts, ties, ())
    dec = harmonic_transformation(system)
    assert dec is not None and {b.disk for b in dec.blocks} == {-1, 0, 1}
    for spin in (0.0, 12000 * RPM):
        _compare(system, spin, 30, 1e-8)


def test_no_cyclic_disk_gives_none():
    assert harmonic_transformation(small_spindle(n_disks=2, rigid_disks=True)) is None


def test_broken_symmetry_is_refused():
    """A mass added at one node of the disk breaks the circulant structure: refused."""
    system = disk_only_system([build_disk("d", GEOMETRY, ALUMINIUM, DiskMesh(2, 8))])
    m = system.mass.tolil()
    m[0, 0] *= 1.01
    assert harmonic_transformation(dataclasses.replace(system, mass=m.tocsr())) is None


def test_lower_bound_of_disk_blocks(paper_system):
    """Eq. S.19: no mode of a disk block of harmonic k lies below f_r(k, 0) - k f_spin."""
    dec = harmonic_transformation(paper_system)
    for spin in np.linspace(0.0, 20000 * RPM, 9):
        for i, b in enumerate(dec.blocks):
            if b.disk < 0 or b.twin != i:
                continue
            mass, _, gyro, k0, k2 = (x.toarray() for x in b.pencil.fixed_parts)
            lam = sla.eigvals(
                np.block(
                    [
                        [np.zeros_like(mass), np.eye(len(mass))],
                        [
                            -np.linalg.solve(mass, k0 + spin**2 * k2),
                            -np.linalg.solve(mass, spin * gyro),
                        ],
                    ]
                )
            )
            lowest = np.min(np.abs(lam.imag)) / (2 * np.pi)
            assert lowest >= b.lower_bound_hz(spin)
            if b.harmonic >= 2:  # resolved harmonics: the bound holds without margin
                bound = b.rest_frequency_hz - b.harmonic * spin / (2 * np.pi)
                assert lowest >= bound - 1e-9 * b.rest_frequency_hz  # rounding at rest


def test_sweep_auto_uses_cyclic_with_progress_and_is_deterministic(paper_system, monkeypatch):
    speeds = np.linspace(0.0, 10000 * RPM, 6)
    calls = []
    one = sweep_modes(
        paper_system, speeds, 20, n_workers=1, progress=lambda i, n: calls.append((i, n))
    )
    assert [m.solver for m in one] == ["cyclic"] * len(speeds)
    assert calls == [(i, len(speeds)) for i in range(1, len(speeds) + 1)]
    calls.clear()
    monkeypatch.setattr(cyclic, "CYCLIC_PARALLEL_MIN_DOFS", 0)  # force the thread pool
    two = sweep_modes(
        paper_system, speeds, 20, n_workers=2, progress=lambda i, n: calls.append((i, n))
    )
    assert sorted(calls) == [(i, len(speeds)) for i in range(1, len(speeds) + 1)]
    for a, b in zip(one, two, strict=True):
        np.testing.assert_array_equal(a.eigenvalues, b.eigenvalues)
        np.testing.assert_array_equal(a.shapes, b.shapes)


def test_progress_on_other_solver_paths():
    system = small_spindle(n_disks=1, rigid_disks=True)
    for solver in ("dense", "sparse", "reduced"):
        calls: list[int] = []
        sweep_modes(
            system, [0.0, 500.0, 1000.0], 6, solver, progress=lambda i, n, c=calls: c.append(i)
        )
        assert sorted(calls) == [1, 2, 3], solver


def test_large_block_sparse_path_matches_dense(monkeypatch):
    """Blocks above DENSE_BLOCK_MAX_DOFS are solved by shift-invert Krylov (eqs. S.8-S.9)."""
    system = small_spindle(n_disks=2, anisotropy=2.0)
    monkeypatch.setattr(cyclic_blocks, "DENSE_BLOCK_MAX_DOFS", 20)
    dec = harmonic_transformation(system)
    assert max(b.size for b in dec.blocks) > 20
    _compare(system, 9000 * RPM, 24, 1e-8)


# --- speed-parametric lateral basis (eqs. S.23-S.25) and batched small blocks (eq. S.26) ---


def _state_space_frequencies(block, spin):
    """All omega > 0 of a block's (SI) matrices by dense QR on the companion matrix: an
    oracle independent of the Hermitian forms of eqs. S.7, S.21, S.23, S.26."""
    mass, _, gyro, k0, k2 = (x.toarray() for x in block.pencil.fixed_parts)
    m = len(mass)
    state = np.block(
        [
            [np.zeros((m, m)), np.eye(m)],
            [-np.linalg.solve(mass, k0 + spin**2 * k2), -np.linalg.solve(mass, spin * gyro)],
        ]
    )
    lam = sla.eigvals(state)
    return np.sort(lam.imag[lam.imag > 0])


def _lateral_sweep(system, speeds, n_modes):
    dec = harmonic_transformation(system)
    basis, trained = cyclic.train_lateral_basis(system, dec, speeds, n_modes)
    assert basis is not None and basis.size < dec.blocks[dec.lateral_block].size // 2
    return dec, basis, trained


@pytest.mark.parametrize("which", ["paper", "small_spindle"])
def test_lateral_basis_sweep_matches_dense_and_is_certified(which, paper_system):
    """The reduced lateral block (eq. S.23) is certified at every speed of the sweep and the
    modes equal the dense state-space QR within the tolerances of the full cyclic path."""
    system = paper_system if which == "paper" else small_spindle(n_disks=2)
    rel = 1e-6 if which == "paper" else 1e-8  # paper model: conditioning (sec. 9)
    speeds = np.linspace(0.0, 10000 * RPM, 11)
    dec, basis, trained = _lateral_sweep(system, speeds, 30)
    assert len(trained) == 4  # training speeds are solved in full and reused by the sweep
    for i, spin in enumerate(speeds):
        if i in trained:
            continue
        cyclic.solve_blocks(dec, spin, 30, basis)  # the reduced path is certified (no raise)
        fast = solve_cyclic(system, spin, 30, dec, lateral=basis)
        # the same lateral modes as the full block solve (eq. S.21), up to the conditioning
        full = solve_cyclic(system, spin, 30, dec)
        np.testing.assert_allclose(fast.frequencies_hz, full.frequencies_hz, rtol=rel)
        if i % 4 != 1:
            continue  # the dense reference (0.5 s a speed on the paper model) at 3 speeds
        ref = solve_state_space(system, spin, 30)
        np.testing.assert_array_equal(fast.is_rigid_body, ref.is_rigid_body)
        err = np.max(np.abs(fast.eigenvalues - ref.eigenvalues) / np.abs(ref.eigenvalues))
        assert err < rel, (spin, err)
        assert np.max(fast.residuals) <= 10 * max(np.max(ref.residuals), 1e-11)


@pytest.mark.parametrize("example", ["hdd_3disk_paper_mesh.toml", "hdd_3disk.toml"])
def test_inertia_count_equals_dense_eigenvalue_count(example):
    """Eq. S.24: neg P(w_c) + neg P(-w_c) on the half is the number of the whole block's
    frequencies below w_c, here against QR on the block's companion matrix."""
    dec = harmonic_transformation(load_model(REPO / "examples" / example).build_system())
    index = next(i for i, b in enumerate(dec.blocks) if b.disk < 0 and b.whirl is not None)
    block = dec.blocks[index]
    for spin in (0.0, 5000 * RPM, 10000 * RPM):
        freqs = _state_space_frequencies(block, spin)
        # cut-offs halfway between consecutive distinct frequencies: "distinct" well above the
        # companion QR's own accuracy on this block (it splits the double whirl pairs at rest
        # by ~1e-6 relative, and a cut-off inside such a pair would test the oracle)
        gaps = np.flatnonzero(np.diff(freqs) > 1e-4 * freqs[1:])[:25]
        for g in gaps:
            omega_c = 0.5 * (freqs[g] + freqs[g + 1])
            assert reduced.count_below(block.whirl, spin, omega_c) == g + 1


def test_forced_residual_failure_falls_back_to_the_full_block(paper_system, monkeypatch):
    """A failed residual check (eq. S.25) makes the ``cyclic`` path refuse the speed and the
    chain's next entry, ``cyclic-exact``, solve it with every block in full, bit for bit."""
    speeds = list(np.linspace(0.0, 10000 * RPM, 9))
    dec, basis, trained = _lateral_sweep(paper_system, speeds, 30)
    spin = speeds[2]
    assert 2 not in trained  # a speed the reduced basis solves
    monkeypatch.setattr(cyclic_blocks, "RITZ_RESIDUAL", 0.0)
    with pytest.raises(SolverError, match="residual"):
        cyclic.solve_blocks(dec, spin, 30, basis)
    chain = sweep.Chain(paper_system, speeds, Request(n_modes=30), "auto", 1)
    fallback = chain.solve(spin)
    full = solve_cyclic(paper_system, spin, 30, dec)
    assert [(a.solver, a.accepted) for a in fallback.attempts] == [
        ("cyclic", False),
        ("cyclic-exact", True),
    ]
    np.testing.assert_array_equal(fallback.eigenvalues, full.eigenvalues)
    np.testing.assert_array_equal(fallback.shapes, full.shapes)


def test_missing_mode_is_caught_by_the_inertia_count(paper_system):
    """At rest (G = 0) the half's eigenvectors are M-orthogonal, so a basis of all the wanted
    shapes but those of one frequency holds exact Ritz pairs (tiny residuals) and nothing
    near the missing frequency: only the count (eq. S.24) can see it, and it does."""
    speeds = np.linspace(0.0, 10000 * RPM, 9)
    dec, basis, _ = _lateral_sweep(paper_system, speeds, 30)
    block = dec.blocks[dec.lateral_block]
    spin = 0.0
    omega, shapes = cyclic_blocks.half_modes(block.whirl, spin, 40)
    cutoff_hz = solve_cyclic(paper_system, spin, 30, dec).frequencies_hz[-1]
    omega_c = 2 * np.pi * cutoff_hz * (1 + 1e-6)
    wanted = int(np.sum(omega <= omega_c))
    clusters = _clusters(omega[:wanted])
    assert len(clusters) >= 3
    missing = clusters[-2]  # a whole cluster below the cut-off
    kept = np.setdiff1d(np.arange(wanted + 4), missing)
    y = block.whirl.half_coordinates(shapes[:, kept])
    crippled = reduced.ReducedBasis.spanning(block.whirl, y)
    ritz = cyclic_blocks.lateral_ritz(crippled, block, spin)
    k = int(np.searchsorted(np.abs(ritz.signed_rad_s), omega_c, side="right"))
    assert k == wanted - len(missing)
    residuals = block.whirl.residual(spin, 1j * ritz.signed_rad_s[:k], ritz.half_shapes[:, :k])
    assert np.max(residuals) < 1e-11
    assert reduced.count_below(block.whirl, spin, omega_c) == wanted
    with pytest.raises(SolverError, match="misses a mode"):
        cyclic_blocks.lateral_certified(crippled, spin, ritz, cutoff_hz)
    with pytest.raises(SolverError):
        cyclic.solve_blocks(dec, spin, 30, crippled)  # the chain then solves it in full
    good = cyclic_blocks.lateral_ritz(basis, block, spin)
    assert cyclic_blocks.lateral_certified(basis, spin, good, cutoff_hz) == wanted


def test_batched_small_blocks_match_companion_qr(paper_system):
    """Eq. S.26 (whirl halves of the k >= 2 disk blocks, the real 1/omega^2 form of the
    axial and k = 0 blocks) against QR on each block's companion matrix."""
    dec = harmonic_transformation(paper_system)
    small = [i for i, b in enumerate(dec.blocks) if b.twin == i and b.size <= 32]
    assert {dec.blocks[i].whirl is not None for i in small} == {True, False}
    for spin in (0.0, 7000 * RPM):
        modes = cyclic_blocks.solve_small_blocks(dec, small, spin, 30)
        assert set(modes) == set(small)
        for i in small:
            lam, shapes, _, _ = modes[i]
            ref = _state_space_frequencies(dec.blocks[i], spin)
            np.testing.assert_allclose(lam.imag, ref[: len(lam)], rtol=1e-9)
            mass, _, gyro, k0, k2 = (x.toarray() for x in dec.blocks[i].pencil.fixed_parts)
            r = (
                (k0 + spin**2 * k2) @ shapes
                + (lam * spin) * (gyro @ shapes)
                + lam**2 * (mass @ shapes)
            )
            scale = np.abs(k0).max() * np.linalg.norm(shapes, axis=0)
            assert np.max(np.linalg.norm(r, axis=0) / scale) < 1e-11


def test_ldl_inertia_equals_eigenvalue_signs():
    """The inertia read from zhetrf's / dsytrf's 1 x 1 and 2 x 2 pivots (Sylvester's law, eq.
    S.24) equals the number of negative eigenvalues from eigvalsh, for complex Hermitian and
    real symmetric matrices, 2 x 2 pivots forced by a zero diagonal."""
    rng = np.random.default_rng(7)
    for trial in range(120):
        n = int(rng.integers(1, 40))
        a = rng.standard_normal((n, n))
        if trial < 60:
            a = a + 1j * rng.standard_normal((n, n))
        a = a + a.conj().T
        if trial % 2 == 0:
            a[np.diag_indices(n)] = 0.0
        expected = int(np.sum(np.linalg.eigvalsh(a) < 0))
        assert kernel.negative_eigenvalues(a) == expected
