"""The spinning flexible annular disk substructure (docs/theory.md, section 2-4).

A Kirchhoff plate clamped at r = b to a non-spinning hub frame (translation u, v, z and small
tilt theta_x, theta_y: the rigid DOFs, listed first) and free at r = a, meshed with n_r x n_theta
conforming annular sectors (spindyn.elements.annular_sector). The spin enters through the fixed-
frame transport derivative D/Dt = d/dt + Omega d/dtheta (eq. D.5) and the centrifugal membrane
prestress (spindyn.elements.membrane). The matrices follow eqs. D.8-D.10, E.3, P.4.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property, lru_cache

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from spindyn.assembly import AssemblyPattern
from spindyn.dofs import (
    DISK_NODAL_KINDS,
    INTERFACE_KINDS,
    RIGID_NODE,
    THETA_X,
    THETA_Y,
    W_R,
    DofMap,
    W,
    Z,
)
from spindyn.elements import annular_sector as sector
from spindyn.elements.materials import Material
from spindyn.elements.membrane import membrane_forces
from spindyn.infra.errors import ModelError
from spindyn.substructures.base import Substructure

RIGID_KINDS: tuple[str, ...] = INTERFACE_KINDS
"""The disk's part-level DOFs (paper X_D, Y_D, Z_D, theta_x, theta_y), first in its DofMap."""

MIN_ELEMENTS_PER_NODAL_DIAMETER = 4
"""Rule of check_resolves_nodal_diameters: n_theta >= 4 n (docs/theory.md, E.7)."""


@dataclass(frozen=True)
class DiskGeometry:
    """An annular disk: clamped at ``inner_radius_m`` (b), free at ``outer_radius_m`` (a).

    Parameters
    ----------
    inner_radius_m : b [m], 0 < b < a.
    outer_radius_m : a [m].
    thickness_m : h [m], > 0.
    """

    inner_radius_m: float
    outer_radius_m: float
    thickness_m: float

    def __post_init__(self) -> None:
        b, a, h = self.inner_radius_m, self.outer_radius_m, self.thickness_m
        if not b > 0:
            raise ModelError(f"disk geometry: inner_radius_m = {b} must be > 0 (clamp radius)")
        if not a > b:
            raise ModelError(
                f"disk geometry: outer_radius_m = {a} must exceed inner_radius_m = {b}"
            )
        if not h > 0:
            raise ModelError(f"disk geometry: thickness_m = {h} must be > 0")

    @property
    def area_m2(self) -> float:
        """pi (a^2 - b^2) [m^2]."""
        return float(np.pi * (self.outer_radius_m**2 - self.inner_radius_m**2))

    @property
    def polar_area_moment_m4(self) -> float:
        """int r^2 dA = pi (a^4 - b^4) / 2 [m^4] (I_p = rho h times this, eq. D.9)."""
        return float(np.pi * (self.outer_radius_m**4 - self.inner_radius_m**4) / 2.0)


@dataclass(frozen=True)
class DiskMesh:
    """Mesh density: ``n_radial`` x ``n_circumferential`` annular sectors.

    Parameters
    ----------
    n_radial : elements across b..a (>= 1).
    n_circumferential : elements around (>= 4).
    radial_grading : outer element's radial length over the inner one's (> 0; 1 = uniform,
        > 1 refines toward the clamp). The default 4 x 24 graded 2.0 is the smallest tested
        mesh with every (m <= 1, n <= 6) frequency within 0.5 % for b/a = 0.1 ... 0.5; the
        paper's 2 x 16 uniform mesh is 0.5-1.1 % stiff for m = 0 and up to 3 % for m = 1
        (docs/theory.md, E.7).
    """

    n_radial: int = 4
    n_circumferential: int = 24
    radial_grading: float = 2.0

    def __post_init__(self) -> None:
        if int(self.n_radial) != self.n_radial or self.n_radial < 1:
            raise ModelError(f"disk mesh: n_radial = {self.n_radial} must be an integer >= 1")
        if int(self.n_circumferential) != self.n_circumferential or self.n_circumferential < 4:
            raise ModelError(
                f"disk mesh: n_circumferential = {self.n_circumferential} must be an integer >= 4"
            )
        if not self.radial_grading > 0:
            raise ModelError(f"disk mesh: radial_grading = {self.radial_grading} must be > 0")

    def radial_nodes_m(self, geometry: DiskGeometry) -> NDArray[np.float64]:
        """Ring radii b = r_0 < ... < r_n = a, lengths in geometric progression (eq. E.6) [m]."""
        n = self.n_radial
        ratio = self.radial_grading ** (1.0 / (n - 1)) if n > 1 else 1.0
        lengths = ratio ** np.arange(n)
        steps = np.concatenate([[0.0], np.cumsum(lengths) / lengths.sum()])
        b, a = geometry.inner_radius_m, geometry.outer_radius_m
        return b + (a - b) * steps


