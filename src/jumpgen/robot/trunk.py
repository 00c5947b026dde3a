"""The trunk tilt: one definition for the simulation's fall rule and the plan's bound.

The trunk is the body the trunk-role pitch joint moves (the waist link), or the base itself on
a robot without a trunk role (its torso rigid with the pelvis). Its tilt is the angle between
its z axis and the world's vertical, ``arccos(R_zz)`` [rad]: base pitch plus waist in a
sagittal motion, whatever the sign. The simulation calls the robot fallen beyond
``sim.fall_tilt_rad`` (`jumpgen.sim.events`); the plan checks the same angle
(`jumpgen.dynamics.feasibility`, ``tilt``) and the dynamic resolution bounds it
(`jumpgen.wholebody.dynamic.constraints.TrunkTilt`).
"""

from __future__ import annotations

import mujoco
import numpy as np
import numpy.typing as npt
import pinocchio as pin

from jumpgen.robot.model import Robot
from jumpgen.robot.spec import RobotSpec

FloatArray = npt.NDArray[np.float64]


def tilt_from_vertical_rad(rotation_zz: npt.ArrayLike) -> FloatArray:
    """The tilt from the vertical of bodies whose world rotations' z-z entries are given [rad].

    Args:
        rotation_zz: ``R[2, 2]`` of each body's world rotation (any shape; rounding beyond
            ±1 is clipped).

    Returns:
        ``arccos(R_zz)`` in [0, π], the same shape.
    """
    return np.asarray(np.arccos(np.clip(np.asarray(rotation_zz, dtype=float), -1.0, 1.0)))


def trunk_body_id(mj_model: mujoco.MjModel, spec: RobotSpec) -> int:
    """The MuJoCo body id of the trunk: the trunk-role joint's body, else the root body."""
    trunk = spec.roles.get("trunk")
    joint = 0 if trunk is None else int(mj_model.joint(trunk.left).id)
    return int(mj_model.jnt_bodyid[joint])


def trunk_frame_id(robot: Robot) -> int:
    """The Pinocchio body frame of the same body (`trunk_body_id`), found by its MJCF name."""
    name = robot.mj_model.body(trunk_body_id(robot.mj_model, robot.spec)).name
    return int(robot.pin_model.getFrameId(name, pin.FrameType.BODY))


def trunk_tilts_rad(robot: Robot, q: FloatArray) -> FloatArray:
    """The trunk tilt of each configuration of a plan [rad], (n,).

    Args:
        robot: The robot (its Pinocchio model).
        q: Pinocchio configurations, (n, nq).
    """
    model = robot.pin_model
    data = model.createData()
    frame = trunk_frame_id(robot)
    zz = np.empty(len(q))
    for k, qk in enumerate(q):
        pin.forwardKinematics(model, data, qk)
        zz[k] = pin.updateFramePlacement(model, data, frame).rotation[2, 2]
    return tilt_from_vertical_rad(zz)
