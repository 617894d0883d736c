"""The exact resolvent P(sigma)^-1 of a model with heads, from the head-free model's harmonic
blocks (docs/heads.md, eq. H.9).

In the head-free model's harmonic coordinates y = Q^T q (eq. S.16) the pencil is
block-diagonal: single-disk blocks d (one harmonic k of one disk) and the mixed blocks s
(axial and lateral: the hub, shaft, bearings and the disks' k = 0, 1 parts). The heads act on
their point rows b = Q^T B (w_P, psi_P of each head: every harmonic of its disk) with the
small impedance F(sigma) = sigma^2 F_M + sigma F_C + F_K, the sliders condensed into it
exactly, F_eff = F_pp - F_ps F_ss^-1 F_sp (eq. H.3). So

    P = [[P_dd + b_d F b_d^T, b_d F b_s^T], [b_s F b_d^T, P_ss + b_s F b_s^T]],

and with the Schur complement on the mixed coordinates,

    A_dd^-1 = P_dd^-1 - H (I + F G)^-1 F H^T-like terms  (Woodbury; H = P_dd^-1 b_d,
              G = b_d^T H),
    S = P_ss + b_s F (I + G F)^-1 b_s^T          (the disks condensed into the points),

a solve costs the single-disk blocks' small inverses, one dense LU of S (the size of the
mixed blocks) and products with Q. Unlike a Woodbury update of the whole head-free pencil,
nothing near-singular is inverted but S itself: a hub mode the heads barely move leaves
P0(sigma) nearly singular in the hub's stiff coordinates, where cancellation would lose every
digit. Every block is solved in its Jacobi-scaled coordinates (eq. S.10).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from numpy.typing import NDArray

from spindyn.dofs import Z
from spindyn.harmonics.decomposition import HarmonicDecomposition, harmonic_transformation
from spindyn.pencil import ParametricPencil, dense
from spindyn.substructures.head import ARM_NODE, SLIDER_NODE, HeadSubstructure
from spindyn.system import SpinningSystem


@dataclass(frozen=True)
class BlockGroup:
    """Single-disk harmonic blocks of one size (eq. S.18): the distinct ones' five scaled
    matrices stacked (5, n_distinct, size, size), every block's coordinates in y
    (n_blocks, size), the distinct block it equals (twins: identical disks) and its Jacobi
    weights (n_blocks, size)."""

    matrices: NDArray[np.float64]
    rows: NDArray[np.int64]
    distinct: NDArray[np.int64]
    weights: NDArray[np.float64]


@dataclass(frozen=True)
class HeadCoupling:
    """The heads on their point values and sliders (eq. H.9): q-columns of the point rows
    ``points`` B (n, n_p), q-coordinates of the sliders (n_s,), and the heads' matrices on
    u = [B^T q; q_sliders] (F_M, F_C, F_K, (n_p + n_s) square)."""

    points: sp.csr_matrix
    sliders: NDArray[np.int64]
    mass: NDArray[np.float64]
    damping: NDArray[np.float64]
    stiffness: NDArray[np.float64]

    @property
    def n_points(self) -> int:
        return int(self.points.shape[1])

    def impedance(self, shift: complex) -> tuple[NDArray[np.complex128], ...]:
        """F_eff(sigma) on the points (sliders condensed), and F_ps, F_ss (eq. H.9)."""
        f = np.asarray(shift**2 * self.mass + shift * self.damping + self.stiffness, dtype=complex)
        n_p = self.n_points
        f_pp, f_ps, f_ss = f[:n_p, :n_p], f[:n_p, n_p:], f[n_p:, n_p:]
        if not len(self.sliders):
            return f_pp, f_ps, f_ss
        return f_pp - f_ps @ np.linalg.solve(f_ss, f[n_p:, :n_p]), f_ps, f_ss


def head_coupling(
    system: SpinningSystem, heads: list[tuple[HeadSubstructure, slice]]
) -> HeadCoupling:
    """B and F of eq. H.9 from the heads' own matrices: each head's M, C, K equal G F G^T on
    its non-arm DOFs, G = [value row, pitch row, slider] (eq. H.5), F read back by the
    pseudo-inverse (and checked)."""
    t = system.transformation.tocsr()
    point_cols: list[sp.csr_matrix] = []
    sliders: list[int] = []
    parts: list[list[NDArray[np.float64]]] = []
    order_p: list[int] = []
    order_s: list[int] = []
    at = 0
    for head, rows in heads:
        local = [head.value_row, head.pitch_row]
        if head.load.slider is not None:
            local.append(np.eye(head.n_dofs)[head.dofs.index(SLIDER_NODE, Z)])
            sliders.append(int(np.argmax(t[rows].T @ local[-1])))
        g = np.column_stack(local)
        free = np.flatnonzero(np.asarray(head.dofs.nodes) != ARM_NODE)
        g_inv = np.linalg.pinv(g[free])
        head_parts = []
        for a in (head.mass, head.damping, head.stiffness):
            a_free = a.toarray()[np.ix_(free, free)]
            f = g_inv @ a_free @ g_inv.T
            scale = float(np.abs(a_free).max(initial=0.0))
            if not np.allclose(g[free] @ f @ g[free].T, a_free, rtol=0.0, atol=1e-12 * scale):
                raise ValueError(f"{head.name}: head matrices not of the form G F G^T")
            head_parts.append(f)
        parts.append(head_parts)
        point_cols.append(sp.csr_matrix(t[rows].T @ g[:, :2]))
        order_p += [at, at + 1]
        order_s += list(range(at + 2, at + g.shape[1]))
        at += g.shape[1]
    order = np.array(order_p + order_s, dtype=np.int64)
    mats = [sla.block_diag(*[p[i] for p in parts])[np.ix_(order, order)] for i in range(3)]
    n_p = len(order_p)
    acting = sum(np.abs(m[:n_p]).sum(axis=1) for m in mats)
    keep = np.concatenate([np.flatnonzero(acting), n_p + np.arange(len(order_s))])
    mass, damping, stiffness = (m[np.ix_(keep, keep)] for m in mats)
    points = sp.hstack(point_cols, format="csr")[:, np.flatnonzero(acting)]
    return HeadCoupling(points, np.array(sliders, dtype=np.int64), mass, damping, stiffness)


@dataclass(frozen=True)
class ExactHeadOperator:
    """What ``HeadResolvent`` needs of a model, prepared once per sweep (eq. H.9).

    Attributes
    ----------
    disk_blocks : the single-disk harmonic blocks by size.
    mixed_rows : y-coordinates of the mixed (axial, lateral) blocks, in one range.
    mixed : their five scaled matrices as one block-diagonal dense array (5, m, m).
    mixed_weights : their Jacobi weights (m,).
    basis_t : Q^T (eq. S.16) on the head-free coordinates.
    mapping : the coordinate of the model of each head-free coordinate.
    points_y : b = Q^T B, the heads' point rows in y (n0, n_p), dense.
    coupling : the heads' matrices.
    scaled : the model's Jacobi-scaled pencil (eq. S.10), for the Ritz steps.
    """

    disk_blocks: list[BlockGroup]
    mixed_rows: NDArray[np.int64]
    mixed: NDArray[np.float64]
    mixed_weights: NDArray[np.float64]
    basis_t: sp.csr_matrix
    mapping: NDArray[np.int64]
    points_y: NDArray[np.float64]
    coupling: HeadCoupling
    scaled: ParametricPencil

    def at(self, n_dofs: int, spin_speed_rad_s: float, shift: complex) -> HeadResolvent:
        return HeadResolvent(self, n_dofs, spin_speed_rad_s, shift)


def exact_operator(
    system: SpinningSystem,
    free: SpinningSystem,
    mapping: NDArray[np.int64],
    heads: list[tuple[HeadSubstructure, slice]],
) -> ExactHeadOperator | None:
    """The operator of eq. H.9, or None where the head-free model has no harmonic
    decomposition (then the reduced basis alone is used)."""
    dec = harmonic_transformation(free)
    if dec is None:
        return None
    coupling = head_coupling(system, heads)
    basis_t = sp.csr_matrix(dec.basis().T)
    mixed = [b for b in dec.blocks if b.disk < 0]
    rows = np.concatenate([b.coordinates for b in mixed] + [np.zeros(0, dtype=np.int64)])
    m = len(rows)
    mats = np.zeros((5, m, m))
    at = 0
    for b in mixed:
        sl = slice(at, at + b.size)
        for i, a in enumerate(dec.blocks[b.twin].scaled.fixed_parts):
            mats[i, sl, sl] = dense(a)
        at += b.size
    weights = np.concatenate([b.weights for b in mixed] + [np.zeros(0)])
    points_y = np.asarray(basis_t @ coupling.points[mapping].toarray())
    return ExactHeadOperator(
        _disk_blocks(dec),
        rows,
        mats,
        weights,
        basis_t,
        mapping,
        points_y,
        coupling,
        system.scaled(),
    )


def _disk_blocks(dec: HarmonicDecomposition) -> list[BlockGroup]:
    """The single-disk blocks of a decomposition grouped by size."""
    by_size: dict[int, list[int]] = {}
    for twin in sorted({b.twin for b in dec.blocks if b.disk >= 0}):
        by_size.setdefault(dec.blocks[twin].size, []).append(twin)
    out = []
    for twins in by_size.values():
        mats = np.stack(
            [np.stack([dense(a) for a in dec.blocks[t].scaled.fixed_parts]) for t in twins], axis=1
        )
        members = [b for b in dec.blocks if b.twin in twins]
        rows = np.stack([b.coordinates for b in members])
        which = np.array([twins.index(b.twin) for b in members], dtype=np.int64)
        weights = np.stack([b.weights for b in members])
        out.append(BlockGroup(mats, rows, which, weights))
    return out


def _pencil(mats: NDArray[np.float64], spin_speed_rad_s: float, shift: complex) -> NDArray:
    """sigma^2 M + sigma (C + Omega G1) + K0 + Omega^2 K2 of stacked five matrices."""
    m, c, g1, k0, k2 = mats
    w = spin_speed_rad_s
    return shift**2 * m + shift * (c + w * g1) + k0 + w**2 * k2


class HeadResolvent:
    """P(sigma)^-1 of a model with heads at one speed and shift (eq. H.9)."""

    def __init__(
        self, op: ExactHeadOperator, n_dofs: int, spin_speed_rad_s: float, shift: complex
    ) -> None:
        self.op, self.n = op, n_dofs
        self.inverses = [
            np.linalg.inv(_pencil(g.matrices, spin_speed_rad_s, shift))[g.distinct]
            for g in op.disk_blocks
        ]
        self.f, self.f_ps, self.f_ss = op.coupling.impedance(shift)
        n_p = op.coupling.n_points
        mixed = np.zeros(op.points_y.shape[0], dtype=bool)
        mixed[op.mixed_rows] = True
        self.disk_mask = ~mixed
        b = op.points_y
        self.h = self._disk_solve(b)  # H = P_dd^-1 b_d
        g = b.T @ self.h  # G = b_d^T P_dd^-1 b_d
        self.inner = sla.lu_factor(np.eye(n_p) + g @ self.f, check_finite=False)  # I + G F
        self.inner_t = sla.lu_factor(np.eye(n_p) + self.f @ g, check_finite=False)  # I + F G
        b_s = b[op.mixed_rows] / op.mixed_weights[:, None]
        f_s = self.f @ sla.lu_solve(self.inner, np.eye(n_p), check_finite=False)
        schur = _pencil(op.mixed, spin_speed_rad_s, shift) + b_s @ f_s @ b_s.T
        self.schur = sla.lu_factor(schur, check_finite=False) if len(schur) else None

    def _disk_solve(self, y: NDArray) -> NDArray[np.complex128]:
        """P_dd^-1 on the single-disk coordinates of y (zero elsewhere), scaled blocks."""
        y = np.asarray(y).reshape(len(self.disk_mask), -1)
        out = np.zeros(y.shape, dtype=complex)
        for group, inverse in zip(self.op.disk_blocks, self.inverses, strict=True):
            w = group.weights[:, :, None]
            out[group.rows] = np.matmul(inverse, y[group.rows] / w) / w
        return out

    def _a_dd_solve(self, y: NDArray) -> NDArray[np.complex128]:
        """(P_dd + b_d F b_d^T)^-1 y on the single-disk coordinates (Woodbury)."""
        t = self._disk_solve(y)
        corr = sla.lu_solve(self.inner_t, self.f @ (self.op.points_y.T @ t), check_finite=False)
        return t - self.h @ corr

    def solve(self, v: NDArray) -> NDArray[np.complex128]:
        """P(sigma)^-1 v (eq. H.9) up to the decomposition's dropped coupling (one step of
        iterative refinement on the full pencil puts it back: ``refine_exactly``)."""
        op = self.op
        v = np.asarray(v, dtype=complex).reshape(self.n, -1)
        sliders = op.coupling.sliders
        v_s = v[sliders]
        v0 = v[op.mapping]
        if len(sliders):  # the sliders' rows eliminated: v0 - B F_ps F_ss^-1 v_s
            reaction = self.f_ps @ np.linalg.solve(self.f_ss, v_s)
            v0 = v0 - op.coupling.points[op.mapping] @ reaction
        y = op.basis_t @ v0
        y_d = np.where(self.disk_mask[:, None], y, 0.0)
        t_d = self._a_dd_solve(y_d)
        b = op.points_y
        z = t_d
        if self.schur is not None:
            rows, w = op.mixed_rows, op.mixed_weights[:, None]
            rhs = y[rows] - b[rows] @ (self.f @ (b.T @ t_d))
            z_s = sla.lu_solve(self.schur, rhs / w, check_finite=False) / w
            back = np.where(self.disk_mask[:, None], b @ (self.f @ (b[rows].T @ z_s)), 0.0)
            z = t_d - self._a_dd_solve(back)
            z[rows] = z_s
        out = np.zeros_like(v)
        out[op.mapping] = op.basis_t.T @ z
        if len(sliders):
            point_values = op.coupling.points.T @ out
            out[sliders] = np.linalg.solve(self.f_ss, v_s - self.f_ps.T @ point_values)
        return out
