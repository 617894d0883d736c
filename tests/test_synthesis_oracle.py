"""Synthesis against a straightforward reference construction (eqs. Y.1-Y.2): T from a plain
union-find over the ties, the matrices as T^T blockdiag(A_s) T, on models with ties, rigid
attachments and fixed DOFs; and the congruence T^T A T for transformations that are not
plain selections (scaled rows, shared coordinates within a part, unordered or combined
columns)."""

import numpy as np
import pytest
import scipy.sparse as sp

from factories import HDD_EXAMPLE, point_rotor
from oracles.floating_frame import frame_matrix, free_beams
from spindyn.dofs import RIGID_NODE, DofRef
from spindyn.model import load_model
from spindyn.synthesis import congruence, fix_node, synthesize, tie_nodes

FIELDS = ("mass", "damping", "gyroscopic_per_rad_s", "stiffness", "stiffness_per_rad_s2")


def reference_transformation(substructures, ties, fixed):
    """T of eq. Y.1 the obvious way: union-find in Python, lowest DOF represents its class."""
    offsets = np.cumsum([0] + [s.n_dofs for s in substructures])
    where = {s.name: (s, int(o)) for s, o in zip(substructures, offsets, strict=False)}

    def local(ref):
        sub, off = where[ref.part]
        return off + sub.dofs.index(ref.node, ref.kind)

    parent = list(range(int(offsets[-1])))

    def find(i):
        while parent[i] != i:
            i = parent[i]
        return i

    for tie in ties:
        a, b = find(local(tie.a)), find(local(tie.b))
        parent[max(a, b)] = min(a, b)
    dead = {find(local(r)) for r in fixed}
    roots = [find(i) for i in range(len(parent))]
    columns = {r: j for j, r in enumerate(sorted({r for r in roots if r not in dead}))}
    t = np.zeros((len(parent), len(columns)))
    for i, r in enumerate(roots):
        if r in columns:
            t[i, columns[r]] = 1.0
    return t, [r for r in sorted(columns)]


def assert_matches_reference(substructures, ties, fixed):
    """T0 of eq. Y.1 as the reference builds it, T = T0 S with every free beam's floating
    frame (eq. Y.3, tests/oracles/floating_frame.py), the matrices T^T blockdiag(A_s) T."""
    system = synthesize(substructures, ties, fixed)
    t0, representatives = reference_transformation(substructures, ties, fixed)
    np.testing.assert_array_equal(system.naming.toarray(), t0)
    t = t0 @ frame_matrix(system).toarray()
    np.testing.assert_allclose(system.transformation.toarray(), t, rtol=1e-14, atol=1e-18)
    for name in FIELDS:
        stacked = sp.block_diag([getattr(s, name) for s in substructures]).toarray()
        expected = t.T @ stacked @ t
        got = getattr(system, name)
        assert got.has_canonical_format
        top = max(np.abs(expected).max(), 1e-300)
        np.testing.assert_allclose(got.toarray(), expected, rtol=0, atol=1e-14 * top)
    refs = [r for s in substructures for r in (s.dofs.ref(i) for i in range(s.n_dofs))]
    assert list(system.dofs) == [refs[i] for i in representatives]
    assert [system.dofs[j] for j in range(system.n_dofs)] == list(system.dofs)
    return system


def test_example_model_matches_the_reference_construction():
    """The HDD example (coarse disks): disks and rigid parts tied to the hub, bearings tied
    to hub and shaft, shaft ends and a bearing side fixed."""
    model = load_model(HDD_EXAMPLE)
    parts = model.build_parts()
    assert parts.ties and parts.fixed
    system = assert_matches_reference(parts.substructures, parts.ties, parts.fixed)
    assert free_beams(system) == ["hub"]
    for ref in list(system.dofs)[::17]:
        assert system.coordinate(ref.part, ref.node, ref.kind) == system.dof_index.of(
            ref.part, ref.node, ref.kind
        )


def test_chains_of_ties_within_and_across_parts_and_fixed_classes():
    """Ties that chain three parts, tie two DOFs of one part together, and a fixed DOF whose
    class spans parts: every member of that class leaves."""
    a, b, c = point_rotor("a"), point_rotor("b", mass_kg=2.0), point_rotor("c", mass_kg=3.0)
    ties = (
        tie_nodes("c", RIGID_NODE, "b", RIGID_NODE, ["u", "theta_x"])
        + tie_nodes("b", RIGID_NODE, "a", RIGID_NODE, ["u"])
        + tie_nodes("a", RIGID_NODE, "a", RIGID_NODE, ["v"], ["theta_y"])
        + tie_nodes("c", RIGID_NODE, "a", RIGID_NODE, ["z"])
    )
    fixed = fix_node("b", RIGID_NODE, ["theta_x"]) + [DofRef("c", RIGID_NODE, "v")]
    assert_matches_reference([a, b, c], ties, fixed)


def random_blocks(rng, sizes, density=0.5):
    return [sp.random(n, n, density=density, random_state=rng, format="csr") for n in sizes]


@pytest.mark.parametrize("case", ["selection", "scaled", "unordered", "combined"])
def test_congruence_equals_the_sparse_products(case):
    rng = np.random.default_rng(7)
    sizes = (6, 9, 4)
    n_local = sum(sizes)
    blocks = random_blocks(rng, sizes)
    columns = rng.integers(-1, 11, size=n_local)  # -1: fixed; repeats: shared coordinates
    columns[[0, 3, 7]] = [2, 2, 2]  # a class within the first part and across parts
    if case == "unordered":
        columns = np.where(columns >= 0, 10 - columns, -1)
    rows = np.flatnonzero(columns >= 0)
    values = (
        np.ones(len(rows)) if case in ("selection", "unordered") else rng.normal(size=len(rows))
    )
    t = sp.csr_matrix((values, (rows, columns[rows])), shape=(n_local, 11))
    if case == "combined":
        t = sp.csr_matrix(t + sp.csr_matrix(([0.5], ([1], [4])), shape=t.shape))
    dense = t.toarray()
    expected = dense.T @ sp.block_diag(blocks).toarray() @ dense
    got = congruence(t, blocks)
    np.testing.assert_allclose(got.toarray(), expected, rtol=0, atol=1e-14 * np.abs(expected).max())
