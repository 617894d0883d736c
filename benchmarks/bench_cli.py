"""Benchmark 5: the commands as users run them (wall time and peak memory), beside the solver.

Run: PYTHONPATH=src python benchmarks/bench_cli.py [--fine] [--memory] [--repeat N]

Every command runs as a subprocess of a small wrapper that times it (wall clock, start-up
included) and reads its peak resident memory from getrusage(RUSAGE_CHILDREN).ru_maxrss (the
largest of the command and its forked workers). In the same run it measures the baseline, the
dense state-space QR (``solvers/dense.py::solve_state_space``) on one speed of the paper's model
(mean of 3 speeds), and the solver alone (``sweep_modes`` in-process, 101 speeds); every figure
is printed with its ratio per speed against that baseline.

--fine   also the fine model (disks 32 x 256, ~1e5 DOF), 51 speeds x 30 modes, as in issue 13.
--memory also the peak memory of a 200- and a 20 000-speed sweep of the example (flatness).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from _models import REPO, hdd_system, machine
from threadpoolctl import threadpool_limits

EXAMPLE = str(REPO / "examples" / "hdd_3disk.toml")
FINE = [
    "--set",
    "disks.*.mesh.n_radial=32",
    "--set",
    "disks.*.mesh.n_circumferential=256",
    "--set",
    "disks.*.mesh.radial_grading=1.0",
]
WRAPPER = """
import json, resource, subprocess, sys, time
t0 = time.perf_counter()
code = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL).returncode
wall = time.perf_counter() - t0
rss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024
print(json.dumps({"wall_s": wall, "peak_rss_bytes": rss, "code": code}))
"""


def run_command(args: list[str], repeat: int) -> dict[str, float]:
    """Best wall time of ``repeat`` runs and the largest peak RSS of ``spindyn ARGS``."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MPLBACKEND="Agg")
    env["PYTHONPATH"] = str(REPO / "src") + os.pathsep + env.get("PYTHONPATH", "")
    walls, rss = [], 0.0
    for _ in range(repeat):
        out = subprocess.run(
            [sys.executable, "-c", WRAPPER, sys.executable, "-m", "spindyn", *args],
            capture_output=True,
            text=True,
            env=env,
            check=True,
        )
        record = json.loads(out.stdout.strip().splitlines()[-1])
        if record["code"] != 0:
            raise RuntimeError(f"spindyn {' '.join(args)} exited {record['code']}")
        walls.append(record["wall_s"])
        rss = max(rss, record["peak_rss_bytes"])
    return {"wall_s": min(walls), "median_s": float(np.median(walls)), "peak_rss_bytes": rss}


def dense_baseline_s() -> float:
    """Mean time of the dense state-space QR on one speed of the paper's model [s]."""
    from spindyn.solvers.dense import solve_state_space

    system = hdd_system()
    speeds = (0.0, 523.6, 1047.2)
    with threadpool_limits(limits=1):
        t0 = time.perf_counter()
        for w in speeds:
            solve_state_space(system, w, 30)
        return (time.perf_counter() - t0) / len(speeds)


def solver_only_s(n_speeds: int = 101, harmonic: bool = False) -> float:
    """The sweep alone on the paper's model, 101 speeds, 45 modes (what the 30-mode Campbell
    diagram solves), 2 workers [s]: certified modes kept in harmonic coordinates, as
    ``campbell`` keeps them (``harmonic``), or expanded to the model's DOFs (``sweep_modes``)."""
    from spindyn.solvers.sweep import iter_sweep_modes

    system = hdd_system()
    speeds = list(np.linspace(0.0, 10_000 * np.pi / 30, n_speeds))
    with threadpool_limits(limits=1):
        t0 = time.perf_counter()
        for _ in iter_sweep_modes(system, speeds, 45, harmonic_shapes=harmonic):
            pass
        return time.perf_counter() - t0


STAGES = """
import time
t0 = time.perf_counter(); c0 = time.process_time()
def mark(name, _t=[t0, c0]):
    t, c = time.perf_counter(), time.process_time()
    print(f"{name}: {t - _t[0]:.3f} s wall, {c - _t[1]:.3f} s CPU", flush=True)
    _t[0], _t[1] = t, c
import numpy as np
import spindyn.analyses.campbell as analysis
from spindyn.cli.common import load_model_arg
from spindyn.modal.tracking import ModeTracker
from spindyn.results import CsvStream
from spindyn.harmonics.block_pencil import block_of_rows, mass_and_gyroscopic
from spindyn.solvers.sweep import iter_sweep_modes
mark("imports (analysis, plotting)")
class A: model = EXAMPLE; set = []
model = load_model_arg(A); system = model.build_system()
mark("model load + build")
speeds = np.linspace(0.0, 10000.0, 101)
raw = list(iter_sweep_modes(system, list(analysis.rpm_to_rad_s(speeds)), 45, harmonic_shapes=True))
mark("sweep (solver, 101 speeds, 45 modes, kept in harmonic coordinates as campbell does)")
sets = analysis.resolve_degenerate_mode_sets(
    system, raw, operators=mass_and_gyroscopic, block_of_rows=block_of_rows
)
mark("degenerate resolution")
tracked = ModeTracker(system.mass, system=system).add_many(sets)
kept = [m.subset(analysis._lowest(m, 30)) for _, m in tracked]
mark("tracking")
results = analysis.modal_results(system, kept, list(speeds), keep_shapes=False)
mark("energies + naming")
stream = CsvStream(OUT + ".csv")
for r, (ids, _) in zip(results, tracked):
    stream.write(r.rows(ids[: len(r.labels)]))
stream.commit()
mark("CSV")
result = analysis.campbell(system, speeds, n_modes=30, keep_modal_results=False)
mark("campbell() again, end to end in-process (workers resolve and name, parent tracks)")
import matplotlib.backends.backend_agg, matplotlib.figure
mark("matplotlib import")
from spindyn.plotting.campbell import plot_campbell
from spindyn.plotting.figure import save_png
save_png(plot_campbell(result).figure, OUT + ".png")
mark("plot + write PNG (as the command draws it)")
"""


