"""A clamped circular plate meshed in tetrahedra (gmsh), read by meshio and assembled by
scikit-fem (the built-in path, eq. SE.12): its frequencies converge to the exact Mindlin-plate
values (Bessel functions, tests/oracles/mindlin_circular_plate.py, whose thin limit is
Leissa's Kirchhoff table), and its Craig-Bampton reduction (eqs. SE.3-SE.6) reproduces the
full model's frequencies below the band to the stated 1e-6."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
import scipy.sparse.linalg as spla

from oracles.mindlin_circular_plate import KIRCHHOFF_LAMBDA2, mindlin_frequency_hz
from spindyn.elements.materials import Material
from spindyn.substructures.superelement import superelement_from_solid
from spindyn.superelements.mesh import assemble_solid, read_solid_mesh
from spindyn.superelements.spiders import Connection, nodes_within, rigid_stage

pytestmark = pytest.mark.skfem
gmsh = pytest.importorskip("gmsh")
pytest.importorskip("skfem")

RADIUS_M, THICKNESS_M = 0.05, 0.0025  # h / a = 0.05: Mindlin's shear and rotary inertia count
MATERIAL = Material(72e9, 0.33, 2750.0)
MODES = ((0, 0), (1, 0), (2, 0), (0, 1))
POSITIONS = (0, 1, 3, 5)
"""Where each of MODES sits among the sorted FE frequencies (the n >= 1 modes are pairs)."""


def plate_mesh(path: Path, size_m: float) -> Path:
    """A disk of RADIUS_M extruded through THICKNESS_M in one layer of tetrahedra."""
    gmsh.initialize(interruptible=False)  # leaves this process' SIGINT handler alone
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("plate")
        disk = gmsh.model.occ.addDisk(0, 0, 0, RADIUS_M, RADIUS_M)
        gmsh.model.occ.extrude([(2, disk)], 0, 0, THICKNESS_M, numElements=[1])
        gmsh.model.occ.synchronize()
        gmsh.option.setNumber("Mesh.MeshSizeMin", size_m)
        gmsh.option.setNumber("Mesh.MeshSizeMax", size_m)
        gmsh.model.mesh.generate(3)
        gmsh.write(str(path))
    finally:
        gmsh.finalize()
    return path


@cache
def _solid(n_across: int, folder: Path):  # type: ignore[no-untyped-def]
    mesh = read_solid_mesh(plate_mesh(folder / f"plate{n_across}.msh", RADIUS_M / n_across), 1.0)
    return mesh, assemble_solid(mesh, MATERIAL, order=2)


def _rim(solid, size_m: float) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Every DOF location on the clamped rim (vertices and the rim edges' midpoints)."""
    r = np.hypot(solid.node_xyz_m[:, 0], solid.node_xyz_m[:, 1])
    return np.flatnonzero(r > RADIUS_M - size_m / 4)


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("plates")


def _clamped_frequencies_hz(n_across: int, folder: Path) -> np.ndarray:
    mesh, solid = _solid(n_across, folder)
    ids = np.arange(len(solid.node_xyz_m))
    rim = Connection("rim", np.zeros(3), _rim(solid, RADIUS_M / n_across), "ground")
    t = rigid_stage(solid.nodes, solid.kinds, dict(enumerate(solid.node_xyz_m)), [rim]).matrix
    assert ids.size
    k, m = (t.T @ solid.stiffness @ t).tocsc(), (t.T @ solid.mass @ t).tocsc()
    lam = spla.eigsh(k.tocsc(), 8, m, sigma=0.0, return_eigenvectors=False)
    return np.sort(np.sqrt(lam)) / (2 * np.pi)


