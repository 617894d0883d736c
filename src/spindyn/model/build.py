"""From a validated ModelSpec to substructures, ties and fixed DOFs, and to a SpinningSystem.

A beam's nodes are its segment ends, every attachment station (disks, bearing sides, rigid
parts, fixed z) and a subdivision of each interval between stations so that every segment
has at least its ``n_elements`` elements' density. A station's 5-DOF interface (u, v, z,
theta_x, theta_y) is the node's lateral DOFs and the beam's axial rigid translation.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from spindyn.dofs import INTERFACE_KINDS, LATERAL_KINDS, RIGID_NODE, DofRef, U, Z
from spindyn.elements.materials import Material
from spindyn.elements.rigid_ring import ring_inertia
from spindyn.infra.errors import ModelError
from spindyn.model.bearings import build_bearing_part
from spindyn.model.checks import Z_TOLERANCE_M
from spindyn.model.fdb import fdb_reports
from spindyn.model.heads import build_head_part
from spindyn.model.loader import ModelFileError, read_model_spec
from spindyn.model.schema import (
    GROUND,
    BeamSpec,
    BearingSpec,
    ModelSpec,
    RigidPartSpec,
    StationSpec,
    SuperelementSpec,
)
from spindyn.model.superelements import build_superelement, superelement_ties
from spindyn.substructures.base import Substructure
from spindyn.substructures.beam import BeamSection, BeamSubstructure, build_beam
from spindyn.substructures.disk import (
    DiskGeometry,
    DiskMesh,
    DiskSubstructure,
    build_disk,
    renamed_disk,
)
from spindyn.substructures.rigid_body import build_rigid_body
from spindyn.substructures.superelement import SuperelementSubstructure
from spindyn.synthesis import Tie, fix_node, synthesize
from spindyn.system import SpinningSystem

T = TypeVar("T")


@dataclass(frozen=True)
class ModelParts:
    """What synthesis needs: the parts, the ties between them and the fixed DOFs."""

    substructures: tuple[Substructure, ...]
    ties: tuple[Tie, ...]
    fixed: tuple[DofRef, ...]


@dataclass(frozen=True)
class Model:
    """A validated model file; ``build_system()`` assembles it (``analysis.campbell`` input).

    Attributes
    ----------
    spec : the validated file content.
    source : the file it came from (used in messages), or None.
    """

    spec: ModelSpec
    source: Path | None = None
    _cache: dict[str, Any] = field(default_factory=dict, repr=False, compare=False)

    @property
    def name(self) -> str:
        """The file's ``name``, else the file's stem, else "model"."""
        if self.spec.name:
            return self.spec.name
        return self.source.stem if self.source is not None else "model"

    @property
    def operating_rpm(self) -> float | None:
        """``[speed_range]``'s ``operating_rpm`` [rpm], None if the file gives none."""
        r = self.spec.speed_range
        return None if r is None else r.operating_rpm

    @property
    def default_speeds_rpm(self) -> NDArray[np.float64] | None:
        """``[speed_range]`` as an array of speeds [rpm]; None if the file has none."""
        r = self.spec.speed_range
        if r is None:
            return None
        return np.linspace(r.start_rpm, r.stop_rpm, r.count)

    def build_parts(self) -> ModelParts:
        """Substructures, ties and fixed DOFs (raise ModelFileError naming the part)."""
        if "parts" not in self._cache:
            self._cache["parts"] = build_parts(self.spec, self.source or "<model>")
        parts: ModelParts = self._cache["parts"]
        return parts

    def build_system(self) -> SpinningSystem:
        """The assembled system M, C, G1, K0, K2 (docs/theory.md, eq. Y.2)."""
        if "system" not in self._cache:
            parts = self.build_parts()
            self._cache["system"] = self._guard(
                "(model)", lambda: synthesize(parts.substructures, parts.ties, parts.fixed)
            )
        system: SpinningSystem = self._cache["system"]
        return system

    def _guard(self, where: str, build: Callable[[], T]) -> T:
        return guarded(self.source or "<model>", where, build)


