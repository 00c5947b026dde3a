"""The measured MuJoCo state as a Pinocchio state (`StateMap`): two routes to the same motion."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from jumpgen.robot import Robot
from jumpgen.sim.measured_state import StateMap


@pytest.fixture(scope="module")
def moving(robot: Robot) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """The robot's MuJoCo model in a tilted, turning, moving state (every joint moving)."""
    model = robot.mj_model
    data = mujoco.MjData(model)
    rng = np.random.default_rng(7)
    mujoco.mj_resetData(model, data)
    data.qpos[:3] = (0.1, -0.05, 1.0)
    quat = rng.normal(size=4)
    data.qpos[3:7] = quat / np.linalg.norm(quat)
    data.qpos[7:] += rng.uniform(-0.3, 0.3, model.nq - 7)
    data.qvel[:] = rng.uniform(-1.5, 1.5, model.nv)
    mujoco.mj_forward(model, data)
    mujoco.mj_subtreeVel(model, data)
    return model, data


def test_com_and_its_velocity_agree_with_mujoco(
    robot: Robot, moving: tuple[mujoco.MjModel, mujoco.MjData]
) -> None:
    """Pinocchio's COM and COM velocity at the converted state are MuJoCo's subtree ones."""
    model, data = moving
    state = StateMap(robot, model).to_pinocchio(data.qpos, data.qvel)
    pdata = robot.pin_model.createData()
    pin.centerOfMass(robot.pin_model, pdata, state.q, state.v)
    root = int(model.jnt_bodyid[0])
    assert np.allclose(pdata.com[0], data.subtree_com[root], atol=1e-9)
    assert np.allclose(pdata.vcom[0], data.subtree_linvel[root], atol=1e-9)
    assert np.linalg.norm(data.subtree_linvel[root]) > 0.5  # a test that can fail


def test_the_velocity_is_the_configurations_rate(
    robot: Robot, moving: tuple[mujoco.MjModel, mujoco.MjData]
) -> None:
    """MuJoCo's qpos integrated by its qvel over dt, converted: Pinocchio's difference / dt = v."""
    model, data = moving
    smap = StateMap(robot, model)
    dt = 1e-6
    later = data.qpos.copy()
    mujoco.mj_integratePos(model, later, data.qvel, dt)
    now = smap.to_pinocchio(data.qpos, data.qvel)
    after = smap.to_pinocchio(later, data.qvel)
    rate = pin.difference(robot.pin_model, now.q, after.q) / dt
    assert np.allclose(rate, now.v, atol=1e-5)


def test_joints_are_matched_by_name(
    robot: Robot, moving: tuple[mujoco.MjModel, mujoco.MjData]
) -> None:
    model, data = moving
    state = StateMap(robot, model).to_pinocchio(data.qpos, data.qvel)
    for name in (robot.joint_names[0], robot.joint_names[-1], "l_knee"):
        j = model.joint(name)
        pin_q = robot.pin_model.joints[robot.pin_model.getJointId(name)].idx_q
        pin_v = robot.pin_model.joints[robot.pin_model.getJointId(name)].idx_v
        assert state.q[pin_q] == data.qpos[j.qposadr[0]]
        assert state.v[pin_v] == data.qvel[j.dofadr[0]]
