"""Quick start: the thesis move (the default job), its joint angles and tip deflections.

    python examples/python/quickstart.py [--end-time S] [--out DIR]

Prints what the run reached and, when matplotlib is installed, draws the joint angles
against the reference and the tip deflections into DIR/quickstart.png.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import flexarm


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--end-time", type=float, default=4.0, help="simulated time (s)")
    ap.add_argument("--out", type=Path, default=Path("flexarm-out/python"), help="folder")
    args = ap.parse_args()

    run = flexarm.run(set={"simulation.end_time": args.end_time, "outputs.plots": False})
    s = run.summary
    print(f"{s['model']['kind']}, {len(run)} samples, {s['solver']['method']}, "
          f"{s['stats']['steps']} steps")
    print(f"theta1 at the end: {np.degrees(run['theta1'][-1]):.4f} deg, "
          f"largest tip deflection of link 2: {np.abs(run['w2_tip']).max() * 1e3:.3f} mm")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no plot")
        return
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    for j in ("1", "2"):
        ax1.plot(run.t, np.degrees(run[f"theta{j}"]), label=f"theta{j}")
        ax1.plot(run.t, np.degrees(run[f"theta{j}_ref"]), "--", label=f"theta{j} reference")
        ax2.plot(run.t, run[f"w{j}_tip"] * 1e3, label=f"w{j} at the tip")
    ax1.set_ylabel("joint angle (deg)")
    ax2.set_ylabel("tip deflection (mm)")
    ax2.set_xlabel("t (s)")
    ax1.legend()
    ax2.legend()
    args.out.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out / "quickstart.png", dpi=100)
    print(f"plot: {args.out / 'quickstart.png'}")


if __name__ == "__main__":
    main()