def load_model(path: str | os.PathLike[str]) -> Model:
    """Read, validate and check the model file at ``path`` (see docs/model-format.md).

    Raises
    ------
    ModelFileError
        With a one-line message naming the file, the field and the fix.
    """
    file = Path(path)
    return Model(spec=read_model_spec(file), source=file)


def guarded(source: str | os.PathLike[str], where: str, build: Callable[[], T]) -> T:
    """``build()``, a ModelError turned into a ModelFileError naming ``source`` and ``where``."""
    try:
        return build()
    except ModelFileError:
        raise
    except ModelError as exc:
        raise ModelFileError(source, where, str(exc)) from None


def _material(spec: ModelSpec, name: str) -> Material:
    m = spec.materials[name]
    return Material(m.youngs_modulus_pa, m.poisson_ratio, m.density_kg_m3, name)


def beam_node_z_m(beam: BeamSpec, stations_m: list[float]) -> NDArray[np.float64]:
    """Node positions of ``beam`` [m]: segment ends, stations and subdivisions.

    Parameters
    ----------
    beam : the beam section of the file.
    stations_m : axial positions where something is attached [m].
    """
    hard = sorted({s.z_start_m for s in beam.segments} | {s.z_end_m for s in beam.segments})
    hard += list(stations_m)
    hard.sort()
    merged = [hard[0]]
    for z in hard[1:]:
        if z - merged[-1] > Z_TOLERANCE_M:
            merged.append(z)
    nodes = [merged[0]]
    for a, b in zip(merged[:-1], merged[1:], strict=True):
        seg = _segment_at(beam, 0.5 * (a + b))
        density = seg.n_elements / (seg.z_end_m - seg.z_start_m)
        n = max(1, math.ceil((b - a) * density - 1e-6))
        nodes.extend(np.linspace(a, b, n + 1)[1:].tolist())
    return np.asarray(nodes)


def _segment_at(beam: BeamSpec, z_m: float) -> Any:
    for seg in beam.segments:
        if seg.z_start_m <= z_m <= seg.z_end_m:
            return seg
    raise ModelError(f"{beam.name}: no segment at z = {z_m} m")  # excluded by the checks


def _stations(spec: ModelSpec) -> dict[str, list[float]]:
    out: dict[str, list[float]] = {b.name: list(b.fixed_z_m) for b in spec.beams}
    for d in spec.disks:
        if d.on in out:
            out[d.on].append(d.z_m)
    for p in spec.rigid_parts:
        out[p.on].append(p.z_m)
    for b in spec.bearings:
        out[b.rotating.beam].append(b.rotating.z_m)
        if isinstance(b.stationary, StationSpec):
            out[b.stationary.beam].append(b.stationary.z_m)
    for se in spec.superelements:
        for c in se.connections:
            if c.beam is not None and c.z_m is not None:
                out[c.beam].append(c.z_m)
    return out


def _rigid_inertia(spec: ModelSpec, part: RigidPartSpec) -> tuple[float, float, float]:
    if part.ring is not None:
        r = part.ring
        rho = spec.materials[r.material].density_kg_m3
        ring = ring_inertia(r.inner_radius_m, r.outer_radius_m, r.height_m, rho)
        return ring.mass_kg, ring.diametral_inertia_kg_m2, ring.polar_inertia_kg_m2
    assert part.mass_kg is not None
    return (
        part.mass_kg,
        part.diametral_inertia_kg_m2 or 0.0,
        part.polar_inertia_kg_m2 or 0.0,
    )


