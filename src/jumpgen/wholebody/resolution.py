"""Whole-body joint trajectory from the task-space references (§II-F).

`resolve_wholebody` integrates the reduced sagittal state from the stance to take-off
(`ground_phase`): at every step one KKT solve (`kkt.KKTSolver`) meets the toe (Eq. 5) and
angular-momentum (Eq. 4) rows exactly, the COM rows (Eq. 7) with damping, both with feedback on
the accumulated position errors, and the arm (Eq. 9) and foot-pitch (Eq. 10) rows in the null
space. In the flight part the joints decelerate toward the stance within their limits, the
base following the ballistic COM and the conserved L_y (`flight`); `trajectory_assembly` builds
the `JointTrajectory`.
"""

from __future__ import annotations

import dataclasses
import logging
from typing import TypeVar

import numpy as np
import pinocchio as pin

from jumpgen.config import JumpgenConfig
from jumpgen.planning.references import References
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import ROLES, Robot
from jumpgen.vocabulary import GRAVITY_M_S2
from jumpgen.wholebody.flight import FlightLimits
from jumpgen.wholebody.ground_phase import GroundPhase, integrate_ground
from jumpgen.wholebody.problem import build_problem
from jumpgen.wholebody.reference_samples import ReferenceSamples, sample_references
from jumpgen.wholebody.trajectory import JointTrajectory
from jumpgen.wholebody.trajectory_assembly import assemble_trajectory

logger = logging.getLogger(__name__)
FLIGHT_TORQUE_PASSES = 4
"""Re-plans of the flight part with a smaller torque share when a joint exceeds its limit."""
_T = TypeVar("_T")


def resolve_wholebody(robot: Robot, refs: References, cfg: JumpgenConfig) -> JointTrajectory:
    """Resolve the references of one scenario into a whole-body joint trajectory.

    Args:
        robot: The robot (its stance is the initial posture).
        refs: Task-space references from `jumpgen.planning.plan_references`.
        cfg: Configuration (``wholebody`` section: rate, gains, damping, flight part).

    Returns:
        The joint trajectory from the stance to take-off plus the flight part, with residuals.
        Add Swing is the No Swing resolution with the arm references simply added.
    """
    problem = build_problem(robot, cfg)
    add_swing = refs.scenario is Scenario.ADD_SWING
    hold = refs.scenario is not Scenario.ARM_SWING
    rs = sample_references(refs, cfg.wholebody.rate_hz, hold_arms=hold)
    ground = integrate_ground(problem, cfg, rs)
    arm_refs = (
        sample_references(refs, cfg.wholebody.rate_hz, hold_arms=False) if add_swing else None
    )
    n = len(rs.t)
    if cfg.wholebody.takeoff_rule == "ground_force":
        n = takeoff_samples(ground, rs, robot.mass_kg)
    if n < len(rs.t):
        logger.info(
            "%s: the floor stops pushing at t = %.3f s, %.3f s before the planned take-off",
            refs.scenario.key,
            rs.t[n - 1],
            rs.t[-1] - rs.t[n - 1],
        )
        ground, rs = _first(ground, n), _first(rs, n)
        arm_refs = None if arm_refs is None else _first(arm_refs, n)
    limits = flight_limits(robot, cfg)
    traj = assemble_trajectory(problem, cfg, rs, ground, arm_refs, limits)
    ratio = flight_torque_ratio(robot, traj)
    for _ in range(FLIGHT_TORQUE_PASSES):
        if ratio <= 1.0:
            break
        # In flight the joint torques are inertial (the whole body falls): they scale with the
        # decelerations, so a smaller share of the limit brings the worst joint within it.
        limits = dataclasses.replace(limits, torque_share=limits.torque_share * 0.95 / ratio)
        retry = assemble_trajectory(problem, cfg, rs, ground, arm_refs, limits)
        retry_ratio = flight_torque_ratio(robot, retry)
        if retry_ratio >= 0.95 * ratio:
            break  # a stop forced by a joint's range, not its share: reported, not retried
        traj, ratio = retry, retry_ratio
    return traj


def flight_torque_ratio(robot: Robot, traj: JointTrajectory) -> float:
    """Largest |joint torque| / limit over the flight part (RNEA, no contact) [-]."""
    model = robot.pin_model
    data = model.createData()
    worst = 0.0
    for k in np.flatnonzero(np.asarray(traj.phase) == "flight"):
        tau = pin.rnea(model, data, traj.q[k], traj.v[k], traj.a[k])[6:]
        worst = max(worst, float(np.max(np.abs(tau) / robot.torque_limits_nm)))
    return worst


def takeoff_samples(ground: GroundPhase, rs: ReferenceSamples, mass_kg: float) -> int:
    """Number of ground samples up to the take-off: where the floor stops pushing.

    The vertical ground force of the resolved motion is ``m (z̈_G + g)`` (Newton, from the COM
    height of the ground phase). The take-off is the last sample before it first reaches zero
    in the push-off (after the lowest point), or the planned take-off if it never does. A
    plan that would decelerate the COM on the ground faster than gravity (the floor pulling)
    leaves the ground there instead.
    """
    dt = float(rs.t[1] - rs.t[0])
    z = ground.com_world[:, 1]
    f_z = mass_kg * (np.gradient(np.gradient(z, dt), dt) + GRAVITY_M_S2)
    pushing = np.isin(rs.phase.astype(str), ("push_off", "tiptoe"))
    stop = np.flatnonzero(pushing & (f_z <= 0.0))
    return int(stop[0]) if stop.size and stop[0] > 0 else len(rs.t)


def _first(obj: _T, n: int) -> _T:
    """`obj` (a dataclass of per-sample arrays) cut to its first `n` samples."""
    length = len(obj.t) if hasattr(obj, "t") else len(obj.states)  # type: ignore[attr-defined]
    cut = {
        f.name: value[:n]
        for f in dataclasses.fields(obj)  # type: ignore[arg-type]
        if isinstance(value := getattr(obj, f.name), np.ndarray) and len(value) == length
    }
    return dataclasses.replace(obj, **cut)  # type: ignore[type-var]


def flight_limits(robot: Robot, cfg: JumpgenConfig) -> FlightLimits:
    """The flight's target (the stance, arms at their initial keyframe) and the role limits."""
    st = robot.spec.stance
    target = np.array(
        [
            cfg.arm.shoulder_keyframes_rad[0],
            cfg.arm.elbow_keyframes_rad[0],
            st["trunk"],
            st["hip"],
            st["knee"],
            st["ankle"],
        ]
    )
    torque = np.array(
        [
            min(
                (robot.torque_limits_nm[robot.joint_index(n)] for n in robot.role_joint_names[r]),
                default=np.inf,
            )
            for r in ROLES
        ]
    )
    return FlightLimits(
        target,
        robot.role_velocity_limits_rad_s,
        torque,
        robot.role_ranges_rad,
        cfg.wholebody.flight_torque_share,
        cfg.wholebody.flight_jerk_limit_rad_s3,
    )