@dataclass(frozen=True, kw_only=True)
class DiskSubstructure(Substructure):
    """A disk's matrices with its geometry and mesh.

    Extra attributes
    ----------------
    geometry, material, mesh : what it was built from.
    nonlinear : True if the centrifugal membrane stiffening is in K2 (eq. P.4).
    angle_offset_rad : angle of the first node column [rad].
    node_radius_m, node_angle_rad : (n_nodes,) position of each elastic node [m, rad];
        node k = (ring - 1) n_theta + column, rings 1..n_r (ring 0 is the clamp, no DOFs).
    """

    geometry: DiskGeometry
    material: Material
    mesh: DiskMesh
    nonlinear: bool
    angle_offset_rad: float
    node_radius_m: NDArray[np.float64]
    node_angle_rad: NDArray[np.float64]

    @property
    def mass_kg(self) -> float:
        """m = rho h pi (a^2 - b^2) [kg]."""
        return self.material.density_kg_m3 * self.geometry.thickness_m * self.geometry.area_m2

    @property
    def polar_inertia_kg_m2(self) -> float:
        """I_p = rho h int r^2 dA [kg m^2]; the diametral inertia is I_d = I_p / 2."""
        rho_h = self.material.density_kg_m3 * self.geometry.thickness_m
        return rho_h * self.geometry.polar_area_moment_m4

    # ---- the mesh as rings and columns (node k = (ring - 1) n_theta + column) ----

    @cached_property
    def ring_radii_m(self) -> NDArray[np.float64]:
        """(n_r + 1,) radii of rings 0..n_r [m]; ring 0 is the clamp r = b (eq. E.6)."""
        return self.mesh.radial_nodes_m(self.geometry)

    @cached_property
    def column_angles_rad(self) -> NDArray[np.float64]:
        """(n_theta,) angle of each node column [rad], starting at ``angle_offset_rad``."""
        nt = self.mesh.n_circumferential
        return self.angle_offset_rad + 2.0 * np.pi * np.arange(nt) / nt

    @cached_property
    def ring_area_weights_m2(self) -> NDArray[np.float64]:
        """(n_r + 1,) trapezoid weights r_i dr_i of rings 0..n_r [m^2 / rad]."""
        radii = self.ring_radii_m
        dr = np.diff(radii)
        half = np.concatenate([[0.0], dr]) / 2 + np.concatenate([dr, [0.0]]) / 2
        return radii * half

    @cached_property
    def _deflection_rows(self) -> tuple[int, int, int, NDArray[np.int64], NDArray[np.int64]]:
        """Local rows of Z, theta_x, theta_y and of every node's w and w_r (node order)."""
        d = self.dofs
        return (
            d.index(RIGID_NODE, Z),
            d.index(RIGID_NODE, THETA_X),
            d.index(RIGID_NODE, THETA_Y),
            d.indices(W),
            d.indices(W_R),
        )

    def total_deflection(
        self, x: NDArray[np.complex128] | NDArray[np.float64]
    ) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
        """Total transverse deflection and its r-slope on rings 0..n_r (eq. D.1).

        w_total(r, theta) = w + z + theta_x r sin(theta) - theta_y r cos(theta): the elastic
        deflection plus the rigid axial and tilt motion of the hub frame (the clamp ring 0
        has only the rigid part).

        Parameters
        ----------
        x : (n_dofs,) or (n_dofs, k) values of the disk's own DOFs [m, rad]; trailing axes
            are carried along (many modes at once).

        Returns
        -------
        value, slope : (n_r + 1, n_theta, ...) complex, [m] and [m/m].
        """
        x = np.asarray(x, dtype=complex)
        iz, itx, ity, iw, iwr = self._deflection_rows
        nr, nt = self.mesh.n_radial, self.mesh.n_circumferential
        tail = x.shape[1:]
        lift = (slice(None),) + (None,) * len(tail)
        angles = self.column_angles_rad
        tilt_slope = x[itx] * np.sin(angles)[lift] - x[ity] * np.cos(angles)[lift]
        radii = self.ring_radii_m[(slice(None), None) + (None,) * len(tail)]
        value = np.empty((nr + 1, nt, *tail), dtype=complex)
        value[...] = x[iz] + radii * tilt_slope[None]
        slope = np.empty_like(value)
        slope[...] = tilt_slope[None]
        value[1:] += x[iw].reshape(nr, nt, *tail)
        slope[1:] += x[iwr].reshape(nr, nt, *tail)
        return value, slope

    def total_deflection_matrix(self) -> sp.csr_matrix:
        """R (2 (n_r + 1) n_theta, n_dofs): ``total_deflection`` as one sparse matrix (eq. D.1),
        rows the value and then the r-slope at (ring, column), ring-major."""
        iz, itx, ity, iw, iwr = self._deflection_rows
        nr, nt = self.mesh.n_radial, self.mesh.n_circumferential
        ring = np.repeat(np.arange(nr + 1), nt)
        sin = np.tile(np.sin(self.column_angles_rad), nr + 1)
        cos = np.tile(np.cos(self.column_angles_rad), nr + 1)
        radius = self.ring_radii_m[ring]
        n_nodes = (nr + 1) * nt
        at = np.arange(n_nodes)
        elastic = at[nt:]
        rows = [at, at, at, elastic, n_nodes + at, n_nodes + at, n_nodes + elastic]
        cols = [
            np.full(n_nodes, iz),
            np.full(n_nodes, itx),
            np.full(n_nodes, ity),
            iw,
            np.full(n_nodes, itx),
            np.full(n_nodes, ity),
            iwr,
        ]
        vals = [np.ones(n_nodes), radius * sin, -radius * cos, np.ones(len(iw))]
        vals += [sin, -cos, np.ones(len(iwr))]
        return sp.csr_matrix(
            (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
            shape=(2 * n_nodes, self.n_dofs),
        )

    def deflection_norms(self, x: NDArray[np.complex128]) -> NDArray[np.float64]:
        """Area-weighted RMS of |total deflection| over rings and columns, per column of x.

        sqrt(sum_i w_i mean_theta |w_total(r_i, theta)|^2 / sum_i w_i), w_i the ring weights.
        """
        value, _ = self.total_deflection(x)
        weights = self.ring_area_weights_m2
        mean_sq = np.mean(value.real**2 + value.imag**2, axis=1)
        return np.sqrt(np.tensordot(weights, mean_sq, axes=(0, 0)) / weights.sum())


def _element_connectivity(mesh: DiskMesh) -> NDArray[np.int64]:
    """(n_el, 4) elastic node of each corner (eq. E.6); -1 on the clamped ring."""
    nr, nt = mesh.n_radial, mesh.n_circumferential
    ring = np.repeat(np.arange(nr), nt)
    col = np.tile(np.arange(nt), nr)
    corners = []
    for end_r, end_t in sector.ELEMENT_CORNERS:
        rr = ring + end_r
        cc = (col + end_t) % nt
        corners.append(np.where(rr == 0, -1, (rr - 1) * nt + cc))
    return np.stack(corners, axis=1)


@lru_cache(maxsize=8)
def _assembly_pattern(n_radial: int, n_circumferential: int) -> tuple[AssemblyPattern, NDArray]:
    """The assembly pattern and element DOFs of an n_r x n_theta disk mesh (rigid DOFs first,
    then 4 per elastic node; the clamped ring has none), shared by identical meshes."""
    conn = _element_connectivity(DiskMesh(n_radial, n_circumferential))
    n_dofs = len(RIGID_KINDS) + sector.N_NODE_DOFS * n_radial * n_circumferential
    edofs = np.where(
        conn[:, :, None] >= 0,
        len(RIGID_KINDS) + sector.N_NODE_DOFS * conn[:, :, None] + np.arange(sector.N_NODE_DOFS),
        -1,
    ).reshape(len(conn), sector.N_ELEMENT_DOFS)
    edofs.setflags(write=False)
    return AssemblyPattern(edofs, n_dofs), edofs


def build_disk(
    name: str,
    geometry: DiskGeometry,
    material: Material,
    mesh: DiskMesh = DiskMesh(),  # noqa: B008 - frozen, immutable default
    *,
    nonlinear: bool = True,
    angle_offset_rad: float = 0.0,
    n_gauss_radial: int = sector.DEFAULT_GAUSS_RADIAL,
    n_gauss_angular: int = sector.DEFAULT_GAUSS_ANGULAR,
) -> DiskSubstructure:
    """Build the spinning disk substructure (eqs. D.8-D.10, E.3, P.4).

    DOFs: rigid (u, v, z, theta_x, theta_y) at RIGID_NODE, then (w, w_r, w_theta, w_r_theta)
    per elastic node. With rho h = m / A:

    - M: m on u, v, z; I_d = I_p / 2 on theta_x, theta_y; int N N^T rho h on w; couplings
      M[z, w] = rho h int N^T, M[theta_x, w] = rho h int r sin(theta) N^T,
      M[theta_y, w] = -rho h int r cos(theta) N^T (eq. D.8).
    - G1: I_p [[0, 1], [-1, 0]] on (theta_x, theta_y); rho h int (N N_t^T - N_t N^T) on w;
      G1[theta_x, w] = -2 rho h int r cos(theta) N^T, G1[theta_y, w] = -2 rho h int r sin(theta)
      N^T and the skew transposes (eq. D.9).
    - K0: int B^T D2 B dA (eq. E.3b). K2: -rho h int N_t N_t^T, plus, if ``nonlinear``, the
      membrane geometric stiffness per unit Omega^2 (eqs. D.10, P.4).

    Parameters
    ----------
    name : part name.
    geometry : radii and thickness [m].
    material : E [Pa], nu, rho [kg/m^3].
    mesh : element counts and radial grading.
    nonlinear : include the centrifugal membrane stiffening (paper's "non-linear" model).
    angle_offset_rad : angle of the first node column [rad].
    n_gauss_radial, n_gauss_angular : quadrature points per element direction (eq. E.5).
    """
    nr, nt = mesh.n_radial, mesh.n_circumferential
    radii = mesh.radial_nodes_m(geometry)
    angles = angle_offset_rad + 2.0 * np.pi * np.arange(nt + 1) / nt
    width = 2.0 * np.pi / nt
    # The sectors of one ring differ only by a rotation, and no element form depends on the
    # absolute angle (eq. E.4: N, its r- and theta-derivatives and dA = r dr dtheta are
    # functions of r and theta - theta_0): one sector per ring, local angle phi = theta -
    # theta_0 in [0, 2 pi / n_theta], gives every element matrix of that ring.
    basis = sector.sector_basis(
        radii[:-1], radii[1:], np.zeros(nr), np.full(nr, width), n_gauss_radial, n_gauss_angular
    )
    rho_h = material.density_kg_m3 * geometry.thickness_m
    nu = material.poisson_ratio
    flexural = material.youngs_modulus_pa * geometry.thickness_m**3 / (12.0 * (1.0 - nu**2))
    d2 = flexural * np.array([[1.0, nu, 0.0], [nu, 1.0, 0.0], [0.0, 0.0, 0.5 * (1.0 - nu)]])

    n_nodes = nr * nt
    dofs = DofMap.build(name, n_nodes, DISK_NODAL_KINDS, rigid_kinds=RIGID_KINDS)
    n_dofs = len(dofs)
    pattern, edofs = _assembly_pattern(nr, nt)
    ring = np.repeat(np.arange(nr), nt)  # ring of element e = ring * n_theta + column
    col = np.tile(np.arange(nt), nr)

    def global_matrix(ring_matrices: NDArray[np.float64]) -> sp.csr_matrix:
        return pattern.assemble(ring_matrices[ring])

    def global_vector(element_vectors: NDArray[np.float64]) -> NDArray[np.float64]:
        keep = edofs >= 0
        return np.bincount(edofs[keep], element_vectors[keep], minlength=n_dofs).astype(float)

    # tilt couplings: int N r sin(theta) dA with theta = theta_0 + phi is
    # sin(theta_0) int N r cos(phi) + cos(theta_0) int N r sin(phi), likewise for cos(theta)
    r_q, phi = basis.radius_m, basis.angle_rad
    ones = sector.load_form(basis, np.ones_like(r_q))[ring]
    r_cos = sector.load_form(basis, r_q * np.cos(phi))[ring]
    r_sin = sector.load_form(basis, r_q * np.sin(phi))[ring]
    s0, c0 = np.sin(angles[col])[:, None], np.cos(angles[col])[:, None]
    with_sin = s0 * r_cos + c0 * r_sin  # int N r sin(theta) dA, (n_el, 16)
    with_cos = c0 * r_cos - s0 * r_sin  # int N r cos(theta) dA
    coupling = {
        Z: rho_h * global_vector(ones),
        THETA_X: rho_h * global_vector(with_sin),
        THETA_Y: -rho_h * global_vector(with_cos),
    }
    gyro_coupling = {
        THETA_X: -2.0 * rho_h * global_vector(with_cos),
        THETA_Y: -2.0 * rho_h * global_vector(with_sin),
    }
    mass_kg = rho_h * geometry.area_m2
    polar = rho_h * geometry.polar_area_moment_m4
    ix = {k: dofs.index(-1, k) for k in RIGID_KINDS}

    def rows_to_matrix(rows: dict[str, NDArray[np.float64]]) -> sp.csr_matrix:
        r, c, v = [], [], []
        for kind, vec in rows.items():
            nz = np.flatnonzero(vec)
            r.append(np.full(len(nz), ix[kind]))
            c.append(nz)
            v.append(vec[nz])
        return sp.csr_matrix(
            (np.concatenate(v), (np.concatenate(r), np.concatenate(c))), shape=(n_dofs, n_dofs)
        )

    rigid_mass = sp.csr_matrix(
        (
            [mass_kg, mass_kg, mass_kg, polar / 2, polar / 2],
            ([ix[k] for k in RIGID_KINDS], [ix[k] for k in RIGID_KINDS]),
        ),
        shape=(n_dofs, n_dofs),
    )
    mass_coupling = rows_to_matrix(coupling)
    mass = (
        rigid_mass
        + mass_coupling
        + mass_coupling.T
        + rho_h * global_matrix(sector.mass_form(basis))
    )
    tilt_gyro = sp.csr_matrix(
        ([polar, -polar], ([ix[THETA_X], ix[THETA_Y]], [ix[THETA_Y], ix[THETA_X]])),
        shape=(n_dofs, n_dofs),
    )
    gyro_rows = rows_to_matrix(gyro_coupling)
    gyro = (
        tilt_gyro
        + gyro_rows
        - gyro_rows.T
        + rho_h * global_matrix(sector.spin_gyroscopic_form(basis))
    )
    stiffness = global_matrix(sector.bending_stiffness_form(basis, d2))
    k2_elements = -rho_h * sector.spin_softening_form(basis)
    if nonlinear:
        q_r, q_t = membrane_forces(
            geometry.inner_radius_m,
            geometry.outer_radius_m,
            geometry.thickness_m,
            material.youngs_modulus_pa,
            nu,
            material.density_kg_m3,
            r_q,
        )
        k2_elements = k2_elements + sector.geometric_stiffness_form(basis, q_r, q_t)
    return DiskSubstructure(
        name=name,
        category="disk",
        dofs=dofs,
        rotating=True,
        mass=mass.tocsr(),
        damping=sp.csr_matrix((n_dofs, n_dofs)),
        gyroscopic_per_rad_s=gyro.tocsr(),
        stiffness=stiffness,
        stiffness_per_rad_s2=global_matrix(k2_elements),
        geometry=geometry,
        material=material,
        mesh=mesh,
        nonlinear=nonlinear,
        angle_offset_rad=float(angle_offset_rad),
        node_radius_m=np.repeat(radii[1:], nt),
        node_angle_rad=np.tile(angles[:-1], nr),
    )


def renamed_disk(disk: DiskSubstructure, name: str) -> DiskSubstructure:
    """A disk identical to ``disk`` (geometry, material, mesh, stiffening, angle offset) named
    ``name``: its matrices shared rather than assembled again (made read-only, so that no one
    changes one disk's through the other's), its DOFs named for it."""
    for matrix in (
        disk.mass,
        disk.damping,
        disk.gyroscopic_per_rad_s,
        disk.stiffness,
        disk.stiffness_per_rad_s2,
    ):
        for array in (matrix.data, matrix.indices, matrix.indptr):
            array.setflags(write=False)
    nt = disk.mesh.n_circumferential
    dofs = DofMap.build(name, disk.mesh.n_radial * nt, DISK_NODAL_KINDS, rigid_kinds=RIGID_KINDS)
    return replace(disk, name=name, dofs=dofs)


def check_resolves_nodal_diameters(disk: DiskSubstructure, nodal_diameters: int) -> None:
    """Raise ModelError if n_theta < 4 n (eq. E.7: coarser, the n-diameter error exceeds ~0.5 %).

    Parameters
    ----------
    disk : the disk.
    nodal_diameters : the largest n of interest [-].
    """
    n = int(nodal_diameters)
    need = max(4, MIN_ELEMENTS_PER_NODAL_DIAMETER * n)
    if disk.mesh.n_circumferential < need:
        raise ModelError(
            f"{disk.name}: n_circumferential = {disk.mesh.n_circumferential} too coarse for "
            f"{n} nodal diameters; use DiskMesh(n_circumferential>={need})"
        )
