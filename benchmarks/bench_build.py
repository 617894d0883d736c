"""Build and harmonic decomposition times of the fine model: examples/hdd_3disk.toml with its
three disks meshed 32 x 256 (98 405 DOF), the model the user waits for (issue 13).

    PYTHONPATH=src python benchmarks/bench_build.py [--repeat N]

Prints the wall time of the whole build (parts + synthesis), of ``synthesize`` alone and of
``harmonic_transformation``, each the best of N runs in this process (the first run included
in the listing).
"""

from __future__ import annotations

import argparse
import time

from _models import hdd_system, machine

import spindyn.model.build as model_build
from spindyn.harmonics.decomposition import harmonic_transformation


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--radial", type=int, default=32)
    parser.add_argument("--circumferential", type=int, default=256)
    args = parser.parse_args()
    synthesize = model_build.synthesize
    spent: dict[str, float] = {}

    def timed_synthesize(*a, **k):  # type: ignore[no-untyped-def]
        start = time.perf_counter()
        out = synthesize(*a, **k)
        spent["synthesize"] = time.perf_counter() - start
        return out

    model_build.synthesize = timed_synthesize
    print(machine())
    rows = []
    for _ in range(args.repeat):
        start = time.perf_counter()
        system = hdd_system(args.radial, args.circumferential)
        build = time.perf_counter() - start
        start = time.perf_counter()
        dec = harmonic_transformation(system)
        harmonic = time.perf_counter() - start
        rows.append((build, spent["synthesize"], harmonic))
        print(
            f"{system.n_dofs} DOF: build {build:.3f} s (synthesize {spent['synthesize']:.3f} s), "
            f"harmonic_transformation {harmonic:.3f} s ({0 if dec is None else len(dec.blocks)} "
            "blocks)"
        )
    best = [min(r[i] for r in rows) for i in range(3)]
    print(f"best: build {best[0]:.3f} s, synthesize {best[1]:.3f} s, harmonic {best[2]:.3f} s")


if __name__ == "__main__":
    main()
