"""The harmonic decomposition's blocks against their direct per-block construction: the
block matrices are Q^T A Q restricted to the block's coordinates, the Jacobi weights and
scaled matrices W^-1 A W^-1 of eq. S.10, and the conservative flag is pencil.is_symmetric of
the block's own K0, K2 (symmetric) and G1 (skew) with no damping."""

import numpy as np
import scipy.sparse as sp

from factories import HDD_EXAMPLE
from spindyn.harmonics.decomposition import harmonic_transformation
from spindyn.model import load_model
from spindyn.pencil import JACOBI_SHIFT_RAD_S as DEFAULT_SHIFT_RAD_S
from spindyn.pencil import is_symmetric

FIELDS = ("mass", "damping", "gyroscopic_per_rad_s", "stiffness", "stiffness_per_rad_s2")


def test_blocks_equal_the_direct_construction():
    system = load_model(HDD_EXAMPLE).build_system()
    dec = harmonic_transformation(system)
    assert dec is not None and len(dec.blocks) > 1
    q = dec.basis()
    for name, index in zip(FIELDS, range(5), strict=True):
        full = (q.T @ getattr(system, name) @ q).toarray()
        top = np.abs(full).max(initial=0.0)
        for block in dec.blocks:
            c = block.coordinates
            got = block.pencil.fixed_parts[index].toarray()
            np.testing.assert_allclose(got, full[np.ix_(c, c)], rtol=0, atol=1e-10 * top + 1e-300)
    for b, block in enumerate(dec.blocks):
        mass, damping, gyro, k0, k2 = block.pencil.fixed_parts
        assert block.conservative == (
            not np.any(damping.data)
            and is_symmetric(k0)
            and is_symmetric(k2)
            and is_symmetric(gyro, -1.0)
        )
        twin = dec.blocks[block.twin]
        w = np.sqrt(
            np.maximum(
                twin.pencil.stiffness.diagonal()
                + DEFAULT_SHIFT_RAD_S**2 * twin.pencil.mass.diagonal(),
                1e-300,
            )
        )
        np.testing.assert_array_equal(block.weights, w)
        inv = sp.diags(1.0 / w)
        for mine, ref in zip(block.scaled.fixed_parts, twin.pencil.fixed_parts, strict=True):
            np.testing.assert_array_equal(mine.toarray(), (inv @ ref @ inv).toarray())
        assert block.twin <= b
