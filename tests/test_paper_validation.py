"""The paper's claims on its HDD spindle (Table 3, Figures 7-11), asserted on the example.

Each test states the paper's sentence and checks it on examples/hdd_3disk.toml with the
paper's own criteria; the reference values are independent of the system model (measured
frequencies, a disk-alone model built from the disk substructure, n f_spin splits).
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np
import pytest

from spindyn.analyses.campbell import modes
from spindyn.analyses.frf import DiskPoint, frequency_response
from spindyn.analyses.measurements import measured_vs_computed, read_measured_csv
from spindyn.analyses.studies import study_variants
from spindyn.elements.materials import Material
from spindyn.model.overrides import model_from_data, read_raw_model
from spindyn.results import ModalResult
from spindyn.substructures.disk import DiskGeometry, DiskMesh, build_disk
from spindyn.synthesis import disk_only_system

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
HDD = EXAMPLES / "hdd_3disk.toml"
RPM = 5400.0
F_SPIN_HZ = RPM / 60.0
N_MODES = 12
TABLE3 = ("U(0,1)b", "B(0,1)b", "B(0,2)b", "U(0,1)f", "U(0,0)", "B(0,0)", "B(0,1)f")
BALANCED = {"B(0,0)": 0, "B(0,1)b": 1, "B(0,1)f": 1, "B(0,2)b": 2}
U_MODES = ("U(0,1)b", "U(0,1)f", "U(0,0)")


@cache
def _variant(study: str, index: int, rpm: float) -> ModalResult:
    variant = study_variants(study)[index]
    model = model_from_data(variant.data(read_raw_model(HDD)), HDD, stiffened=True)
    return modes(model, rpm, N_MODES, solver="auto")


def _base(rpm: float = RPM) -> ModalResult:
    return _variant("flexibility", 0, rpm)  # the example as given


def _freq(result: ModalResult, label: str) -> np.ndarray:
    return np.sort(result.frequency_hz[[lab.label == label for lab in result.labels]])


@cache
def _clamped_disk_modes(rpm: float) -> ModalResult:
    """One example disk clamped to a fixed hub, from the disk substructure (not the model file)."""
    spec = read_raw_model(HDD)
    d = spec["disks"][0]
    mat = spec["materials"][d["material"]]
    disk = build_disk(
        "disk",
        DiskGeometry(d["inner_radius_m"], d["outer_radius_m"], d["thickness_m"]),
        Material(mat["youngs_modulus_pa"], mat["poisson_ratio"], mat["density_kg_m3"]),
        DiskMesh(
            d["mesh"]["n_radial"],
            d["mesh"]["n_circumferential"],
            d["mesh"].get("radial_grading", DiskMesh().radial_grading),
        ),
    )
    return modes(disk_only_system([disk]), rpm, 8, solver="auto")


def test_table3_all_seven_modes_named_and_within_5_percent_of_measured():
    """Paper: "Table 3 ... The results agree within 5% error." """
    result = _base()
    measured = read_measured_csv(EXAMPLES / "hdd_3disk_measured.csv")
    assert sorted(measured["label"]) == sorted(TABLE3)
    rows = measured_vs_computed(result, measured)
    for row in rows:
        assert row["how"] == "at speed", row
        assert abs(row["error_percent"]) < 5.0, row


def test_table3_balanced_modes_are_the_clamped_disk_modes_split_by_n_f_spin():
    """B modes: the disk alone, f_r -/+ n f_spin (rotating-frame f_r of the clamped disk)."""
    disk = _clamped_disk_modes(RPM)
    system = _base()
    for label, n in BALANCED.items():
        if n == 0:
            reference = _freq(disk, "B(0,0)")[0]
        else:
            backward, forward = _freq(disk, f"B(0,{n})b")[0], _freq(disk, f"B(0,{n})f")[0]
            # the disk alone splits its n-diameter pair by exactly 2 n f_spin
            assert forward - backward == pytest.approx(2 * n * F_SPIN_HZ, rel=1e-6)
            f_rotating = 0.5 * (forward + backward)
            sign = -1 if label.endswith("b") else 1
            reference = f_rotating + sign * n * F_SPIN_HZ
        found = _freq(system, label)
        assert found.size >= 1, label
        assert np.abs(found / reference - 1).max() < 0.005, (label, found, reference)


def test_figure8_disk_modes_reappear_in_the_system_and_u_modes_are_new():
    """Paper: "All natural frequencies of a spinning disk case exactly match with those of a
    disk-spindle-bearing-shaft system except ... U(0,1) ... forward and backward ... and U(0,0)"."""
    for rpm in (0.0, RPM):
        alone = _variant("disk-only", 0, rpm)
        system = _variant("disk-only", 1, rpm)
        f_sys = system.frequency_hz
        top = f_sys.max()
        for f in alone.frequency_hz[alone.frequency_hz < top]:
            assert np.min(np.abs(f_sys / f - 1)) < 0.005, (rpm, f)
        for label in U_MODES:
            # not a disk mode of the same pattern: B(m,n) of the disk alone is elsewhere
            same_pattern = _freq(alone, "B" + label[1:])
            for f in _freq(system, label):
                assert np.min(np.abs(same_pattern / f - 1)) > 0.005, (rpm, label, f)


