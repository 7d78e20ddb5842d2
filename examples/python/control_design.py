"""Control design: linearize the arm at the goal pose and read off its vibration modes.

    python examples/python/control_design.py [--goal-deg A B]

At the static pose under gravity with the joints at the goal angles, `Arm.linearize` gives
the exact `xdot = A x + B tau`. The eigenvalues of A with the joints held (the joint
torques eliminated so the joint accelerations stay zero) give natural frequencies and
damping ratios; without holding them, A's own eigenvalues are the free arm's. The held
frequencies are compared with `flexarm.modes`, which linearizes the same locked arm.
"""

from __future__ import annotations

import argparse

import numpy as np

import flexarm


def locked_matrix(a: np.ndarray, b: np.ndarray, n: int) -> np.ndarray:
    """The elastic block of the state matrix with the joints held still."""
    a2, b2 = a[n:, :], b[n:, :]
    tau = -np.linalg.solve(b2[:2], a2[:2])  # torques that keep the joint accelerations zero
    rows = a2 + b2 @ tau
    keep = [i for i in range(2 * n) if i % n >= 2]  # elastic coordinates and rates
    top = np.eye(2 * n)[[n + i for i in range(2, n)]][:, keep]
    return np.vstack([top, rows[2:][:, keep]])


def modes_of(a: np.ndarray) -> list[tuple[float, float]]:
    """(natural frequency in rad/s, damping ratio) of each oscillatory eigenvalue pair."""
    lam = np.linalg.eigvals(a)
    out = [(abs(v), -v.real / abs(v)) for v in lam if v.imag > 0]
    return sorted(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--goal-deg", type=float, nargs=2, default=[45.0, 45.0])
    ap.add_argument("--damping-ratio", type=float, default=0.02)
    args = ap.parse_args()

    sets = {"initial.joints_deg": args.goal_deg, "model.damping_ratio": args.damping_ratio}
    arm = flexarm.Arm(set=sets)
    q = arm.static_equilibrium(np.radians(args.goal_deg))
    a, b = arm.linearize(q)
    n = arm.dof
    held = modes_of(locked_matrix(a, b, n))
    free = modes_of(a)
    reference = flexarm.modes(set=sets)["arm_locked"]["omega_rad_s"]
    print(f"goal {args.goal_deg} deg, {n} coordinates: {', '.join(arm.coordinates)}")
    print("joints held:   omega (rad/s)   f (Hz)   damping   flexarm.modes omega")
    for (w, z), ref in zip(held, reference):
        print(f"              {w:12.4f} {w / (2 * np.pi):9.3f} {z:9.4f}   {ref:12.4f}")
    print("joints free (no control):")
    for w, z in free:
        print(f"              {w:12.4f} {w / (2 * np.pi):9.3f} {z:9.4f}")
    worst = max(abs(w - ref) / ref for (w, _), ref in zip(held, reference))
    print(f"largest relative difference from flexarm.modes: {worst:.2e} "
          "(modes linearizes at the undeformed pose, this at the static sag)")


if __name__ == "__main__":
    main()
