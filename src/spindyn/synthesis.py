"""Substructure synthesis by geometric compatibility (docs/theory.md, section Y).

Every substructure keeps its own DOFs. Interface compatibility (a disk's rigid-body
motion equals the spindle's motion at the clamp, eqs. 54-55 of the paper), rigid
attachments and fixed DOFs are all one sparse transformation x = T q from the
independent coordinates q to the stacked substructure DOFs x; the system matrices are
M = T^T M_s T and likewise for C, G1, K0, K2 (eq. Y.2). A free beam is assembled in its
floating frame, T = T0 S, its stiffness on its deformation alone (eq. Y.3).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray
from scipy.sparse.csgraph import connected_components

from spindyn.dofs import INTERFACE_KINDS, DofRef, DofSequence
from spindyn.floating_frame import by_part, floating_frames, frame_shift
from spindyn.infra.errors import ModelError
from spindyn.pencil import SpeedTerm
from spindyn.substructures.base import Substructure, Tie, tie_nodes
from spindyn.substructures.disk import RIGID_KINDS, DiskSubstructure
from spindyn.system import SpinningSystem

__all__ = [
    "Congruence",
    "Tie",
    "compatibility_transformation",
    "congruence",
    "fix_node",
    "synthesize",
    "tie_nodes",
]


def fix_node(part: str, node: int, kinds: Iterable[str] = INTERFACE_KINDS) -> list[DofRef]:
    """References of DOFs ``kinds`` of ``part[node]`` to be fixed to zero."""
    return [DofRef(part, node, k) for k in kinds]


def synthesize(
    substructures: Sequence[Substructure],
    ties: Iterable[Tie] = (),
    fixed: Iterable[DofRef] = (),
    *,
    ignore_missing_fixed: bool = False,
) -> SpinningSystem:
    """Assemble the global system from substructures, ties and fixed DOFs.

    DOFs joined by ties form one coordinate (union-find); a coordinate with any fixed DOF is
    removed. The remaining coordinates, in order of first appearance, are q.
    """
    names = [s.name for s in substructures]
    if len(set(names)) != len(names):
        dup = sorted({n for n in names if names.count(n) > 1})
        raise ModelError(f"part names must be unique; repeated: {dup}")
    offsets = np.cumsum([0] + [s.n_dofs for s in substructures])
    locate = _DofLocator(substructures, offsets)
    pairs = np.array([(locate(t.a), locate(t.b)) for t in ties], dtype=np.int64).reshape(-1, 2)
    fixed_local = np.array(
        [locate(r) for r in fixed if not (ignore_missing_fixed and not locate.has(r))],
        dtype=np.int64,
    )
    transformation = compatibility_transformation(int(offsets[-1]), pairs, fixed_local)
    # the representative of coordinate j: the lowest DOF with a one in column j
    representatives = np.flatnonzero(np.diff(transformation.indptr))[
        np.unique(transformation.indices, return_index=True)[1]
    ]

    sizes = [s.n_dofs for s in substructures]
    reduce_blocks = Congruence(transformation, sizes)
    frames = floating_frames(substructures, offsets, transformation)
    framed = {f.part for f in frames}
    shift = frame_shift(frames, transformation.shape[1])
    if shift is not None:
        moved = np.flatnonzero(np.diff(shift.indptr))
        shift_rows = sp.csr_matrix(shift[moved])

    def in_frames(a: sp.csr_matrix) -> sp.csr_matrix:
        """S^T A S with S = I + E (eq. Y.3): E's rows are the framed beams' deformation
        coordinates ``moved`` alone, so only A's rows and columns there take part."""
        if shift is None or a.nnz == 0:
            return a
        a = sp.csr_matrix(a)
        a_e = sp.csr_matrix(a[:, moved] @ shift_rows)
        e_a = sp.csr_matrix(shift_rows.T @ a[moved])
        return _canonical_block(a + (a_e + e_a + shift_rows.T @ a_e[moved]))

    def reduce(field_name: str) -> sp.csr_matrix:
        if field_name != "stiffness" or not framed:
            return in_frames(reduce_blocks([getattr(s, field_name) for s in substructures]))
        zero = [sp.csr_matrix((n, n)) for n in sizes]
        rest = [zero[i] if s.name in framed else s.stiffness for i, s in enumerate(substructures)]
        own = [
            f.deformation_stiffness if f is not None else zero[i]
            for i, f in enumerate(by_part(substructures, frames))
        ]
        return _canonical_block(in_frames(reduce_blocks(rest)) + reduce_blocks(own))

    def reduce_term(offset: int, term: SpeedTerm) -> SpeedTerm:
        rows = transformation[offset : offset + term.matrix.shape[0]].tocsr()
        return SpeedTerm(in_frames(congruence(rows, [term.matrix])), term.role, term.coefficient)

    values = (
        transformation if shift is None else sp.csr_matrix(transformation + transformation @ shift)
    )
    return SpinningSystem(
        mass=reduce("mass"),
        damping=reduce("damping"),
        gyroscopic_per_rad_s=reduce("gyroscopic_per_rad_s"),
        stiffness=reduce("stiffness"),
        stiffness_per_rad_s2=reduce("stiffness_per_rad_s2"),
        speed_terms=tuple(
            reduce_term(int(off), term)
            for sub, off in zip(substructures, offsets[:-1], strict=True)
            for term in sub.speed_terms
        ),
        transformation=values,
        ties=transformation,
        substructures=tuple(substructures),
        offsets=tuple(int(o) for o in offsets[:-1]),
        dofs=DofSequence(tuple(s.dofs for s in substructures), offsets, representatives),
    )


