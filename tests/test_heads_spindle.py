"""Heads on the paper's spindle (three disks on a hub, bearings, shaft): the reduced path
(head-free modes of the cyclic path plus attachment modes, refined by exact inverse iteration
through the harmonic blocks and a Schur complement on the hub's blocks) against the dense
solution of the whole model, and the frequency response against a sparse LU solve."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla

from factories import EXAMPLES
from spindyn.analyses.forced import direct_receptance
from spindyn.analyses.heads_frf import head_receptance, head_vector
from spindyn.analyses.heads_reduced import sweep_head_modes
from spindyn.analyses.heads_refine import REFINE_ABOVE
from spindyn.model.build import Model
from spindyn.model.loader import read_model_data, validate_model_data
from spindyn.model.overrides import apply_overrides

COARSE = ("disks.*.mesh.n_circumferential=12", "disks.*.mesh.n_radial=2")
RPM = np.pi / 30


def _example(*overrides: str) -> Model:
    path = EXAMPLES / "hdd_3disk_heads.toml"
    data = apply_overrides(read_model_data(path), [*COARSE, *overrides])
    return Model(spec=validate_model_data(data, path), source=path)


@pytest.fixture(scope="module")
def damped():
    # the example's sliders, stiffer suspensions and a dashpot on disk 2's up head: the heads
    # move the modes measurably
    return _example(
        "heads.*.slider.suspension_stiffness_n_m=2000.0",
        "heads.head2_up.damping_n_s_m=0.5",
        "heads.head2_up.stiffness_n_m=3000.0",
        "heads.head3_down.pitch_stiffness_nm_rad=0.3",
    ).build_system()


def _all_eigenvalues(system, spin_rad_s: float) -> np.ndarray:
    """Every eigenvalue (Im >= 0) of the whole model by QZ, in Jacobi-scaled coordinates
    (eq. S.10): the reference, computed by no spindyn solver. QZ runs on the companion form of
    the reversed polynomial mu^2 K + mu D + M (mu = 1/lambda), whose largest eigenvalues are the
    wanted lowest modes: QZ's error is relative to the largest eigenvalue, so that on this stiff
    spindle (17 decades of stiffness) the direct companion form is good to ~1e-5 only in the
    lowest modes (docs/theory.md, sec. 9), the reversed one to ~1e-9."""
    w = system.jacobi_weights
    m, d, k = (a.toarray() / np.outer(w, w) for a in system.at(spin_rad_s))
    n = len(m)
    z, eye = np.zeros((n, n)), np.eye(n)
    mu = sla.eig(np.block([[z, eye], [-m, -d]]), np.block([[eye, z], [z, k]]), right=False)
    lam = 1.0 / mu[np.isfinite(mu) & (np.abs(mu) > 0)]
    lam = lam[lam.imag > 1e-6 * np.abs(lam)]
    return lam[np.argsort(lam.imag)]


@pytest.mark.parametrize("rpm", [0.0, 5400.0, 10_000.0])
def test_reduced_path_matches_the_whole_model(damped, rpm):
    n = 24
    (ours,) = sweep_head_modes(damped, [rpm * RPM], n)
    assert ours.attempts[-1].accepted and ours.attempts[0].solver.startswith("heads")
    ref = _all_eigenvalues(damped, rpm * RPM)[:n]
    # to the certification's tolerance (eq. S.28) and better: QZ is good to ~1e-9 here
    np.testing.assert_allclose(ours.eigenvalues.imag, ref.imag, rtol=1e-7)
    np.testing.assert_allclose(ours.eigenvalues.real, ref.real, atol=1e-8 * np.abs(ref).max())
    # a cluster whose first-order error bound (eq. S.28) is above REFINE_ABOVE (half the
    # certification's tolerance) is refined (eq. H.9) until it is below REFINED_BOUND
    assert ours.error_bounds.max() <= REFINE_ABOVE
    assert np.any(ours.damping_ratios > 1e-6)  # the dashpot damps some modes


def test_head_frf_on_the_spindle_equals_the_direct_solve(damped):
    f, c = head_vector(damped, "head2_up"), head_vector(damped, "head1_down")
    grid = np.array([50.0, 480.0, 700.0, 1600.0])
    spin = 7200.0 * RPM
    np.testing.assert_allclose(
        head_receptance(damped, spin, f, c, grid),
        direct_receptance(damped, spin, f, c, grid),
        rtol=1e-6,  # the sparse LU's own accuracy on the stiff hub (17 decades of stiffness)
    )
