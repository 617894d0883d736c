"""A free beam in its floating frame (docs/theory.md, eq. Y.3): the coordinates of its first
node carry the beam's rigid motion, those of every other node its deformation from it, so that
its stiffness acts on the deformation alone (``spindyn.synthesis`` assembles with it)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from spindyn.dofs import LATERAL_KINDS
from spindyn.substructures.base import Substructure
from spindyn.substructures.beam import BeamSubstructure


@dataclass(frozen=True)
class FloatingFrame:
    """A free beam in floating-frame coordinates (docs/theory.md, eq. Y.3): its first node's
    lateral coordinates carry the beam's rigid motion, every other node's its deformation
    from it.

    part : the beam. arms_m : (n_nodes,) each node's distance from the first [m], the sum of
    the element lengths. coordinates : (n_nodes, 4) the coordinates of (u, v, theta_x,
    theta_y) at every node. deformation_stiffness : the beam's K0 with the first node's
    lateral rows and columns removed, the beam's stiffness in these coordinates (K0 R = 0).
    """

    part: str
    arms_m: NDArray[np.float64]
    coordinates: NDArray[np.int64]
    deformation_stiffness: sp.csr_matrix


def floating_frames(
    substructures: Sequence[Substructure], offsets: NDArray[np.int64], ties: sp.csr_matrix
) -> list[FloatingFrame]:
    """The beams that float (eq. Y.3): every lateral DOF free, in a coordinate of its own
    that no other beam's DOF shares (a beam clamped or tied to another beam keeps its
    coordinates)."""
    t = sp.csr_matrix(ties)
    count = np.diff(t.indptr)
    coordinate = np.full(t.shape[0], -1, dtype=np.int64)
    coordinate[count == 1] = t.indices[t.indptr[:-1][count == 1]]
    beam_rows = [
        (sub, int(off) + np.arange(sub.n_dofs))
        for sub, off in zip(substructures, offsets, strict=False)
        if isinstance(sub, BeamSubstructure)
    ]
    frames = []
    for sub, rows in beam_rows:
        lateral = rows[np.isin(np.asarray(sub.dofs.kinds), LATERAL_KINDS)]
        mine = coordinate[lateral]
        others = np.concatenate(
            [coordinate[r] for s, r in beam_rows if s is not sub] + [np.zeros(0, np.int64)]
        )
        if np.any(mine < 0) or len(np.unique(mine)) < len(mine) or np.isin(mine, others).any():
            continue
        coords = np.array(
            [
                [coordinate[rows[sub.dofs.index(node, k)]] for k in LATERAL_KINDS]
                for node in range(sub.n_nodes)
            ]
        )
        keep = np.ones(sub.n_dofs)
        keep[sub.dofs.indices(kind=LATERAL_KINDS, node=0)] = 0.0
        mask = sp.diags(keep)
        frames.append(
            FloatingFrame(
                part=sub.name,
                arms_m=np.concatenate([[0.0], np.cumsum(np.diff(sub.node_z_m))]),
                coordinates=coords,
                deformation_stiffness=sp.csr_matrix(mask @ sub.stiffness @ mask),
            )
        )
    return frames


def frame_shift(frames: Sequence[FloatingFrame], n: int) -> sp.csr_matrix | None:
    """E of S = I + E (eq. Y.3): at node i of a framed beam, u_i = d + u_0 + a_i theta_y0,
    v_i = d + v_0 - a_i theta_x0, theta_i = d + theta_0 (a_i its arm); None without frames."""
    if not frames:
        return None
    rows, cols, vals = [], [], []
    u, v, tx, ty = range(4)
    for f in frames:
        first = f.coordinates[0]
        for node in range(1, len(f.arms_m)):
            own, arm = f.coordinates[node], float(f.arms_m[node])
            for kind, target, factor in (
                (u, u, 1.0),
                (u, ty, arm),
                (v, v, 1.0),
                (v, tx, -arm),
                (tx, tx, 1.0),
                (ty, ty, 1.0),
            ):
                rows.append(own[kind])
                cols.append(first[target])
                vals.append(factor)
    return sp.csr_matrix((vals, (rows, cols)), shape=(n, n))


def by_part(
    substructures: Sequence[Substructure], frames: Sequence[FloatingFrame]
) -> list[FloatingFrame | None]:
    """Each substructure's frame, None where it has none."""
    found = {f.part: f for f in frames}
    return [found.get(s.name) for s in substructures]
