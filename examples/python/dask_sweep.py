"""A sweep of payload mass x damping ratio on a Dask cluster of two local workers.

    python examples/python/dask_sweep.py [--quick] [--out DIR]

Each point's resolved scenario travels to a worker, which runs it with its installed
flexarm; the rows come back in grid order as a DataFrame (the columns of `flexarm
sweep`'s results.csv). Prints a table and, with matplotlib, plots the end-effector's
residual vibration against the payload mass, one line per damping ratio.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import flexarm


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="2 x 2 points, 1 s each")
    ap.add_argument("--out", type=Path, default=Path("flexarm-out/python"), help="folder")
    args = ap.parse_args()

    from dask.distributed import Client, LocalCluster

    masses = [1.0, 5.0] if args.quick else [1.0, 3.0, 5.0, 7.0, 9.0, 11.0, 14.0]
    ratios = [0.0, 0.02] if args.quick else [0.0, 0.01, 0.02, 0.05]
    base = {"simulation.end_time": 1.0 if args.quick else 4.0, "outputs.plots": False}
    grid = {"payload.mass": masses, "model.damping_ratio": ratios}
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            rows = flexarm.sweep(None, grid, set=base, client=client)
    metric = "end_effector.residual_amplitude_m"
    table = rows.pivot(index="payload.mass", columns="model.damping_ratio", values=metric)
    print(f"{metric} (m), payload mass (kg) x damping ratio:")
    print(table.to_string(float_format=lambda v: f"{v:.3e}"))
    args.out.mkdir(parents=True, exist_ok=True)
    rows.to_csv(args.out / "dask_sweep.csv", index=False)
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no plot")
        return
    fig, ax = plt.subplots(figsize=(7, 4))
    for zeta in table.columns:
        ax.plot(table.index, table[zeta] * 1e3, "o-", label=f"damping ratio {zeta}")
    ax.set_xlabel("payload mass (kg)")
    ax.set_ylabel("residual vibration amplitude (mm)")
    ax.legend()
    fig.savefig(args.out / "dask_sweep.png", dpi=100)
    print(f"plot: {args.out / 'dask_sweep.png'}")


if __name__ == "__main__":
    main()
