"""The written trajectory, re-evaluated with Pinocchio, meets the references (issue accuracy)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from jumpgen.experiments.pipeline import PlannedJump
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot


def _recompute(robot: Robot, jump: PlannedJump) -> dict[str, np.ndarray]:
    """COM, L_y and toe from q alone (velocities by finite differences of q)."""
    model, data = robot.pin_model, robot.pin_model.createData()
    tr = jump.trajectory
    n = int(np.searchsorted(tr.t, tr.takeoff_time_s - 1e-9))  # ground samples
    dt = tr.t[1] - tr.t[0]
    toe = model.getFrameId(robot.spec.sites["toe"].left)
    com, L, toe_p = [], [], []
    for k in range(n - 1):
        q = tr.q[k]
        v = pin.difference(model, q, tr.q[k + 1]) / dt
        com.append(pin.centerOfMass(model, data, q)[[0, 2]])
        L.append(pin.computeCentroidalMomentum(model, data, q, v).angular[1])
        pin.framesForwardKinematics(model, data, q)
        toe_p.append(data.oMf[toe].translation[[0, 2]].copy())
    t = tr.t[: n - 1]
    refs = jump.references
    return {
        "t": t,
        "com": np.array(com),
        "L": np.array(L),
        "toe": np.array(toe_p),
        "com_ref": np.column_stack((refs.com_x.pos(t), refs.com_z.pos(t))),
        "L_ref": refs.L_y.pos(t),
    }


@pytest.mark.parametrize("scenario", [Scenario.NO_SWING, Scenario.ARM_SWING])
def test_com_momentum_and_toe_from_the_written_trajectory(
    robot: Robot, jumps: dict[Scenario, PlannedJump], scenario: Scenario
) -> None:
    r = _recompute(robot, jumps[scenario])
    assert np.max(np.linalg.norm(r["com"] - r["com_ref"], axis=1)) < 1e-3  # 1 mm
    peak = np.max(np.abs(r["L_ref"]))
    assert np.max(np.abs(r["L"] - r["L_ref"])) < 0.01 * peak  # 1 % of the peak
    assert np.max(np.linalg.norm(r["toe"] - r["toe"][0], axis=1)) < 1e-4  # 0.1 mm


def test_arm_swing_follows_the_arm_references(
    robot: Robot, jumps: dict[Scenario, PlannedJump]
) -> None:
    jump = jumps[Scenario.ARM_SWING]
    tr = jump.trajectory
    ground = tr.t < tr.takeoff_time_s
    for role, ref in (("shoulder", jump.references.shoulder), ("elbow", jump.references.elbow)):
        i = robot.pin_model.joints[robot.pin_model.getJointId(robot.spec.roles[role].left)].idx_q
        assert np.max(np.abs(tr.q[ground, i] - ref.pos(tr.t[ground]))) < 1e-3


def test_add_swing_differs_from_no_swing_only_in_the_arm_joints(
    robot: Robot, jumps: dict[Scenario, PlannedJump]
) -> None:
    no, add = jumps[Scenario.NO_SWING].trajectory, jumps[Scenario.ADD_SWING].trajectory
    arm = {robot.spec.roles[r].left for r in ("shoulder", "elbow")}
    arm |= {robot.spec.roles[r].right for r in ("shoulder", "elbow")}
    ground = no.t < no.takeoff_time_s
    for name, i in zip(no.joint_names, no.joint_q_idx, strict=True):
        diff = np.max(np.abs(no.q[ground, i] - add.q[ground, i]))
        assert (diff > 0.1) if name in arm else (diff == 0.0), name
    np.testing.assert_array_equal(no.q[ground, :7], add.q[ground, :7])  # same base motion
