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
from typing import NamedTuple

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
    bounded: np.ndarray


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
        phase=refs.timeline.phases_at(t),
    )


class TiptoeStart(NamedTuple):
    """The foot when the tiptoe phase began (all zero before it).

    Attributes:
        pitch_rad: Foot pitch [rad].
        rate_rad_s: Foot pitch rate of the step before [rad/s].
        time_s: Time of the first tiptoe sample [s].
        duration_s: From it to the last ground sample (take-off) [s].
    """

    pitch_rad: float = 0.0
    rate_rad_s: float = 0.0
    time_s: float = 0.0
    duration_s: float = 0.0


BEFORE_TIPTOE = TiptoeStart()
"""What `_foot_command` gets before the tiptoe phase (no start pitch, no rate blend)."""


def _foot_command(
    p: WholeBodyProblem,
    cfg: JumpgenConfig,
    s: list[float],
    toe_z: float,
    plan: tuple[str, float, float],
    start: TiptoeStart,
    t: float,
) -> tuple[str, float, float, float]:
    """Foot-rule branch, the foot row's weight (0: off), its rate target and pitch error.

    Args:
        p: The static problem.
        cfg: Configuration.
        s: Reduced state (as a list).
        toe_z: Toe height, world [m].
        plan: (phase, planned foot pitch [rad], planned rate [rad/s]) at this sample.
        start: Foot state at the first tiptoe sample (zeros before it).
        t: Time of this sample [s].
    """
    _, _, pitch0, _, _, _, hip, knee, ankle = s
    phi = pitch0 + hip + knee + ankle
    toe_h = toe_z - p.toe0_z
    state = FootState(
        plan[0],
        ankle,
        phi,
        toe_h + p.toe_heel_m * math.sin(phi),
        toe_h,
        plan[1],
        plan[2],
        start.pitch_rad,
        cfg.foot.tiptoe_pitch_rad,
        start.rate_rad_s,
        t - start.time_s,
        start.duration_s,
    )
    tgt = foot_target(state, cfg.foot, p.ankle_range_rad[0])
    if not tgt.controlled:
        return tgt.mode, 0.0, 0.0, 0.0
    err = tgt.pitch_rad - phi
    return tgt.mode, tgt.weight, tgt.rate_rad_s + cfg.wholebody.foot_gain_1_s * err, err


def _role_limits(p: WholeBodyProblem) -> list[tuple[float, float, float]]:
    """Per pitch role: (velocity limit [rad/s], lower, upper [rad]) as plain floats.

    The stepper checks every step against them; floats are cheaper than numpy at this size.
    """
    lo, hi = p.role_range_rad[:, 0].tolist(), p.role_range_rad[:, 1].tolist()
    return list(zip(p.role_rate_limit_rad_s.tolist(), lo, hi, strict=True))


