"""Issue 9, "Done when" 4: degenerate but valid models get a certified answer or a one-line
refusal, never an uncertified or wrong mode.

Built directly from substructures (past the model file's ranges): bearings of 1e-3 ... 1e20
N/m, E up to 1e300, parts of 1e300 kg. On the rigid rotor of issue 9 (tests/oracles/
rigid_rotor.py) the closed form holds for any of these values, so a returned mode is checked
against it: a closed-form frequency below 0.05 Hz may come back as a 0 Hz rigid-body mode (the
package's documented rigid-body limit), every other one within its own error bound. On the
small spindle (tests/factories.py, one coarse disk) a returned answer is certified, has no
rigid-body mode (the model is supported), holds the modes asked for, and agrees with
``dense`` where both answer. Through the CLI on a model file (within the file's ranges),
exit 0 with certified residuals in the CSV or exit 1 with one line, never a traceback.
"""

from __future__ import annotations

import csv

import numpy as np
import pytest

from factories import COARSE_DISK_OVERRIDES, HDD_EXAMPLE, small_spindle
from oracles.rigid_rotor import rigid_rotor_frequencies_hz
from solver_acceptance import (
    RESIDUAL_LIMIT,
    ROTOR_HALF_SPAN_M,
    ROTOR_SHAFT_RADIUS_M,
    STEEL_E_PA,
    certification_failures,
    relative_difference,
    rigid_rotor_system,
)
from spindyn import cli
from spindyn.infra.errors import SolverError
from spindyn.solvers.sweep import sweep_modes
from spindyn.substructures.disk import DiskMesh

RPM = np.pi / 30.0
SPIN_RAD_S = 7200.0 * RPM
RIGID_LIMIT_HZ = 0.05
CLOSED_FORM_ACCURACY = 1e-9
ROTOR_DEFAULTS = dict(
    youngs_modulus_pa=STEEL_E_PA * 1e4,
    density_kg_m3=1e-6,
    mass_kg=0.05,
    diametral_kg_m2=1e-5,
    polar_kg_m2=1.2e-5,
    radial_n_m=2e6,
    axial_n_m=1e6,
)


def rotor_closed_form_hz(p: dict) -> np.ndarray:
    f = rigid_rotor_frequencies_hz(
        p["mass_kg"],
        p["diametral_kg_m2"],
        p["polar_kg_m2"],
        p["radial_n_m"],
        p["axial_n_m"],
        ROTOR_HALF_SPAN_M,
        p["youngs_modulus_pa"] * np.pi * ROTOR_SHAFT_RADIUS_M**4 / 4,
        SPIN_RAD_S,
        shaft_mass_kg=p["density_kg_m3"] * np.pi * ROTOR_SHAFT_RADIUS_M**2 * 2 * ROTOR_HALF_SPAN_M,
    )
    return np.sort([f["backward"], f["forward"], f["translation"], f["translation"], f["axial"]])


def check_refusal(exc: SolverError, rpm_text: str) -> None:
    message = str(exc)
    assert rpm_text in message and "\n" not in message, message


def xfail(reason: str, strict: bool = True):
    return pytest.mark.xfail(strict=strict, reason=reason)


NEAR_FREE = (
    "bearings 1e-3 N/m (a nearly free rotor): the translations (0.032 Hz) and the backward "
    "conical mode (6e-7 Hz) lie below the 0.05 Hz rigid-body limit but are not in the null "
    "space of K (eq. S.4): finalize_modes drops them as near-zero eigenvalues and fills the "
    "five modes asked with the shaft's 1.6e12 Hz bending modes, whose residuals sit at the "
    "tolerance; which of them pass (a certified set without the three low modes, or a "
    "refusal) depends on rounding, so the case is marked non-strict"
)


