"""Benchmark 3: time per speed and peak memory of the cyclic solver against model size.

Run: PYTHONPATH=src python benchmarks/bench_scaling.py [--max-dofs N]

Models: the paper's HDD spindle with its 3 disks meshed n_r x n_theta (up to 64 x 256), and
the long multi-disk stack (6 and 12 disks on the same spindle, ``_models.stack_system``).
Each model runs in its own subprocess, so that its peak memory (ru_maxrss) is its own: model
build, harmonic decomposition (once per sweep), mean time per speed of ``solve_cyclic`` over 3
speeds (30 modes, one thread, the modes kept in harmonic coordinates as a Campbell sweep
keeps them, eq. N.7), and the post-processing of those speeds (degenerate resolution,
tracking, naming; ``analysis.modal_results``). The log-log slopes of time per
speed and of peak memory against DOF are fitted with np.polyfit. ``--max-dofs`` skips the
models above that size (1e6 DOF needs ~20 GB and minutes per speed).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time

import numpy as np

CASES = (
    (3, 4, 32),
    (3, 8, 64),
    (3, 16, 128),
    (3, 32, 256),
    (3, 64, 256),
    (6, 32, 256),
    (12, 32, 256),
    (12, 64, 256),
)
"""(disks, n_r, n_theta); DOF ~ 4 n_r n_theta per disk."""
SPEEDS_RAD_S = (0.0, 523.6, 1047.2)
N_MODES = 30


def one(n_disks: int, n_r: int, n_t: int) -> dict[str, float]:
    from _models import hdd_system, stack_system
    from threadpoolctl import threadpool_limits

    from spindyn.analyses.campbell import modal_results
    from spindyn.harmonics.block_pencil import mass_and_gyroscopic
    from spindyn.harmonics.decomposition import harmonic_transformation
    from spindyn.modal.degenerate import resolve_degenerate_mode_sets
    from spindyn.modal.tracking import ModeTracker
    from spindyn.solvers.cyclic import solve_cyclic

    t0 = time.perf_counter()
    system = hdd_system(n_r, n_t) if n_disks == 3 else stack_system(n_disks, n_r, n_t)
    t_build = time.perf_counter() - t0
    t0 = time.perf_counter()
    dec = harmonic_transformation(system)
    t_dec = time.perf_counter() - t0
    with threadpool_limits(limits=1):
        t0 = time.perf_counter()
        # in harmonic coordinates, as a Campbell sweep keeps them (eq. N.7)
        sets = [solve_cyclic(system, w, N_MODES, dec, harmonic=True) for w in SPEEDS_RAD_S]
        t_speed = (time.perf_counter() - t0) / len(SPEEDS_RAD_S)
        rpm = [30 * w / np.pi for w in SPEEDS_RAD_S]

        def post() -> None:  # speed by speed, as campbell() batches a model of this size
            tracker = ModeTracker(system.mass, system=system)
            for modes, r in zip(sets, rpm, strict=True):
                done = resolve_degenerate_mode_sets(system, [modes], operators=mass_and_gyroscopic)
                ((_, aligned),) = tracker.add_many(done)
                modal_results(system, [aligned], [r], keep_shapes=False)

        post()  # first call: imports and the per-system operators (once per run)
        t0 = time.perf_counter()
        post()
        t_post = (time.perf_counter() - t0) / len(SPEEDS_RAD_S)
    return {
        "n_disks": n_disks,
        "n_r": n_r,
        "n_t": n_t,
        "dofs": system.n_dofs,
        "build_s": t_build,
        "decomposition_s": t_dec,
        "per_speed_s": t_speed,
        "post_per_speed_s": t_post,
        "blocks": len(dec.blocks) if dec is not None else 0,
        "peak_rss_bytes": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
    }


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--max-dofs", type=float, default=1.1e6)
    parser.add_argument("--one", nargs=3, type=int, metavar=("DISKS", "NR", "NT"))
    opts = parser.parse_args()
    if opts.one:
        print(json.dumps(one(*opts.one)))
        return
    from _models import machine

    print(f"machine: {machine()}; load average {os.getloadavg()[0]:.1f}")
    rows = []
    for n_disks, n_r, n_t in CASES:
        if n_disks * 4 * n_r * n_t > opts.max_dofs:
            print(f"{n_disks} disks {n_r} x {n_t}: skipped (above --max-dofs)")
            continue
        out = subprocess.run(
            [sys.executable, __file__, "--one", str(n_disks), str(n_r), str(n_t)],
            capture_output=True,
            text=True,
            check=True,
        )
        r = json.loads(out.stdout.strip().splitlines()[-1])
        rows.append(r)
        print(
            f"{n_disks:2d} disks {n_r:2d} x {n_t:3d}: {r['dofs']:8d} DOF, "
            f"build {r['build_s']:.2f} s, "
            f"decomposition {r['decomposition_s']:.2f} s ({r['blocks']} blocks), "
            f"{1e3 * r['per_speed_s']:.0f} ms/speed solve + {1e3 * r['post_per_speed_s']:.0f} "
            f"ms/speed post-processing, peak RSS {r['peak_rss_bytes'] / 2**20:.0f} MiB",
            flush=True,
        )
    if len(rows) >= 2:
        dofs = np.log([r["dofs"] for r in rows])
        for key, what in (
            ("per_speed_s", "time per speed (solve)"),
            ("post_per_speed_s", "time per speed (post-processing)"),
            ("peak_rss_bytes", "peak memory"),
        ):
            slope = np.polyfit(dofs, np.log([r[key] for r in rows]), 1)[0]
            print(f"log-log slope of {what} vs DOF: {slope:.2f}")


if __name__ == "__main__":
    main()
