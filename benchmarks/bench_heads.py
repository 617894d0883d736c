"""Heads on the paper model (examples/hdd_3disk_heads.toml, six heads): the cost per speed of
the heads' paths (spindyn.analyses.heads_reduced, run by the chain runner) against the
head-free model's sweep (cyclic path) and against the registry's chain on the model with heads
(what a sweep of it costs without the heads' paths), measured in the same run; serially (one
worker, one BLAS thread) so that the ratios compare algorithms, and on two workers as the
commands run.

    PYTHONPATH=src python benchmarks/bench_heads.py [--speeds 21] [--chain-speeds 1]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

from spindyn.analyses.heads_reduced import sweep_head_modes
from spindyn.model.build import Model, load_model
from spindyn.model.loader import read_model_data, validate_model_data
from spindyn.model.overrides import apply_overrides
from spindyn.solvers.sweep import sweep_modes

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
N_MODES = 30


REPEAT = 3
"""Each measurement is the best of this many runs (other processes share the machine)."""


def _timed(fn, repeat: int = REPEAT):
    best, out = float("inf"), None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return out, best


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--speeds", type=int, default=21)
    parser.add_argument(
        "--chain-speeds",
        type=int,
        default=1,
        help="speeds of the registry chain on the model with heads (slow)",
    )
    args = parser.parse_args()
    threadpool_limits(1)
    rpm = np.linspace(0.0, 10_000.0, args.speeds)
    rad = rpm * np.pi / 30.0
    free = load_model(EXAMPLES / "hdd_3disk.toml").build_system()
    path = EXAMPLES / "hdd_3disk_heads.toml"
    damped = load_model(path).build_system()
    data = apply_overrides(read_model_data(path), ["heads.*.slider.air_bearing_damping_n_s_m=0.0"])
    conservative = Model(spec=validate_model_data(data, path)).build_system()
    print(
        f"paper model: {free.n_dofs} DOF; with six heads {damped.n_dofs} DOF; "
        f"{args.speeds} speeds 0-10000 rpm, {N_MODES} modes"
    )
    for workers in (1, 2):
        _, t_free = _timed(lambda w=workers: sweep_modes(free, rad, N_MODES, "auto", n_workers=w))
        per_free = t_free / len(rpm)
        print(f"{workers} worker(s): head-free sweep (cyclic) {per_free * 1e3:7.1f} ms/speed")
        for name, system in (("damped air bearings", damped), ("undamped", conservative)):

            def whole(system=system, w=workers):
                system.memo.clear()  # the basis made again: it is part of a sweep's cost
                return sweep_head_modes(system, list(rad), N_MODES, n_workers=w)

            sets, t_solve = _timed(whole)
            per = t_solve / len(rpm)
            paths = sorted({m.attempts[-1].solver for m in sets})
            print(
                f"  heads, {name:20s}: {per * 1e3:7.1f} ms/speed = {per / per_free:5.1f} x "
                f"head-free (the basis included); accepted by {paths}"
            )
    chain = rad[: args.chain_speeds]
    if not len(chain):
        return
    sets, t_chain = _timed(
        lambda: sweep_modes(damped, chain, N_MODES, "auto", n_workers=1), repeat=1
    )
    per_chain = t_chain / len(chain)
    print(
        f"registry chain on the damped model: {per_chain:7.1f} s/speed = "
        f"{per_chain / per_free:7.0f} x the 2-worker head-free sweep "
        f"({sets[0].attempts[-1].solver})"
    )


if __name__ == "__main__":
    main()
