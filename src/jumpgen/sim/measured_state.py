"""The measured MuJoCo state as a Pinocchio state (`PinocchioState`), joints matched by name.

MuJoCo's free joint is ``qpos = [x y z qw qx qy qz, joints]`` with ``qvel`` starting with the
base's linear velocity in the world frame and its angular velocity in the base frame;
Pinocchio's free flyer is ``q = [x y z qx qy qz qw, joints]`` with ``v`` starting with both
base velocities in the base frame (`jumpgen.robot.freejoint`). The joints are found by name
in both models, so the map does not rely on the two models ordering them alike.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt

from jumpgen.errors import SimulationError
from jumpgen.robot import Robot
from jumpgen.robot.freejoint import mj_to_pin_q, mj_to_pin_v
from jumpgen.robot.model import BASE_NQ, BASE_NV

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]


@dataclass(frozen=True)
class PinocchioState:
    """One state in Pinocchio's conventions.

    Attributes:
        q: Configuration (base x y z, quaternion x y z w, joints) [m, -, rad], (nq,).
        v: Velocity (base linear and angular in the base frame, joint rates), (nv,).
    """

    q: FloatArray
    v: FloatArray


class StateMap:
    """Where each Pinocchio joint's coordinate sits in MuJoCo's ``qpos`` / ``qvel``.

    Args:
        robot: The robot (its Pinocchio joint names).
        model: The MuJoCo model simulated (a copy of the robot's: the same joint names).

    Raises:
        SimulationError: A Pinocchio joint has no MuJoCo joint of its name.
    """

    def __init__(self, robot: Robot, model: mujoco.MjModel) -> None:
        qpos, dof = [], []
        for name in robot.joint_names:
            jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
            if jid < 0:
                raise SimulationError(f"joint {name!r} of the robot is not in the MuJoCo model")
            qpos.append(int(model.jnt_qposadr[jid]))
            dof.append(int(model.jnt_dofadr[jid]))
        free = int(model.jnt_qposadr[0]), int(model.jnt_dofadr[0])
        if model.jnt_type[0] != mujoco.mjtJoint.mjJNT_FREE:
            raise SimulationError("the MuJoCo model's first joint is not its free joint")
        self.qpos_index: IntArray = np.concatenate(
            (free[0] + np.arange(BASE_NQ), np.array(qpos, dtype=np.int64))
        )
        self.qvel_index: IntArray = np.concatenate(
            (free[1] + np.arange(BASE_NV), np.array(dof, dtype=np.int64))
        )

    def to_pinocchio(self, qpos: npt.ArrayLike, qvel: npt.ArrayLike) -> PinocchioState:
        """The Pinocchio state of MuJoCo's ``(qpos, qvel)``."""
        mj_q = np.asarray(qpos, dtype=float)[self.qpos_index]
        mj_v = np.asarray(qvel, dtype=float)[self.qvel_index]
        return PinocchioState(mj_to_pin_q(mj_q), mj_to_pin_v(mj_q, mj_v))