class _DofLocator:
    """Index in the stacked x = [x_1; x_2; ...] of a named substructure DOF (eq. Y.1)."""

    def __init__(self, substructures: Sequence[Substructure], offsets: NDArray[np.int64]):
        self._names = [s.name for s in substructures]
        self._parts = {s.name: (s, int(o)) for s, o in zip(substructures, offsets, strict=False)}

    def has(self, ref: DofRef) -> bool:
        return ref.part in self._parts and (ref.node, ref.kind) in self._parts[ref.part][0].dofs

    def __call__(self, ref: DofRef) -> int:
        if ref.part not in self._parts:
            raise ModelError(f"{ref}: no part named {ref.part!r} (parts: {self._names})")
        sub, offset = self._parts[ref.part]
        return offset + sub.dofs.index(ref.node, ref.kind)


def compatibility_transformation(
    n_local: int, ties: NDArray[np.int64], fixed: NDArray[np.int64]
) -> sp.csr_matrix:
    """T of x = T q (eq. Y.1) from tied pairs (k, 2) and fixed DOFs of the stacked x.

    The classes of DOFs joined by ties are the connected components of the tie graph; each
    class is represented by its lowest DOF, a class with a fixed DOF is removed, and the
    remaining classes in order of their representative are the columns of T (ones in the rows
    of the members).
    """
    representative = np.arange(n_local)
    if len(ties):
        tied, pair = np.unique(ties, return_inverse=True)
        pair = pair.reshape(-1, 2)
        graph = sp.coo_matrix(
            (np.ones(len(pair)), (pair[:, 0], pair[:, 1])), shape=(len(tied), len(tied))
        )
        n_classes, label = connected_components(graph, directed=False)
        lowest = np.full(n_classes, n_local)
        np.minimum.at(lowest, label, tied)  # ``tied`` is ascending: lowest member per class
        representative[tied] = lowest[label]
    removed = np.zeros(n_local, dtype=bool)
    removed[representative[fixed]] = True
    free = ~removed[representative]
    is_column = free & (representative == np.arange(n_local))
    column_of = np.cumsum(is_column) - 1
    index_dtype = np.int32 if n_local < 2**31 else np.int64
    return sp.csr_matrix(
        (
            np.ones(int(free.sum())),
            column_of[representative[free]].astype(index_dtype),
            np.concatenate([[0], np.cumsum(free)]).astype(index_dtype),
        ),
        shape=(n_local, int(is_column.sum())),
    )


def congruence(transformation: sp.spmatrix, blocks: Sequence[sp.spmatrix]) -> sp.csr_matrix:
    """T^T blockdiag(A_1, A_2, ...) T (eq. Y.2), exact for any T (see ``Congruence``)."""
    return Congruence(transformation, [b.shape[0] for b in blocks])(blocks)


