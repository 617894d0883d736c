"""Benchmark 2: the fine HDD model (3 disks of 32 x 256 elements, ~100 000 DOF), 51 speeds.

Run: PYTHONPATH=src python benchmarks/bench_fine_model.py
Prints the model build time, the harmonic decomposition time, the sweep time (51 speeds,
0-10 000 rpm, 30 modes, 2 workers) and the peak memory (ru_maxrss). The sweep is streamed:
each speed's ModeSet is reduced to its frequencies and largest residual as soon as it is done
(51 ModeSets of 30 complex shapes of 10^5 DOF would hold 2.4 GB by themselves).
"""

from __future__ import annotations

import os
import resource
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from _models import hdd_system, machine
from threadpoolctl import threadpool_limits

from spindyn.harmonics.decomposition import harmonic_transformation
from spindyn.solvers.cyclic import solve_cyclic

N_SPEEDS, N_MODES, N_WORKERS = 51, 30, 2


def main() -> None:
    print(f"machine: {machine()}; load average {os.getloadavg()[0]:.1f}")
    t0 = time.perf_counter()
    system = hdd_system(32, 256)
    print(f"model: {system.n_dofs} DOF, built in {time.perf_counter() - t0:.1f} s", flush=True)
    speeds = np.linspace(0.0, 10_000 * np.pi / 30, N_SPEEDS)
    t0 = time.perf_counter()
    dec = harmonic_transformation(system)
    t_dec = time.perf_counter() - t0

    def one(w: float) -> tuple[np.ndarray, float]:
        modes = solve_cyclic(system, w, N_MODES, dec)
        return modes.frequencies_hz, float(modes.residuals.max())

    t1 = time.perf_counter()
    with threadpool_limits(limits=1), ThreadPoolExecutor(N_WORKERS) as pool:
        results = list(pool.map(one, speeds))
    t_sweep = time.perf_counter() - t1
    peak_gb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6
    freqs = np.array([f for f, _ in results])
    print(f"harmonic decomposition: {t_dec:.1f} s, {len(dec.blocks)} blocks")
    print(
        f"sweep ({N_SPEEDS} speeds, {N_MODES} modes, {N_WORKERS} workers): {t_sweep:.1f} s "
        f"({t_sweep / N_SPEEDS:.2f} s/speed); decomposition + sweep {t_dec + t_sweep:.1f} s"
    )
    print(f"peak memory (ru_maxrss): {peak_gb:.2f} GB")
    print(f"largest backward error: {max(r for _, r in results):.1e}")
    print(f"lowest frequencies at rest / 10 000 rpm [Hz]: {freqs[0, :4]} / {freqs[-1, :4]}")


if __name__ == "__main__":
    main()
