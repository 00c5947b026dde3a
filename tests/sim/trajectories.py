"""Hand-built joint trajectories for the simulation tests (independent of the planner)."""

from __future__ import annotations

import numpy as np

from jumpgen.planning.phase_plan import JumpEvents, PhasePlan, segment
from jumpgen.robot import ROLES, Robot, apply_roles
from jumpgen.vocabulary import Phase
from jumpgen.wholebody.trajectory import JointTrajectory, Residuals

PIN_BASE_NQ = 7
PIN_BASE_NV = 6


def trajectory_from_joints(
    robot: Robot, q0: np.ndarray, t: np.ndarray, joints: np.ndarray, takeoff_time_s: float = np.inf
) -> JointTrajectory:
    """Build a JointTrajectory: base from `q0` (held), joints (n, dof), rates by differences.

    Args:
        robot: The robot.
        q0: Pinocchio configuration of the first sample (gives the base pose).
        t: Sample times [s], (n,).
        joints: Joint angles per sample [rad], (n, dof).
        takeoff_time_s: Planned take-off [s]: the phase plan's flight starts there (none when
            it is after the last sample), so the simulation stops after the apex.
    """
    n = t.size
    q = np.tile(q0, (n, 1))
    q[:, PIN_BASE_NQ:] = joints
    v = np.zeros((n, robot.pin_model.nv))
    v[:, PIN_BASE_NV:] = np.gradient(joints, t, axis=0)
    a = np.gradient(v, t, axis=0)
    res = Residuals(0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0)
    plan = _plan(float(t[0]), float(t[-1]), takeoff_time_s)
    return JointTrajectory(
        t=t,
        q=q,
        v=v,
        a=a,
        state=np.zeros((n, 9)),
        state_rate=np.zeros((n, 9)),
        phase=plan.phases_at(t),
        foot_mode=np.array(["flat"] * n),
        joint_names=robot.joint_names,
        joint_q_idx=tuple(range(PIN_BASE_NQ, PIN_BASE_NQ + robot.dof)),
        takeoff_time_s=takeoff_time_s,
        residuals=res,
        phase_plan=plan,
    )


def _plan(t0: float, t1: float, takeoff_s: float) -> PhasePlan:
    """On the floor from ``t0``, in flight from ``takeoff_s`` when it is before ``t1`` [s]."""
    t_to = min(takeoff_s, t1)
    segments = [segment(Phase.SINKING, t0, t_to, ("toe", "heel"))]
    if t_to < t1:
        segments.append(segment(Phase.FLIGHT, t_to, t1, ()))
    return PhasePlan(tuple(segments), JumpEvents(t0, t_to, t_to, t_to))


def standing_trajectory(
    robot: Robot, duration_s: float = 1.0, rate_hz: float = 1000.0
) -> JointTrajectory:
    """The stance (arms at shoulder 0, elbow -0.3) held for `duration_s`."""
    q0 = robot.stance_q(0.0, -0.3)
    t = np.arange(round(duration_s * rate_hz) + 1) / rate_hz
    joints = np.tile(q0[PIN_BASE_NQ:], (t.size, 1))
    return trajectory_from_joints(robot, q0, t, joints)


def smoothstep(s: np.ndarray) -> np.ndarray:
    """Quintic 0 -> 1 on s in [0, 1] with zero end velocity and acceleration."""
    s = np.clip(s, 0.0, 1.0)
    return s**3 * (10 - 15 * s + 6 * s**2)


def squat_jump_trajectory(
    robot: Robot,
    crouch: dict[str, float],
    extend: dict[str, float],
    hold_s: float = 0.3,
    push_s: float = 0.18,
    flight_s: float = 0.5,
    rate_hz: float = 1000.0,
) -> JointTrajectory:
    """A squat jump: hold a crouch, extend the legs fast, hold the extension in flight.

    Args:
        robot: The robot.
        crouch: Role -> angle of the crouch [rad] (others from the stance).
        extend: Role -> angle at the end of the extension [rad].
        hold_s: Time in the crouch before the push [s].
        push_s: Duration of the extension [s].
        flight_s: Time the extension is held afterwards [s].
        rate_hz: Sample rate [Hz].
    """

    def joints_of(values: dict[str, float]) -> np.ndarray:
        st = dict(robot.spec.stance, shoulder=0.0, elbow=-0.3) | values
        return apply_roles(np.zeros(robot.dof), [st[r] for r in ROLES], robot.role_indices)

    j0, j1 = joints_of(crouch), joints_of(extend)
    q0 = robot.q_on_floor(j0)
    t = np.arange(round((hold_s + push_s + flight_s) * rate_hz) + 1) / rate_hz
    s = smoothstep((t - hold_s) / push_s)[:, None]
    joints = j0 + s * (j1 - j0)
    return trajectory_from_joints(robot, q0, t, joints, takeoff_time_s=hold_s + push_s)
