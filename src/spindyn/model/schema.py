"""The model file's sections as frozen pydantic models (docs/model-format.md).

The file is TOML, SI units, ``schema_version = 1``. Every section is a ``Section``
(``spindyn.model.fields``): frozen, no extra keys (an unknown key is reported with the closest
known key, "did you mean"), and checked field by field, every number inside its range
(``spindyn.model.ranges``). Checks that need more than one section (material names, stations
on beams, overlapping disks) live in ``spindyn.model.checks``; the fluid-film and superelement
sections in ``fdb_specs`` and ``superelement_specs``.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import (
    Field,
    field_validator,
    model_validator,
)

from spindyn.model.bearing_specs import (
    LATERAL_DAMPING_KEYS,
    LATERAL_STIFFNESS_KEYS,
    TABLE_COEFFICIENT_KEYS,
    BearingGeometrySpec,
    BearingSpec,
    DampingForm,
    DampingSpec,
    LateralDampingSpec,
    LateralStiffnessSpec,
    SpeedList,
    SpeedTableSpec,
    StationOrGround,
    StationSpec,
    StiffnessForm,
    StiffnessSpec,
)
from spindyn.model.fdb_specs import (
    FdbJournalSpec,
    FdbSpec,
    FdbThrustSpec,
    FluidFilmSpec,
    GroovesSpec,
    SpiralGroovesSpec,
)
from spindyn.model.fields import (
    GROUND,
    STIFFENED_CONTEXT,
    FiniteFloat,
    Name,
    NonNegativeFloat,
    PositiveFloat,
    Section,
)
from spindyn.model.head_specs import HeadSpec, SliderSpec
from spindyn.model.superelement_specs import (
    ConnectionSpec,
    SuperelementMatricesSpec,
    SuperelementMeshSpec,
    SuperelementSpec,
)

SCHEMA_VERSION = 1
"""The only model-file version this spindyn reads."""

__all__ = [
    "HeadSpec",
    "SliderSpec",
    "BearingGeometrySpec",
    "BearingSpec",
    "DampingForm",
    "DampingSpec",
    "LATERAL_DAMPING_KEYS",
    "LATERAL_STIFFNESS_KEYS",
    "LateralDampingSpec",
    "LateralStiffnessSpec",
    "SpeedList",
    "SpeedTableSpec",
    "StationOrGround",
    "StationSpec",
    "StiffnessForm",
    "StiffnessSpec",
    "TABLE_COEFFICIENT_KEYS",
    "GROUND",
    "SCHEMA_VERSION",
    "STIFFENED_CONTEXT",
    "ConnectionSpec",
    "FdbJournalSpec",
    "FdbSpec",
    "FdbThrustSpec",
    "FluidFilmSpec",
    "GroovesSpec",
    "ModelSpec",
    "SpiralGroovesSpec",
    "SuperelementMatricesSpec",
    "SuperelementMeshSpec",
    "SuperelementSpec",
]


class MaterialSpec(Section):
    """``[materials.NAME]``: an isotropic material. ``surrogate = true`` marks a stand-in for a
    part modelled as rigid and nearly massless (the common rigid-rotor device: E x 1e4,
    density 1e-6): its modulus and density may then lie outside the physical ranges
    (``ranges.SURROGATE_RANGES``); the eigen-solution's certification still guards accuracy."""

    surrogate: bool = False
    youngs_modulus_pa: PositiveFloat
    poisson_ratio: Annotated[float, Field(gt=-1.0, lt=0.5)]
    density_kg_m3: PositiveFloat


class DiskMeshSpec(Section):
    """``mesh = {...}`` of a disk: rings x sectors, geometric radial grading."""

    n_radial: Annotated[int, Field(ge=1, le=64)] = 4
    n_circumferential: Annotated[int, Field(ge=4, le=256)] = 24
    radial_grading: Annotated[float, Field(gt=0, le=100, allow_inf_nan=False)] = 2.0


class DiskSpec(Section):
    """``[[disks]]``: a flexible annular disk clamped at its inner radius."""

    name: Name
    z_m: FiniteFloat
    on: Name
    inner_radius_m: PositiveFloat
    outer_radius_m: PositiveFloat
    thickness_m: PositiveFloat
    material: Name
    mesh: DiskMeshSpec = DiskMeshSpec()
    nonlinear: bool = True
    angle_offset_rad: FiniteFloat = 0.0

    @model_validator(mode="after")
    def _radii(self) -> DiskSpec:
        if self.inner_radius_m >= self.outer_radius_m:
            raise ValueError(
                f"inner_radius_m = {self.inner_radius_m} must be less than outer_radius_m = "
                f"{self.outer_radius_m}; fix: swap or correct the radii"
            )
        if self.thickness_m >= self.outer_radius_m - self.inner_radius_m:
            raise ValueError(
                f"thickness_m = {self.thickness_m} is not thin against the annulus width "
                f"{self.outer_radius_m - self.inner_radius_m:.6g} m; fix: check the units (metres)"
            )
        return self


class SegmentSpec(Section):
    """``[[beams.segments]]``: a piece of constant hollow circular section."""

    z_start_m: FiniteFloat
    z_end_m: FiniteFloat
    outer_radius_m: PositiveFloat
    inner_radius_m: NonNegativeFloat = 0.0
    n_elements: Annotated[int, Field(ge=1, le=200)] = 1

    @model_validator(mode="after")
    def _order(self) -> SegmentSpec:
        if self.z_end_m <= self.z_start_m:
            raise ValueError(
                f"z_end_m = {self.z_end_m} must be greater than z_start_m = {self.z_start_m}; "
                "fix: swap the ends"
            )
        if self.inner_radius_m >= self.outer_radius_m:
            raise ValueError(
                f"inner_radius_m = {self.inner_radius_m} must be less than outer_radius_m = "
                f"{self.outer_radius_m}; fix: correct the radii"
            )
        return self