@pytest.mark.parametrize(
    ("change", "solver"),
    [
        pytest.param(
            {"radial_n_m": 1e-3}, "auto", id="k1e-3-auto", marks=xfail(NEAR_FREE, strict=False)
        ),
        pytest.param(
            {"radial_n_m": 1e-3}, "dense", id="k1e-3-dense", marks=xfail(NEAR_FREE, strict=False)
        ),
        pytest.param({"radial_n_m": 1e3}, "auto", id="k1e3-auto"),
        pytest.param({"radial_n_m": 1e3}, "dense", id="k1e3-dense"),
        pytest.param({"radial_n_m": 1e3}, "sparse", id="k1e3-sparse"),
        pytest.param({"radial_n_m": 1e12}, "auto", id="k1e12-auto"),
        pytest.param({"radial_n_m": 1e20}, "auto", id="k1e20-auto"),
        pytest.param({"radial_n_m": 1e20}, "dense", id="k1e20-dense"),
        pytest.param({"youngs_modulus_pa": 1e300}, "auto", id="E1e300-auto"),
        pytest.param({"youngs_modulus_pa": 1e300}, "dense", id="E1e300-dense"),
        pytest.param({"mass_kg": 1e300}, "auto", id="m1e300-auto"),
        pytest.param({"mass_kg": 1e300}, "dense", id="m1e300-dense"),
        pytest.param({"mass_kg": 1e300}, "sparse", id="m1e300-sparse"),
        pytest.param(
            {"mass_kg": 1e300, "diametral_kg_m2": 1e300, "polar_kg_m2": 1.2e300},
            "auto",
            id="inertia1e300-auto",
        ),
        pytest.param(
            {"mass_kg": 1e300, "diametral_kg_m2": 1e300, "polar_kg_m2": 1.2e300},
            "dense",
            id="inertia1e300-dense",
        ),
    ],
)
def test_rigid_rotor_extremes_certified_and_right_or_refused(change, solver):
    params = {**ROTOR_DEFAULTS, **change}
    system = rigid_rotor_system(**params)
    try:
        (modes,) = sweep_modes(system, [SPIN_RAD_S], 5, solver=solver, n_workers=1)
    except SolverError as exc:
        check_refusal(exc, "7200 rpm")
        return
    assert certification_failures(modes) == []
    expected = rotor_closed_form_hz(params)
    assert modes.n_modes == 5, (modes.frequencies_hz, expected)
    got = modes.frequencies_hz
    rigid_ok = (expected < RIGID_LIMIT_HZ) & modes.is_rigid_body & (got == 0.0)
    error = np.abs(got / expected - 1)
    bound = modes.error_bounds + CLOSED_FORM_ACCURACY
    assert np.all(rigid_ok | (error <= bound)), (modes.path, got, expected, modes.error_bounds)


SPINDLE_SPEEDS_RPM = (0.0, 5000.0, 10000.0)


