"""The plain-number `PlanningBody` the planner needs, measured on a robot's Pinocchio model."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from jumpgen.config import JumpgenConfig
from jumpgen.planning.body import ArmSegments, PlanningBody
from jumpgen.robot import Robot

TIPTOE_CONTACTS = ("toe",)
"""The contact points that stay on the floor on the tiptoe (until the foot model names them)."""


def _limits(model: pin.Model, joint: str) -> tuple[float, float]:
    iq = model.joints[model.getJointId(joint)].idx_q
    return float(model.lowerPositionLimit[iq]), float(model.upperPositionLimit[iq])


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

    Toe and heel x are the contact-sphere centres of the left foot (the contact points lie
    directly below them on flat ground).
    """
    model = robot.pin_model
    q = robot.stance_q(cfg.arm.shoulder_keyframes_rad[0], cfg.arm.elbow_keyframes_rad[0])
    data = model.createData()
    com = pin.centerOfMass(model, data, q)
    pin.framesForwardKinematics(model, data, q)
    x_of = {
        k: float(data.oMf[model.getFrameId(robot.spec.sites[k].left)].translation[0])
        for k in ("toe", "heel")
    }
    roles = robot.spec.roles
    return PlanningBody(
        mass_kg=float(pin.computeTotalMass(model)),
        com_x_m=float(com[0]),
        com_z_m=float(com[2]),
        toe_x_m=x_of["toe"],
        heel_x_m=x_of["heel"],
        arm=_arm_segments(robot, q),
        shoulder_range_rad=_limits(model, roles["shoulder"].left),
        elbow_range_rad=_limits(model, roles["elbow"].left),
        ankle_range_rad=_limits(model, roles["ankle"].left),
        contact_names=tuple(dict.fromkeys(c.key for c in robot.contact_spheres)),
        tiptoe_contact_names=TIPTOE_CONTACTS,
    )
