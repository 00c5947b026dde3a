"""Static set-up of a whole-body resolution for one robot: maps, frames, limits, start state."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from jumpgen.config import JumpgenConfig
from jumpgen.robot import Robot
from jumpgen.wholebody.sagittal import SagittalMap, build_sagittal_map


@dataclass(frozen=True)
class WholeBodyProblem:
    """Everything about the robot the resolution loop needs, computed once.

    Attributes:
        model: Pinocchio model.
        smap: Sagittal reduced-coordinate map.
        toe_frame_id: Pinocchio frame id of the left foot's tiptoe pivot, the point the toe
            task holds (the mean of the foot model's tiptoe points: the toe site of a foot
            with one, `jumpgen.robot.Robot.pivot_frame_ids`).
        s0: Initial reduced state (stance) [m, m, rad, rad...].
        toe0_world: Initial pivot position (x, z) [m].
        toe0_z: Initial pivot height [m] (a float, for the per-step foot rule).
        toe_heel_m: Sagittal (x, z) distance from the pivot to the mean of the left foot's
            points the tiptoe raises (the toe-heel distance of the foot rule) [m].
        ankle_range_rad: Ankle pitch (lower, upper) [rad]; lower = dorsiflexion limit.
        joint_names: Joint names in Pinocchio (= MJCF) order.
        joint_q_idx: Their ``q`` indices.
        joint_v_idx: Their ``v`` indices.
        velocity_limits_rad_s: Their velocity limits (robot spec) [rad/s].
        role_rate_limit_rad_s: Per pitch role (shoulder … ankle), the smallest velocity
            limit of its joints [rad/s], (6,).
        role_range_rad: Per pitch role, the intersection of its joints' ranges [rad], (6, 2).
        damping_com: ``λ²`` of the COM rows (``wholebody.damping``) [m²/rad²].
        joint_weights: ``W`` of the minimised ``θ̇ᵀ W θ̇`` per role (``wholebody.joint_weights``).
    """

    model: pin.Model
    smap: SagittalMap
    toe_frame_id: int
    s0: np.ndarray
    toe0_world: np.ndarray
    toe0_z: float
    toe_heel_m: float
    ankle_range_rad: tuple[float, float]
    joint_names: tuple[str, ...]
    joint_q_idx: tuple[int, ...]
    joint_v_idx: tuple[int, ...]
    velocity_limits_rad_s: np.ndarray
    role_rate_limit_rad_s: np.ndarray
    role_range_rad: np.ndarray
    damping_com: float
    joint_weights: tuple[float, ...]


def build_problem(robot: Robot, cfg: JumpgenConfig) -> WholeBodyProblem:
    """Set up the resolution of ``robot`` starting from its stance with the initial arm pose."""
    model = robot.pin_model
    shoulder0, elbow0 = cfg.arm.shoulder_keyframes_rad[0], cfg.arm.elbow_keyframes_rad[0]
    q0 = robot.stance_q(shoulder0, elbow0)
    smap = build_sagittal_map(model, dict(robot.role_joint_names), q0)
    toe_id = robot.pivot_frame_ids[0]
    line = robot.foot_line_world(q0, "left")
    toe, heel = line.pivot_world_m, line.raised_world_m
    ankle = model.getJointId(robot.spec.roles["ankle"].left)
    iq = model.joints[ankle].idx_q
    names = tuple(model.names[j] for j in range(2, model.njoints))
    return WholeBodyProblem(
        model=model,
        smap=smap,
        toe_frame_id=int(toe_id),
        s0=smap.state_from_q(q0),
        toe0_world=np.array((toe[0], toe[2])),
        toe0_z=float(toe[2]),
        toe_heel_m=math.dist((toe[0], toe[2]), (heel[0], heel[2])),
        ankle_range_rad=(float(model.lowerPositionLimit[iq]), float(model.upperPositionLimit[iq])),
        joint_names=names,
        joint_q_idx=tuple(model.joints[j].idx_q for j in range(2, model.njoints)),
        joint_v_idx=tuple(model.joints[j].idx_v for j in range(2, model.njoints)),
        velocity_limits_rad_s=robot.velocity_limits_rad_s,
        role_rate_limit_rad_s=robot.role_velocity_limits_rad_s,
        role_range_rad=robot.role_ranges_rad,
        damping_com=cfg.wholebody.damping,
        joint_weights=tuple(cfg.wholebody.joint_weights),
    )
