#!/usr/bin/env python3
"""Where a control engineer starts: sweep the paper's search parameters K and eps over a scenario on a
Dask cluster, draw the mean-square tracking error over (K, eps) and the tracking of the best setting.

    PYTHONPATH=build/release/python python3 examples/sweep_surface.py --out out/surface.png
    ... --scheduler tcp://HOST:8786     # a running cluster (dask-scheduler, dask-worker on each machine)

Without --scheduler it starts a LocalCluster of --workers processes. Headless: matplotlib's Agg backend.
"""
import argparse
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from distributed import Client, LocalCluster  # noqa: E402

import kbc  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenario", default=str(ROOT / "scenarios" / "paper_linear_sine.yaml"))
    parser.add_argument("--out", default="sweep_surface.png", help="the PNG to write")
    parser.add_argument("--points", type=int, default=8, help="values of K and of eps each (points: its square)")
    parser.add_argument("--steps", type=int, default=None, help="samples per run (default: the scenario's)")
    parser.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes")
    parser.add_argument("--scheduler", help="address of a running Dask scheduler instead of a LocalCluster")
    args = parser.parse_args()

    K = np.round(np.linspace(0.2, 0.9, args.points), 6)
    eps = np.round(np.geomspace(0.001, 0.1, args.points), 6)
    if args.scheduler:
        client, cluster = Client(args.scheduler), None
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, dashboard_address=None)
        client = Client(cluster)
    try:
        points = kbc.sweep(args.scenario, {"K": K, "eps": eps}, client=client, steps=args.steps)
    finally:
        client.close()
        if cluster:
            cluster.close()

    ms = np.full((len(K), len(eps)), np.nan)
    for p in points:
        if p["status"] == "ok":
            ms[p["point"] // len(eps), p["point"] % len(eps)] = p["ms_kbc"]
    best = min((p for p in points if p["status"] == "ok"), key=lambda p: (p["ms_kbc"], p["point"]))
    print(f"{len(points)} points; best K={best['settings']['K']} eps={best['settings']['eps']}: "
          f"MS {best['ms_kbc']:.6g} (servo alone {best['ms_baseline']:.6g})")
    run = kbc.run(args.scenario, set={"controller.parameters.K": best["settings"]["K"],
                                      "controller.parameters.eps": best["settings"]["eps"]}, steps=args.steps)

    figure = plt.figure(figsize=(13, 5))
    surface = figure.add_subplot(1, 2, 1, projection="3d")
    kk, ee = np.meshgrid(K, np.log10(eps), indexing="ij")
    surface.plot_surface(kk, ee, np.log10(ms), cmap="viridis", edgecolor="k", linewidth=0.3)
    surface.set_xlabel("K")
    surface.set_ylabel("log10 eps")
    surface.set_zlabel("log10 MS kbc")
    surface.set_title(f"MS over (K, eps): {run.summary['scenario']}")
    tracking = figure.add_subplot(1, 2, 2)
    t, axis0 = run.trace["k"], run.trace["axis"] == run.trace["axis"][0]
    tracking.plot(t[axis0], run.trace["desired"][axis0], "k--", label="Xd (desired)")
    tracking.plot(t[axis0], run.trace["baseline_output"][axis0], label="servo alone")
    tracking.plot(t[axis0], run.trace["output"][axis0], label="kbc")
    tracking.set_xlabel("sample k")
    tracking.set_ylabel(str(run.trace["axis"][0]))
    tracking.set_title(f"best: K={best['settings']['K']}, eps={best['settings']['eps']}, MS {best['ms_kbc']:.3g}")
    tracking.legend()
    figure.tight_layout()
    pathlib.Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