class Congruence:
    """A -> T^T blockdiag(A_1, A_2, ...) T (eq. Y.2) for one T and block sizes, prepared once
    for the five matrices of a synthesis.

    When every row of T has at most one entry (x_i = t_i q_j: ties, fixed DOFs, scaled
    attachments), the product is a move of entries: entry (i, k) of A_s goes to
    (j(i), j(k)) times t_i t_k. A row of A_s whose DOF is alone in its coordinate (and whose
    part has no two DOFs in one coordinate) is, remapped, that coordinate's row: those rows
    are moved as they are, in order (``_Move``); the rows of shared coordinates are summed
    and inserted between them. Otherwise the two sparse products are formed.
    """

    def __init__(self, transformation: sp.spmatrix, sizes: Sequence[int]) -> None:
        t = sp.csr_matrix(transformation, copy=True)
        t.sum_duplicates()
        self.transformation = t
        self.n = int(t.shape[1])
        self.general = bool(np.any(np.diff(t.indptr) > 1))
        if self.general:
            return
        has = np.diff(t.indptr) > 0
        self.coordinate = np.full(t.shape[0], -1, dtype=t.indices.dtype)
        self.coordinate[has] = t.indices
        self.coefficient = np.zeros(t.shape[0])
        self.coefficient[has] = t.data
        self.unit = bool(np.all(t.data == 1.0))
        members = np.bincount(t.indices, minlength=self.n)
        alone = has & (members[np.maximum(self.coordinate, 0)] == 1)
        offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
        self.moves = [
            _Move.plan(self, int(lo), int(hi), alone[lo:hi])
            for lo, hi in zip(offsets[:-1], offsets[1:], strict=True)
        ]
        own = np.concatenate([m.lo + m.own for m in self.moves] + [np.zeros(0, dtype=np.int64)])
        # moved rows keep their order: their coordinates must increase along x
        self.ordered = bool(np.all(np.diff(self.coordinate[own]) > 0))
        self.own_coordinates = self.coordinate[own]

    def __call__(self, blocks: Sequence[sp.spmatrix]) -> sp.csr_matrix:
        n = self.n
        if all(b.nnz == 0 for b in blocks):
            return sp.csr_matrix((n, n))
        blocks = [_canonical_block(b) for b in blocks]
        if self.general:
            t = self.transformation
            return sp.csr_matrix(t.T @ sp.block_diag(blocks, format="csr") @ t)
        if not self.ordered:
            return self._summed(blocks, [np.arange(m.size) for m in self.moves])
        moved = [m(self, b) for m, b in zip(self.moves, blocks, strict=True)]
        count = np.zeros(n, dtype=np.int64)
        count[self.own_coordinates] = np.concatenate([k for _, _, k in moved] + [count[:0]])
        cols = np.concatenate([c for c, _, _ in moved])
        vals = np.concatenate([v for _, v, _ in moved])
        start = np.concatenate([[0], np.cumsum(count)])
        summed = self._summed(blocks, [m.shared for m in self.moves])
        return _merged(cols, vals, start, summed)

    def _summed(self, blocks: Sequence[sp.csr_matrix], rows: Sequence[NDArray]) -> sp.csr_matrix:
        """Rows ``rows[s]`` of every block moved to their coordinates and summed: t_i A_ik t_k
        into (j(i), j(k)) (eq. Y.2)."""
        r, c, v = [np.zeros(0, dtype=np.int64)], [np.zeros(0, dtype=np.int64)], [np.zeros(0)]
        for move, block, picked in zip(self.moves, blocks, rows, strict=True):
            if not len(picked):
                continue
            part = block[picked].tocoo()
            i, k = move.lo + picked[part.row], move.lo + part.col
            keep = (self.coordinate[i] >= 0) & (self.coordinate[k] >= 0)
            i, k = i[keep], k[keep]
            r.append(self.coordinate[i])
            c.append(self.coordinate[k])
            v.append(part.data[keep] * self.coefficient[i] * self.coefficient[k])
        n = self.n
        out = sp.coo_matrix(
            (np.concatenate(v), (np.concatenate(r), np.concatenate(c))), shape=(n, n)
        ).tocsr()
        out.sum_duplicates()
        out.eliminate_zeros()
        return out


@dataclass(frozen=True)
class _Move:
    """The rows of one block A_s that are moved as they are (``own``, local indices) and those
    of shared coordinates (``shared``); ``head``: entries in local columns below it may be out
    of coordinate order in a row, those from it on are in order and after them."""

    lo: int
    size: int
    own: NDArray[np.int64]
    shared: NDArray[np.int64]
    head: int
    drops: bool
    """Some of the block's columns are fixed DOFs."""

    @classmethod
    def plan(cls, whole: Congruence, lo: int, hi: int, alone: NDArray[np.bool_]) -> _Move:
        coordinate = whole.coordinate[lo:hi]
        free = coordinate >= 0
        order = coordinate[free]
        if len(np.unique(order)) < len(order):
            alone = np.zeros_like(alone)  # two of its DOFs share a coordinate
        return cls(
            lo=lo,
            size=hi - lo,
            own=np.flatnonzero(alone),
            shared=np.flatnonzero(~alone & free),
            head=_ordered_from(coordinate),
            drops=not bool(free.all()),
        )

    def __call__(
        self, whole: Congruence, block: sp.csr_matrix
    ) -> tuple[NDArray, NDArray[np.float64], NDArray[np.int64]]:
        """Coordinates (columns, T's index type), values and per-row counts of the moved rows,
        in order."""
        if not len(self.own):
            return np.zeros(0, dtype=whole.coordinate.dtype), np.zeros(0), np.zeros(0, np.int64)
        own = self.own
        if own[-1] - own[0] + 1 == len(own):  # a range of rows: no copy of the pattern
            lo, hi = block.indptr[own[0]], block.indptr[own[-1] + 1]
            local, vals, indptr = block.indices[lo:hi], block.data[lo:hi], block.indptr[own[0] :]
            indptr = indptr[: len(own) + 1] - lo
        else:
            rows = block[own]
            local, vals, indptr = rows.indices, rows.data, rows.indptr
        coordinate = whole.coordinate[self.lo : self.lo + self.size]
        cols = coordinate[local]
        if not whole.unit:
            t = whole.coefficient[self.lo : self.lo + self.size]
            vals = vals * np.repeat(t[own], np.diff(indptr)) * t[local]
        if self.drops:
            keep = cols >= 0
            indptr = np.concatenate([[0], np.cumsum(keep)])[indptr]
            local, cols, vals = local[keep], cols[keep], vals[keep]
        if self.head:
            cols, vals = _sort_heads(cols, vals, indptr, local < self.head, whole.n)
        return cols, vals, np.diff(indptr)


