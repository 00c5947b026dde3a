"""Pinocchio and MuJoCo loaded from the same MJCF describe the same body."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from jumpgen.robot import Robot, mj_to_pin_q, mj_to_pin_v, pin_to_mj_qpos, pin_to_mj_qvel

SEEDS = range(6)


def random_state(robot: Robot, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    q = pin.randomConfiguration(
        robot.pin_model, -np.ones(robot.pin_model.nq), np.ones(robot.pin_model.nq)
    )
    lo, hi = robot.joint_ranges_rad.T
    q[7:] = rng.uniform(lo, hi)
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)
    q[:3] = rng.uniform(-1, 1, 3)
    v = rng.normal(size=robot.pin_model.nv) * 2.0
    return q, v


def mj_state(robot: Robot, q: np.ndarray, v: np.ndarray) -> mujoco.MjData:
    data = mujoco.MjData(robot.mj_model)
    data.qpos[:] = pin_to_mj_qpos(q)
    data.qvel[:] = pin_to_mj_qvel(q, v)
    mujoco.mj_forward(robot.mj_model, data)
    mujoco.mj_subtreeVel(robot.mj_model, data)
    return data


def test_structure(robot: Robot) -> None:
    assert robot.dof == 22
    assert robot.pin_model.nq == 29 and robot.pin_model.nv == 28
    assert robot.mj_model.nq == 29 and robot.mj_model.nv == 28 and robot.mj_model.nu == 22
    assert robot.pin_model.joints[1].shortname() == "JointModelFreeFlyer"
    assert tuple(robot.pin_model.names[2:]) == robot.joint_names
    actuators = tuple(robot.mj_model.actuator(i).name for i in range(robot.mj_model.nu))
    assert actuators == robot.joint_names
    assert robot.mj_model.opt.timestep == pytest.approx(0.0005)


def test_mass(robot: Robot) -> None:
    assert robot.mass_kg == pytest.approx(60.0, abs=1e-9)
    assert float(np.sum(robot.mj_model.body_mass)) == pytest.approx(60.0, abs=1e-9)


def test_pitch_axes_are_plus_y(any_robot: Robot) -> None:
    robot = any_robot
    for name in robot.joint_names:
        axis = robot.mj_model.jnt_axis[robot.mj_model.joint(name).id]
        if "pitch" in name or name.endswith(("knee", "elbow")):
            np.testing.assert_array_equal(axis, [0, 1, 0])


@pytest.mark.parametrize("seed", SEEDS)
def test_com_and_angular_momentum_agree(any_robot: Robot, seed: int) -> None:
    robot = any_robot
    q, v = random_state(robot, seed)
    data = mj_state(robot, q, v)
    pdata = robot.pin_model.createData()
    com = pin.centerOfMass(robot.pin_model, pdata, q)
    np.testing.assert_allclose(com, data.subtree_com[1], atol=1e-9)
    h = pin.computeCentroidalMomentum(robot.pin_model, pdata, q, v)
    np.testing.assert_allclose(h.angular, data.subtree_angmom[1], atol=1e-9)
    np.testing.assert_allclose(h.linear, robot.mass_kg * data.subtree_linvel[1], atol=1e-9)


@pytest.mark.parametrize("seed", SEEDS)
def test_sites_agree(any_robot: Robot, seed: int) -> None:
    robot = any_robot
    q, v = random_state(robot, seed)
    data = mj_state(robot, q, v)
    pts = robot.contact_points_world(q)
    names = [
        robot.spec.sites[k].left if i == 0 else robot.spec.sites[k].right
        for k in ("toe", "heel")
        for i in (0, 1)
    ]
    for p, name in zip(pts, names, strict=True):
        np.testing.assert_allclose(p, data.site_xpos[robot.mj_model.site(name).id], atol=1e-9)


@pytest.mark.parametrize("seed", SEEDS)
def test_freejoint_round_trip(robot: Robot, seed: int) -> None:
    q, v = random_state(robot, seed)
    qpos = pin_to_mj_qpos(q)
    assert qpos[3] == q[6]
    np.testing.assert_allclose(mj_to_pin_q(qpos), q, atol=1e-15)
    np.testing.assert_allclose(mj_to_pin_v(qpos, pin_to_mj_qvel(q, v)), v, atol=1e-12)


def test_base_velocity_frames(any_robot: Robot) -> None:
    """World-frame base velocity from MuJoCo matches Pinocchio's local velocity rotated."""
    robot = any_robot
    q, v = random_state(robot, 3)
    data = mj_state(robot, q, v)
    pdata = robot.pin_model.createData()
    pin.forwardKinematics(robot.pin_model, pdata, q, v)
    world = pin.getVelocity(robot.pin_model, pdata, 1, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    np.testing.assert_allclose(world.linear, data.qvel[:3], atol=1e-12)