def rotating_mass(spec: ModelSpec) -> tuple[float, float]:
    """(mass [kg], centre-of-mass z [m]) of the rotating parts: rotating beams' segments,
    the disks and rigid parts on them (the static load of a coupled FDB, eq. Q.6)."""
    items: list[tuple[float, float]] = []
    rotating = {b.name for b in spec.beams if b.rotating}
    for b in spec.beams:
        if b.rotating:
            rho = spec.materials[b.material].density_kg_m3
            items += [
                (
                    rho
                    * math.pi
                    * (s.outer_radius_m**2 - s.inner_radius_m**2)
                    * (s.z_end_m - s.z_start_m),
                    0.5 * (s.z_start_m + s.z_end_m),
                )
                for s in b.segments
            ]
    for d in spec.disks:
        if d.on in rotating:
            rho = spec.materials[d.material].density_kg_m3
            items.append(
                (rho * math.pi * (d.outer_radius_m**2 - d.inner_radius_m**2) * d.thickness_m, d.z_m)
            )
    items += [(_rigid_inertia(spec, p)[0], p.z_m) for p in spec.rigid_parts if p.on in rotating]
    mass = sum(m for m, _ in items)
    return mass, (sum(m * z for m, z in items) / mass if mass > 0 else 0.0)


def build_parts(spec: ModelSpec, source: str | os.PathLike[str] = "<model>") -> ModelParts:
    """Substructures, ties and fixed DOFs of a checked ModelSpec.

    Parameters
    ----------
    spec : a ModelSpec that passed ``spindyn.model.checks.check_model``.
    source : file name for messages.
    """
    subs: list[Substructure] = []
    ties: list[Tie] = []
    fixed: list[DofRef] = []
    stations = _stations(spec)
    beams: dict[str, BeamSubstructure] = {}
    for i, b in enumerate(spec.beams):

        def make_beam(b: BeamSpec = b) -> BeamSubstructure:
            z = beam_node_z_m(b, stations[b.name])
            mid = 0.5 * (z[:-1] + z[1:])
            sections = [
                BeamSection(s.outer_radius_m, s.inner_radius_m)
                for s in (_segment_at(b, float(m)) for m in mid)
            ]
            return build_beam(
                b.name,
                z,
                sections,
                _material(spec, b.material),
                rotating=b.rotating,
                theory=b.theory,
                category=b.category,
            )

        beam = guarded(source, f"beams[{i}]", make_beam)
        beams[b.name] = beam
        subs.append(beam)
        for z_m in b.fixed_z_m:
            fixed += fix_node(b.name, beam.node_at(z_m), LATERAL_KINDS)
            fixed += fix_node(b.name, RIGID_NODE, (Z,))

    identical: dict[tuple, DiskSubstructure] = {}  # type: ignore[type-arg]
    built_disks: dict[str, Any] = {}
    for i, d in enumerate(spec.disks):

        def make_disk(d: Any = d) -> Substructure:
            geometry = DiskGeometry(d.inner_radius_m, d.outer_radius_m, d.thickness_m)
            material = _material(spec, d.material)
            mesh = DiskMesh(d.mesh.n_radial, d.mesh.n_circumferential, d.mesh.radial_grading)
            key = (geometry, material, mesh, bool(d.nonlinear), float(d.angle_offset_rad))
            if key in identical:  # the disks of a stack are usually alike: assembled once
                return renamed_disk(identical[key], d.name)
            disk = build_disk(
                d.name,
                geometry,
                material,
                mesh,
                nonlinear=d.nonlinear,
                angle_offset_rad=d.angle_offset_rad,
            )
            identical[key] = disk
            return disk

        disk = guarded(source, f"disks[{i}]", make_disk)
        subs.append(disk)
        built_disks[d.name] = disk
        if d.on == "ground":
            fixed += fix_node(d.name, RIGID_NODE, INTERFACE_KINDS)
        else:
            beam = beams[d.on]
            ties += beam.interface_ties(beam.node_at(d.z_m), d.name, RIGID_NODE)

    for i, p in enumerate(spec.rigid_parts):
        beam_spec = next(b for b in spec.beams if b.name == p.on)

        def make_part(p: RigidPartSpec = p, rotating: bool = beam_spec.rotating) -> Substructure:
            mass, diametral, polar = _rigid_inertia(spec, p)
            return build_rigid_body(p.name, mass, diametral, polar, rotating=rotating)

        subs.append(guarded(source, f"rigid_parts[{i}]", make_part))
        beam = beams[p.on]
        ties += beam.interface_ties(beam.node_at(p.z_m), p.name, RIGID_NODE)

    r = spec.speed_range
    default_rpm = np.zeros(0) if r is None else np.linspace(r.start_rpm, r.stop_rpm, r.count)
    rotor = rotating_mass(spec) if any(b.fdb is not None for b in spec.bearings) else None
    for i, br in enumerate(spec.bearings):

        def make_bearing(br: BearingSpec = br) -> Substructure:
            return build_bearing_part(br, default_rpm, rotor)

        subs.append(guarded(source, f"bearings[{i}]", make_bearing))
        rot = beams[br.rotating.beam]
        ties += rot.interface_ties(rot.node_at(br.rotating.z_m), br.name, 0)
        if isinstance(br.stationary, StationSpec):
            st = beams[br.stationary.beam]
            ties += st.interface_ties(st.node_at(br.stationary.z_m), br.name, 1)
        elif br.stationary == GROUND:
            fixed += fix_node(br.name, 1, INTERFACE_KINDS)

    folder = Path(source).parent
    for i, se in enumerate(spec.superelements):  # docs/superelements.md

        def make_superelement(se: SuperelementSpec = se) -> SuperelementSubstructure:
            return build_superelement(spec, se, folder)

        part = guarded(source, f"superelements[{i}]", make_superelement)
        subs.append(part)
        se_ties, se_fixed = guarded(
            source, f"superelements[{i}].connections", partial(superelement_ties, se, part, beams)
        )
        ties += se_ties
        fixed += se_fixed
    disk_specs = {d.name: d for d in spec.disks}
    for i, h in enumerate(spec.heads):

        def make_head(h: Any = h) -> tuple[Substructure, list[Tie], list[DofRef]]:
            return build_head_part(h, disk_specs[h.disk], built_disks[h.disk])

        head, head_ties, arm = guarded(source, f"heads[{i}]", make_head)
        subs.append(head)
        ties += head_ties
        if h.arm == GROUND:  # else a superelement's connection holds it (superelement_ties)
            fixed += arm
    return ModelParts(tuple(subs), tuple(ties), tuple(fixed))


