#!/usr/bin/env python3
"""Wall time of a 64-point kbc.sweep (K x eps, 8 x 8, over scenarios/paper_linear_noise.yaml, 20000 samples each) on a Dask
LocalCluster of 1 and of 2 worker processes (one thread each), and kbc sweep's numbers for the same grid
to compare with (the largest MS difference).

    PYTHONPATH=build/release/python python3 python/tests/sweep_wall_time.py build/release/tools/kbc
"""
import json
import pathlib
import subprocess
import sys
import time

from distributed import Client, LocalCluster

import kbc

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIO = str(ROOT / "scenarios" / "paper_linear_noise.yaml")
STEPS = 20000
GRID = {"K": [0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9], "eps": [0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2]}


def main():
    program = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "build/release/tools/kbc")
    args = [program, "sweep", SCENARIO, "--format", "json", "--jobs", "2", "--steps", str(STEPS)]
    for name, values in GRID.items():
        args += ["--grid", f"{name}=" + ",".join(kbc.yaml_text(v) for v in values)]
    expected = json.loads(subprocess.run(args, capture_output=True, text=True, check=True).stdout)["points"]
    for workers in (1, 2, 1, 2):  # twice each: the machine is shared
        with LocalCluster(n_workers=workers, threads_per_worker=1, dashboard_address=None) as cluster, \
                Client(cluster) as client:
            client.submit(lambda: None).result()  # the workers up
            start = time.perf_counter()
            points = kbc.sweep(SCENARIO, GRID, client=client, steps=STEPS)
            seconds = time.perf_counter() - start
        worst = max(abs(p["ms_kbc"] - q["ms_kbc"]) for p, q in zip(points, expected))
        print(f"{len(points)} points on {workers} Dask worker{'s' if workers > 1 else ''}: {seconds:.1f} s; "
              f"identical to kbc sweep: {points == expected}, largest MS difference {worst}")


if __name__ == "__main__":
    main()
