"""Whole-body joint trajectory from the task-space references (§II-F).

`resolve_wholebody` plans the stretches of the phase plan in order, one resolver per kind of
segment (`RESOLVERS`). The ground resolver integrates the reduced sagittal state from the
stance to take-off (`ground_phase`): at every step one KKT solve (`kkt.KKTSolver`) meets the
toe (Eq. 5) and angular-momentum (Eq. 4) rows exactly, the COM rows (Eq. 7) with damping, both
with feedback on the accumulated position errors, and the arm (Eq. 9) and foot-pitch (Eq. 10)
rows in the null space. In the flight part (the flight resolver) the joints decelerate toward
the stance within their limits, the base following the ballistic COM and the conserved L_y
(`flight`); `trajectory_assembly` builds the `JointTrajectory`.
"""

from __future__ import annotations

import dataclasses
import logging
from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeVar

import numpy as np
import pinocchio as pin

from jumpgen.config import JumpgenConfig
from jumpgen.errors import WholeBodyError
from jumpgen.planning.phase_plan import SegmentKind, Stretch
from jumpgen.planning.references import References
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import ROLES, Robot
from jumpgen.vocabulary import GRAVITY_M_S2, Phase
from jumpgen.wholebody.flight import FlightLimits
from jumpgen.wholebody.ground_phase import GroundPhase, integrate_ground
from jumpgen.wholebody.problem import WholeBodyProblem, build_problem
from jumpgen.wholebody.reference_samples import ReferenceSamples, sample_references
from jumpgen.wholebody.trajectory import JointTrajectory
from jumpgen.wholebody.trajectory_assembly import (
    GroundStretch,
    assemble_trajectory,
    flight_part,
)

logger = logging.getLogger(__name__)
FLIGHT_TORQUE_PASSES = 4
"""Re-plans of the flight part with a smaller torque share when a joint exceeds its limit."""
PUSHING = (str(Phase.PUSH_OFF), str(Phase.TIPTOE))
"""The phases in which the floor's push is watched for the take-off (after the lowest point)."""
_T = TypeVar("_T")


@dataclass(frozen=True)
class Resolution:
    """What one resolution has to work with, and what its stretches have produced so far.

    Attributes:
        robot: The robot.
        refs: The references (with their phase plan).
        cfg: The configuration.
        problem: The static whole-body problem.
        ground: The resolved ground stretch, None before it.
        trajectory: The trajectory once a flight stretch has closed it, else None.
    """

    robot: Robot
    refs: References
    cfg: JumpgenConfig
    problem: WholeBodyProblem
    ground: GroundStretch | None = None
    trajectory: JointTrajectory | None = None


Resolver = Callable[[Resolution, Stretch], Resolution]
"""Plans one stretch of the phase plan (consecutive segments of one `SegmentKind`)."""


def resolve_ground(res: Resolution, stretch: Stretch) -> Resolution:
    """The ground resolver: Eqs. 4-10 integrated over the stretch's samples (`ground_phase`).

    With ``wholebody.takeoff_rule = "ground_force"`` the stretch ends where the floor stops
    pushing (`takeoff_samples`).

    Raises:
        WholeBodyError: The stretch does not start the motion (a ground stretch after a
            flight needs a landing resolver).
    """
    if res.ground is not None or stretch.t_start_s > res.refs.phase_plan.t_start:
        raise WholeBodyError(
            f"{res.refs.scenario.key}: no resolver for a ground stretch from "
            f"t = {stretch.t_start_s:.3f} s after the motion's start (a landing)"
        )
    refs, cfg = res.refs, res.cfg
    rate = cfg.wholebody.rate_hz
    hold = refs.scenario is not Scenario.ARM_SWING
    rs = sample_references(refs, rate, hold_arms=hold, t_end_s=stretch.t_end_s)
    ground = integrate_ground(res.problem, cfg, rs)
    add_swing = refs.scenario is Scenario.ADD_SWING
    arm_refs = sample_references(refs, rate, False, stretch.t_end_s) if add_swing else None
    n = len(rs.t)
    if cfg.wholebody.takeoff_rule == "ground_force":
        n = takeoff_samples(ground, rs, res.robot.mass_kg)
    if n < len(rs.t):
        logger.info(
            "%s: the floor stops pushing at t = %.3f s, %.3f s before the planned take-off",
            refs.scenario.key,
            rs.t[n - 1],
            rs.t[-1] - rs.t[n - 1],
        )
        ground, rs = _first(ground, n), _first(rs, n)
        arm_refs = None if arm_refs is None else _first(arm_refs, n)
    return dataclasses.replace(res, ground=GroundStretch(rs, ground, arm_refs))


