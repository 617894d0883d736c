"""The assembled speed-parametric system M q'' + D(Omega) q' + K(Omega) q = 0 of a model, with
the way back from the global coordinates q to every part."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from spindyn.dofs import DofRef, GlobalDofIndex
from spindyn.infra.errors import SolverError
from spindyn.infra.units import rad_s_to_rpm
from spindyn.pencil import JACOBI_FLOOR, ParametricPencil
from spindyn.substructures.base import Substructure


@dataclass(frozen=True, kw_only=True)
class SpinningSystem(ParametricPencil):
    """Global matrices in the independent coordinates q, and the way back to every part.

    The pencil (M, C, G1, K0, K2, speed terms) is ``ParametricPencil``'s (eq. S.2);
    ``transformation`` T maps q to the stacked substructure DOFs x = T q (docs/theory.md,
    eqs. Y.1, Y.3): T = T0 S, T0 the ties and S a free beam's floating frame;
    ``offsets[i]`` is the first row of substructure i in x.
    """

    transformation: sp.csr_matrix
    ties: sp.csr_matrix | None = None
    """The compatibility part T0 of T = T0 S (eq. Y.3): ones where a substructure DOF names a
    coordinate (a free beam's are its deformation, its first node's its rigid motion); None
    if T = T0. ``dof_index``, ``dof_coordinates`` and ``coordinate`` read it."""
    substructures: tuple[Substructure, ...]
    offsets: tuple[int, ...]
    dofs: Sequence[DofRef]
    """A representative substructure DOF for each global coordinate."""
    memo: dict[object, object] = field(default_factory=dict, compare=False, repr=False)
    """What solvers make from the system on first use (``spindyn.infra.memo.remember``): its
    harmonic decomposition."""

    @property
    def naming(self) -> sp.csr_matrix:
        """T0: which coordinate each substructure DOF names (``ties``, else T)."""
        return self.transformation if self.ties is None else self.ties

    @cached_property
    def dof_index(self) -> GlobalDofIndex:
        """The coordinates by name (``dof_index.of(part, node, kind)``), every substructure
        DOF answering with the coordinate it is tied to."""
        t = self.naming.tocoo()
        every = []
        for sub, off in zip(self.substructures, self.offsets, strict=True):
            rows = (t.row >= off) & (t.row < off + sub.n_dofs)
            every += [
                (sub.dofs.ref(int(r - off)), int(c))
                for r, c in zip(t.row[rows], t.col[rows], strict=True)
            ]
        return GlobalDofIndex.build(self.dofs, every)

    @cached_property
    def dof_coordinates(self) -> NDArray[np.int64]:
        """For every stacked substructure DOF x_i (eq. Y.1) the coordinate j it names (row i
        of T0 is e_j^T: x_i = q_j, or for a framed beam's node, q_j its deformation there, eq.
        Y.3), -1 if x_i is fixed or a combination."""
        t = self.naming.tocsr()
        single = np.diff(t.indptr) == 1
        out = np.full(t.shape[0], -1, dtype=np.int64)
        first = t.indptr[:-1][single]
        unit = t.data[first] == 1.0
        out[np.flatnonzero(single)[unit]] = t.indices[first[unit]]
        return out

    def coordinate(self, part: str, node: int, kind: str) -> int:
        """The coordinate of ``part[node].kind`` (``dof_coordinates``); -1 if that DOF is fixed
        or does not exist."""
        for sub, off in zip(self.substructures, self.offsets, strict=True):
            if sub.name == part:
                if (node, kind) not in sub.dofs:
                    return -1
                return int(self.dof_coordinates[off + sub.dofs.index(node, kind)])
        return -1

    def part(self, name: str) -> tuple[Substructure, slice]:
        """The substructure called ``name`` and its rows in x = T q."""
        for sub, off in zip(self.substructures, self.offsets, strict=True):
            if sub.name == name:
                return sub, slice(off, off + sub.n_dofs)
        raise KeyError(f"no part named {name!r}; parts are {[s.name for s in self.substructures]}")

    @cached_property
    def _part_transformations(self) -> dict[str, sp.csr_matrix]:
        """T_s, the rows of T belonging to each part (x_s = T_s q)."""
        return {
            sub.name: self.transformation[off : off + sub.n_dofs].tocsr()
            for sub, off in zip(self.substructures, self.offsets, strict=True)
        }

    def expand(self, q: NDArray[np.complex128] | NDArray[np.float64], name: str) -> NDArray:
        """Substructure ``name``'s own DOF values for global coordinates q (vector or columns)."""
        if name not in self._part_transformations:
            self.part(name)  # raises the KeyError naming the parts
        return self._part_transformations[name] @ q

    def check_solvable(self, spin_speeds_rad_s: Sequence[float]) -> None:
        """Raise SolverError unless nothing non-finite reaches a numerical library and the
        model's dynamic range fits double precision: the speeds [rad/s], the matrices, the
        speed terms' coefficients at every speed, the Jacobi span (eq. S.10) and the pencil
        at the ends of the range."""
        speeds = list(spin_speeds_rad_s)
        if not all(math.isfinite(w) for w in speeds):
            raise SolverError("spin speeds must be finite")
        if not self.parts_are_finite:
            raise SolverError(
                "the model's matrices hold a non-finite entry (an input too large or too small "
                "for double precision?)"
            )
        bad = next((w for w in speeds if not self.coefficients_are_finite_at(w)), None)
        if bad is not None:
            raise SolverError(f"a bearing coefficient is not finite at {rad_s_to_rpm(bad):.6g} rpm")
        span, top, low = self.jacobi_span
        if span > 1.0 / JACOBI_FLOOR:
            where = f"{rad_s_to_rpm(min(speeds)):.6g} ... {rad_s_to_rpm(max(speeds)):.6g} rpm"
            raise SolverError(
                f"no solver path can solve the modes at {where}: the diagonal stiffness and mass "
                f"of '{self.dofs[top]}' are {span:.1g} times those of '{self.dofs[low]}' "
                f"(> {1 / JACOBI_FLOOR:g}), more than double precision holds in one model; fix: "
                "make the stiff part less stiff (E x 1e4 of its support's is rigid enough) or the "
                "heavy part lighter"
            )
        for w in sorted({min(speeds), max(speeds)}) if speeds else []:
            if not self.is_finite_at(w):
                raise SolverError(
                    f"the model's matrices hold a non-finite entry at {rad_s_to_rpm(w):.6g} rpm "
                    "(an input too large or too small for double precision?)"
                )

    def stiffest_part(
        self, spin_speed_rad_s: float, eigenvalue: complex, shape: NDArray[np.complex128]
    ) -> tuple[str, float]:
        """The part whose entries |x_s|^T |K_s(Omega)| |x_s| are the largest for the mode
        (eigenvalue, shape), and how many times the mode's own stiffness |x^H K x| they are:
        the ratio that the rounding eps multiplies in the bound of eq. S.28."""
        mass_x, _, stiff_x = self.products(spin_speed_rad_s, shape)
        own = abs(np.vdot(shape, stiff_x)) or abs(np.vdot(shape, mass_x)) * abs(eigenvalue) ** 2
        best, name = 0.0, ""
        for sub in self.substructures:
            x_s = np.abs(self.expand(shape, sub.name)).ravel()
            k_s = abs(sub.stiffness) + spin_speed_rad_s**2 * abs(sub.stiffness_per_rad_s2)
            value = float(x_s @ (k_s @ x_s))
            if value > best:
                best, name = value, sub.name
        return name, best / own
