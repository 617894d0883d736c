"""Benchmark 1: Campbell sweep of the paper's model, fast solver vs dense state-space QR.

Run: PYTHONPATH=src python benchmarks/bench_campbell_paper.py
Prints the whole-sweep time (101 speeds, 0-10 000 rpm, 30 modes, solver="auto", which is the
cyclic harmonic-block solver on this model) with 1 and 2 workers, the dense time per speed
(measured on a few speeds in the same run), the ratio, the largest relative frequency
difference between the two on those speeds, and the one-core cost of one speed of the cyclic
solver with the sweep's certified lateral basis (docs/theory.md, eqs. S.23-S.26), after the
decomposition and the training (which the whole-sweep times include).
"""

from __future__ import annotations

import os
import time

import numpy as np
from _models import hdd_system, machine
from threadpoolctl import threadpool_limits

from spindyn.harmonics.decomposition import harmonic_transformation
from spindyn.infra.blas import blas_threads
from spindyn.solvers.cyclic import solve_cyclic, train_lateral_basis
from spindyn.solvers.dense import solve_state_space
from spindyn.solvers.sweep import sweep_modes

N_SPEEDS, N_MODES, N_DENSE, N_PASSES = 101, 30, 5, 5


def main() -> None:
    system = hdd_system()
    speeds = np.linspace(0.0, 10_000 * np.pi / 30, N_SPEEDS)
    t0 = time.perf_counter()
    dec = harmonic_transformation(system)
    t_dec = time.perf_counter() - t0
    with blas_threads(1):
        t0 = time.perf_counter()
        lateral, trained = train_lateral_basis(system, dec, speeds, N_MODES)
        t_train = time.perf_counter() - t0
        passes = []
        for _ in range(N_PASSES):  # best and median of a few passes: the machine is shared
            t0 = time.perf_counter()
            for w in speeds:
                solve_cyclic(system, w, N_MODES, dec, lateral=lateral)
            passes.append((time.perf_counter() - t0) / N_SPEEDS)
        t0 = time.perf_counter()
        for w in speeds[:: N_SPEEDS // 10]:
            solve_cyclic(system, w, N_MODES, dec)
        t_full = (time.perf_counter() - t0) / len(speeds[:: N_SPEEDS // 10])
    sweeps = {}
    for workers in (1, 2):
        t0 = time.perf_counter()
        fast = sweep_modes(system, speeds, N_MODES, solver="auto", n_workers=workers)
        sweeps[workers] = time.perf_counter() - t0
    idx = np.linspace(0, N_SPEEDS - 1, N_DENSE).round().astype(int)
    t0 = time.perf_counter()
    with threadpool_limits(limits=2):
        dense = [solve_state_space(system, speeds[i], N_MODES) for i in idx]
    t_dense = (time.perf_counter() - t0) / N_DENSE
    diff = max(
        float(np.max(np.abs(fast[i].frequencies_hz / d.frequencies_hz - 1.0)))
        for i, d in zip(idx, dense, strict=True)
    )
    best = min(sweeps.values())
    per_speed = best / N_SPEEDS
    print(f"machine: {machine()}; load average {os.getloadavg()[0]:.1f}")
    print(f"model: {system.n_dofs} DOF; {N_SPEEDS} speeds, {N_MODES} modes")
    sizes = sorted({dec.blocks[b.twin].size for b in dec.blocks}, reverse=True)
    print(
        f"harmonic decomposition: {t_dec * 1e3:.0f} ms, {len(dec.blocks)} blocks, "
        f"{len({b.twin for b in dec.blocks})} distinct, sizes {sizes}, "
        f"coupling error {dec.coupling_error:.1e}"
    )
    print(f"solver used: {fast[0].solver}")
    size = 0 if lateral is None else lateral.size
    print(
        f"lateral basis: {size} complex vectors from {len(trained)} training speeds, "
        f"trained in {t_train * 1e3:.0f} ms"
    )
    print(
        f"one speed, one core: {min(passes) * 1e3:.2f} ms best, "
        f"{np.median(passes) * 1e3:.2f} ms median of {N_PASSES} passes with the lateral basis; "
        f"{t_full * 1e3:.2f} ms with the full lateral block"
    )
    for workers, t in sweeps.items():
        print(
            f"fast sweep, {workers} worker(s): {t:.3f} s total, {t / N_SPEEDS * 1e3:.2f} ms/speed"
        )
    print(f"dense QR: {t_dense:.3f} s/speed (mean of {N_DENSE} speeds)")
    print(f"speed-up per speed: {t_dense / per_speed:.0f}x")
    print(f"max relative frequency difference vs dense: {diff:.2e}")


if __name__ == "__main__":
    main()
