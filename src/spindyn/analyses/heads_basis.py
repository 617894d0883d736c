"""The reduced basis of a model with heads at one speed: the head-free model's modes at that
speed and the heads' attachment modes (docs/heads.md, eq. H.7).

A head is a rank <= 4 load on a disk (eq. H.5): the loaded model's modes are combinations of
the head-free model's modes, the low ones dynamically and the rest quasi-statically. At each
speed Omega

    V(Omega) = orth_W [ A_0, A_1, ..., E,  Re X_0(Omega), Im X_0(Omega) ],

X_0(Omega) the head-free model's lowest modes at that speed (the cyclic path, which the
head-free model allows: certified, ~10 ms a speed on the paper model), A_0 = K_s^-1 B the
static responses to unit forces and pitch moments at the heads (B: the point rows, eqs.
H.1-H.2; K_s = K0 + sigma^2 M), A_{j+1} = K_s^-1 [M A_j, G1 A_j, C A_j] (second-order Krylov
vectors: the next terms of the dynamic compliance about s = 0; the G1 and C branches on the
first levels only), E the unit vectors of the heads' own coordinates (sliders); orthonormal
in the Jacobi-scaled coordinates of eq. S.10. The speed-independent part (A, E) is made once.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from spindyn.analyses.heads_resolvent import ExactHeadOperator, exact_operator
from spindyn.dofs import DofRef
from spindyn.infra.memo import remember
from spindyn.modeset import ModeSet
from spindyn.pencil import ParametricPencil, dense
from spindyn.solvers.sweep import sweep_modes
from spindyn.substructures.head import HeadSubstructure
from spindyn.synthesis import Tie, synthesize
from spindyn.system import SpinningSystem

EXTRA_FREE_MODES = 8
"""Head-free modes in the basis beyond the modes asked for."""

KRYLOV_LEVELS = 6
"""Levels of attachment vectors A_0 ... A_{L-1} (eq. H.7)..."""

BRANCH_LEVELS = 2
"""... of which the first have the gyroscopic and damping branches too."""

BASIS_TOLERANCE = 1e-12
"""Directions of the basis below this fraction of its largest singular value are dropped."""

STATIC_SHIFT_RAD_S = np.pi
"""sigma of the static operator K_s = K0 + sigma^2 M [rad/s] (regular for a free model too)."""


def head_parts(system: SpinningSystem) -> list[tuple[HeadSubstructure, slice]]:
    """The heads of ``system`` and their rows in x = T q."""
    return [
        (sub, slice(off, off + sub.n_dofs))
        for sub, off in zip(system.substructures, system.offsets, strict=True)
        if isinstance(sub, HeadSubstructure)
    ]


def head_point_rows(system: SpinningSystem) -> sp.csr_matrix:
    """B (n_q, n_b): every head's point row w_P and, where it has a pitch spring, psi_P, in the
    system's coordinates (eqs. H.1-H.2); B^T q are the heads' point values."""
    t = system.transformation.tocsr()
    cols = []
    for head, rows in head_parts(system):
        local = [head.value_row]
        if head.load.pitch_stiffness_nm_rad > 0:
            local.append(head.pitch_row)
        for row in local:
            cols.append(np.asarray(t[rows].T @ row).ravel())
    if not cols:
        return sp.csr_matrix((system.n_dofs, 0))
    return sp.csr_matrix(np.column_stack(cols))


def head_free_system(system: SpinningSystem) -> tuple[SpinningSystem, NDArray[np.int64]]:
    """The model without its heads, and the coordinate of ``system`` of each of its
    coordinates: the parts, ties and fixed DOFs read back from x = T q (eq. Y.1). Made once
    per system (its harmonic decomposition is then made once too)."""
    return remember(system.memo, "head-free system", lambda: _head_free_system(system))


def _head_free_system(system: SpinningSystem) -> tuple[SpinningSystem, NDArray[np.int64]]:
    t = system.naming.tocsr()
    keep, refs_rows = [], []
    for sub, off in zip(system.substructures, system.offsets, strict=True):
        if isinstance(sub, HeadSubstructure):
            continue
        keep.append(sub)
        refs_rows += [(sub.dofs.ref(i), off + i) for i in range(sub.n_dofs)]
    first: dict[int, DofRef] = {}
    ties, fixed = [], []
    for ref, row in refs_rows:
        start, stop = t.indptr[row], t.indptr[row + 1]
        if stop == start:
            fixed.append(ref)
            continue
        col = int(t.indices[start])
        if col in first:
            ties.append(Tie(first[col], ref))
        else:
            first[col] = ref
    free = synthesize(keep, ties, fixed)
    index = system.dof_index
    mapping = np.array([index.of(r.part, r.node, r.kind) for r in free.dofs], dtype=np.int64)
    return free, mapping


@dataclass(frozen=True)
class HeadsBasis:
    """What the reduced path keeps for a sweep (eqs. H.7-H.9).

    Attributes
    ----------
    static : (n, s) the speed-independent columns A, E, orthonormal in the scaled
        coordinates.
    weights : the Jacobi weights w of x_hat = W x (eq. S.10).
    scaled : the model's scaled pencil (projected at each speed).
    conservative : the model is conservative (eq. S.2).
    free : the head-free model, and ``mapping`` its coordinates in the model.
    n_free : head-free modes per speed.
    exact : the exact resolvent of eq. H.9 (None: the head-free model is not cyclic).
    free_rigid : the head-free model has rigid-body modes (an unsupported model).
    """

    static: NDArray[np.float64]
    weights: NDArray[np.float64]
    scaled: ParametricPencil
    conservative: bool
    free: SpinningSystem
    mapping: NDArray[np.int64]
    n_free: int
    exact: ExactHeadOperator | None
    free_rigid: bool = False

    def head_free_modes(self, spin_speeds_rad_s: list[float], n_workers: int = 1) -> list[ModeSet]:
        """The head-free model's certified modes at the speeds (one sweep of the ``auto``
        chain: the head-free model's disks are cyclic where the heads' exact resolvent
        applies)."""
        return sweep_modes(self.free, spin_speeds_rad_s, self.n_free, "auto", n_workers=n_workers)

    def at(
        self, spin_speed_rad_s: float, free_modes: ModeSet | None = None
    ) -> tuple[NDArray[np.float64], tuple[NDArray[np.float64], ...]]:
        """V(Omega) (scaled, orthonormal) and the projected scaled M, D(Omega), K(Omega)."""
        if free_modes is None:
            (free_modes,) = self.head_free_modes([spin_speed_rad_s])
        x = np.zeros((len(self.weights), free_modes.n_modes), dtype=complex)
        x[self.mapping] = free_modes.shapes
        block = np.hstack([x.real, x.imag]) * self.weights[:, None]
        block -= self.static @ (self.static.T @ block)
        block /= np.maximum(np.linalg.norm(block, axis=0), 1e-300)
        u, sv, _ = sla.svd(block, full_matrices=False, check_finite=False)
        basis = np.hstack([self.static, u[:, sv > BASIS_TOLERANCE * sv[0]]])
        pencil = self.scaled.project(basis)
        return basis, tuple(dense(a) for a in pencil.at(spin_speed_rad_s))


def build_basis(system: SpinningSystem, n_modes: int) -> HeadsBasis:
    """The speed-independent part of eq. H.7 for ``system`` and ``n_modes`` modes a speed."""
    free, mapping = head_free_system(system)
    weights = system.jacobi_weights
    static = _static_columns(system, mapping) * weights[:, None]
    static /= np.maximum(np.linalg.norm(static, axis=0), 1e-300)
    u, sv, _ = sla.svd(static, full_matrices=False, check_finite=False)
    static = u[:, sv > BASIS_TOLERANCE * sv[0]]
    exact = exact_operator(system, free, mapping, head_parts(system))
    n_free = min(int(n_modes) + EXTRA_FREE_MODES, free.n_dofs)
    model = HeadsBasis(
        static,
        weights,
        system.scaled(),
        system.is_conservative,
        free,
        mapping,
        n_free,
        exact,
    )
    (rest,) = model.head_free_modes([0.0])
    return replace(model, free_rigid=bool(rest.is_rigid_body.any()))


def _static_columns(system: SpinningSystem, mapping: NDArray[np.int64]) -> NDArray[np.float64]:
    """A_0 ... A_{L-1} and E of eq. H.7."""
    points = head_point_rows(system).toarray()
    lu = spla.splu(sp.csc_matrix(system.stiffness + STATIC_SHIFT_RAD_S**2 * system.mass))
    columns = []
    level = lu.solve(points) if points.shape[1] else points
    branches = [a for a in (system.gyroscopic_per_rad_s, system.damping) if a.nnz]
    for depth in range(KRYLOV_LEVELS):
        columns.append(level)
        nxt = [system.mass @ level]
        if depth < BRANCH_LEVELS:
            nxt += [a @ level for a in branches]
        level = lu.solve(np.hstack(nxt))
        level = level / np.maximum(np.linalg.norm(level, axis=0), 1e-300)
    own = np.setdiff1d(np.arange(system.n_dofs), mapping)
    unit = np.zeros((system.n_dofs, own.size))
    unit[own, np.arange(own.size)] = 1.0
    return np.hstack([*columns, unit])
