"""Names of modes in the field's convention (docs/theory.md, section 10).

Disk modes are B(m,n) (balanced: the hub does not move) or U(m,n) (unbalanced: the disks'
n = 0 or n = 1 deformation moves the hub axially or tilts it), after Shen & Ku (1997) and the
paper's Figure 5, with suffix f/b for forward/backward travel in the fixed frame; a backward
wave past its critical speed travels forward in the fixed frame but keeps its name "b", flagged
``reflected`` (docs/theory.md, eq. C.4). Modes whose
energy is mostly outside the disks' elastic deformation are named by the spindle motion that
dominates: "axial", "rocking", "translation", or "bending" when the stationary shaft carries
most of the energy.

All modes of a ModeSet are named together: the disks' deflection norms, harmonic content and
whirl amplitudes are array operations over the modes (``spindyn.modal.stacked``,
``spindyn.modal.disk_descriptors``); only the label strings are made one by one.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping, Sequence

import numpy as np
from numpy.typing import NDArray

from spindyn.modal.energy import ModeEnergy, stacked_mode_energy
from spindyn.modal.labels import DiskLabels, disk_mode_mask, labels_of
from spindyn.modal.stacked import StackedParts, stacked_parts
from spindyn.modeset import ModeSet
from spindyn.results import ModeLabel
from spindyn.system import SpinningSystem


def name_modes(system: SpinningSystem, modes: ModeSet, energy: ModeEnergy) -> list[ModeLabel]:
    """A ModeLabel for every mode of ``modes``."""
    parts = stacked_parts(system)
    return stacked_name_modes(parts, modes, energy, parts.expand(modes.shapes))


def describe_modes(system: SpinningSystem, modes: ModeSet) -> tuple[ModeEnergy, list[ModeLabel]]:
    """Energy bookkeeping (eq. N.1) and names of every mode of ``modes``, from one expansion
    of the shapes to the parts' stacked DOFs."""
    ((energy, labels),) = describe_mode_sets(system, [modes])
    return energy, labels


def describe_mode_sets(
    system: SpinningSystem, mode_sets: Sequence[ModeSet]
) -> list[tuple[ModeEnergy, list[ModeLabel]]]:
    """``describe_modes`` for many ModeSets (speeds) at once: their shapes side by side in one
    expansion, one energy bookkeeping and one naming pass, split back per set."""
    sets = list(mode_sets)
    if not sets:
        return []
    if any(m.coordinates is not None for m in sets):
        return [_described_one(system, m) for m in sets]
    parts = stacked_parts(system)
    joined = sets[0] if len(sets) == 1 else _joined(sets)
    x = parts.expand(joined.shapes)
    energy = stacked_mode_energy(parts, joined, x)
    spins = np.concatenate([np.full(m.n_modes, m.spin_speed_rad_s) for m in sets])
    labels = stacked_name_modes(parts, joined, energy, x, spins)
    bounds = np.cumsum([0, *(m.n_modes for m in sets)])
    return [
        (
            ModeEnergy(
                energy.by_category[a:b], energy.strain_by_category[a:b], energy.kind_kinetic[a:b]
            ),
            labels[a:b],
        )
        for a, b in zip(bounds[:-1], bounds[1:], strict=True)
    ]


def _described_one(system: SpinningSystem, modes: ModeSet) -> tuple[ModeEnergy, list[ModeLabel]]:
    """``describe_modes`` of one set, in harmonic coordinates where its shapes are (eq. N.7)."""
    if modes.coordinates is None:
        return describe_mode_sets(system, [modes])[0]
    from spindyn.harmonics.block_pencil import full_modes
    from spindyn.modal.harmonic_naming import (
        NotInHarmonicCoordinates,
        describe_in_harmonic_coordinates,
    )

    try:
        return describe_in_harmonic_coordinates(system, modes)
    except NotInHarmonicCoordinates:
        return describe_mode_sets(system, [full_modes(system, modes)])[0]


def _joined(sets: list[ModeSet]) -> ModeSet:
    """The modes of several sets as one (only the fields naming uses are meaningful)."""
    return ModeSet(
        spin_speed_rad_s=float("nan"),
        eigenvalues=np.concatenate([m.eigenvalues for m in sets]),
        shapes=np.hstack([m.shapes for m in sets]),
        residuals=np.concatenate([m.residuals for m in sets]),
        is_rigid_body=np.concatenate([m.is_rigid_body for m in sets]),
        solver="",
    )


def stacked_name_modes(
    parts: StackedParts,
    modes: ModeSet,
    energy: ModeEnergy,
    stacked_shapes: NDArray[np.complex128],
    spin_speeds_rad_s: NDArray[np.float64] | None = None,
) -> list[ModeLabel]:
    """``name_modes`` from the stacked shapes x = T q of ``modes`` (n_local, k);
    ``spin_speeds_rad_s``: each mode's spin speed where ``modes`` joins several speeds (the
    reflected-wave rule, eq. C.4, needs it), default ``modes.spin_speed_rad_s``."""
    from spindyn.modal.disk_descriptors import disk_mode_descriptors

    x = stacked_shapes
    is_disk_mode = disk_mode_mask(parts, modes, energy)
    descriptors = DiskLabels.none(modes.n_modes)
    if is_disk_mode.any():
        chosen = np.flatnonzero(is_disk_mode)
        norms = np.array([disk.deflection_norms(x[rows][:, chosen]) for disk, rows in parts.disks])
        best = np.argmax(norms, axis=0)  # the disk that deflects most names the mode
        for d, (disk, rows) in enumerate(parts.disks):
            cols = chosen[best == d]
            if len(cols):
                descriptors.set(cols, disk_mode_descriptors(disk, x[rows][:, cols]))  # type: ignore[arg-type]
    forward, backward = parts.whirl_amplitudes(x)
    return labels_of(modes, energy, is_disk_mode, descriptors, forward, backward, spin_speeds_rad_s)


def line_label(labels: list[ModeLabel]) -> str:
    """The name of a Campbell line: its most frequent label (ties: the first in sorted order)."""
    return most_frequent_label(Counter(lab.label for lab in labels))


def most_frequent_label(counts: Mapping[str, int]) -> str:
    """The label with the largest count (ties: the first in sorted order); "" if none."""
    if not counts:
        return ""
    return min(counts.items(), key=lambda item: (-item[1], item[0]))[0]
