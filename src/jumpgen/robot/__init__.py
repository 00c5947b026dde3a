"""Robot layer: the spec TOML, the MuJoCo and Pinocchio models of one MJCF, the role map."""

from jumpgen.robot.foot import FootContact, FootModel, foot_model
from jumpgen.robot.freejoint import mj_to_pin_q, mj_to_pin_v, pin_to_mj_qpos, pin_to_mj_qvel
from jumpgen.robot.info import format_robot_info, robot_info
from jumpgen.robot.loading import load_robot, robot_from_spec
from jumpgen.robot.model import Robot
from jumpgen.robot.roles import apply_roles, role_joint_indices, role_matrix
from jumpgen.robot.spec import BUILTIN_SPEC, ROLES, RobotSpec, SidePair, load_spec

__all__ = [
    "BUILTIN_SPEC",
    "ROLES",
    "FootContact",
    "FootModel",
    "Robot",
    "RobotSpec",
    "SidePair",
    "apply_roles",
    "foot_model",
    "format_robot_info",
    "load_robot",
    "load_spec",
    "mj_to_pin_q",
    "mj_to_pin_v",
    "pin_to_mj_qpos",
    "pin_to_mj_qvel",
    "robot_from_spec",
    "robot_info",
    "role_joint_indices",
    "role_matrix",
]