def _ordered_from(coordinate: NDArray[np.int64]) -> int:
    """The first local column h such that the free columns from h on have increasing
    coordinates, all above those of the free columns before h (0: the block's columns are in
    coordinate order)."""
    position = np.flatnonzero(coordinate >= 0)
    order = coordinate[position]
    if len(order) < 2:
        return 0
    breaks = np.flatnonzero(np.diff(order) <= 0)
    if not len(breaks):
        return 0
    first = int(breaks[-1]) + 1
    top = order[:first].max()
    first += int(np.searchsorted(order[first:], top, side="right"))
    return int(position[first]) if first < len(position) else len(coordinate)


def _sort_heads(
    cols: NDArray[np.int64],
    vals: NDArray[np.float64],
    indptr: NDArray[np.int64],
    head: NDArray[np.bool_],
    n: int,
) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """Sort each row's leading entries (``head``, the first of every row) by coordinate."""
    where = np.flatnonzero(head)
    if not len(where):
        return cols, vals
    per_row = np.diff(np.concatenate([[0], np.cumsum(head)])[indptr])
    heads = sp.csr_matrix(
        (vals[where], cols[where], np.concatenate([[0], np.cumsum(per_row)])),
        shape=(len(per_row), n),
    )
    heads.has_sorted_indices = False
    heads.sort_indices()
    cols, vals = cols.copy(), vals.copy()
    cols[where], vals[where] = heads.indices, heads.data
    return cols, vals


def _merged(
    cols: NDArray[np.int64],
    vals: NDArray[np.float64],
    start: NDArray[np.int64],
    summed: sp.csr_matrix,
) -> sp.csr_matrix:
    """The moved rows (row j at ``start[j]:start[j + 1]``) with the summed rows inserted:
    the system matrix, exact zeros removed (as a sparse product leaves them)."""
    n = summed.shape[0]
    if summed.nnz:
        rows = np.flatnonzero(np.diff(summed.indptr))  # the shared coordinates: few
        cols = _interleaved(cols, summed.indices.astype(cols.dtype), start[rows], summed, rows)
        vals = _interleaved(vals, summed.data, start[rows], summed, rows)
        start = start + summed.indptr
    out = sp.csr_matrix((vals, cols, start), shape=(n, n))
    out.eliminate_zeros()
    return out


def _interleaved(
    moved: NDArray, inserted: NDArray, at: NDArray, summed: sp.csr_matrix, rows: NDArray
) -> NDArray:
    """``moved`` with row ``rows[r]`` of ``summed`` (its part of ``inserted``) put at ``at[r]``."""
    pieces = np.split(moved, at)
    extra = np.split(inserted, summed.indptr[rows[1:]])
    out = [pieces[0]]
    for piece, row in zip(pieces[1:], extra, strict=True):
        out += [row, piece]
    return np.concatenate(out)


def _canonical_block(block: sp.spmatrix) -> sp.csr_matrix:
    out = sp.csr_matrix(block)
    if not out.has_canonical_format:
        out = out.copy()
        out.sum_duplicates()
    return out


def disk_only_system(disks: Sequence[DiskSubstructure]) -> SpinningSystem:
    """Disks clamped to a fixed, non-moving hub: every rigid DOF fixed (paper Fig. 8(a))."""
    fixed = [ref for d in disks for ref in fix_node(d.name, -1, RIGID_KINDS)]
    return synthesize(list(disks), ties=(), fixed=fixed)