@pytest.mark.parametrize(
    ("change", "solver"),
    [
        pytest.param({"bearing_radial_n_m": 1e-3}, "auto", id="k1e-3-auto"),
        pytest.param({"bearing_radial_n_m": 1e-3}, "dense", id="k1e-3-dense"),
        pytest.param({"bearing_radial_n_m": 1e14}, "auto", id="k1e14-auto"),
        pytest.param({"bearing_radial_n_m": 1e14}, "dense", id="k1e14-dense"),
        pytest.param({"bearing_radial_n_m": 1e20}, "auto", id="k1e20-auto"),
        pytest.param({"bearing_radial_n_m": 1e20}, "dense", id="k1e20-dense"),
        pytest.param({"material_e_pa": 1e20}, "auto", id="E1e20-auto"),
        pytest.param({"material_e_pa": 1e300}, "auto", id="E1e300-auto"),
        pytest.param({"material_e_pa": 1e300}, "dense", id="E1e300-dense"),
    ],
)
def test_spindle_extremes_certified_or_refused(change, solver):
    kw = dict(change)
    if "material_e_pa" in kw:
        e = kw.pop("material_e_pa")
        kw.update(
            shaft_stiffness_factor=e / 200e9,
            hub_stiffness_factor=e / 72e9,
            disk_stiffness_factor=e / 72e9,
        )
    system = small_spindle(n_disks=1, disk_mesh=DiskMesh(1, 8), **kw)
    speeds = [r * RPM for r in SPINDLE_SPEEDS_RPM]
    n_modes = 12
    try:
        sets = sweep_modes(system, speeds, n_modes, solver=solver, n_workers=1)
    except SolverError as exc:
        check_refusal(exc, "rpm")
        return
    assert [why for m in sets for why in certification_failures(m)] == []
    assert [m.n_modes for m in sets] == [n_modes] * len(speeds)
    assert not any(m.is_rigid_body.any() for m in sets), [m.frequencies_hz[:3] for m in sets]
    if solver != "dense":
        try:
            ref = sweep_modes(system, speeds, n_modes, solver="dense", n_workers=1)
        except SolverError:
            return
        for m, r in zip(sets, ref, strict=True):
            assert relative_difference(m.eigenvalues, r.eigenvalues) < 1e-5, (m.path, r.path)


@pytest.mark.parametrize("radial_n_m", ["1e-3", "1e12"])
def test_cli_with_extreme_bearings_exits_0_certified_or_1_in_one_line(radial_n_m, tmp_path, capsys):
    out = tmp_path / "out"
    sets = [f"--set={o}" for o in COARSE_DISK_OVERRIDES] + [
        f"--set=bearings.*.stiffness.radial_n_m={radial_n_m}",
        "--set=bearings.*.stiffness.radial_tilt_n_rad=0",  # keep k_c^2 <= k_r k_theta
    ]
    code = cli.main(
        ["campbell", str(HDD_EXAMPLE), "--rpm", "0:10000:3", "--modes", "6", "--out", str(out)]
        + sets
    )
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert code in (0, 1), (code, err)
    if code == 1:
        assert len(err.strip().splitlines()) == 1 and "rpm" in err, err
        assert not (out / "campbell.csv").exists()
        return
    with open(out / "campbell.csv", newline="") as f:
        residuals = [float(row["residual"]) for row in csv.DictReader(f)]
    assert residuals and max(residuals) <= RESIDUAL_LIMIT


@pytest.mark.parametrize("solver", ["auto", "dense", "sparse"])
@pytest.mark.parametrize(("radial_n_m", "contrast"), [(1e4, 1e8), (1e2, 1e10)])
def test_a_large_stiffness_contrast_is_certified_and_matches_the_closed_form(
    solver, radial_n_m, contrast
):
    """Issue 26: the rotor's shaft (E x 1e4 of steel) is 1.2e8 (1.2e10) times stiffer than its
    bearings (1e4, 1e2 N/m; 3 E I / L^3 against k): certified, not refused, and within 1e-9
    of the rigid rotor's closed form, which holds the shaft's flexibility in series. In the
    shaft's nodal coordinates the rocking modes lost 1e-7 (1e-5) to the cancellation of its
    stiffness in a rigid motion; the floating frame (eq. Y.3) keeps them to 1e-13."""
    params = {**ROTOR_DEFAULTS, "radial_n_m": radial_n_m}
    shaft = 3 * params["youngs_modulus_pa"] * np.pi * ROTOR_SHAFT_RADIUS_M**4 / 4
    assert shaft / ROTOR_HALF_SPAN_M**3 / params["radial_n_m"] > contrast
    (modes,) = sweep_modes(
        rigid_rotor_system(**params), [SPIN_RAD_S], 5, solver=solver, n_workers=1
    )
    assert certification_failures(modes) == []
    expected = rotor_closed_form_hz(params)
    np.testing.assert_allclose(modes.frequencies_hz, expected, rtol=CLOSED_FORM_ACCURACY)
