"""flexarm.Arm: the mass matrix, forward dynamics against a run, exact linearization."""

from __future__ import annotations

import numpy as np
import pytest

import flexarm


@pytest.fixture(scope="module")
def fall() -> flexarm.Run:
    """A passive fall sampled finely with tight tolerances (tau = 0 throughout)."""
    return flexarm.run(
        set={
            "control.kind": "none",
            "simulation.end_time": 0.03,
            "simulation.output_dt": 1e-4,
            "simulation.rtol": 1e-10,
            "simulation.atol": 1e-12,
            "outputs.plots": False,
        },
    )


def test_mass_matrix_is_symmetric_positive_definite(fall: flexarm.Run) -> None:
    arm = flexarm.Arm(set={"control.kind": "none"})
    assert arm.dof == 6 and arm.coordinates == fall.coordinates
    for q in fall.q[::50]:
        m = arm.mass_matrix(q)
        assert m.shape == (6, 6)
        assert np.allclose(m, m.T, rtol=0, atol=1e-14 * np.abs(m).max())
        assert np.linalg.eigvalsh(m).min() > 0


def test_forward_dynamics_matches_the_runs_rate_differences(fall: flexarm.Run) -> None:
    arm = flexarm.Arm(set={"control.kind": "none"})
    dt = np.diff(fall.t)
    assert np.allclose(dt, 1e-4)
    q, qd = fall.q, fall.qd
    fd = (qd[2:] - qd[:-2]) / (fall.t[2:] - fall.t[:-2])[:, None]
    worst = 0.0
    for k in range(1, len(fall) - 1, 10):
        tau = [fall["tau1"][k], fall["tau2"][k]]
        a = arm.forward_dynamics(q[k], qd[k], tau)
        worst = max(worst, float(np.linalg.norm(a - fd[k - 1]) / np.linalg.norm(a)))
    assert worst < 2e-3, worst
    # The balance M qdd + h = Q holds at the same state.
    k = len(fall) // 2
    a = arm.forward_dynamics(q[k], qd[k], [0.0, 0.0])
    assert np.allclose(arm.mass_matrix(q[k]) @ a + arm.bias(q[k], qd[k]), 0, atol=1e-9)


def test_energy_is_conserved_along_the_fall(fall: flexarm.Run) -> None:
    arm = flexarm.Arm(set={"control.kind": "none"})
    e = np.array([arm.energy(q, qd) for q, qd in zip(fall.q[::30], fall.qd[::30])])
    assert np.allclose(e, fall["energy"][::30], rtol=1e-12, atol=1e-12)
    assert np.ptp(e) < 1e-6 * abs(e[0])
    parts = arm.energy_parts(fall.q[0], fall.qd[0])
    assert parts["total"] == pytest.approx(e[0]) and parts["kinetic"] == 0.0


def locked_frequencies(a: np.ndarray, b: np.ndarray, n: int) -> np.ndarray:
    """Natural frequencies (rad/s) with the joints held: the torques that keep the joint
    accelerations zero eliminated from (A, B); eigenvalues +-i w of the elastic block."""
    a21 = a[n:, :n]  # d(qdd)/dq
    b2 = b[n:, :]
    tau = -np.linalg.solve(b2[:2], a21[:2, 2:])  # torque per elastic displacement
    k = a21[2:, 2:] + b2[2:] @ tau  # qdd_e = k q_e
    lam = np.linalg.eigvals(-k)
    return np.sort(np.sqrt(lam.real))


@pytest.mark.parametrize(
    "sets",
    [
        {"model.gravity": 0.0},
        {"model.gravity": 0.0, "model.kind": "ttfel", "model.bending_modes": 2},
        {"model.gravity": 0.0, "payload.mass": 3.0, "initial.joints_deg": [30.0, 60.0]},
    ],
)
def test_linearize_at_a_locked_static_pose_gives_the_modes(sets: dict[str, object]) -> None:
    arm = flexarm.Arm(set=sets)
    modes = flexarm.modes(set=sets)
    theta = np.radians(modes["joints_deg"])
    q = arm.static_equilibrium(theta)
    assert np.allclose(q[2:], 0.0, atol=1e-12)  # no gravity: the rest shape is straight
    a, b = arm.linearize(q)
    n = arm.dof
    assert a.shape == (2 * n, 2 * n) and b.shape == (2 * n, 2)
    w = locked_frequencies(a, b, n)
    assert np.allclose(w, modes["arm_locked"]["omega_rad_s"], rtol=1e-9)


def test_linearize_is_the_exact_jacobian() -> None:
    arm = flexarm.Arm(set={"model.damping_ratio": 0.02})
    q = arm.static_equilibrium([0.4, 0.9]) + 1e-3
    qd = np.linspace(-0.2, 0.3, arm.dof)
    tau = np.array([2.0, -1.0])
    a, b = arm.linearize(q, qd, tau)
    n, h = arm.dof, 1e-6
    for j in range(2 * n):
        e = np.zeros(2 * n)
        e[j] = h
        f = lambda x: arm.forward_dynamics(q + x[:n], qd + x[n:], tau)  # noqa: E731
        col = (f(e) - f(-e)) / (2 * h)
        assert np.allclose(a[n:, j], col, rtol=1e-5, atol=1e-6 * np.abs(a[n:]).max())
    assert np.array_equal(a[:n, n:], np.eye(n)) and not a[:n, :n].any()
    for j in range(2):
        dt = np.zeros(2)
        dt[j] = 1.0
        diff = arm.forward_dynamics(q, qd, tau + dt) - arm.forward_dynamics(q, qd, tau)
        assert np.allclose(b[n:, j], diff, rtol=1e-9, atol=1e-12)


def test_static_equilibrium_balances_gravity() -> None:
    arm = flexarm.Arm()
    q = arm.static_equilibrium([0.3, 0.5])
    h = arm.bias(q, np.zeros(arm.dof))
    assert np.abs(h[2:]).max() < 1e-9 * np.abs(h[:2]).max()
    assert q[0] == 0.3 and q[1] == 0.5


def test_wrong_lengths_are_scenario_errors() -> None:
    arm = flexarm.Arm(set={"model.kind": "rr"})
    with pytest.raises(flexarm.ScenarioError, match="q has 3 values: the model has 2"):
        arm.mass_matrix([0.0, 0.0, 0.0])
    with pytest.raises(flexarm.ScenarioError, match="tau has 1 values"):
        arm.forward_dynamics([0, 0], [0, 0], [1.0])
