"""Feed-forward torques folded into the position servos: the stance held without a sag."""

from __future__ import annotations

import numpy as np
import pytest

from jumpgen.config import default_config
from jumpgen.dynamics.contact_dynamics import plan_dynamics
from jumpgen.errors import SimulationError
from jumpgen.robot import Robot
from jumpgen.sim import simulate
from sim.trajectories import standing_trajectory


def _tracking_error_rad(robot: Robot, result, traj) -> np.ndarray:  # type: ignore[no-untyped-def]
    q_ref = traj.q[0, 7:]
    return np.array(
        [
            np.abs(result.table[f"q:{n}"][-200:] - q_ref[k]).mean()
            for k, n in enumerate(robot.joint_names)
        ]
    )


def test_gravity_feedforward_removes_the_servo_sag(robot: Robot) -> None:
    cfg = default_config()
    traj = standing_trajectory(robot, duration_s=0.6)
    n = len(traj.t)
    dyn = plan_dynamics(robot, traj.t, traj.q, traj.v, traj.a, np.ones((n, 4), bool))
    plain = simulate(robot, traj, cfg)
    fed = simulate(robot, traj, cfg, feedforward_nm=dyn.joint_torques_nm)
    err_plain = _tracking_error_rad(robot, plain, traj)
    err_fed = _tracking_error_rad(robot, fed, traj)
    knee = robot.joint_index(robot.spec.roles["knee"].left)
    # Without feed-forward the knee servo must sag by about its gravity torque / kp.
    sag = abs(dyn.joint_torques_nm[0, knee]) / cfg.sim.kp_nm_per_rad
    assert err_plain[knee] == pytest.approx(sag, rel=0.3)
    assert err_fed[knee] < 0.2 * err_plain[knee]
    assert err_fed.max() < 0.5 * err_plain.max()


def test_feedforward_of_the_wrong_shape_is_refused(robot: Robot) -> None:
    traj = standing_trajectory(robot, duration_s=0.1)
    with pytest.raises(SimulationError, match="feed-forward torques of shape"):
        simulate(robot, traj, default_config(), feedforward_nm=np.zeros((3, 2)))
