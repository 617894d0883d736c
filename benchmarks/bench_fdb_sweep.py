"""The FDB example's sweep against the same model on ball bearings (issue 22: <= 2 x a speed).

Prints the solver's cost per speed (``sweep_modes``, 15 speeds 1000-15 000 rpm, 30 modes, one
worker, one BLAS thread, best of 3) of examples/fdb_spindle.toml, and as the baseline measured
in the same run the same model with its coupled FDB replaced by two ball bearings (the
geometry of examples/hdd_3disk.toml's commented bearing) at the journals' heights; the film
speed table is made before the timing (it is cached on disk by the commands).

    PYTHONPATH=src python benchmarks/bench_fdb_sweep.py
"""

from __future__ import annotations

import copy
import time
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

from spindyn.model.build import Model
from spindyn.model.loader import read_model_data, validate_model_data
from spindyn.solvers.sweep import sweep_modes

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "fdb_spindle.toml"
SPEEDS_RAD_S = list(np.linspace(1000.0, 15000.0, 15) * np.pi / 30.0)
N_MODES = 30
BALL = {
    "ball_diameter_m": 2.0e-3,
    "pitch_diameter_m": 9.0e-3,
    "n_balls": 8,
    "inner_conformity": 0.52,
    "outer_conformity": 0.53,
    "contact_angle_deg": 25.0,
    "axial_preload_n": 5.0,
}


def on_ball_bearings(data: dict) -> dict:
    """The model with its FDB replaced by a ball bearing at each journal."""
    out = copy.deepcopy(data)
    (fdb,) = [b for b in out["bearings"] if "fdb" in b]
    balls = []
    for i, journal in enumerate(fdb["fdb"]["journals"]):
        z = journal["z_m"]
        balls.append(
            {
                "name": f"ball{i}",
                "rotating": {**fdb["rotating"], "z_m": z},
                "stationary": {**fdb["stationary"], "z_m": z},
                "geometry": {**BALL, "contact_faces_up": i == 0},
            }
        )
    out["bearings"] = [b for b in out["bearings"] if b is not fdb] + balls
    return out


def per_speed(system) -> tuple[float, list[str]]:  # type: ignore[no-untyped-def]
    sweep_modes(system, SPEEDS_RAD_S[:2], N_MODES, n_workers=1)  # tables, decomposition
    best = np.inf
    for _ in range(3):
        t = time.perf_counter()
        sets = sweep_modes(system, SPEEDS_RAD_S, N_MODES, n_workers=1)
        best = min(best, time.perf_counter() - t)
    return best / len(SPEEDS_RAD_S), sorted({m.solver for m in sets})


def main() -> None:
    threadpool_limits(1)
    data = read_model_data(EXAMPLE)
    fdb = Model(spec=validate_model_data(data, EXAMPLE)).build_system()
    ball = Model(spec=validate_model_data(on_ball_bearings(data), EXAMPLE)).build_system()
    t_ball, paths_ball = per_speed(ball)
    t_fdb, paths_fdb = per_speed(fdb)
    print(f"{len(SPEEDS_RAD_S)} speeds 1000-15000 rpm, {N_MODES} modes, one worker")
    print(f"baseline: on two ball bearings  {t_ball * 1e3:7.2f} ms/speed ({paths_ball})")
    print(
        f"coupled FDB (journals + thrust) {t_fdb * 1e3:7.2f} ms/speed ({paths_fdb}) = "
        f"{t_fdb / t_ball:4.1f} x the baseline (issue 22: <= 2 x)"
    )


if __name__ == "__main__":
    main()