def part_mass_kg(sub: Substructure) -> float:
    """Translational mass of a part: 1^T M_uu 1 over its u DOFs (a unit x translation) [kg].

    Parameters
    ----------
    sub : any substructure (bearings give 0).
    """
    iu = sub.dofs.indices(kind=U)
    if iu.size == 0:
        return 0.0
    return float(sub.mass[iu][:, iu].sum())


def summarize(model: Model) -> dict[str, Any]:
    """Parts, DOF counts and masses of a model (what ``spindyn check`` prints)."""
    parts = model.build_parts()
    system = model.build_system()
    rows: list[dict[str, Any]] = []
    for sub in parts.substructures:
        rows.append(
            {
                "name": sub.name,
                "category": sub.category,
                "rotating": bool(sub.rotating),
                "n_dofs": int(sub.n_dofs),
                "mass_kg": part_mass_kg(sub),
            }
        )
    rotating = sum((float(r["mass_kg"]) for r in rows if r["rotating"]), 0.0)
    default_rpm = model.default_speeds_rpm
    default_rpm = np.zeros(0) if default_rpm is None else default_rpm
    films = fdb_reports(model.spec, default_rpm, rotating_mass(model.spec))
    stationary = sum((float(r["mass_kg"]) for r in rows if not r["rotating"]), 0.0)
    return {
        "model": model.name,
        "file": str(model.source) if model.source else None,
        "n_parts": len(rows),
        "n_dofs": int(system.n_dofs),
        "n_substructure_dofs": int(sum(r["n_dofs"] for r in rows)),
        "rotating_mass_kg": rotating,
        "stationary_mass_kg": stationary,
        "speed_range_rpm": None
        if model.spec.speed_range is None
        else [
            model.spec.speed_range.start_rpm,
            model.spec.speed_range.stop_rpm,
            model.spec.speed_range.count,
        ],
        "parts": rows,
        "fdb": films,
    }
