"""Whole-body joint trajectory from the task-space references (§II-F), step by step.

`resolve_wholebody` integrates the reduced sagittal state from the stance to take-off at the
configured rate; at every step the rates come from one KKT solve (`kkt.KKTSolver`), which
meets the toe (Eq. 5), angular-momentum (Eq. 4) and COM (Eq. 7) rows with feedback on the
accumulated position errors, and the arm (Eq. 9) and foot-pitch (Eq. 10) rows in the null
space. The flight part holds the take-off posture (`flight.py`).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

from jumpgen.config import JumpgenConfig
from jumpgen.planning.foot_rule import FootState, foot_target
from jumpgen.planning.references import References
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.wholebody.finish import assemble_trajectory
from jumpgen.wholebody.problem import WholeBodyProblem, build_problem
from jumpgen.wholebody.result import JointTrajectory

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class ReferenceSamples:
    """The references sampled on the output time grid of the ground phase.

    Attributes:
        t: Time [s], (n,).
        com: COM (x, z) [m], (n, 2).
        com_vel: COM velocity (x, z) [m/s], (n, 2).
        L_y: Centroidal angular momentum [kg·m²/s], (n,).
        arm: Shoulder and elbow pitch [rad], (n, 2).
        arm_vel: Their rates [rad/s], (n, 2).
        foot_pitch: Planned foot pitch [rad], (n,).
        foot_rate: Its rate [rad/s], (n,).
        phase: Phase name per sample.
    """

    t: np.ndarray
    com: np.ndarray
    com_vel: np.ndarray
    L_y: np.ndarray
    arm: np.ndarray
    arm_vel: np.ndarray
    foot_pitch: np.ndarray
    foot_rate: np.ndarray
    phase: np.ndarray


@dataclass(frozen=True)
class GroundPhase:
    """Raw output of the ground-phase integration (one row per output sample)."""

    states: np.ndarray
    rates: np.ndarray
    rows: np.ndarray
    com: np.ndarray
    toe: np.ndarray
    foot_mode: np.ndarray
    foot_error: np.ndarray


def sample_references(refs: References, rate_hz: float, hold_arms: bool) -> ReferenceSamples:
    """Sample the references from 0 to take-off (inclusive) every ``1 / rate_hz``."""
    t_to = refs.timeline.t_takeoff
    n = math.floor(t_to * rate_hz + 1e-9) + 1
    t = np.arange(n) / rate_hz
    cx, cz = refs.com_x.sample(t), refs.com_z.sample(t)
    sh, el = refs.shoulder.sample(t), refs.elbow.sample(t)
    arm = np.column_stack((sh.pos, el.pos))
    arm_vel = np.column_stack((sh.vel, el.vel))
    if hold_arms:
        arm, arm_vel = np.tile(arm[0], (n, 1)), np.zeros_like(arm_vel)
    foot = refs.foot_pitch.sample(t)
    return ReferenceSamples(
        t=t,
        com=np.column_stack((cx.pos, cz.pos)),
        com_vel=np.column_stack((cx.vel, cz.vel)),
        L_y=np.asarray(refs.L_y.pos(t)),
        arm=arm,
        arm_vel=arm_vel,
        foot_pitch=foot.pos,
        foot_rate=foot.vel,
        phase=np.array([refs.timeline.phase_at(float(x)) for x in t]),
    )


def _foot_command(
    p: WholeBodyProblem,
    cfg: JumpgenConfig,
    s: np.ndarray,
    toe_z: float,
    rs: ReferenceSamples,
    k: int,
) -> tuple[str, bool, float, float]:
    """Foot-rule branch, whether the foot row is active, its rate target and pitch error."""
    phi = s[2] + s[6] + s[7] + s[8]
    toe_h = toe_z - p.toe0_world[1]
    state = FootState(
        phase=str(rs.phase[k]),
        ankle_pitch_rad=float(s[8]),
        foot_pitch_rad=float(phi),
        heel_height_m=toe_h + p.toe_heel_m * math.sin(phi),
        toe_height_m=toe_h,
        planned_pitch_rad=float(rs.foot_pitch[k]),
        planned_rate_rad_s=float(rs.foot_rate[k]),
    )
    tgt = foot_target(state, cfg.foot, p.ankle_range_rad[0])
    if not tgt.controlled:
        return tgt.mode, False, 0.0, 0.0
    err = tgt.pitch_rad - phi
    return tgt.mode, True, tgt.rate_rad_s + cfg.wholebody.foot_gain_1_s * err, err


def integrate_ground(p: WholeBodyProblem, cfg: JumpgenConfig, rs: ReferenceSamples) -> GroundPhase:
    """Integrate the reduced state over the ground phase (explicit Euler at the output rate)."""
    wb = cfg.wholebody
    n, dt = len(rs.t), 1.0 / wb.rate_hz
    states, rates = np.empty((n, 9)), np.empty((n, 9))
    rows, com, toe = np.empty((n, 5, 9)), np.empty((n, 2)), np.empty((n, 2))
    modes, foot_err = np.empty(n, dtype=object), np.zeros(n)
    s, b, active_prev = p.s0.copy(), np.zeros(8), True
    for k in range(n):
        tr = p.evaluator.evaluate(s)
        b[0:2] = wb.toe_gain_1_s * (p.toe0_world - tr.toe_world)
        b[2] = rs.L_y[k]
        b[3:5] = rs.com_vel[k] + wb.com_gain_1_s * (rs.com[k] - tr.com_world)
        b[5:7] = rs.arm_vel[k] + wb.arm_gain_1_s * (rs.arm[k] - s[3:5])
        modes[k], active, b[7], foot_err[k] = _foot_command(p, cfg, s, tr.toe_world[1], rs, k)
        if active != active_prev:
            p.solver.set_foot_active(active)
            active_prev = active
        sd = p.solver.solve(tr.M, b)
        states[k], rates[k], rows[k], com[k], toe[k] = s, sd, tr.M, tr.com_world, tr.toe_world
        s = s + dt * sd
    p.solver.set_foot_active(True)
    return GroundPhase(states, rates, rows, com, toe, modes, foot_err)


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
    return assemble_trajectory(problem, cfg, rs, ground, arm_refs)
