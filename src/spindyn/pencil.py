"""The speed-parametric quadratic pencil: the one operator every solver works on
(docs/theory.md, eq. S.2).

    P(lambda, Omega) = lambda^2 M + lambda D(Omega) + K(Omega),
    D(Omega) = C + Omega G1 + sum_j c_j(Omega) D_j,
    K(Omega) = K0 + Omega^2 K2 + sum_j c_j(Omega) K_j,

affine in fixed matrices with scalar coefficient functions of the spin speed (the role pyMOR's
``LincombOperator`` plays): C, G1, K0, K2 are the fixed parts of the structure, the
``speed_terms`` carry speed-dependent bearing coefficients (a table interpolated in speed).

Every form a solver path works on is this type transformed: its Jacobi-scaled copy
(``scaled``, eq. S.10), its Galerkin projection on a basis (``project``, eq. S.12), one harmonic
block of it (eq. S.18) or the complex whirl half of an isotropic block (``whirl_half``,
eq. S.21). A transformed pencil keeps the map back, x = ``basis`` y, to the coordinates of the
pencil it came from. The matrices of an assembled pencil are sparse (CSR); those of a
projected or half pencil are dense arrays.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any, Literal

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import ArrayLike, NDArray

JACOBI_SHIFT_RAD_S = np.pi
"""sigma in the Jacobi weights w = sqrt(|diag K0| + sigma^2 diag M) (eq. S.10) [rad/s]."""

JACOBI_FLOOR = 1e-30
"""No squared Jacobi weight below this fraction of the largest (eq. S.10)."""

SYMMETRY_TOLERANCE = 1e-13
"""A matrix is symmetric (skew) if |A -/+ A^T| <= this fraction of max |A| entry by entry."""

COMMUTATION_TOLERANCE = 1e-12
"""A pencil commutes with a quarter turn J (eq. S.21) if J A J^T = A to this fraction of
max |A| for each of its five matrices."""

Matrix = Any
"""A pencil matrix: ``scipy.sparse`` CSR or a dense (m, m) array."""

FIXED_PARTS: tuple[str, ...] = (
    "mass",
    "damping",
    "gyroscopic_per_rad_s",
    "stiffness",
    "stiffness_per_rad_s2",
)
"""The names of the fixed matrices M, C, G1, K0, K2, in this order."""


@dataclass(frozen=True)
class SpeedTerm:
    """c(Omega) A added to D(Omega) (``role="velocity"``) or K(Omega) (``"stiffness"``).

    ``coefficient`` maps the spin speed [rad/s] to the dimensionless factor c; ``matrix`` is in
    the pencil's coordinates, in the units of a damping [N s/m] or stiffness [N/m] matrix.
    """

    matrix: Matrix
    role: Literal["velocity", "stiffness"]
    coefficient: Callable[[float], float]


def dense(a: Matrix) -> NDArray[Any]:
    """A pencil matrix as a dense array."""
    return a.toarray() if sp.issparse(a) else np.asarray(a)


def jacobi_weights(
    stiffness_diagonal: NDArray[Any], mass_diagonal: NDArray[Any]
) -> NDArray[np.float64]:
    """w = sqrt(|diag K| + sigma^2 diag M), sigma = pi rad/s: the scaling that gives every
    coordinate a stiffness ~1 (eq. S.10), at least 1e-30 of the largest squared."""
    diag = _weight_squares(stiffness_diagonal, mass_diagonal)
    floor = 1e-300 if not np.any(diag > 0) else JACOBI_FLOOR * float(diag.max())
    return np.sqrt(np.maximum(diag, floor))


def jacobi_span(
    stiffness_diagonal: NDArray[Any], mass_diagonal: NDArray[Any]
) -> tuple[float, int, int]:
    """max / min of the positive squared Jacobi weights (eq. S.10), and the coordinates of the
    largest and the smallest: above 1 / JACOBI_FLOOR the floor replaces some coordinate's own
    weight, and its stiffness and mass are lost below the others' rounding."""
    diag = _weight_squares(stiffness_diagonal, mass_diagonal)
    positive = np.flatnonzero(diag > 0)
    if not positive.size:
        return 1.0, 0, 0
    top = int(positive[np.argmax(diag[positive])])
    low = int(positive[np.argmin(diag[positive])])
    return float(diag[top] / diag[low]), top, low


