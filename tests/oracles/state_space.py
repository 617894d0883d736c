"""Dense QZ on the state-space pencil: an oracle independent of spindyn's own solvers."""

import numpy as np
import scipy.linalg as sla


def state_space_modes(system, spin_speed_rad_s):
    """Eigenvalues (Im > 0, finite, ascending) and q-shapes of M q'' + D q' + K q = 0 by QZ,
    on the pencil scaled by w = sqrt(|diag K| + diag M) (a diagonal congruence: same
    eigenvalues, backward errors relative to the scaled entries)."""
    n = system.n_dofs
    m = system.mass.toarray()
    d = system.velocity_matrix(spin_speed_rad_s).toarray()
    k = system.stiffness_at(spin_speed_rad_s).toarray()
    s = 1.0 / np.sqrt(np.abs(np.diag(k)) + np.diag(m))
    m, d, k = (s[:, None] * a * s[None, :] for a in (m, d, k))
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-k, -d]])
    b = sla.block_diag(np.eye(n), m)
    lam, z = sla.eig(a, b)
    keep = np.flatnonzero((lam.imag > 0) & np.isfinite(lam))
    keep = keep[np.argsort(lam.imag[keep])]
    return lam[keep], s[:, None] * z[:n, keep]
