"""The same model with one beam in floating-frame coordinates, and its lowest modes by a dense
solve: a second implementation, from the parts and their ties alone, of what spindyn's
synthesis does for a free beam (eq. Y.3), with its own eigensolver. Nothing here imports
spindyn's solvers or its synthesis.

q = S p: the beam's reference node keeps its four lateral coordinates, which now carry the rigid
motion a = (u, v, theta_x, theta_y) of the whole beam; every other node's coordinates carry its
deformation d from that motion,

    u_i = d + u_r + (z_i - z_r) theta_y_r,   v_i = d + v_r - (z_i - z_r) theta_x_r,
    theta_i = d + theta_r.

The beam's stiffness does no work in a rigid motion (K_b R = 0), so in p it acts on d alone: its
share of K is K_b with the reference node's rows and columns removed, placed as it is, and
never summed with the parts that carry the rigid motion. Every other part is assembled from its
own matrices and transformed by S. The eigenvalues come from the inverted companion form
(mu = 1 / lambda) of the Jacobi-scaled pencil, whose largest |mu|, the lowest modes, a dense
eigensolver returns to working accuracy relative to themselves.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

LATERAL = ("u", "v", "theta_x", "theta_y")


def _ties(system) -> sp.csr_matrix:
    """x = T0 q: the compatibility of the parts alone (the system's ``ties``)."""
    return system.transformation if system.ties is None else system.ties


def _coordinate(system, part: str, node: int, kind: str) -> int:
    sub, rows = system.part(part)
    row = _ties(system)[rows.start + sub.dofs.index(node, kind)]
    assert row.nnz == 1 and row.data[0] == 1.0
    return int(row.indices[0])


def _frame(system, beam_name: str, reference_node: int) -> sp.csr_matrix:
    beam, _ = system.part(beam_name)
    z = beam.node_z_m
    ref = {k: _coordinate(system, beam_name, reference_node, k) for k in LATERAL}
    assert min(ref.values()) >= 0, "the reference node must be free"
    n = _ties(system).shape[1]
    rows, cols, vals = list(range(n)), list(range(n)), [1.0] * n
    for node in range(beam.n_nodes):
        if node == reference_node:
            continue
        arm = float(z[node] - z[reference_node])
        own = {k: _coordinate(system, beam_name, node, k) for k in LATERAL}
        for kind, target, factor in (
            ("u", "u", 1.0),
            ("u", "theta_y", arm),
            ("v", "v", 1.0),
            ("v", "theta_x", -arm),
            ("theta_x", "theta_x", 1.0),
            ("theta_y", "theta_y", 1.0),
        ):
            assert own[kind] >= 0, "every node of the beam must be free"
            rows.append(own[kind])
            cols.append(ref[target])
            vals.append(factor)
    return sp.csr_matrix((vals, (rows, cols)), shape=(n, n))


def free_beams(system) -> list[str]:
    """The beams that float: every lateral DOF in a coordinate of its own (no clamp, no two
    DOFs in one coordinate, none shared with another beam)."""
    ties = _ties(system).tocsr()
    owner: dict[int, list[str]] = {}
    lateral: dict[str, list[int]] = {}
    for sub, off in zip(system.substructures, system.offsets, strict=True):
        if not hasattr(sub, "node_z_m"):
            continue
        cols = []
        for i in range(sub.n_dofs):
            if sub.dofs.kinds[i] not in LATERAL:
                continue
            row = ties[off + i]
            cols.append(int(row.indices[0]) if row.nnz == 1 else -1)
        lateral[sub.name] = cols
        for c in cols:
            owner.setdefault(c, []).append(sub.name)
    return [
        name
        for name, cols in lateral.items()
        if min(cols) >= 0 and len(set(cols)) == len(cols) and all(len(owner[c]) == 1 for c in cols)
    ]


def frame_matrix(system) -> sp.csr_matrix:
    """S of q_nodal = S q over every free beam (module doc; each touches its own coordinates)."""
    n = _ties(system).shape[1]
    s = sp.identity(n, format="csr")
    for name in free_beams(system):
        s = s + _frame(system, name, 0) - sp.identity(n, format="csr")
    return sp.csr_matrix(s)


def floating_frame_pencil(system, beam_name: str, spin_speed_rad_s: float, reference_node: int = 0):
    """(M, D, K) at one speed in the coordinates p of the module doc, and S (q = S p)."""
    s = _frame(system, beam_name, reference_node)
    ties = _ties(system)
    n = ties.shape[1]
    mass, damping, stiffness = (sp.csr_matrix((n, n)) for _ in range(3))
    for sub, off in zip(system.substructures, system.offsets, strict=True):
        t = ties[off : off + sub.n_dofs].tocsr()
        k_s = sub.stiffness + spin_speed_rad_s**2 * sub.stiffness_per_rad_s2
        d_s = sub.damping + spin_speed_rad_s * sub.gyroscopic_per_rad_s
        for term in sub.speed_terms:
            c = float(term.coefficient(spin_speed_rad_s))
            if term.role == "stiffness":
                k_s = k_s + c * term.matrix
            else:
                d_s = d_s + c * term.matrix
        mass = mass + s.T @ (t.T @ sub.mass @ t) @ s
        damping = damping + s.T @ (t.T @ d_s @ t) @ s
        if sub.name == beam_name:
            keep = np.ones(sub.n_dofs)
            keep[sub.dofs.indices(kind=LATERAL, node=reference_node)] = 0.0
            mask = sp.diags(keep)
            stiffness = stiffness + t.T @ (mask @ sub.stiffness @ mask) @ t
            assert spin_speed_rad_s == 0 or not sub.stiffness_per_rad_s2.nnz
        else:
            stiffness = stiffness + s.T @ (t.T @ k_s @ t) @ s
    return mass.toarray(), damping.toarray(), stiffness.toarray(), s


def floating_frame_eigenvalues(system, beam_name: str, spin_speed_rad_s: float) -> np.ndarray:
    """Eigenvalues lambda (Im > 0, ascending in Im) of the pencil of ``floating_frame_pencil``."""
    m, d, k, _ = floating_frame_pencil(system, beam_name, spin_speed_rad_s)
    w = 1.0 / np.sqrt(np.abs(np.diag(k)) + np.pi**2 * np.diag(m))
    m, d, k = (w[:, None] * a * w[None, :] for a in (m, d, k))
    n = len(w)
    lu = sla.lu_factor(k)
    companion = np.block(
        [[np.zeros((n, n)), np.eye(n)], [-sla.lu_solve(lu, m), -sla.lu_solve(lu, d)]]
    )
    mu = sla.eigvals(companion)
    lam = 1.0 / mu[np.abs(mu) > 0]
    lam = lam[lam.imag > 0]
    return lam[np.argsort(lam.imag)]