def test_clamped_plate_converges_to_the_exact_frequencies(folder: Path) -> None:
    exact = np.array(
        [
            mindlin_frequency_hz(
                *key,
                RADIUS_M,
                THICKNESS_M,
                MATERIAL.youngs_modulus_pa,
                MATERIAL.poisson_ratio,
                MATERIAL.density_kg_m3,
            )
            for key in MODES
        ]
    )
    counts = np.array([4, 6, 8])
    found = np.array([_clamped_frequencies_hz(n, folder)[list(POSITIONS)] for n in counts])
    error = found / exact - 1
    assert np.all(error > 0)  # conforming elements: upper bounds
    assert np.all(np.diff(error, axis=0) < 0)  # decreasing with the element size
    # fit e = c (a / size)^-p per mode: a convergence rate, and the limit it extrapolates to
    rates = -np.polyfit(np.log(counts), np.log(error), 1)[0]
    assert np.all(rates > 1.2) and np.all(rates < 4.5), rates
    limit = found[-1] - (found[-2] - found[-1]) / ((counts[-1] / counts[-2]) ** rates - 1)
    assert np.max(np.abs(limit / exact - 1)) < 4e-3
    # the reference's own thin limit is Kirchhoff's (Leissa's table)
    d = MATERIAL.youngs_modulus_pa * 1e-4**3 / (12 * (1 - MATERIAL.poisson_ratio**2))
    thin = [
        mindlin_frequency_hz(
            *key,
            RADIUS_M,
            1e-4,
            MATERIAL.youngs_modulus_pa,
            MATERIAL.poisson_ratio,
            MATERIAL.density_kg_m3,
        )
        * 2
        * np.pi
        * RADIUS_M**2
        * np.sqrt(MATERIAL.density_kg_m3 * 1e-4 / d)
        for key in MODES
    ]
    assert np.allclose(thin, [KIRCHHOFF_LAMBDA2[k] for k in MODES], rtol=2e-4)


def test_craig_bampton_reproduces_the_full_model_below_the_band(folder: Path) -> None:
    """The plate clamped at its rim with a 20 g rigid hub (a rigid spider at the centre, the
    mass on its point): the full model against its reduction to the spider's six DOFs plus the
    modes and residual vectors the estimate asks for at a band holding four modes."""
    n_across = 6
    mesh, solid = _solid(n_across, folder)
    ids = np.arange(len(solid.node_xyz_m))
    centre = np.array([0.0, 0.0, 0.5 * THICKNESS_M])
    hub = nodes_within(ids, solid.node_xyz_m, centre, 0.2 * RADIUS_M)
    connections = [
        Connection("rim", np.zeros(3), _rim(solid, RADIUS_M / n_across), "ground"),
        Connection("hub", centre, hub, "rigid"),
    ]
    hub_mass = np.diag([0.02, 0.02, 0.02, 2e-6, 2e-6, 4e-6])  # kg, kg m^2 on the point

    stage = rigid_stage(solid.nodes, solid.kinds, dict(enumerate(solid.node_xyz_m)), connections)
    point = np.flatnonzero(stage.nodes < -1)
    k_full = (stage.matrix.T @ solid.stiffness @ stage.matrix).tocsc()
    m_full = (stage.matrix.T @ solid.mass @ stage.matrix).tolil()
    m_full[np.ix_(point, point)] = m_full[np.ix_(point, point)].toarray() + hub_mass
    lam = spla.eigsh(k_full, 12, m_full.tocsc(), sigma=0.0, return_eigenvectors=False)
    full_hz = np.sort(np.sqrt(lam)) / (2 * np.pi)
    band_hz = 1.02 * full_hz[5]

    se = superelement_from_solid("plate", solid, mesh, connections, band_hz, tolerance=1e-6)
    m_r = se.mass.toarray()
    at = [se.dofs.index(-3, kind) for kind in ("u", "v", "z", "theta_x", "theta_y", "theta_z")]
    m_r[np.ix_(at, at)] += hub_mass
    reduced_hz = np.sqrt(scipy.linalg.eigh(se.stiffness.toarray(), m_r, eigvals_only=True))
    reduced_hz = reduced_hz / (2 * np.pi)
    below = full_hz < band_hz
    error = np.abs(reduced_hz[: below.sum()] / full_hz[below] - 1)
    assert np.all(error < 1e-6), error
    assert se.estimate is not None
    assert se.estimate.relative_error(band_hz) <= 1e-6
    assert np.max(error) <= se.estimate.relative_error(band_hz)  # it errs on the safe side
    assert se.mass.shape[0] < 0.05 * k_full.shape[0]
