"""The speed-parametric quadratic pencil every solver works on (docs/theory.md, eq. S.2).

    P(lambda, Omega) = lambda^2 M + lambda D(Omega) + K(Omega),
    D(Omega) = C + Omega G1 + sum_j c_j(Omega) D_j,
    K(Omega) = K0 + Omega^2 K2 + sum_j c_j(Omega) K_j,

affine in fixed sparse matrices with scalar coefficient functions of the spin speed (the role
pyMOR's ``LincombOperator`` plays): C, G1, K0, K2 are the fixed parts of the structure, the
``speed_terms`` carry speed-dependent bearing coefficients (a table interpolated in speed).
The same type serves the assembled model (``spindyn.system.SpinningSystem`` extends it), its
Jacobi-scaled copy and its projections on a reduced basis.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import Literal

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

JACOBI_SHIFT_RAD_S = np.pi
"""sigma in the Jacobi weights w = sqrt(diag(K0) + sigma^2 diag(M)) (eq. S.10) [rad/s]."""

SYMMETRY_TOLERANCE = 1e-13
"""A matrix is symmetric (skew) if |A -/+ A^T| <= this fraction of max |A| entry by entry."""


@dataclass(frozen=True)
class SpeedTerm:
    """c(Omega) A added to D(Omega) (``role="velocity"``) or K(Omega) (``"stiffness"``).

    ``coefficient`` maps the spin speed [rad/s] to the dimensionless factor c; ``matrix`` is in
    the pencil's coordinates, in the units of a damping [N s/m] or stiffness [N/m] matrix.
    """

    matrix: sp.csr_matrix
    role: Literal["velocity", "stiffness"]
    coefficient: Callable[[float], float]


@dataclass(frozen=True, kw_only=True)
class ParametricPencil:
    """M, C, G1, K0, K2 and speed terms; ``at(Omega)`` gives (M, D, K) (eq. S.2)."""

    mass: sp.csr_matrix
    damping: sp.csr_matrix
    gyroscopic_per_rad_s: sp.csr_matrix
    stiffness: sp.csr_matrix
    stiffness_per_rad_s2: sp.csr_matrix
    speed_terms: tuple[SpeedTerm, ...] = field(default=())

    @property
    def n_dofs(self) -> int:
        return int(self.mass.shape[0])

    def _terms(self, role: str, spin_speed_rad_s: float) -> list[tuple[float, sp.csr_matrix]]:
        return [
            (float(t.coefficient(spin_speed_rad_s)), t.matrix)
            for t in self.speed_terms
            if t.role == role
        ]

    def velocity_matrix(self, spin_speed_rad_s: float) -> sp.csr_matrix:
        """D(Omega) = C + Omega G1 + sum c_j(Omega) D_j."""
        out = self.damping + spin_speed_rad_s * self.gyroscopic_per_rad_s
        for c, a in self._terms("velocity", spin_speed_rad_s):
            out = out + c * a
        return sp.csr_matrix(out)

    def stiffness_at(self, spin_speed_rad_s: float) -> sp.csr_matrix:
        """K(Omega) = K0 + Omega^2 K2 + sum c_j(Omega) K_j."""
        out = self.stiffness + spin_speed_rad_s**2 * self.stiffness_per_rad_s2
        for c, a in self._terms("stiffness", spin_speed_rad_s):
            out = out + c * a
        return sp.csr_matrix(out)

    def gyroscopic(self, spin_speed_rad_s: float) -> sp.csr_matrix:
        """G(Omega) = Omega G1."""
        return sp.csr_matrix(spin_speed_rad_s * self.gyroscopic_per_rad_s)

    def at(self, spin_speed_rad_s: float) -> tuple[sp.csr_matrix, sp.csr_matrix, sp.csr_matrix]:
        """(M, D(Omega), K(Omega)) of the pencil at Omega [rad/s] (eq. S.2)."""
        return (
            self.mass,
            self.velocity_matrix(spin_speed_rad_s),
            self.stiffness_at(spin_speed_rad_s),
        )

    def products(
        self, spin_speed_rad_s: float, x: NDArray[np.complex128], stiffness: bool = True
    ) -> tuple[NDArray[np.complex128], NDArray[np.complex128], NDArray[np.complex128]]:
        """M x, D(Omega) x and K(Omega) x from the fixed parts, without forming D and K
        (``stiffness=False``: K x is not formed and returned as an empty array)."""
        x = np.asarray(x, dtype=complex).reshape(self.n_dofs, -1)
        mass_x = real_times(self.mass, x)
        vel = spin_speed_rad_s * real_times(self.gyroscopic_per_rad_s, x)
        if self.damping.nnz:
            vel = vel + real_times(self.damping, x)
        for c, a in self._terms("velocity", spin_speed_rad_s):
            vel = vel + c * real_times(a, x)
        if not stiffness:
            return mass_x, vel, np.zeros((0, x.shape[1]), dtype=complex)
        stiff = real_times(self.stiffness, x)
        if self.stiffness_per_rad_s2.nnz:
            stiff = stiff + spin_speed_rad_s**2 * real_times(self.stiffness_per_rad_s2, x)
        for c, a in self._terms("stiffness", spin_speed_rad_s):
            stiff = stiff + c * real_times(a, x)
        return mass_x, vel, stiff

    def residual(
        self,
        spin_speed_rad_s: float,
        eigenvalues: NDArray[np.complex128],
        shapes: NDArray[np.complex128],
    ) -> NDArray[np.float64]:
        """Scaled relative residual rho = ||W^-1 P(lambda) x|| / ||W x|| of each column
        (eq. S.10)."""
        lam = np.asarray(eigenvalues, dtype=complex)
        x = np.asarray(shapes, dtype=complex).reshape(self.n_dofs, -1)
        mass_x, vel, stiff = self.products(spin_speed_rad_s, x)
        return scaled_residuals(self.jacobi_weights, lam, x, mass_x, vel, stiff)

    @cached_property
    def jacobi_weights(self) -> NDArray[np.float64]:
        """w = sqrt(|diag K0| + sigma^2 diag M), sigma = pi rad/s: the scaling that gives every
        coordinate a stiffness ~1 (eq. S.10)."""
        diag = np.abs(self.stiffness.diagonal()) + JACOBI_SHIFT_RAD_S**2 * self.mass.diagonal()
        floor = 1e-300 if not np.any(diag > 0) else 1e-30 * float(diag.max())
        return np.sqrt(np.maximum(diag, floor))

    def scaled(self) -> ParametricPencil:
        """The congruent pencil W^-1 P W^-1 in Jacobi-scaled coordinates x_hat = W x
        (eq. S.10): same eigenvalues, every diagonal stiffness ~1."""
        inv = sp.diags(1.0 / self.jacobi_weights)

        def congruent(a: sp.spmatrix) -> sp.csr_matrix:
            return sp.csr_matrix(inv @ a @ inv)

        return ParametricPencil(
            mass=congruent(self.mass),
            damping=congruent(self.damping),
            gyroscopic_per_rad_s=congruent(self.gyroscopic_per_rad_s),
            stiffness=congruent(self.stiffness),
            stiffness_per_rad_s2=congruent(self.stiffness_per_rad_s2),
            speed_terms=tuple(
                SpeedTerm(congruent(t.matrix), t.role, t.coefficient) for t in self.speed_terms
            ),
        )

    def project(self, basis: NDArray[np.float64]) -> ParametricPencil:
        """V^T P V on a real basis V (n, r): the Galerkin projection (eq. S.12), as a pencil
        of dense-in-sparse r x r matrices with the same speed dependence."""

        def projected(a: sp.spmatrix) -> sp.csr_matrix:
            return sp.csr_matrix(basis.T @ (a @ basis))

        return ParametricPencil(
            mass=projected(self.mass),
            damping=projected(self.damping),
            gyroscopic_per_rad_s=projected(self.gyroscopic_per_rad_s),
            stiffness=projected(self.stiffness),
            stiffness_per_rad_s2=projected(self.stiffness_per_rad_s2),
            speed_terms=tuple(
                SpeedTerm(projected(t.matrix), t.role, t.coefficient) for t in self.speed_terms
            ),
        )

    @property
    def is_speed_affine(self) -> bool:
        """True if the pencil has no speed terms: D = C + Omega G1, K = K0 + Omega^2 K2."""
        return not self.speed_terms

    @cached_property
    def is_conservative(self) -> bool:
        """True if D(Omega) = Omega G1 with G1 skew and K(Omega) is symmetric at every speed
        (eq. S.2): the eigenvalues of a stable model are then purely imaginary and the left
        eigenvectors equal the right ones. Damping or cross-coupled (non-symmetric) bearing
        stiffness make the pencil non-conservative."""
        if self.damping.nnz and np.any(self.damping.data):
            return False
        if any(t.role == "velocity" for t in self.speed_terms):
            return False
        checks = [
            (self.stiffness, 1.0),
            (self.stiffness_per_rad_s2, 1.0),
            (self.gyroscopic_per_rad_s, -1.0),
        ] + [(t.matrix, 1.0) for t in self.speed_terms]
        return all(is_symmetric(a, sign) for a, sign in checks)

    @cached_property
    def _absolute_fixed(self) -> tuple[sp.csr_matrix, ...]:
        """|M|, |C|, |G1|, |K0|, |K2| entry by entry (cached once)."""
        return tuple(
            sp.csr_matrix(abs(a))
            for a in (
                self.mass,
                self.damping,
                self.gyroscopic_per_rad_s,
                self.stiffness,
                self.stiffness_per_rad_s2,
            )
        )

    def absolute_products(
        self, spin_speed_rad_s: float, abs_x: NDArray[np.float64], abs_lambda: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """(|lambda|^2 |M| + |lambda| |D| + |K|) |x| column by column, with each fixed part
        and speed term taken entry-wise on its own (eq. S.28), without forming |D| or |K|."""
        a_m, a_c, a_g, a_k0, a_k2 = self._absolute_fixed
        om = abs(spin_speed_rad_s)
        out = abs_lambda**2 * (a_m @ abs_x) + a_k0 @ abs_x
        d_x = a_c @ abs_x if a_c.nnz else 0.0
        if a_g.nnz:
            d_x = d_x + om * (a_g @ abs_x)
        if a_k2.nnz:
            out = out + om**2 * (a_k2 @ abs_x)
        for c, a in self._terms("velocity", spin_speed_rad_s):
            d_x = d_x + abs(c) * (abs(a) @ abs_x)
        for c, a in self._terms("stiffness", spin_speed_rad_s):
            out = out + abs(c) * (abs(a) @ abs_x)
        return np.asarray(out + abs_lambda * d_x)

    def rounding_forms(
        self,
        spin_speed_rad_s: float,
        shapes: NDArray[np.complex128],
        left_shapes: NDArray[np.complex128],
        abs_lambda: NDArray[np.float64],
    ) -> NDArray[np.float64]:
        """|y|^T (|lambda|^2 |M| + |lambda| |D| + |K|) |x| per column: the numerator of the
        rounding part of the eigenvalue error bound (eq. S.28)."""
        scale = self.absolute_products(spin_speed_rad_s, np.abs(shapes), abs_lambda)
        return np.asarray(np.einsum("ij,ij->j", np.abs(left_shapes), scale))


def is_symmetric(matrix: sp.spmatrix, sign: float = 1.0) -> bool:
    """A = sign A^T to ``SYMMETRY_TOLERANCE`` (sign -1: skew)."""
    if matrix.nnz == 0:
        return True
    diff = sp.coo_matrix(matrix - sign * matrix.T)
    top = float(abs(matrix).max())
    return not diff.nnz or float(np.abs(diff.data).max(initial=0.0)) <= SYMMETRY_TOLERANCE * top


def real_times(mat: sp.spmatrix, x: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """mat @ x for a real sparse mat and complex x, as one real product on the interleaved
    (Re, Im) columns of x viewed as floats (no copies)."""
    if np.iscomplexobj(mat.data):
        return np.asarray(mat @ x)
    pairs = np.ascontiguousarray(x, dtype=np.complex128).view(np.float64)
    return np.ascontiguousarray(mat @ pairs).view(np.complex128)


def scaled_residuals(
    weights: NDArray[np.float64],
    eigenvalues: NDArray[np.complex128],
    x: NDArray[np.complex128],
    mass_x: NDArray[np.complex128],
    velocity_x: NDArray[np.complex128],
    stiffness_x: NDArray[np.complex128],
) -> NDArray[np.float64]:
    """rho = ||W^-1 (lambda^2 M x + lambda D x + K x)|| / ||W x|| per column (eq. S.10)."""
    r = mass_x * eigenvalues**2 + velocity_x * eigenvalues + stiffness_x
    numerator = np.linalg.norm(r / weights[:, None], axis=0)
    denominator = np.linalg.norm(x * weights[:, None], axis=0)
    return np.where(denominator > 0, numerator / np.where(denominator > 0, denominator, 1.0), 0.0)
