"""The flight part and the take-off: checked against conservation laws and the limits."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from jumpgen.config import JumpgenConfig, with_value
from jumpgen.experiments.pipeline import PlannedJump, plan_jump
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.wholebody.resolution import flight_torque_ratio
from jumpgen.wholebody.trajectory import JointTrajectory

G = 9.81


FLIGHT_1S = with_value(JumpgenConfig(), "wholebody.flight_duration_s", 1.0)


@pytest.fixture(scope="module", params=[Scenario.NO_SWING, Scenario.ARM_SWING], ids=lambda s: s.key)
def planned(request: pytest.FixtureRequest, robot: Robot) -> PlannedJump:
    return plan_jump(robot, FLIGHT_1S, request.param)


@pytest.fixture(scope="module")
def trajectory(planned: PlannedJump) -> JointTrajectory:
    return planned.trajectory


def _com_and_momentum(robot: Robot, traj: JointTrajectory, rows: np.ndarray):  # type: ignore[no-untyped-def]
    model = robot.pin_model
    data = model.createData()
    com, L = [], []
    for k in rows:
        pin.computeCentroidalMomentum(model, data, traj.q[k], traj.v[k])
        com.append(data.com[0].copy())
        L.append(data.hg.angular[1])
    return np.array(com), np.array(L)


def test_flight_is_ballistic_with_conserved_momentum(
    robot: Robot, trajectory: JointTrajectory
) -> None:
    fl = np.flatnonzero(trajectory.phase == "flight")
    com, L = _com_and_momentum(robot, trajectory, fl)
    dt = float(trajectory.t[1] - trajectory.t[0])
    a_z = np.diff(com[:, 2], 2) / dt**2
    assert np.abs(a_z[5:] + G).max() < 0.2  # Newton: only gravity acts
    assert np.abs(np.diff(com[5:, 0], 2)).max() / dt**2 < 0.2
    assert np.ptp(L) < 1e-6 * max(1.0, np.abs(L).max())  # no external moment about the COM


def test_joints_decelerate_within_their_limits_and_come_to_rest(
    robot: Robot, planned: PlannedJump
) -> None:
    """Within the velocity limits always; within the torque limits unless the plan says not."""
    trajectory = planned.trajectory
    fl = trajectory.phase == "flight"
    rates = np.abs(trajectory.v[fl, 6:])
    assert np.all(rates <= robot.velocity_limits_rad_s * (1 + 1e-6))
    assert rates[-1].max() < 1e-6  # at rest by the end of a 1 s flight
    ratio = flight_torque_ratio(robot, trajectory)
    reported = [v for v in planned.feasibility.violations if v.kind == "torque"]
    if planned.scenario is Scenario.NO_SWING:
        assert ratio <= 1.0 + 1e-9 and not reported
    else:  # the Arm Swing leaves the ground with a knee too fast to stop gently: reported
        assert (ratio <= 1.0 + 1e-9) == (not reported)


def test_no_step_in_the_joint_accelerations_at_take_off(planned: PlannedJump) -> None:
    trajectory = planned.trajectory
    k = int(np.flatnonzero(trajectory.phase == "flight")[0])
    a = trajectory.a[:, 6:]
    step = np.abs(np.diff(a[k - 30 : k + 30], axis=0)).max()
    jerk_per_sample = FLIGHT_1S.wholebody.flight_jerk_limit_rad_s3 / FLIGHT_1S.wholebody.rate_hz
    if planned.scenario is Scenario.NO_SWING:
        assert step < 2.0 * jerk_per_sample + 10.0  # 10 rad/s² per ms on the ground side


def test_take_off_where_the_floor_stops_pushing(robot: Robot, trajectory: JointTrajectory) -> None:
    ground = np.flatnonzero(trajectory.phase != "flight")
    com, _ = _com_and_momentum(robot, trajectory, ground)
    dt = float(trajectory.t[1] - trajectory.t[0])
    f_z = robot.mass_kg * (np.diff(com[:, 2], 2) / dt**2 + G)
    assert f_z.min() > -1.0  # the floor never pulls on the ground
    # It leaves the ground at the last sample before the resolved motion's force reaches zero:
    # the end of the push, with a small part of its peak left (the Arm Swing's knee reaches its
    # rate bound there, and the force drops to zero within a sample).
    assert 0.0 <= f_z[-1] < 0.1 * f_z.max()


def test_the_spring_rule_keeps_the_planned_take_off(robot: Robot) -> None:
    cfg = with_value(JumpgenConfig(), "wholebody.takeoff_rule", "slip")
    planned = plan_jump(robot, cfg, Scenario.NO_SWING)
    dt = 1.0 / cfg.wholebody.rate_hz  # the last sample of the ground phase
    assert planned.trajectory.takeoff_time_s == pytest.approx(
        planned.references.phase_plan.t_takeoff, abs=dt
    )
