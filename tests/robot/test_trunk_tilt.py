"""The trunk tilt: one definition, the same angle in the plan's model and the simulation's."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from jumpgen.robot import Robot, pin_to_mj_qpos
from jumpgen.robot.trunk import (
    tilt_from_vertical_rad,
    trunk_body_id,
    trunk_frame_id,
    trunk_tilts_rad,
)


@pytest.mark.parametrize("angle", [0.0, 0.3, 1.0, 2.5, math.pi])
def test_the_tilt_of_a_rotation_about_a_horizontal_axis_is_its_angle(angle: float) -> None:
    for axis in (np.array([0.0, 1.0, 0.0]), np.array([1.0, 1.0, 0.0]) / math.sqrt(2.0)):
        R = pin.exp3(angle * axis)
        assert float(tilt_from_vertical_rad(R[2, 2])) == pytest.approx(angle, abs=1e-7)
    # a z-z entry rounded beyond 1 is upright, not NaN
    assert tilt_from_vertical_rad(np.array([1.0 + 1e-12, -1.0 - 1e-12])) == pytest.approx(
        [0.0, math.pi]
    )


def test_the_plans_trunk_tilt_is_the_simulations(robot: Robot) -> None:
    """Base pitch plus waist, read from Pinocchio's frame and from MuJoCo's body alike."""
    mj = robot.mj_model
    body = trunk_body_id(mj, robot.spec)
    assert mj.body(body).name == robot.pin_model.frames[trunk_frame_id(robot)].name
    trunk = robot.spec.roles["trunk"].left
    assert int(mj.jnt_bodyid[mj.joint(trunk).id]) == body
    waist = 7 + robot.joint_index(trunk)
    rng = np.random.default_rng(0)
    qs = []
    for pitch, bend in ((0.4, 0.35), (-0.2, 0.9), (0.1, -0.3)):
        q = robot.stance_q(0.0, 0.0)
        q[waist] = bend
        q[3:7] = pin.Quaternion(pin.exp3(np.array([0.0, pitch, 0.0]))).coeffs()
        qs.append(q)
    q = robot.stance_q(0.0, 0.0)
    q[3:7] = pin.Quaternion(pin.exp3(rng.normal(size=3) * 0.5)).coeffs()  # not sagittal
    q[7:] += rng.normal(size=robot.dof) * 0.1
    qs.append(q)
    plan = trunk_tilts_rad(robot, np.array(qs))
    data = mujoco.MjData(mj)
    for k, q in enumerate(qs):
        data.qpos[:] = pin_to_mj_qpos(q)
        mujoco.mj_kinematics(mj, data)
        assert plan[k] == pytest.approx(float(tilt_from_vertical_rad(data.xmat[body][8])), abs=1e-9)
    # in a sagittal pose the tilt is base pitch plus waist, whatever the sign
    assert plan[:3] == pytest.approx([0.75, 0.7, 0.2], abs=1e-9)