class GroundStepper:
    """One resolution step of the ground phase per call, outputs stored in preallocated arrays.

    The feed-forward part of every target (reference rates plus gain times reference
    positions) is precomputed for all samples, so a step only subtracts the feedback.

    Args:
        p: The static problem.
        cfg: Configuration (``wholebody`` gains, ``foot`` rule parameters).
        rs: References on the output grid.
    """

    def __init__(self, p: WholeBodyProblem, cfg: JumpgenConfig, rs: ReferenceSamples) -> None:
        n, wb = len(rs.t), cfg.wholebody
        self.p, self.cfg, self.rs = p, cfg, rs
        self.states, self.rates = np.empty((n, 9)), np.empty((n, 9))
        self.rows, self.y = np.zeros((n, 5, 9)), np.zeros((n, 7))
        self.modes, self.foot_err = np.empty(n, dtype=object), np.zeros(n)
        # b[:7] = ff - gain * y with y = (toe x, toe z, 0, COM x, COM z, shoulder, elbow)
        self._gain = np.array(
            [wb.toe_gain_1_s] * 2 + [0.0] + [wb.com_gain_1_s] * 2 + [wb.arm_gain_1_s] * 2
        )
        self._ff = np.column_stack(
            (
                np.tile(wb.toe_gain_1_s * p.toe0_world, (n, 1)),
                rs.L_y,
                rs.com_vel + wb.com_gain_1_s * rs.com,
                rs.arm_vel + wb.arm_gain_1_s * rs.arm,
            )
        )
        self._plan = list(
            zip(rs.phase.tolist(), rs.foot_pitch.tolist(), rs.foot_rate.tolist(), strict=True)
        )
        self.bounded = np.zeros(n, dtype=np.int8)  # bit j set: role j held at a bound
        self._enforce = wb.joint_limits == "enforce"
        self._dt = 1.0 / wb.rate_hz
        self._approach = max(wb.limit_approach_s, self._dt)
        self._limits = _role_limits(p)
        self._b, self._foot_weight = np.zeros(8), 1.0
        self._t = rs.t.tolist()
        self._tiptoe_start: TiptoeStart | None = None
        p.solver.set_foot_active(True)

    def step(self, k: int, s: np.ndarray) -> np.ndarray:
        """Resolve the rates ṡ at sample ``k`` and state ``s`` (Eqs. 4-10) and record them."""
        p, b, ff, M, y = self.p, self._b, self._ff[k], self.rows[k], self.y[k]
        p.evaluator.update(s, M, y)
        y[5:7] = s[3:5]
        np.subtract(ff, self._gain * y, out=b[:7])
        plan, t = self._plan[k], self._t[k]
        if plan[0] == "tiptoe" and self._tiptoe_start is None:
            self._tiptoe_start = self._start_tiptoe(k, s)
        sl = s.tolist()
        mode, weight, b[7], self.foot_err[k] = _foot_command(
            p, self.cfg, sl, float(y[1]), plan, self._tiptoe_start or BEFORE_TIPTOE, t
        )
        if weight != self._foot_weight:
            self._set_foot_weight(weight)
        sd = self._solve(k, s, sl, M, b) if self._enforce else p.solver.solve(M, b)
        self.modes[k], self.states[k], self.rates[k] = mode, s, sd
        return sd

    def _solve(
        self, k: int, s: np.ndarray, sl: list[float], M: np.ndarray, b: np.ndarray
    ) -> np.ndarray:
        """Rates within the velocity limits and such that the next step stays in range."""
        sd = self.p.solver.solve(M, b)
        if self._within_limits(sl, sd.tolist()):
            return sd
        lo, hi = self._rate_bounds(s)
        sol = self.p.solver.resolve_bounded(lo, hi)
        self.bounded[k] = sum(1 << j for j in sol.active)
        return sol.rates

    def _within_limits(self, sl: list[float], rl: list[float]) -> bool:
        """Whether every role rate is within the bounds of `_rate_bounds`."""
        tau = self._approach
        for j, (vmax, lo, hi) in enumerate(self._limits):
            v = rl[3 + j]
            if not -vmax <= v <= vmax or not lo <= sl[3 + j] + tau * v <= hi:
                return False
        return True

    def _rate_bounds(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per-role rate bounds [rad/s].

        The velocity limits, and toward each range limit at most (distance to it) /
        ``wholebody.limit_approach_s`` (a velocity damper: the joint slows down exponentially
        before the stop instead of hitting it).
        """
        vmax, lo, hi = (np.array(c) for c in zip(*self._limits, strict=True))
        th, tau = s[3:], self._approach
        return np.maximum(-vmax, (lo - th) / tau), np.minimum(vmax, (hi - th) / tau)

    def _set_foot_weight(self, weight: float) -> None:
        """Switch the foot row on or off, or fade it (0 < weight < 1)."""
        if (weight > 0.0) != (self._foot_weight > 0.0):
            self.p.solver.set_foot_active(weight > 0.0)
        if weight > 0.0:
            self.p.solver.set_foot_weight(weight)
        self._foot_weight = weight

    def _start_tiptoe(self, k: int, s: np.ndarray) -> TiptoeStart:
        """Foot pitch and rate at the first tiptoe sample ``k`` (rate of step ``k - 1``)."""
        rate0 = float(self.p.solver.foot_row @ self.rates[k - 1]) if k else 0.0
        t0 = self._t[k]
        return TiptoeStart(float(s[2] + s[6] + s[7] + s[8]), rate0, t0, self._t[-1] - t0)

    def result(self) -> GroundPhase:
        """The recorded ground phase (restores the solver's default foot row)."""
        self.p.solver.set_foot_active(True)
        return GroundPhase(
            self.states,
            self.rates,
            self.rows,
            self.y[:, 3:5],
            self.y[:, 0:2],
            self.modes,
            self.foot_err,
            self.bounded,
        )


def integrate_ground(p: WholeBodyProblem, cfg: JumpgenConfig, rs: ReferenceSamples) -> GroundPhase:
    """Integrate the reduced state over the ground phase (explicit Euler at the output rate)."""
    stepper = GroundStepper(p, cfg, rs)
    dt = 1.0 / cfg.wholebody.rate_hz
    s = p.s0.copy()
    for k in range(len(rs.t)):
        s += dt * stepper.step(k, s)  # in place: the stepper has recorded a copy of s
    return stepper.result()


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