class BeamSpec(Section):
    """``[[beams]]``: a rotating spindle/hub or a stationary shaft along z."""

    name: Name
    rotating: bool
    theory: Literal["euler", "rayleigh", "timoshenko"] = "rayleigh"
    material: Name
    segments: Annotated[list[SegmentSpec], Field(min_length=1)]
    fixed_z_m: list[FiniteFloat] = []
    category: Literal["hub", "shaft"] | None = None

    @model_validator(mode="after")
    def _contiguous(self) -> BeamSpec:
        segs = sorted(self.segments, key=lambda s: s.z_start_m)
        for a, b in zip(segs[:-1], segs[1:], strict=True):
            if abs(a.z_end_m - b.z_start_m) > 1e-9:
                raise ValueError(
                    f"segment ending at z = {a.z_end_m} m and segment starting at z = "
                    f"{b.z_start_m} m leave a gap or overlap; fix: make each z_start_m equal "
                    "the previous z_end_m"
                )
        return self

    @property
    def z_range_m(self) -> tuple[float, float]:
        """(lowest, highest) z of the beam [m]."""
        return (
            min(s.z_start_m for s in self.segments),
            max(s.z_end_m for s in self.segments),
        )


class RingSpec(Section):
    """``ring = {...}``: a rigid ring whose inertia follows from its size and material."""

    inner_radius_m: NonNegativeFloat
    outer_radius_m: PositiveFloat
    height_m: PositiveFloat
    material: Name

    @model_validator(mode="after")
    def _radii(self) -> RingSpec:
        if self.inner_radius_m >= self.outer_radius_m:
            raise ValueError(
                f"inner_radius_m = {self.inner_radius_m} must be less than outer_radius_m = "
                f"{self.outer_radius_m}; fix: correct the radii"
            )
        return self


class RigidPartSpec(Section):
    """``[[rigid_parts]]``: a rigid body attached to a beam node."""

    name: Name
    on: Name
    z_m: FiniteFloat
    mass_kg: PositiveFloat | None = None
    diametral_inertia_kg_m2: NonNegativeFloat | None = None
    polar_inertia_kg_m2: NonNegativeFloat | None = None
    ring: RingSpec | None = None

    @model_validator(mode="after")
    def _one_inertia(self) -> RigidPartSpec:
        explicit = [
            k
            for k in ("mass_kg", "diametral_inertia_kg_m2", "polar_inertia_kg_m2")
            if getattr(self, k) is not None
        ]
        if self.ring is not None and explicit:
            raise ValueError(f"give either 'ring' or {explicit}, not both; fix: remove one of them")
        if self.ring is None and self.mass_kg is None:
            raise ValueError(
                "missing 'mass_kg' (or a 'ring' table); fix: add mass_kg = ... "
                "[and diametral_inertia_kg_m2, polar_inertia_kg_m2] or ring = {...}"
            )
        return self


class SpeedRangeSpec(Section):
    """``[speed_range]``: the default Campbell sweep."""

    start_rpm: NonNegativeFloat
    stop_rpm: NonNegativeFloat
    count: Annotated[int, Field(ge=1, le=10000)]
    operating_rpm: NonNegativeFloat | None = None
    """The drive's running speed: where `heads` takes its frequency response and `compare`
    and `study` their table of modes, unless the command line names another."""

    @model_validator(mode="after")
    def _order(self) -> SpeedRangeSpec:
        if self.stop_rpm < self.start_rpm:
            raise ValueError(
                f"stop_rpm = {self.stop_rpm} is below start_rpm = {self.start_rpm}; "
                "fix: make stop_rpm >= start_rpm"
            )
        if self.operating_rpm is not None and not (
            self.start_rpm <= self.operating_rpm <= self.stop_rpm
        ):
            raise ValueError(
                f"operating_rpm = {self.operating_rpm} is outside start_rpm ... stop_rpm = "
                f"{self.start_rpm} ... {self.stop_rpm}; fix: give a speed inside the range"
            )
        return self


class ModelSpec(Section):
    """The whole file."""

    schema_version: Literal[1]
    name: Name | None = None
    description: str = ""
    materials: Annotated[dict[Name, MaterialSpec], Field(min_length=1)]
    disks: list[DiskSpec] = []
    beams: list[BeamSpec] = []
    bearings: list[BearingSpec] = []
    rigid_parts: list[RigidPartSpec] = []
    superelements: list[SuperelementSpec] = []
    heads: list[HeadSpec] = []
    speed_range: SpeedRangeSpec | None = None
    """The default sweep of ``spindyn campbell`` (``--rpm`` given instead, it may be left out)."""
    supported: bool = True
    """Require every beam to be held (stationary: a fixed z; rotating: a bearing or a fixed z);
    false allows a free model, whose rigid-body modes are reported at 0 Hz."""

    @field_validator("schema_version", mode="before")
    @classmethod
    def _version(cls, value: Any) -> Any:
        if value != SCHEMA_VERSION or isinstance(value, bool):
            raise ValueError(
                f"schema_version = {value!r} is not supported; fix: write schema_version = "
                f"{SCHEMA_VERSION}"
            )
        return value