def stages() -> None:
    """Time the stages of ``spindyn campbell EXAMPLE --modes 30`` in one fresh process."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MPLBACKEND="Agg")
    env["PYTHONPATH"] = str(REPO / "src") + os.pathsep + env.get("PYTHONPATH", "")
    with tempfile.TemporaryDirectory() as tmp:
        code = f"EXAMPLE = {EXAMPLE!r}; OUT = {str(Path(tmp) / 'c')!r}\n" + STAGES
        out = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True
        )
    print("stages of campbell EXAMPLE --modes 30 in one process:")
    print("  " + out.stdout.strip().replace("\n", "\n  "))


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--fine", action="store_true")
    parser.add_argument("--memory", action="store_true")
    parser.add_argument("--repeat", type=int, default=3)
    opts = parser.parse_args()
    print(f"machine: {machine()}; load average {os.getloadavg()[0]:.1f}")
    stages()
    dense = dense_baseline_s()
    print(f"baseline: dense state-space QR, one speed of the paper model: {dense:.3f} s")
    for harmonic, what in ((True, "kept in harmonic coordinates, as campbell"), (False, "in q")):
        solver = min(solver_only_s(harmonic=harmonic) for _ in range(opts.repeat))
        print(
            f"solver only (101 speeds, 45 modes, in-process, modes {what}, best of "
            f"{opts.repeat}): {solver:.3f} s = {1e3 * solver / 101:.1f} ms/speed, "
            f"{dense / (solver / 101):.0f}x the dense QR per speed"
        )
    with tempfile.TemporaryDirectory() as tmp:
        out = str(Path(tmp) / "out")
        cases: list[tuple[str, list[str], int]] = [
            ("spindyn --help", ["--help"], 0),
            ("spindyn check EXAMPLE", ["check", EXAMPLE], 0),
            (
                "spindyn campbell EXAMPLE --modes 30 (101 speeds, CSV + PNG)",
                ["campbell", EXAMPLE, "--modes", "30", "--out", out],
                101,
            ),
            (
                "spindyn modes EXAMPLE --rpm 5400 (12 modes, 12 pictures)",
                ["modes", EXAMPLE, "--rpm", "5400", "--out", out],
                1,
            ),
        ]
        if opts.fine:
            cases.append(
                (
                    "fine model: campbell --rpm 0:10000:51 --modes 30",
                    [
                        "campbell",
                        EXAMPLE,
                        "--rpm",
                        "0:10000:51",
                        "--modes",
                        "30",
                        "--out",
                        out,
                        *FINE,
                    ],
                    51,
                )
            )
        if opts.memory:
            for n in (200, 20_000):
                cases.append(
                    (
                        f"campbell EXAMPLE --rpm 0:10000:{n} --modes 30 (memory)",
                        [
                            "campbell",
                            EXAMPLE,
                            "--rpm",
                            f"0:10000:{n}",
                            "--modes",
                            "30",
                            "--out",
                            out,
                        ],
                        n,
                    )
                )
        peaks = {}
        for title, args, n_speeds in cases:
            repeat = opts.repeat if n_speeds <= 101 else 1
            r = run_command(args, repeat)
            peaks[n_speeds] = r["peak_rss_bytes"]
            line = (
                f"{title}: {r['wall_s']:.2f} s wall (median {r['median_s']:.2f} s of {repeat}), "
                f"peak RSS {r['peak_rss_bytes'] / 2**20:.0f} MiB"
            )
            if n_speeds:
                per_speed = r["wall_s"] / n_speeds
                line += (
                    f"; {1e3 * per_speed:.1f} ms/speed = {dense / per_speed:.0f}x the dense QR "
                    "per speed (paper-model baseline)"
                )
            print(line, flush=True)
        if opts.memory:
            ratio = peaks[20_000] / peaks[200]
            growth = (peaks[20_000] - peaks[200]) / (20_000 - 200)
            print(
                f"peak memory 20 000 / 200 speeds: {ratio:.2f}; growth {growth / 1e3:.1f} kB a "
                "speed (the records the result keeps: 32 bytes a mode, plus the label counts)"
            )


if __name__ == "__main__":
    main()
