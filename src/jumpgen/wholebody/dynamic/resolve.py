"""`resolve_dynamic`: the dynamic resolution of one scenario as a `JointTrajectory`."""

from __future__ import annotations

import dataclasses
import logging

import numpy as np
import pinocchio as pin

from jumpgen.config import JumpgenConfig
from jumpgen.planning.references import References
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.vocabulary import GRAVITY_M_S2, Phase
from jumpgen.wholebody.dynamic.landing import LandingInfeasibleError
from jumpgen.wholebody.dynamic.references import sample_dynamic_references
from jumpgen.wholebody.dynamic.setup import build_setup
from jumpgen.wholebody.dynamic.stepper import TIERS_GROUND, DynamicRun, integrate
from jumpgen.wholebody.layout import BASE_PITCH, BASE_X, BASE_Z, N_STATE, SHOULDER
from jumpgen.wholebody.problem import WholeBodyProblem, build_problem
from jumpgen.wholebody.trajectory import (
    COM_GAVE_WAY_M,
    PLAN_FORCES_KEY,
    JointTrajectory,
    LandingSummary,
    Residuals,
)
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


def _support_x(robot: Robot, q: np.ndarray) -> float:
    """Mean x of the contact points' sphere centres at ``q`` [m]."""
    model = robot.pin_model
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    return float(np.mean([data.oMf[f].translation[0] for f in robot.point_frame_ids]))


def _landing_summary(run: DynamicRun, robot: Robot, joint_names: tuple[str, ...]) -> LandingSummary:
    """What the landing asked for and what the QP delivered (plan.json ``landing``)."""
    ref = run.landing
    assert ref is not None
    k = run.touchdown_index
    t = run.t[k:]
    err = np.linalg.norm(run.com_error[k:], axis=1)
    fz = run.forces[k:, :, 2].sum(axis=1)
    gave_way = err > COM_GAVE_WAY_M
    dt = float(run.t[1] - run.t[0])
    peak_ref, peak_ref_t = ref.drop.peak_force()
    recovery = np.linspace(ref.t_lowest_s, ref.t_recovered_s, 401)
    f_rec = ref.ground_force_n(recovery)
    if float(f_rec.max()) > peak_ref:
        peak_ref, peak_ref_t = float(f_rec.max()), float(recovery[int(np.argmax(f_rec))])
    limits = robot.torque_limits_nm
    ratio = np.max(np.abs(run.torques[k:]), axis=0) / limits
    # the rest target moves with the feet (the soft contact creeps under load)
    target_x = float(ref.com_x.pos(ref.t_end_s)) + _support_x(robot, run.q[-1])
    target_x -= _support_x(robot, run.q[k])
    com_speed = float(np.linalg.norm((run.com[-1] - run.com[-2]) / dt)) if len(t) > 1 else 0.0
    nan = float("nan")
    return LandingSummary(
        touchdown_planned_s=run.touchdown_planned_s,
        touchdown_s=float(run.t[k]),
        touchdown_com_velocity_mps=ref.touchdown.com_vel_m_s,
        touchdown_momentum=ref.touchdown.L_y,
        lowest_s=ref.t_lowest_s,
        recovered_s=ref.t_recovered_s,
        end_s=ref.t_end_s,
        reference_peak_force_n=peak_ref,
        reference_peak_force_time_s=peak_ref_t,
        peak_force_n=float(fz.max()),
        peak_force_time_s=float(t[int(np.argmax(fz))]),
        body_weight_n=ref.drop.mass_kg * GRAVITY_M_S2,
        com_error_max_m=float(err.max()),
        com_error_max_time_s=float(t[int(np.argmax(err))]),
        com_gave_way_s=float(np.count_nonzero(gave_way)) * dt,
        com_gave_way_from_s=float(t[gave_way][0]) if gave_way.any() else nan,
        com_gave_way_to_s=float(t[gave_way][-1]) if gave_way.any() else nan,
        limits_active_s=float(np.count_nonzero(run.limit_active[k:])) * dt,
        tiers_given_way_s=float(np.count_nonzero(run.tiers_kept[k:] < TIERS_GROUND)) * dt,
        end_com_offset_m=float(run.com[-1, 0]) - target_x,
        end_com_speed_mps=com_speed,
        end_momentum=float(run.L_y[-1]),
        torque_ratio_max={n: float(r) for n, r in zip(joint_names, ratio, strict=True)},
    )


def resolve_dynamic(
    robot: Robot, refs: References, cfg: JumpgenConfig, until_touchdown: bool = False
) -> JointTrajectory:
    """Resolve the references by the dynamic QP (docs/method.md, "The dynamic resolution").

    No Swing holds the arms at their initial keyframe; Add Swing tracks the swing with the No
    Swing COM and L_y (the dynamics then compensate the arms, which the paper's Add Swing,
    the swing written over the joints afterwards, does not); Arm Swing tracks all of Eq. 2.

    Args:
        robot: The robot.
        refs: The references with their phase plan.
        cfg: The configuration (``wholebody`` rate and flight, ``dynamic`` weights and gains).
        until_touchdown: With a landing planned, end the plan in flight before its touchdown
            (a calibration's probe: every sample is the full plan's; `integrate`).
    """
    p = build_problem(robot, cfg)
    setup = build_setup(robot, cfg, robot.contact_friction)
    samples = sample_dynamic_references(
        refs, cfg.wholebody.rate_hz, hold_arms=refs.scenario is Scenario.NO_SWING
    )
    failure = None
    try:
        run = integrate(
            setup, samples, refs.phase_plan, cfg, robot.contact_radius_m, until_touchdown
        )
    except LandingInfeasibleError as failed:  # the plan without its landing, the failure kept
        failure = str(failed)
        logger.warning("%s: %s; the plan ends in flight", refs.scenario.key, failure)
        cfg = dataclasses.replace(cfg, landing=dataclasses.replace(cfg.landing, planned=False))
        setup = build_setup(robot, cfg, robot.contact_friction)
        run = integrate(setup, samples, refs.phase_plan, cfg, robot.contact_radius_m)
    dt = 1.0 / cfg.wholebody.rate_hz
    k_to, k_td = run.takeoff_index, run.touchdown_index
    states, rates = _states(p, run)
    left_out = run.touchdown_left_out_s  # a probe's plan: the touchdown after its last step
    t_flight_end = float(
        run.t[k_td] if k_td >= 0 else left_out if np.isfinite(left_out) else run.t[-1]
    )
    plan = refs.phase_plan.with_flight_from(float(run.t[k_to]), t_flight_end)
    if run.landing is not None:
        spans = list(run.landing.phase_spans())
        spans[-1] = (spans[-1][0], spans[-1][1], max(spans[-1][2], float(run.t[-1])))
        plan = plan.with_landing(spans, setup.point_names)
    elif np.isfinite(left_out):  # its landing begins there, as the full plan's (the flight
        # then checked against the floor as the full plan's is), without a sample
        plan = plan.with_landing([(Phase.LANDING, left_out, left_out + dt)], setup.point_names)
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
    landed = np.arange(n) >= k_td if k_td >= 0 else np.zeros(n, dtype=bool)
    ground = (np.arange(n) < k_to) | landed
    ref_com = np.full((n, 2), np.nan)
    ref_com[:k_to] = samples.com.pos[:k_to]
    if run.landing is not None:
        ref_com[landed] = run.landing.com(run.t[landed]).pos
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
        landing=None if run.landing is None else _landing_summary(run, robot, p.joint_names),
        landing_failure=failure,
        landing_reference=run.landing,
    )
