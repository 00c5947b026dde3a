"""The ground phase of §II-F: the reduced state integrated from the stance to take-off.

At every step `GroundStepper` evaluates the kinematics once (`SagittalKinematics`), lets the
KKT solver (`KKTSolver.step`) write every task's rows and solve, and records the result; the
integration is explicit Euler at ``wholebody.rate_hz``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from jumpgen.config import JumpgenConfig
from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.kkt import KKTSolver, RowDamping
from jumpgen.wholebody.layout import N_STATE
from jumpgen.wholebody.limits import JointRangeLimit, JointVelocityLimit, Limit
from jumpgen.wholebody.problem import WholeBodyProblem
from jumpgen.wholebody.reference_samples import ReferenceSamples
from jumpgen.wholebody.tasks import GROUND_TASKS, N_ROWS, FootPitchTask, TaskSetup


@dataclass(frozen=True)
class GroundPhase:
    """Raw output of the ground-phase integration (one row per output sample).

    Attributes:
        states: Reduced states ``s``, (n, 9).
        rates: Their rates ṡ, (n, 9).
        task_jacobian: The stacked task rows against ṡ per step (`TASK_ROWS`), (n, rows, 9).
        com_world: COM (x, z) [m], (n, 2).
        toe_world: Toe site (x, z) [m], (n, 2).
        foot_mode: Foot-rule branch per step.
        foot_pitch_error_rad: Foot pitch minus its target (0 when free) [rad], (n,).
        bounded_roles: Bit ``j`` set: pitch role ``j`` held at a rate bound, (n,).
        com_damping: ``λ²`` used on the COM rows per step [m²/rad²], (n,).
    """

    states: np.ndarray
    rates: np.ndarray
    task_jacobian: np.ndarray
    com_world: np.ndarray
    toe_world: np.ndarray
    foot_mode: np.ndarray
    foot_pitch_error_rad: np.ndarray
    bounded_roles: np.ndarray
    com_damping: np.ndarray


def rate_limits(p: WholeBodyProblem, cfg: JumpgenConfig) -> tuple[Limit, ...]:
    """The limits of the step: velocity and range per role when ``joint_limits = "enforce"``."""
    wb = cfg.wholebody
    if wb.joint_limits != "enforce":
        return ()
    approach_s = max(wb.limit_approach_s, 1.0 / wb.rate_hz)
    return (
        JointVelocityLimit(p.role_rate_limit_rad_s),
        JointRangeLimit(p.role_range_rad, approach_s),
    )


class GroundStepper:
    """One resolution step of the ground phase per call, outputs stored in preallocated arrays.

    Args:
        p: The static problem.
        cfg: Configuration (``wholebody`` gains, damping and limits, ``foot`` rule).
        rs: References on the output grid.
    """

    def __init__(self, p: WholeBodyProblem, cfg: JumpgenConfig, rs: ReferenceSamples) -> None:
        n = len(rs.t)
        self.kinematics = SagittalKinematics(p.model, p.smap, p.toe_frame_id)
        damping = RowDamping.from_com(p.damping_com)
        self.solver = KKTSolver(
            TaskSetup(p, cfg, rs), damping, p.joint_weights, GROUND_TASKS, rate_limits(p, cfg)
        )
        self._foot = next(t for t in self.solver.tasks if isinstance(t, FootPitchTask))
        self._bounded_com_damping = damping.bounded_com
        self.states, self.rates = np.empty((n, N_STATE)), np.empty((n, N_STATE))
        self.task_jacobian = np.zeros((n, N_ROWS, N_STATE))
        self._task_jacobian_at = list(self.task_jacobian)  # per-sample views, made once
        self._solver_step = self.solver.step
        self._com3, self._toe3 = np.zeros((n, 3)), np.zeros((n, 3))  # x, y, z: no slicing
        self.foot_mode, self.foot_error = np.empty(n, dtype=object), np.zeros(n)
        self.bounded = np.zeros(n, dtype=np.int8)
        self.com_damping = np.full(n, damping.com)

    def step(self, k: int, s: np.ndarray) -> np.ndarray:
        """Resolve the rates ṡ at sample ``k`` and state ``s`` (Eqs. 4-10) and record them."""
        kin = self.kinematics
        kin.update(s)
        sd, bounded, active = self._solver_step(kin, k, self._task_jacobian_at[k])
        if bounded:
            self.bounded[k] = sum(1 << j for j in active)
            self.com_damping[k] = self._bounded_com_damping
        foot = self._foot.last_error
        self.foot_mode[k], self.foot_error[k] = foot.mode, foot.error[0]
        self._com3[k], self._toe3[k] = kin.com_world, kin.toe_world
        self.states[k], self.rates[k] = s, sd
        kin.state_rate_before = sd
        return sd

    def result(self) -> GroundPhase:
        """The recorded ground phase."""
        return GroundPhase(
            self.states,
            self.rates,
            self.task_jacobian,
            self._com3[:, 0:3:2],
            self._toe3[:, 0:3:2],
            self.foot_mode,
            self.foot_error,
            self.bounded,
            self.com_damping,
        )


def integrate_ground(p: WholeBodyProblem, cfg: JumpgenConfig, rs: ReferenceSamples) -> GroundPhase:
    """Integrate the reduced state over the ground phase (explicit Euler at the output rate)."""
    stepper = GroundStepper(p, cfg, rs)
    dt = 1.0 / cfg.wholebody.rate_hz
    s = p.s0.copy()
    for k in range(len(rs.t)):
        s += dt * stepper.step(k, s)  # in place: the stepper has recorded a copy of s
    return stepper.result()