def _weight_squares(
    stiffness_diagonal: NDArray[Any], mass_diagonal: NDArray[Any]
) -> NDArray[np.float64]:
    return np.asarray(
        np.abs(np.real(stiffness_diagonal)) + JACOBI_SHIFT_RAD_S**2 * np.real(mass_diagonal)
    )


def _finite(a: Matrix) -> bool:
    return bool(np.all(np.isfinite(a.data if sp.issparse(a) else a)))


def _is_zero(a: Matrix) -> bool:
    return (a.nnz == 0 or not np.any(a.data)) if sp.issparse(a) else not np.any(a)


@dataclass(frozen=True, kw_only=True)
class ParametricPencil:
    """M, C, G1, K0, K2 and speed terms; ``at(Omega)`` gives (M, D, K) (eq. S.2).

    ``basis``: x = basis @ y maps this pencil's coordinates y back to those of the pencil it
    was derived from (None for an assembled pencil).
    """

    mass: Matrix
    damping: Matrix
    gyroscopic_per_rad_s: Matrix
    stiffness: Matrix
    stiffness_per_rad_s2: Matrix
    speed_terms: tuple[SpeedTerm, ...] = field(default=())
    basis: Matrix = field(default=None, repr=False)

    @property
    def n_dofs(self) -> int:
        return int(self.mass.shape[-1])

    @property
    def fixed_parts(self) -> tuple[Matrix, ...]:
        """(M, C, G1, K0, K2), in ``FIXED_PARTS`` order."""
        return tuple(getattr(self, name) for name in FIXED_PARTS)

    def _terms(self, role: str, spin_speed_rad_s: float) -> list[tuple[float, Matrix]]:
        return [
            (float(t.coefficient(spin_speed_rad_s)), t.matrix)
            for t in self.speed_terms
            if t.role == role
        ]

    def velocity_matrix(self, spin_speed_rad_s: float) -> Matrix:
        """D(Omega) = C + Omega G1 + sum c_j(Omega) D_j."""
        out = self.damping + spin_speed_rad_s * self.gyroscopic_per_rad_s
        for c, a in self._terms("velocity", spin_speed_rad_s):
            out = out + c * a
        return sp.csr_matrix(out) if sp.issparse(out) else out

    def stiffness_at(self, spin_speed_rad_s: float) -> Matrix:
        """K(Omega) = K0 + Omega^2 K2 + sum c_j(Omega) K_j."""
        out = self.stiffness + spin_speed_rad_s**2 * self.stiffness_per_rad_s2
        for c, a in self._terms("stiffness", spin_speed_rad_s):
            out = out + c * a
        return sp.csr_matrix(out) if sp.issparse(out) else out

    def gyroscopic(self, spin_speed_rad_s: float) -> Matrix:
        """G(Omega) = Omega G1."""
        return spin_speed_rad_s * self.gyroscopic_per_rad_s

    def at(self, spin_speed_rad_s: float) -> tuple[Matrix, Matrix, Matrix]:
        """(M, D(Omega), K(Omega)) of the pencil at Omega [rad/s] (eq. S.2)."""
        return (
            self.mass,
            self.velocity_matrix(spin_speed_rad_s),
            self.stiffness_at(spin_speed_rad_s),
        )

    def is_finite_at(self, spin_speed_rad_s: float) -> bool:
        """Whether every entry of M, D(Omega) and K(Omega) is finite (nothing else may reach
        LAPACK)."""
        return all(_finite(a) for a in self.at(spin_speed_rad_s))

    @cached_property
    def parts_are_finite(self) -> bool:
        """Whether every entry of every fixed part and speed-term matrix is finite."""
        return all(_finite(a) for a in self.matrices)

    def coefficients_are_finite_at(self, spin_speed_rad_s: float) -> bool:
        """Whether every speed term's coefficient c_j(Omega) is finite."""
        return all(np.isfinite(t.coefficient(spin_speed_rad_s)) for t in self.speed_terms)

    def products(
        self, spin_speed_rad_s: float, x: NDArray[np.complex128], stiffness: bool = True
    ) -> tuple[NDArray[np.complex128], NDArray[np.complex128], NDArray[np.complex128]]:
        """M x, D(Omega) x and K(Omega) x from the fixed parts, without forming D and K
        (``stiffness=False``: K x is not formed and returned as an empty array)."""
        x = np.asarray(x, dtype=complex).reshape(self.n_dofs, -1)
        mass_x = real_times(self.mass, x)
        vel = spin_speed_rad_s * real_times(self.gyroscopic_per_rad_s, x)
        if not _is_zero(self.damping):
            vel = vel + real_times(self.damping, x)
        for c, a in self._terms("velocity", spin_speed_rad_s):
            vel = vel + c * real_times(a, x)
        if not stiffness:
            return mass_x, vel, np.zeros((0, x.shape[1]), dtype=complex)
        stiff = real_times(self.stiffness, x)
        if not _is_zero(self.stiffness_per_rad_s2):
            stiff = stiff + spin_speed_rad_s**2 * real_times(self.stiffness_per_rad_s2, x)
        for c, a in self._terms("stiffness", spin_speed_rad_s):
            stiff = stiff + c * real_times(a, x)
        return mass_x, vel, stiff

    def residual(
        self, spin_speed_rad_s: float, eigenvalues: ArrayLike, shapes: ArrayLike
    ) -> NDArray[np.float64]:
        """Scaled relative residual rho = ||W^-1 P(lambda) x|| / ||W x|| of each column
        (eq. S.10): the one residual of the solver layer."""
        lam = np.asarray(eigenvalues, dtype=complex)
        x = np.asarray(shapes, dtype=complex).reshape(self.n_dofs, -1)
        mass_x, vel, stiff = self.products(spin_speed_rad_s, x)
        return scaled_residuals(self.jacobi_weights, lam, x, mass_x, vel, stiff)

    @cached_property
    def jacobi_weights(self) -> NDArray[np.float64]:
        """The Jacobi weights of K0 and M (``jacobi_weights``, eq. S.10)."""
        return jacobi_weights(self.stiffness.diagonal(), self.mass.diagonal())

    @cached_property
    def jacobi_span(self) -> tuple[float, int, int]:
        """The span of the Jacobi weights of K0 and M and where it lies (``jacobi_span``)."""
        return jacobi_span(self.stiffness.diagonal(), self.mass.diagonal())

    def map(self, f: Callable[[Matrix], Matrix], basis: Matrix = None) -> ParametricPencil:
        """The pencil of f(A) for every matrix A of this one (fixed parts and speed terms), the
        same speed dependence, with the map back ``basis``."""
        return ParametricPencil(
            **{name: f(getattr(self, name)) for name in FIXED_PARTS},
            speed_terms=tuple(replace(t, matrix=f(t.matrix)) for t in self.speed_terms),
            basis=basis,
        )

    @property
    def matrices(self) -> tuple[Matrix, ...]:
        """Every matrix: M, C, G1, K0, K2, then each speed term's."""
        return (*self.fixed_parts, *(t.matrix for t in self.speed_terms))

    def scaled(self) -> ParametricPencil:
        """The congruent pencil W^-1 P W^-1 in Jacobi-scaled coordinates x_hat = W x
        (eq. S.10): same eigenvalues, every diagonal stiffness ~1; x = ``basis`` x_hat
        (made once)."""
        return self._scaled

    @cached_property
    def _scaled(self) -> ParametricPencil:
        inv = 1.0 / self.jacobi_weights
        scale = sp.diags(inv)

        def congruent(a: Matrix) -> Matrix:
            if sp.issparse(a):
                return sp.csr_matrix(scale @ a @ scale)
            return inv[:, None] * np.asarray(a) * inv[None, :]

        return self.map(congruent, basis=scale)

    def project(self, basis: NDArray[Any]) -> ParametricPencil:
        """V^H P V on a basis V (n, r), real or complex: the Galerkin projection (eq. S.12), a
        pencil of dense r x r matrices with the same speed dependence and x = V y."""
        v_h = basis.conj().T

        def projected(a: Matrix) -> NDArray[Any]:
            return dense(v_h @ (a @ basis))

        return self.map(projected, basis=basis)

    def whirl_half(
        self, first: NDArray[np.int64], second: NDArray[np.int64], family: NDArray[np.int64]
    ) -> ParametricPencil | None:
        """The complex half of the pencil if it commutes with a quarter turn about the spin
        axis (eq. S.21), else None: P^H P P with P = (e_a - i s e_b)/sqrt 2 on the pairs
        (a, b) = (``first``, ``second``) covering every coordinate once; ``family`` of each pair
        (0: u-v, 1: tilts, 2: disk cos-sin), whose relative signs s are found by trying the
        four combinations. A mode of the half at omega > 0 is x = P y, one at omega < 0 the
        backward whirl conj(P y) at -omega."""
        m = self.n_dofs
        if 2 * len(first) != m or len(np.unique(np.concatenate([first, second]))) != m:
            return None
        every = (*self.fixed_parts, *(term.matrix for term in self.speed_terms))
        mats = [sp.csr_matrix(a) for a in every]
        for s_tilt in (1.0, -1.0):
            for s_disk in (1.0, -1.0):
                sign = np.array([1.0, s_tilt, s_disk])[family]
                # J is a signed permutation: J A J^T is sparse, as A is
                turn = sp.csr_matrix(
                    (
                        np.concatenate([sign, -sign]),
                        (np.concatenate([second, first]), np.concatenate([first, second])),
                    ),
                    shape=(m, m),
                )
                if all(_commutes(turn, a) for a in mats):
                    cols = np.arange(len(first))
                    rows = np.concatenate([first, second])
                    values = np.concatenate([np.ones(len(first)), -1j * sign]) / np.sqrt(2.0)
                    half = sp.csc_matrix((values, (rows, np.tile(cols, 2))), shape=(m, len(cols)))
                    out = self.project(half)
                    return replace(out, basis=half.toarray())
        return None

    def half_coordinates(self, shapes: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """The coordinates y of shapes of the pencil this whirl half came from (eq. S.21): x =
        P y (forward) or conj(P y) (backward), P = ``basis``. Since P^T P = 0, P^H x vanishes
        for a backward shape and P^H conj(x) for a forward one."""
        forward = self.basis.conj().T @ shapes
        backward = self.basis.conj().T @ shapes.conj()
        pick = np.linalg.norm(forward, axis=0) >= np.linalg.norm(backward, axis=0)
        return np.where(pick[None, :], forward, backward)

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
        if not _is_zero(self.damping):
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
    def _absolute_fixed(self) -> tuple[Matrix, ...]:
        """|M|, |C|, |G1|, |K0|, |K2| entry by entry (cached once)."""
        return tuple(
            sp.csr_matrix(abs(a)) if sp.issparse(a) else np.abs(a) for a in self.fixed_parts
        )

    def absolute_products(
        self, spin_speed_rad_s: float, abs_x: NDArray[np.float64], abs_lambda: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """(|lambda|^2 |M| + |lambda| |D| + |K|) |x| column by column, with each fixed part
        and speed term taken entry-wise on its own (eq. S.28), without forming |D| or |K|."""
        a_m, a_c, a_g, a_k0, a_k2 = self._absolute_fixed
        om = abs(spin_speed_rad_s)
        out = abs_lambda**2 * (a_m @ abs_x) + a_k0 @ abs_x
        d_x = a_c @ abs_x if not _is_zero(a_c) else 0.0
        if not _is_zero(a_g):
            d_x = d_x + om * (a_g @ abs_x)
        if not _is_zero(a_k2):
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

    def left_eigenvectors(
        self, spin_speed_rad_s: float, eigenvalues: ArrayLike, shapes: ArrayLike
    ) -> NDArray[np.complex128]:
        """Left eigenvectors y_k, y^H P(lambda_k) = 0, scaled to y^H (2 lambda M + D) x = 1
        (eqs. X.3, S.29), by two steps of inverse iteration on P(lambda_k)^H from a shifted
        start (the LU of the nearly singular P^H amplifies the null direction by ~1/eps). M, D
        and K are laid on one sparsity pattern once, so that each mode's P(lambda) is a sum of
        three vectors."""
        mass, damping, stiffness = self.at(spin_speed_rad_s)
        lam = np.asarray(eigenvalues, dtype=complex)
        x = np.asarray(shapes, dtype=complex)
        n = x.shape[0]
        pattern = sp.csc_matrix(abs(mass) + abs(damping) + abs(stiffness) + sp.identity(n))
        pattern.sort_indices()
        m, d, k, eye = (_on_pattern(pattern, a) for a in (mass, damping, stiffness, sp.identity(n)))
        top_m, top_k = float(np.abs(m).max(initial=0.0)), float(np.abs(k).max(initial=0.0))
        rng = np.random.default_rng(0)
        out = np.empty_like(x)
        for j, l in enumerate(lam):
            shift = 1e-10 * (abs(l) ** 2 * top_m + top_k)
            values = l**2 * m + l * d + k + shift * eye
            lu = spla.splu(
                sp.csc_matrix((values, pattern.indices, pattern.indptr), shape=(n, n)),
                permc_spec="MMD_AT_PLUS_A",  # a (nearly) symmetric pattern: less fill than COLAMD
            )
            y = rng.standard_normal(n) + 0j
            for _ in range(2):
                y = lu.solve(y, trans="H")
                y = y / np.linalg.norm(y)
            scale = np.conj(y) @ (2 * l * (mass @ x[:, j]) + damping @ x[:, j])
            out[:, j] = y / np.conj(scale)
        return out


def _on_pattern(pattern: sp.csc_matrix, a: Any) -> NDArray[np.float64]:
    """The entries of ``a`` at the positions of ``pattern``'s stored entries (sorted CSC)."""
    n = pattern.shape[0]
    columns = np.repeat(np.arange(n), np.diff(pattern.indptr))
    keys = columns * n + pattern.indices
    a = sp.coo_matrix(a)
    out = np.zeros(len(keys), dtype=np.result_type(a.dtype, float))
    np.add.at(out, np.searchsorted(keys, a.col.astype(np.int64) * n + a.row), a.data)
    return out


def _commutes(turn: sp.csr_matrix, a: sp.csr_matrix) -> bool:
    """J A J^T = A to ``COMMUTATION_TOLERANCE`` of max |A|."""
    if a.nnz == 0:
        return True
    diff = (turn @ a @ turn.T - a).tocoo()
    top = float(abs(a).max())
    return float(np.abs(diff.data).max(initial=0.0)) <= COMMUTATION_TOLERANCE * top


def is_symmetric(matrix: Matrix, sign: float = 1.0) -> bool:
    """A = sign A^T to ``SYMMETRY_TOLERANCE`` (sign -1: skew)."""
    if not sp.issparse(matrix):
        a = np.asarray(matrix)
        top = float(np.abs(a).max(initial=0.0))
        return float(np.abs(a - sign * a.T).max(initial=0.0)) <= SYMMETRY_TOLERANCE * top
    if matrix.nnz == 0:
        return True
    diff = sp.coo_matrix(matrix - sign * matrix.T)
    top = float(abs(matrix).max())
    return not diff.nnz or float(np.abs(diff.data).max(initial=0.0)) <= SYMMETRY_TOLERANCE * top


def real_times(mat: Matrix, x: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """mat @ x for a real mat and complex x, as one real product on the interleaved
    (Re, Im) columns of x viewed as floats (no copies)."""
    values = mat.data if sp.issparse(mat) else mat
    if np.iscomplexobj(values):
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
