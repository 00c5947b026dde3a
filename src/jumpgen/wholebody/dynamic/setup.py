"""The tasks and constraints of the dynamic resolution, built once from the robot and config."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from jumpgen.config import JumpgenConfig
from jumpgen.robot import ROLES, Robot
from jumpgen.robot.model import BASE_NQ, BASE_NV
from jumpgen.robot.trunk import trunk_frame_id
from jumpgen.vocabulary import GRAVITY_M_S2
from jumpgen.wholebody.dynamic.constraints import (
    CentreOfPressure,
    ContactAcceleration,
    FlightClearance,
    FlightPower,
    FloatingBaseDynamics,
    FrictionPyramid,
    JointBraking,
    TorqueLimit,
    TrunkTilt,
)
from jumpgen.wholebody.dynamic.constraints.joint_braking import BrakingOfContacts
from jumpgen.wholebody.dynamic.constraints.soft_contact import (
    SoftContactAcceleration,
    contact_parameters,
)
from jumpgen.wholebody.dynamic.tasks import (
    BaseLateralTask,
    ComAccelerationTask,
    FootPitchTask,
    FootPlacementTask,
    HandTask,
    JointTask,
    MomentumRateTask,
    SymmetryTask,
    TorqueEffortTask,
    TrunkPitchTask,
    arm_points,
)
from jumpgen.wholebody.dynamic.terms import DynamicModel

#: Time constant of the contact offset correction [s] (`ContactAcceleration`).
CONTACT_TIME_CONSTANT_S = 0.01
#: ``ε`` of ``ε ‖q̈‖²`` in every step's cost (keeps the Hessian definite) [1/(rad/s²)²].
ACCELERATION_REGULARISATION = 1e-8
#: Added to ``feasibility.cop_margin_m`` in the QP, so the plan's check finds it inside [m].
COP_EXTRA_MARGIN_M = 0.002
#: Shoulder and elbow: the roles of the arm swing task.
ARM_ROLES = ("shoulder", "elbow")


@dataclass(frozen=True)
class DynamicSetup:
    """Everything one dynamic resolution steps with.

    Attributes:
        model: The evaluator of the per-step terms.
        q0: The start configuration (the stance, arms at the initial keyframe).
        eom: The floating-base rows.
        contact: The closed contacts' rows (rigid, or MuJoCo's soft law: `contact_rows`).
        friction: The friction pyramids.
        cop: The centre of pressure's margin inside the heel-toe support.
        flight_power: The flight's power bound (its peaks set after the ground phase).
        clearance: The flight's foot clearance (its heights set at take-off).
        torque: The torque limits.
        braking: The joint velocity and range bounds.
        tilt: The trunk's tilt below the simulation's fall bound (in the braking tier).
        com: The COM task.
        momentum: The L_y task.
        arm: The arm swing task (both arms' shoulder and elbow joints).
        arm_roles: Per arm-task row, the index into (shoulder, elbow).
        hand: The arm swing as the hands' paths (``dynamic.arm_task = "hand"``; else None:
            ``arm`` is tracked, and only recorded when ``hand`` is).
        foot: The foot pitch task (tiptoe).
        lateral: Base y, roll, yaw held.
        hold: The non-pitch joints held at the stance (None without any).
        symmetry: Left = right.
        posture: The regulariser toward the stance.
        trunk: The trunk held upright on the ground (None: ``dynamic.trunk_weight = 0``).
        flight: The flight's return of every joint to the stance.
        effort: The torque effort (the paper's weight matrix).
        landing_feet: Before a planned landing, in flight: the feet under the COM at their
            stance offsets (``landing.feet_weight``).
        landing_foot: The feet flat, in flight before and on a planned landing (the same
            weight).
        landing_momentum: L_y on a planned landing (``landing.momentum_task_weight``).
        landing_posture: Every joint to the stance from a planned landing's lowest point,
            its cost ramped in (``landing.stance_posture_weight``; None at 0).
        landing_base: The base's pitch to the stance's, ramped in with ``landing_posture``
            (``landing.stance_base_weight``; None at 0).
        takeoff_momentum: With a landing planned, L_y → 0 on the tiptoe instead of Eq. 3's
            reference (``landing.takeoff_momentum_weight``; None at 0: Eq. 3's).
        regularisation: ``ε`` per unknown of a step with ``n_c`` contacts: `regularisation`.
        force_regularisation: Weight of ``‖f‖²`` [1/N²].
        mirror_pairs: (left, right) joint indices of each two-sided pitch role.
        point_names: Name (``toe``, ``heel``) of each of the robot's contact points.
        raised: Per contact point, whether the tiptoe raises it.
    """

    model: DynamicModel
    q0: np.ndarray
    eom: FloatingBaseDynamics
    contact: ContactAcceleration | SoftContactAcceleration
    friction: FrictionPyramid
    cop: CentreOfPressure
    flight_power: FlightPower
    clearance: FlightClearance
    torque: TorqueLimit
    braking: JointBraking
    tilt: TrunkTilt
    com: ComAccelerationTask
    momentum: MomentumRateTask
    arm: JointTask
    arm_roles: np.ndarray
    hand: HandTask | None
    foot: FootPitchTask
    lateral: BaseLateralTask
    hold: JointTask | None
    symmetry: SymmetryTask
    posture: JointTask
    trunk: TrunkPitchTask | None
    flight: JointTask
    effort: TorqueEffortTask
    landing_feet: FootPlacementTask
    landing_foot: FootPitchTask
    landing_momentum: MomentumRateTask
    landing_posture: JointTask | None
    landing_base: TrunkPitchTask | None
    takeoff_momentum: MomentumRateTask | None
    force_regularisation: float
    mirror_pairs: tuple[tuple[int, ...], ...]
    point_names: tuple[str, ...]
    raised: np.ndarray

    def regularisation(self, n_contacts: int) -> np.ndarray:
        """``ε`` per unknown of a step with ``n_contacts`` closed points."""
        nv = self.model.model.nv
        return np.concatenate(
            (
                np.full(nv, ACCELERATION_REGULARISATION),
                np.full(3 * n_contacts, self.force_regularisation),
            )
        )


PINV_RCOND = 1e-10
"""Relative cut-off of the closed points' inverse inertia (their Jacobian rows are dependent)."""


def braking_accelerations(robot: Robot, cfg: JumpgenConfig, q0: np.ndarray) -> np.ndarray:
    """Per joint, the braking acceleration ``b`` of `JointBraking` in flight [rad/s²].

    ``dynamic.braking_rad_s2`` when set, else ``dynamic.braking_torque_share`` of the joint's
    torque limit over its diagonal mass-matrix entry at the stance.
    """
    if cfg.dynamic.braking_rad_s2 > 0.0:
        return np.full(robot.dof, cfg.dynamic.braking_rad_s2)
    M = pin.crba(robot.pin_model, robot.pin_model.createData(), q0)
    inertia = np.diag(M)[BASE_NV:]
    return np.asarray(cfg.dynamic.braking_torque_share * robot.torque_limits_nm / inertia)


def closed_chain_inverse_inertia(robot: Robot, q: np.ndarray, closed: Sequence[int]) -> np.ndarray:
    """Per joint, its acceleration per unit torque with the points ``closed`` held [1/(kg·m²)].

    The diagonal of the contact-consistent inverse inertia ``M⁻¹ − M⁻¹Jcᵀ(Jc M⁻¹ Jcᵀ)⁺Jc M⁻¹``
    (``Jc``: the closed points' linear Jacobians): the joint driven alone, every other joint
    free, the floor holding the points. With both feet flat this is the body turning over the
    ankle, not the foot turning under it.
    """
    model = robot.pin_model
    data = model.createData()
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    M_inv = np.linalg.inv(M)
    if not closed:
        return np.asarray(np.diag(M_inv)[BASE_NV:])
    frames = [robot.point_frame_ids[p] for p in closed]
    Jc = np.vstack(
        [pin.getFrameJacobian(model, data, f, pin.LOCAL_WORLD_ALIGNED)[:3] for f in frames]
    )
    MJ = M_inv @ Jc.T
    P = M_inv - MJ @ np.linalg.pinv(Jc @ MJ, rcond=PINV_RCOND) @ MJ.T
    return np.asarray(np.diag(P)[BASE_NV:])


def ground_braking(
    robot: Robot, cfg: JumpgenConfig, q0: np.ndarray, own_rad_s2: np.ndarray, raised: np.ndarray
) -> BrakingOfContacts | None:
    """``b`` per set of closed points on the ground, for `JointBraking` (None: a fixed ``b``).

    While a point the tiptoe raises is closed (a heel down), a joint brakes at most
    ``dynamic.braking_torque_share`` of its torque limit times its closed-chain inverse
    inertia (`closed_chain_inverse_inertia` at the stance ``q0``), and never more than its
    own ``b``: with a flat foot the ankle's own ``b`` (its foot's inertia) is 100-200 times
    what its torque can do to the body, and the braking came too late (the G1's ankles left
    their range in the sinking). On the tiptoe only (heels open) and in flight the own ``b``
    holds: there the contact can open (the take-off), and the foot brakes alone.
    """
    if cfg.dynamic.braking_rad_s2 > 0.0:
        return None
    share = cfg.dynamic.braking_torque_share * robot.torque_limits_nm

    def braking(closed: tuple[int, ...]) -> np.ndarray:
        if not any(raised[p] for p in closed):
            return own_rad_s2
        chain = share * closed_chain_inverse_inertia(robot, q0, closed)
        return np.asarray(np.minimum(own_rad_s2, chain))

    return braking


def contact_rows(robot: Robot, cfg: JumpgenConfig) -> ContactAcceleration | SoftContactAcceleration:
    """The closed contacts' rows of ``dynamic.contact_model``.

    ``rigid``: `ContactAcceleration`; ``soft``: MuJoCo's soft contact law
    (`SoftContactAcceleration`), each point's parameters read from the robot's MuJoCo model
    with the verification's timestep ``sim.timestep_s``.
    """
    if cfg.dynamic.contact_model == "rigid":
        return ContactAcceleration(1.0 / cfg.wholebody.rate_hz, CONTACT_TIME_CONSTANT_S)
    parameters = tuple(
        contact_parameters(robot.mj_model, p.geom_id, cfg.sim.timestep_s) for p in robot.foot.points
    )
    return SoftContactAcceleration(parameters, robot.contact_radius_m)


def settled_stance(robot: Robot, q0: np.ndarray, contact: SoftContactAcceleration) -> np.ndarray:
    """The stance lowered to where MuJoCo's soft contact holds it at rest.

    Every sphere carries an equal share of the weight; the base sinks by the mean distance at
    rest (`ContactParameters.static_distance`), so the plan starts where the verification's
    settling leaves the robot instead of sinking in its first steps.
    """
    share = robot.mass_kg * GRAVITY_M_S2 / len(contact.parameters)
    sink = float(np.mean([p.static_distance(share) for p in contact.parameters]))
    q = q0.copy()
    q[2] += sink
    return q


def _joint_weights(robot: Robot, cfg: JumpgenConfig) -> np.ndarray:
    """``wholebody.joint_weights`` per joint (its role's; 1 without a role)."""
    w = np.ones(robot.dof)
    for role, weight in zip(ROLES, cfg.wholebody.joint_weights, strict=True):
        for name in robot.role_joint_names[role]:
            w[robot.joint_index(name)] = weight
    return w


def _base_frame(model: pin.Model) -> int:
    return next(
        i
        for i, f in enumerate(model.frames)
        if f.parentJoint == 1 and f.type == pin.FrameType.JOINT
    )


def _trunk_task(robot: Robot, cfg: JumpgenConfig, data: pin.Data) -> TrunkPitchTask | None:
    """The trunk pitch task on the trunk role joint's child body (None when its weight is 0)."""
    dyn = cfg.dynamic
    if dyn.trunk_weight <= 0.0:
        return None
    model = robot.pin_model
    joint = model.getJointId(robot.role_joint_names["trunk"][0])
    frame = next(
        i
        for i, f in enumerate(model.frames)
        if f.parentJoint == joint and f.type == pin.FrameType.BODY
    )
    return TrunkPitchTask(
        frame, np.array(data.oMf[frame].rotation), dyn.trunk_weight, dyn.trunk_frequency_rad_s
    )


def _hand_task(
    robot: Robot, cfg: JumpgenConfig, q0: np.ndarray, arm_j: list[int]
) -> HandTask | None:
    """The hand task of ``dynamic.arm_task = "hand"`` (both arms), else None."""
    dyn = cfg.dynamic
    if dyn.arm_task != "hand":
        return None
    elbows = robot.role_joint_names["elbow"]
    pairs = zip(elbows, elbows[::-1], strict=True)
    arms = [arm_points(robot.pin_model, q0, e, o) for e, o in pairs]
    return HandTask(
        robot.pin_model,
        arms,
        q0,
        BASE_NQ + np.array(arm_j),
        BASE_NV + np.array(arm_j),
        max(dyn.arm_weight, 1e-12),
        dyn.arm_frequency_rad_s,
    )


def build_setup(robot: Robot, cfg: JumpgenConfig, friction: np.ndarray) -> DynamicSetup:
    """Build the tasks and constraints (gains and weights from ``cfg.dynamic``).

    Args:
        robot: The robot.
        cfg: The configuration.
        friction: Per contact point, its friction coefficient (the MJCF's; with the soft law
            the pyramid within which MuJoCo's law holds, `ContactParameters.law_friction`).
    """
    dyn = cfg.dynamic
    model = robot.pin_model
    q0 = robot.stance_q(cfg.arm.shoulder_keyframes_rad[0], cfg.arm.elbow_keyframes_rad[0])
    dt = 1.0 / cfg.wholebody.rate_hz
    q_idx = BASE_NQ + np.arange(robot.dof)
    v_idx = BASE_NV + np.arange(robot.dof)
    arm_joints = [
        (robot.joint_index(n), k)
        for k, r in enumerate(ARM_ROLES)
        for n in robot.role_joint_names[r]
    ]
    arm_j = [j for j, _ in arm_joints]
    pitch = {robot.joint_index(n) for r in ROLES for n in robot.role_joint_names[r]}
    other = [j for j in range(robot.dof) if j not in pitch]
    pairs = [
        tuple(robot.joint_index(n) for n in robot.role_joint_names[r])
        for r in ROLES
        if len(robot.role_joint_names[r]) == 2
    ]
    data = model.createData()
    pin.framesForwardKinematics(model, data, q0)
    feet = tuple(robot.pivot_frame_ids)
    torque = TorqueLimit(dyn.torque_share * robot.torque_limits_nm)
    contact = contact_rows(robot, cfg)
    if isinstance(contact, SoftContactAcceleration):
        q0 = settled_stance(robot, q0, contact)
    own_braking = braking_accelerations(robot, cfg, q0)
    raised = ~robot.foot.stays_on_tiptoe
    pin.framesForwardKinematics(model, data, q0)
    com0 = np.array(pin.centerOfMass(model, data, q0))
    land = cfg.landing
    return DynamicSetup(
        model=DynamicModel(robot),
        q0=q0,
        eom=FloatingBaseDynamics(),
        contact=contact,
        friction=FrictionPyramid(
            friction
            if isinstance(contact, ContactAcceleration)
            else np.array([par.law_friction() for par in contact.parameters])
        ),
        cop=CentreOfPressure(cfg.feasibility.cop_margin_m + COP_EXTRA_MARGIN_M),
        flight_power=FlightPower(torque),
        clearance=FlightClearance(model, robot.point_frame_ids, dt),
        torque=torque,
        braking=JointBraking(
            robot.joint_ranges_rad,
            robot.velocity_limits_rad_s,
            own_braking,
            dt,
            ground_braking(robot, cfg, q0, own_braking, raised),
        ),
        tilt=TrunkTilt(
            trunk_frame_id(robot),
            cfg.sim.fall_tilt_rad - dyn.tilt_margin_rad,
            dyn.tilt_braking_rad_s2,
            dt,
        ),
        com=ComAccelerationTask(dyn.com_weight, dyn.com_frequency_rad_s),
        momentum=MomentumRateTask(max(dyn.momentum_weight, 1e-12), dyn.momentum_gain_1_s),
        arm=JointTask(
            "arm", q_idx[arm_j], v_idx[arm_j], max(dyn.arm_weight, 1e-12), dyn.arm_frequency_rad_s
        ),
        arm_roles=np.array([k for _, k in arm_joints]),
        # the arm's other joints (roll, yaw) stay in "hold": the hand task moves them where it
        # needs to (its weight per metre is the arm's over its length), they return otherwise
        hand=_hand_task(robot, cfg, q0, arm_j),
        foot=FootPitchTask(
            feet,
            [np.array(data.oMf[f].rotation) for f in feet],
            max(dyn.foot_weight, 1e-12),
            dyn.foot_frequency_rad_s,
        ),
        lateral=BaseLateralTask(
            _base_frame(model), max(dyn.lateral_weight, 1e-12), dyn.lateral_frequency_rad_s
        ),
        hold=JointTask(
            "hold",
            q_idx[other],
            v_idx[other],
            max(dyn.lateral_weight, 1e-12),
            dyn.lateral_frequency_rad_s,
        )
        if other
        else None,
        symmetry=SymmetryTask(
            [tuple(q_idx[list(p)]) for p in pairs],
            [tuple(v_idx[list(p)]) for p in pairs],
            max(dyn.lateral_weight, 1e-12),
            dyn.lateral_frequency_rad_s,
        ),
        posture=JointTask(
            "posture", q_idx, v_idx, max(dyn.posture_weight, 1e-12), dyn.posture_frequency_rad_s
        ),
        trunk=_trunk_task(robot, cfg, data),
        flight=JointTask(
            "flight", q_idx, v_idx, max(dyn.lateral_weight, 1e-12), dyn.flight_frequency_rad_s
        ),
        effort=TorqueEffortTask(
            torque,
            robot.torque_limits_nm,
            _joint_weights(robot, cfg),
            max(dyn.effort_weight, 1e-12),
        ),
        landing_feet=FootPlacementTask(
            [(f,) for f in feet],
            np.array([(np.array(data.oMf[f].translation) - com0)[[0, 2]] for f in feet]),
            land.feet_weight,
            land.feet_frequency_rad_s,
            land.capture_gain,
        ),
        landing_foot=FootPitchTask(
            feet,
            [np.array(data.oMf[f].rotation) for f in feet],
            land.feet_weight,
            land.feet_frequency_rad_s,
        ),
        landing_momentum=MomentumRateTask(land.momentum_task_weight, dyn.momentum_gain_1_s),
        landing_posture=(
            JointTask(
                "landing_posture",
                q_idx,
                v_idx,
                land.stance_posture_weight,
                land.stance_frequency_rad_s,
            )
            if land.stance_posture_weight > 0
            else None
        ),
        landing_base=(
            TrunkPitchTask(
                _base_frame(model),
                np.array(data.oMf[_base_frame(model)].rotation),
                land.stance_base_weight,
                land.stance_frequency_rad_s,
            )
            if land.stance_base_weight > 0
            else None
        ),
        takeoff_momentum=(
            MomentumRateTask(land.takeoff_momentum_weight, dyn.momentum_gain_1_s)
            if land.takeoff_momentum_weight > 0
            else None
        ),
        force_regularisation=dyn.force_regularisation,
        mirror_pairs=tuple(pairs),
        point_names=tuple(p.name for p in robot.foot.points),
        raised=raised,
    )