def resolve_flight(res: Resolution, stretch: Stretch) -> Resolution:
    """The flight resolver: joints decelerating toward the stance within their limits.

    The flight lasts ``wholebody.flight_duration_s``; it is re-planned with a smaller torque
    share while a joint's flight torque exceeds its limit (`FLIGHT_TORQUE_PASSES`).

    Raises:
        WholeBodyError: No ground stretch before it (nothing to take off from).
    """
    if res.ground is None or res.trajectory is not None:
        raise WholeBodyError(
            f"{res.refs.scenario.key}: a flight stretch from t = {stretch.t_start_s:.3f} s "
            "without a take-off before it"
        )
    robot, cfg, problem, ground = res.robot, res.cfg, res.problem, res.ground
    plan = res.refs.phase_plan
    n_f = round(cfg.wholebody.flight_duration_s * cfg.wholebody.rate_hz)
    limits = flight_limits(robot, cfg)

    def attempt(lim: FlightLimits) -> JointTrajectory:
        flight = flight_part(problem, cfg, ground, lim, n_f) if n_f else None
        return assemble_trajectory(problem, cfg, plan, ground, flight)

    traj = attempt(limits)
    ratio = flight_torque_ratio(robot, traj)
    for _ in range(FLIGHT_TORQUE_PASSES):
        if ratio <= 1.0:
            break
        # In flight the joint torques are inertial (the whole body falls): they scale with the
        # decelerations, so a smaller share of the limit brings the worst joint within it.
        limits = dataclasses.replace(limits, torque_share=limits.torque_share * 0.95 / ratio)
        retry = attempt(limits)
        retry_ratio = flight_torque_ratio(robot, retry)
        if retry_ratio >= 0.95 * ratio:
            break  # a stop forced by a joint's range, not its share: reported, not retried
        traj, ratio = retry, retry_ratio
    return dataclasses.replace(res, trajectory=traj)


RESOLVERS: dict[SegmentKind, Resolver] = {
    SegmentKind.GROUND: resolve_ground,
    SegmentKind.FLIGHT: resolve_flight,
}
"""The resolver of each kind of segment."""


def resolve_wholebody(
    robot: Robot, refs: References, cfg: JumpgenConfig, until_touchdown: bool = False
) -> JointTrajectory:
    """Resolve the references of one scenario into a whole-body joint trajectory.

    The stretches of the phase plan (consecutive segments of one kind) are planned in order,
    each by the resolver of its kind (`RESOLVERS`).

    Args:
        robot: The robot (its stance is the initial posture).
        refs: Task-space references from `jumpgen.planning.plan_references`.
        cfg: Configuration (``wholebody`` section: rate, gains, damping, flight part).
        until_touchdown: The dynamic method's planned landing: end the plan in flight before
            its touchdown (a calibration's probe, `jumpgen.wholebody.dynamic.resolve_dynamic`).

    Returns:
        The joint trajectory from the stance to take-off plus the flight part, with residuals.
        Add Swing is the No Swing resolution with the arm references simply added.

    Raises:
        WholeBodyError: The phase plan has a stretch no resolver can plan.
    """
    if cfg.wholebody.method == "dynamic":
        from jumpgen.wholebody.dynamic import resolve_dynamic

        return resolve_dynamic(robot, refs, cfg, until_touchdown)
    res = Resolution(robot, refs, cfg, build_problem(robot, cfg))
    for stretch in refs.phase_plan.stretches():
        res = RESOLVERS[stretch.kind](res, stretch)
    if res.trajectory is not None:
        return res.trajectory
    if res.ground is None:
        raise WholeBodyError(f"{refs.scenario.key}: the phase plan has no ground stretch")
    return assemble_trajectory(res.problem, cfg, refs.phase_plan, res.ground, None)


def flight_torque_ratio(robot: Robot, traj: JointTrajectory) -> float:
    """Largest |joint torque| / limit over the flight part (RNEA, no contact) [-]."""
    model = robot.pin_model
    data = model.createData()
    worst = 0.0
    for k in np.flatnonzero(np.asarray(traj.phase) == Phase.FLIGHT):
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
    pushing = np.isin(rs.phase.astype(str), PUSHING)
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