def _named_change(a: ModalResult, b: ModalResult, labels: tuple[str, ...]) -> dict[str, float]:
    out = {}
    for label in labels:
        fa, fb = _freq(a, label), _freq(b, label)
        assert fa.size and fa.size == fb.size, label
        out[label] = float(np.max(np.abs(fb / fa - 1)))
    return out


def test_figure9_nonlinearity_negligible_at_low_speed_and_growing():
    """Paper: "Discrepancy between linear and non-linear models increases with the increase
    of the rotational speed." Checked: < 1 % at 3000 rpm, > 1 % at 10 000 rpm, growing."""
    labels = ("U(0,1)b", "B(0,1)b", "B(0,0)", "U(0,0)")
    changes = []
    for rpm in (3000.0, RPM, 10000.0):
        nonlinear = _base(rpm) if rpm == RPM else _variant("nonlinearity", 0, rpm)
        linear = _variant("nonlinearity", 1, rpm)
        changes.append(_named_change(linear, nonlinear, labels))
    assert max(changes[0].values()) < 0.01
    assert max(changes[2].values()) > 0.01
    for label in labels:
        assert changes[0][label] < changes[1][label] < changes[2][label], label


def test_figure10_shaft_flexibility_lowers_u01_spindle_flexibility_does_not():
    """Paper: "shaft flexibility lowers the frequency of U(0,1) mode, i.e., 50 Hz ... spindle
    flexibility has no influence"; "Natural frequencies except U(0,1) mode do not change"."""
    flexible = _base()
    rigid_spindle = _variant("flexibility", 1, RPM)
    rigid_shaft = _variant("flexibility", 2, RPM)
    for label in ("U(0,1)b", "U(0,1)f"):
        drop = _freq(rigid_shaft, label)[0] - _freq(flexible, label)[0]
        assert 10.0 < drop < 100.0, (label, drop)
        assert _named_change(flexible, rigid_spindle, (label,))[label] < 0.01
    others = ("B(0,1)b", "B(0,2)b", "U(0,0)", "B(0,0)", "B(0,1)f")
    for result in (rigid_spindle, rigid_shaft):
        assert max(_named_change(flexible, result, others).values()) < 0.005


def test_figure11_fixed_fixed_shaft_acts_like_a_rigid_shaft_for_u01():
    """Paper: "fixed-fixed boundary condition of a shaft produces the same result as ... a
    rigid shaft"; every other mode unchanged."""
    fixed_fixed = _variant("shaft-bc", 1, RPM)
    rigid_shaft = _variant("flexibility", 2, RPM)
    for label in ("U(0,1)b", "U(0,1)f"):
        assert _named_change(rigid_shaft, fixed_fixed, (label,))[label] < 0.02
    others = ("B(0,1)b", "B(0,2)b", "U(0,0)", "B(0,0)", "B(0,1)f")
    assert max(_named_change(_base(), fixed_fixed, others).values()) < 0.005


def test_figure7_frf_peaks_at_the_computed_natural_frequencies():
    """Paper Figure 7: the FRF at 5400 rpm shows the Table 3 modes as peaks."""
    result = _base()
    point = DiskPoint("disk1", 0.9 * 0.0475, 0.0)
    frf = frequency_response(
        HDD_MODEL(), RPM, point, point, damping_ratio=1e-3, max_frequency_hz=750, modal=result
    )
    peaks = frf.peaks()
    for label, f, _ in peaks:
        nat = _freq(result, label)
        assert np.min(np.abs(nat / f - 1)) < 1e-3, (label, f)
    assert set(TABLE3) <= {lab for lab, _, _ in peaks}


@cache
def HDD_MODEL():  # noqa: N802 - a cached constant
    return model_from_data(read_raw_model(HDD), HDD)
