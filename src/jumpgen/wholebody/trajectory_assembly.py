"""Turn the resolved stretches of the phase plan into the `JointTrajectory`: residuals, limits."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from jumpgen.config import JumpgenConfig
from jumpgen.planning.phase_plan import PhasePlan, SegmentKind
from jumpgen.wholebody.flight import (
    FlightLimits,
    flight_motion,
    role_acceleration_limits,
    role_flights,
    takeoff_state,
)
from jumpgen.wholebody.ground_phase import GroundPhase
from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.layout import ARM, BASE, JOINT_PART
from jumpgen.wholebody.problem import WholeBodyProblem
from jumpgen.wholebody.reference_samples import ReferenceSamples
from jumpgen.wholebody.tasks import HARD_ROWS, TASK_ROWS, AngularMomentumTask, ComTask
from jumpgen.wholebody.trajectory import JointTrajectory, Residuals
from jumpgen.wholebody.violations import find_limit_violations, find_speed_violations

#: The COM rows of the stacked task Jacobian.
COM_ROWS = TASK_ROWS[ComTask.name]
#: The angular-momentum row.
ANGULAR_MOMENTUM_ROW = TASK_ROWS[AngularMomentumTask.name].start


def com_jacobian_sigma_min(
    task_jacobian: np.ndarray, hard: slice = HARD_ROWS, com: slice = COM_ROWS
) -> np.ndarray:
    """Smallest singular value of J_G (Eq. 8) per step, from the stacked task rows (n, rows, 9).

    Eq. 6 eliminates the base rates through the ``hard`` rows, which leaves the ``com`` rows
    against the joint rates: ``J_G`` (2, 6).
    """
    J = task_jacobian
    Jp = -np.linalg.solve(J[:, hard, BASE], J[:, hard, JOINT_PART])
    J_G = J[:, com, JOINT_PART] + J[:, com, BASE] @ Jp
    # σ_min² is the smaller eigenvalue of the 2×2 Gram matrix J_G J_Gᵀ (closed form)
    G = J_G @ np.swapaxes(J_G, 1, 2)
    half_tr = 0.5 * (G[:, 0, 0] + G[:, 1, 1])
    det = G[:, 0, 0] * G[:, 1, 1] - G[:, 0, 1] * G[:, 1, 0]
    lam = half_tr - np.sqrt(np.maximum(half_tr**2 - det, 0.0))
    return np.asarray(np.sqrt(np.maximum(lam, 0.0)))


def _residuals(
    p: WholeBodyProblem,
    cfg: JumpgenConfig,
    rs: ReferenceSamples,
    g: GroundPhase,
    arm_ref: np.ndarray,
    sigma: np.ndarray,
) -> Residuals:
    L = np.einsum("ij,ij->i", g.task_jacobian[:, ANGULAR_MOMENTUM_ROW, :], g.rates)
    active = g.foot_mode != "free"
    com_error = np.linalg.norm(g.com_world - rs.com, axis=1)
    return Residuals(
        com_max_m=float(np.max(com_error)),
        com_max_time_s=float(rs.t[int(np.argmax(com_error))]),
        angular_momentum_max=float(np.max(np.abs(L - rs.L_y))),
        toe_drift_max_m=float(np.max(np.linalg.norm(g.toe_world - p.toe0_world, axis=1))),
        arm_max_rad=float(np.max(np.abs(g.states[:, ARM] - arm_ref))),
        foot_pitch_max_rad=float(np.max(np.abs(g.foot_pitch_error_rad[active]), initial=0.0)),
        sigma_min=float(np.min(sigma)),
        damping_max=float(np.max(g.com_damping)),
        limits_active_s=float(np.count_nonzero(g.bounded_roles)) / cfg.wholebody.rate_hz,
    )


@dataclass(frozen=True)
class GroundStretch:
    """A resolved ground stretch of the phase plan.

    Attributes:
        refs: The reference samples it tracked (cut at the take-off found).
        ground: The integrated reduced states.
        arm_refs: Add Swing: the arm references written over the arms; else None.
    """

    refs: ReferenceSamples
    ground: GroundPhase
    arm_refs: ReferenceSamples | None

    def states(self) -> tuple[np.ndarray, np.ndarray]:
        """The reduced states and rates, (n, 9) each, the Add Swing arm overlay applied."""
        states, rates = self.ground.states.copy(), self.ground.rates.copy()
        if self.arm_refs is not None:  # Add Swing: the arm trajectory simply added
            states[:, ARM], rates[:, ARM] = self.arm_refs.arm, self.arm_refs.arm_vel
        return states, rates


@dataclass(frozen=True)
class FlightStretch:
    """A resolved flight stretch: the samples after the take-off.

    Attributes:
        states: Reduced states, (n_f, 9).
        rates: Their rates, (n_f, 9).
    """

    states: np.ndarray
    rates: np.ndarray


def flight_part(
    p: WholeBodyProblem,
    cfg: JumpgenConfig,
    before: GroundStretch,
    limits: FlightLimits,
    n_f: int,
) -> FlightStretch:
    """The flight part after ``before``, ``n_f`` samples.

    The joints decelerate toward the target within ``limits``, the base follows the ballistic
    COM and the conserved L_y (`jumpgen.wholebody.flight`).
    """
    dt = 1.0 / cfg.wholebody.rate_hz
    states, rates = before.states()
    to = takeoff_state(p.model, p.smap, states, rates, dt)
    t_to = float(before.refs.t[-1])
    q_to = p.smap.q_full_many(to.state[None])[0]
    acc_limits = role_acceleration_limits(p.model, p.smap, q_to, limits)
    flights = role_flights(to, t_to, dt, limits, acc_limits)
    ts = t_to + dt * np.arange(1, n_f + 1)
    kin = SagittalKinematics(p.model, p.smap, p.toe_frame_id)
    fs, fr = flight_motion(kin, to, flights, ts, cfg.wholebody.com_gain_1_s)
    return FlightStretch(fs, fr)


def resolved_plan(plan: PhasePlan, t_ground_s: np.ndarray, t_end_s: float) -> PhasePlan:
    """The phase plan as resolved: the flight from the sample after the last ground one.

    The flight starts at the planned take-off, or earlier, one step after the last ground
    sample ``t_ground_s[-1]`` [s], when the resolution left the ground before it; it ends at
    ``t_end_s`` [s]. Its phases at the trajectory's samples are those of the trajectory.
    """
    dt = float(t_ground_s[1] - t_ground_s[0]) if len(t_ground_s) > 1 else 0.0
    planned = next(s for s in plan.segments if s.kind is SegmentKind.FLIGHT)
    t_flight = min(planned.t_start_s, float(t_ground_s[-1]) + dt)
    return plan.with_flight_from(t_flight, t_end_s)


def assemble_trajectory(
    p: WholeBodyProblem,
    cfg: JumpgenConfig,
    plan: PhasePlan,
    before: GroundStretch,
    flight: FlightStretch | None,
) -> JointTrajectory:
    """Build the trajectory: the ground stretch, the flight part, full q/v/a, residuals, limits.

    Args:
        p: The problem.
        cfg: The configuration.
        plan: The planned phase plan.
        before: The resolved ground stretch.
        flight: The resolved flight after it, None without one.
    """
    rs, g = before.refs, before.ground
    states, rates = before.states()
    sigma = com_jacobian_sigma_min(g.task_jacobian)
    residuals = _residuals(p, cfg, rs, g, rs.arm, sigma)
    dt = 1.0 / cfg.wholebody.rate_hz
    t_to = float(rs.t[-1])
    to = takeoff_state(p.model, p.smap, states, rates, dt)
    n_f = 0
    if flight is not None and len(flight.states):
        n_f = len(flight.states)
        states, rates = np.vstack((states, flight.states)), np.vstack((rates, flight.rates))
    t = np.arange(len(states)) * dt
    q = p.smap.q_full_many(states)
    v = p.smap.v_full_many(states, rates)
    a = np.gradient(v, dt, axis=0)
    violations = find_limit_violations(p.model, t, q, p.joint_names, p.joint_q_idx)
    speeding = find_speed_violations(t, v, p.joint_names, p.joint_v_idx, p.velocity_limits_rad_s)
    residuals = dataclasses.replace(
        residuals, joint_limit_violations=violations, joint_speed_violations=speeding
    )
    phases = resolved_plan(plan, rs.t, float(t[-1]))
    after = phases.phases_at(t_to + dt * np.arange(1, n_f + 1))
    com_world = np.vstack((g.com_world, np.full((n_f, 2), np.nan)))
    return JointTrajectory(
        t=t,
        q=q,
        v=v,
        a=a,
        state=states,
        state_rate=rates,
        phase=np.concatenate((rs.phase.astype(object), after)),
        foot_mode=np.concatenate((g.foot_mode, after)),
        joint_names=p.joint_names,
        joint_q_idx=p.joint_q_idx,
        takeoff_time_s=t_to,
        residuals=residuals,
        phase_plan=phases,
        takeoff_com_world=(float(to.com_world[0]), float(to.com_world[1])),
        takeoff_com_velocity_mps=(float(to.com_vel_world[0]), float(to.com_vel_world[1])),
        extras={
            "sigma_min": np.concatenate((sigma, np.full(n_f, np.nan))),
            "bounded_roles": np.concatenate((g.bounded_roles, np.zeros(n_f, dtype=np.int8))),
            "com_x": com_world[:, 0],
            "com_z": com_world[:, 1],
        },
    )
