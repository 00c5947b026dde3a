"""The plain-number `PlanningBody` the planner needs, measured on a robot's Pinocchio model."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from jumpgen.config import JumpgenConfig
from jumpgen.planning.body import ArmSegments, PlanningBody
from jumpgen.robot import Robot, SidePair


def _limits(model: pin.Model, pair: SidePair) -> tuple[float, float]:
    """The range both sides' joints of a role allow [rad] (the G1's shoulders differ)."""
    ids = [model.joints[model.getJointId(name)].idx_q for name in (pair.left, pair.right)]
    lower = max(float(model.lowerPositionLimit[iq]) for iq in ids)
    upper = min(float(model.upperPositionLimit[iq]) for iq in ids)
    return lower, upper


def _arm_segments(robot: Robot, q: np.ndarray) -> ArmSegments:
    """Both arms' mass distribution from the subtrees of the shoulder and elbow pitch joints."""
    model = robot.pin_model
    data = model.createData()
    pin.centerOfMass(model, data, q, True)  # subtree COMs (joint frames) and masses
    js = model.getJointId(robot.spec.roles["shoulder"].left)
    je = model.getJointId(robot.spec.roles["elbow"].left)
    p_s, p_e = data.oMi[js].translation, data.oMi[je].translation
    m_arm, m_low = data.mass[js], data.mass[je]
    c_arm, c_low = data.oMi[js].act(data.com[js]), data.oMi[je].act(data.com[je])
    c_up = (m_arm * c_arm - m_low * c_low) / (m_arm - m_low)
    return ArmSegments(
        upper_mass_kg=2.0 * float(m_arm - m_low),
        upper_length_m=float(np.linalg.norm(p_e - p_s)),
        upper_com_m=float(np.linalg.norm(c_up - p_s)),
        lower_mass_kg=2.0 * float(m_low),
        lower_com_m=float(np.linalg.norm(c_low - p_e)),
    )


def planning_body(robot: Robot, cfg: JumpgenConfig) -> PlanningBody:
    """Measure the stance of ``robot`` (initial arm keyframe) for the planner.

    Toe and heel x are the left foot's tiptoe pivot and the mean of its raised points, the
    contact-sphere centres of the foot model (the contact points lie directly below them on
    flat ground); the contact point names go with them.
    """
    model = robot.pin_model
    q = robot.stance_q(cfg.arm.shoulder_keyframes_rad[0], cfg.arm.elbow_keyframes_rad[0])
    data = model.createData()
    com = pin.centerOfMass(model, data, q)
    line = robot.foot_line_world(q, "left")
    roles = robot.spec.roles
    return PlanningBody(
        mass_kg=float(pin.computeTotalMass(model)),
        com_x_m=float(com[0]),
        com_z_m=float(com[2]),
        toe_x_m=float(line.pivot_world_m[0]),
        heel_x_m=float(line.raised_world_m[0]),
        contact_names=robot.foot.names,
        tiptoe_names=robot.foot.tiptoe_names,
        arm=_arm_segments(robot, q),
        shoulder_range_rad=_limits(model, roles["shoulder"]),
        elbow_range_rad=_limits(model, roles["elbow"]),
        ankle_range_rad=_limits(model, roles["ankle"]),
    )
