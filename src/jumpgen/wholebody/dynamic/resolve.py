"""`resolve_dynamic`: the dynamic resolution of one scenario as a `JointTrajectory`."""

from __future__ import annotations

import logging

import numpy as np

from jumpgen.config import JumpgenConfig
from jumpgen.planning.references import References
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.wholebody.dynamic.references import sample_dynamic_references
from jumpgen.wholebody.dynamic.setup import build_setup
from jumpgen.wholebody.dynamic.stepper import DynamicRun, integrate
from jumpgen.wholebody.layout import BASE_PITCH, BASE_X, BASE_Z, N_STATE, SHOULDER
from jumpgen.wholebody.problem import WholeBodyProblem, build_problem
from jumpgen.wholebody.trajectory import PLAN_FORCES_KEY, JointTrajectory, Residuals
from jumpgen.wholebody.violations import find_limit_violations, find_speed_violations

logger = logging.getLogger(__name__)


def _states(p: WholeBodyProblem, run: DynamicRun) -> tuple[np.ndarray, np.ndarray]:
    """The reduced sagittal state and its rate of every sample (as the kinematic method's)."""
    states = np.array([p.smap.state_from_q(q) for q in run.q])
    rates = np.zeros((len(run.q), N_STATE))
    pitch = states[:, BASE_PITCH]
    c, s = np.cos(pitch), np.sin(pitch)
    rates[:, BASE_X] = c * run.v[:, 0] + s * run.v[:, 2]
    rates[:, BASE_Z] = -s * run.v[:, 0] + c * run.v[:, 2]
    rates[:, BASE_PITCH] = run.v[:, 4]
    for r, idx in enumerate(p.smap.role_v_idx):
        rates[:, SHOULDER + r] = run.v[:, idx[0]] if idx else 0.0
    return states, rates


def _residuals(p: WholeBodyProblem, run: DynamicRun, cfg: JumpgenConfig) -> Residuals:
    g = slice(0, run.takeoff_index)
    t, q, v = run.t, run.q, run.v
    com_error = np.linalg.norm(run.com_error[g], axis=1)
    return Residuals(
        com_max_m=float(np.max(com_error)),
        com_max_time_s=float(t[int(np.argmax(com_error))]),
        angular_momentum_max=float(np.nanmax(np.abs(run.L_y_error[g]))),
        toe_drift_max_m=float(np.max(run.contact_drift[g])),
        arm_max_rad=float(np.nanmax(run.arm_error[g])),
        foot_pitch_max_rad=float(np.nanmax(run.foot_error[g], initial=0.0)),
        sigma_min=float("nan"),
        damping_max=0.0,
        limits_active_s=float(np.count_nonzero(run.limit_active[g])) / cfg.wholebody.rate_hz,
        joint_limit_violations=find_limit_violations(p.model, t, q, p.joint_names, p.joint_q_idx),
        joint_speed_violations=find_speed_violations(
            t, v, p.joint_names, p.joint_v_idx, p.velocity_limits_rad_s
        ),
    )


def resolve_dynamic(robot: Robot, refs: References, cfg: JumpgenConfig) -> JointTrajectory:
    """Resolve the references by the dynamic QP (docs/method.md, "The dynamic resolution").

    No Swing holds the arms at their initial keyframe; Add Swing tracks the swing with the No
    Swing COM and L_y (the dynamics then compensate the arms, which the paper's Add Swing,
    the swing written over the joints afterwards, does not); Arm Swing tracks all of Eq. 2.

    Args:
        robot: The robot.
        refs: The references with their phase plan.
        cfg: The configuration (``wholebody`` rate and flight, ``dynamic`` weights and gains).
    """
    p = build_problem(robot, cfg)
    setup = build_setup(robot, cfg, robot.contact_friction)
    samples = sample_dynamic_references(
        refs, cfg.wholebody.rate_hz, hold_arms=refs.scenario is Scenario.NO_SWING
    )
    run = integrate(setup, samples, refs.phase_plan, cfg)
    dt = 1.0 / cfg.wholebody.rate_hz
    k_to = run.takeoff_index
    states, rates = _states(p, run)
    plan = refs.phase_plan.with_flight_from(float(run.t[k_to]), float(run.t[-1]))
    phase = plan.phases_at(run.t)
    foot_mode = phase.copy()
    residuals = _residuals(p, run, cfg)
    com_to = run.com[k_to - 1]
    vel_to = (run.com[k_to] - run.com[k_to - 1]) / dt
    if k_to < len(samples.t) - 1:
        logger.info(
            "%s: the floor stops pushing at t = %.3f s, %.3f s before the planned take-off",
            refs.scenario.key,
            run.t[k_to - 1],
            refs.phase_plan.t_takeoff - run.t[k_to - 1],
        )
    n = len(run.t)
    ground = np.arange(n) < k_to
    ref_com = np.full((n, 2), np.nan)
    ref_com[ground] = samples.com.pos[:k_to]
    err = np.where(ground[:, None], run.com_error, np.nan)
    return JointTrajectory(
        t=run.t,
        q=run.q,
        v=run.v,
        a=run.a,
        state=states,
        state_rate=rates,
        phase=phase,
        foot_mode=foot_mode,
        joint_names=p.joint_names,
        joint_q_idx=p.joint_q_idx,
        takeoff_time_s=float(run.t[k_to - 1]),
        residuals=residuals,
        phase_plan=plan,
        extras={
            "com_x": np.where(ground, run.com[:, 0], np.nan),
            "com_z": np.where(ground, run.com[:, 2], np.nan),
            "sigma_min": np.full(n, np.nan),
            "bounded_roles": np.zeros(n, dtype=np.int8),
            "com_error_x_m": err[:, 0],
            "com_error_z_m": err[:, 1],
            PLAN_FORCES_KEY: run.forces,
            "joint_torques_nm": run.torques,
            "limit_active": run.limit_active,
            "constraint_tiers_kept": run.tiers_kept,
            "equality_residual": run.equality_residual,
            "reference_com_x": ref_com[:, 0],
            "reference_com_z": ref_com[:, 1],
        },
        takeoff_com_world=(float(com_to[0]), float(com_to[2])),
        takeoff_com_velocity_mps=(float(vel_to[0]), float(vel_to[2])),
    )
