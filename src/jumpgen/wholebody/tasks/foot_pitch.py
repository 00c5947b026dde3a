"""Eq. 10: the foot pitch follows the foot rule (§II-E) in the COM null space."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar, NamedTuple

import numpy as np

from jumpgen.config.params import FootParams
from jumpgen.planning.foot_rule import FootState, foot_target
from jumpgen.vocabulary import Phase
from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.layout import ANKLE, BASE_PITCH, FOOT_PITCH_CHAIN, HIP, KNEE, N_STATE
from jumpgen.wholebody.problem import WholeBodyProblem
from jumpgen.wholebody.sagittal import V_BASE_PITCH_RATE
from jumpgen.wholebody.tasks.task import Level, Task, TaskBlock, TaskError, TaskJacobian


class TiptoeStart(NamedTuple):
    """The foot when the tiptoe phase began (all zero before it).

    Attributes:
        pitch_rad: Foot pitch [rad].
        rate_rad_s: Foot pitch rate of the two steps before, extrapolated to the first tiptoe
            step [rad/s].
        time_s: Time of the first tiptoe sample [s].
        duration_s: From it to the last ground sample (take-off) [s].
        acc_rad_s2: Foot pitch acceleration of the two steps before [rad/s²].
    """

    pitch_rad: float = 0.0
    rate_rad_s: float = 0.0
    time_s: float = 0.0
    duration_s: float = 0.0
    acc_rad_s2: float = 0.0


class FootPlan(NamedTuple):
    """The planned foot at one step: the foot task's target (`FootPitchTask.set_target`).

    Attributes:
        phase: Phase name.
        pitch_rad: Planned foot pitch [rad].
        rate_rad_s: Its rate [rad/s].
        time_s: Time of the step [s].
        step: Index of the step's sample (0 at the first).
        time_before_s: Time of the sample before (``time_s`` at the first) [s].
    """

    phase: str
    pitch_rad: float
    rate_rad_s: float
    time_s: float
    step: int
    time_before_s: float


BEFORE_TIPTOE = TiptoeStart()
_TIPTOE = Phase.TIPTOE
"""Looked up once: a member look-up on an enum class costs ~0.25 µs on Python 3.11 (per step)."""
"""What the foot rule gets before the tiptoe phase (no start pitch, no rate blend)."""


@dataclass(frozen=True, slots=True)
class FootPitchError(TaskError):
    """`TaskError` of the foot task, with the foot-rule branch that produced it.

    Attributes:
        mode: Foot-rule branch ("flat", "ankle_limit", "parallel", "free", "tiptoe").
    """

    mode: str = "flat"


class FootPitchTask(Task):
    """Foot pitch rate [rad/s] (base pitch + hip + knee + ankle: all pitch axes parallel).

    One row against ``v``: the base pitch rate and the left hip, knee and ankle rates.
    Target from the foot rule (fed each step by `set_target` with the planned phase, pitch,
    rate and time) plus ``wholebody.foot_gain_1_s`` × the pitch error; weight 0 (row off)
    when the rule says "free", fading in the rule's release band.

    Args:
        problem: The static problem (toe height, toe-heel distance, ankle range, joints).
        foot: Foot-rule parameters.
        takeoff_time_s: Time of the last ground sample (the end of the tiptoe) [s].
        gain_1_s: Pitch feedback gain (``wholebody.foot_gain_1_s``) [1/s].
        cost: Weight of the row (see `Task`).
        level: Priority level (the paper's: secondary, Eq. 10).

    Attributes:
        last_error: The error of the last `compute_error` (with its foot-rule branch).
    """

    name: ClassVar[str] = "foot_pitch"
    dim: ClassVar[int] = 1
    constant_jacobian: ClassVar[bool] = True

    def __init__(
        self,
        problem: WholeBodyProblem,
        foot: FootParams,
        takeoff_time_s: float,
        gain_1_s: float,
        cost: float = 1.0,
        level: Level = Level.SECONDARY,
    ) -> None:
        super().__init__(level, cost, gain_1_s)
        smap = problem.smap
        self._v_chain = [V_BASE_PITCH_RATE] + [
            smap.role_v_index(r) for r in ("hip", "knee", "ankle")
        ]
        self._row = np.zeros(N_STATE)  # the same row against ṡ
        self._row[list(FOOT_PITCH_CHAIN)] = 1.0
        self._error_rad = np.zeros(1)
        self._toe0_z, self._toe_heel_m = problem.toe0_z, problem.toe_heel_m
        self._dorsiflexion_limit_rad = problem.ankle_range_rad[0]
        self._foot = foot
        self._tiptoe_pitch_rad = foot.tiptoe_pitch_rad
        self._takeoff_time_s = takeoff_time_s
        self._plan = FootPlan("stand", 0.0, 0.0, 0.0, 0, 0.0)  # of this step
        self._start = BEFORE_TIPTOE  # until the first tiptoe sample
        self._rate_two_before: np.ndarray | None = None  # ṡ of step k - 2 at step k

    def attach(self, block: TaskBlock) -> None:
        """Write into ``block`` from now on (its constant row at once)."""
        self._jacobian = TaskJacobian(block.jacobian)
        self._jacobian.rows[:] = 0.0
        self._jacobian.rows[0, self._v_chain] = 1.0
        self._rate_target = block.rate_target
        self.last_error = FootPitchError(self._error_rad, self._rate_target)

    def set_target(self, plan: FootPlan) -> None:
        """The planned phase, foot pitch and rate at the time of this step."""
        self._plan = plan

    def compute_jacobian(self, kin: SagittalKinematics) -> TaskJacobian:
        """The foot pitch row (Eq. 10, constant)."""
        return self._jacobian

    def compute_error(self, kin: SagittalKinematics) -> FootPitchError:
        """Foot-rule branch, weight (0: off), commanded pitch rate and pitch error [rad]."""
        phase, planned_pitch_rad, planned_rate_rad_s, t, _, _ = self._plan
        if phase == _TIPTOE and self._start is BEFORE_TIPTOE:
            self._start = self._start_tiptoe(kin)
        s = kin.state_list
        ankle = s[ANKLE]
        phi = s[BASE_PITCH] + s[HIP] + s[KNEE] + ankle  # foot pitch (Eq. 10)
        toe_h = kin.toe_world.item(2) - self._toe0_z
        start = self._start
        state = FootState._make(  # _make: cheaper than the keyword-capable constructor
            (
                phase,
                ankle,
                phi,
                toe_h + self._toe_heel_m * math.sin(phi),
                toe_h,
                planned_pitch_rad,
                planned_rate_rad_s,
                start.pitch_rad,
                self._tiptoe_pitch_rad,
                start.rate_rad_s,
                t - start.time_s,
                start.duration_s,
                start.acc_rad_s2,
            )
        )
        tgt = foot_target(state, self._foot, self._dorsiflexion_limit_rad)
        if tgt.controlled:
            lag = tgt.pitch_rad - phi
            self._rate_target[0] = tgt.rate_rad_s + self.gain_1_s * lag
            self._error_rad[0], weight = -lag, tgt.weight
        else:
            self._rate_target[0] = self._error_rad[0] = weight = 0.0
        self._rate_two_before = kin.state_rate_before  # a new array every step (the solve's)
        last = self.last_error  # its arrays are this task's buffers: new only on a change
        if weight != last.weight or tgt.mode != last.mode:
            self.last_error = FootPitchError(self._error_rad, self._rate_target, weight, tgt.mode)
        return self.last_error

    def _start_tiptoe(self, kin: SagittalKinematics) -> TiptoeStart:
        """Foot pitch, rate and acceleration at the first tiptoe sample (this step, ``k``).

        The rate and acceleration come from the rates of steps ``k - 2`` and ``k - 1``; the
        rate is extrapolated by one step, so the foot keeps the acceleration it had while free
        (the tiptoe target then continues the free motion in pitch, rate and acceleration).
        """
        _, _, _, t0, k, t_before = self._plan
        rate1 = float(self._row @ kin.state_rate_before) if k else 0.0
        before = self._rate_two_before
        acc0 = 0.0
        if k >= 2 and before is not None and before is not kin.state_rate_before:
            acc0 = (rate1 - float(self._row @ before)) / (t0 - t_before)
        rate0 = rate1 + acc0 * (t0 - t_before) if k else 0.0
        s = kin.state
        pitch = float(s[BASE_PITCH] + s[HIP] + s[KNEE] + s[ANKLE])
        return TiptoeStart(pitch, rate0, t0, self._takeoff_time_s - t0, acc0)
