"""The ground phase of §II-F: the reduced state integrated from the stance to take-off.

`ground_tasks` builds the tasks from the configuration (gains, the paper's priorities) and
`step_limits` the limits. At every step `GroundStepper` sets each task's target from the
reference samples, evaluates the kinematics once (`SagittalKinematics`), lets the KKT solver
(`KKTSolver.step`) write every task's rows and solve, and records the result; the integration
is explicit Euler at ``wholebody.rate_hz``.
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
from jumpgen.wholebody.tasks import (
    N_ROWS,
    AngularMomentumTask,
    ArmTask,
    ComTask,
    FootPitchTask,
    FootPlan,
    Level,
    Task,
    ToeTask,
)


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


def step_limits(p: WholeBodyProblem, cfg: JumpgenConfig) -> tuple[Limit, ...]:
    """The limits of the step: velocity and range per role when ``joint_limits = "enforce"``.

    A new limit is one more entry here (and its file in `jumpgen.wholebody.limits`).
    """
    wb = cfg.wholebody
    if wb.joint_limits != "enforce":
        return ()
    approach_s = max(wb.limit_approach_s, 1.0 / wb.rate_hz)
    return (
        JointVelocityLimit(p.role_rate_limit_rad_s),
        JointRangeLimit(p.role_range_rad, approach_s),
    )


@dataclass(frozen=True)
class GroundTasks:
    """The tasks of the ground step (`GROUND_TASKS` order), built from the configuration.

    Attributes:
        toe: Eq. 5.
        angular_momentum: Eq. 4.
        com: Eq. 7.
        arm: Eq. 9.
        foot_pitch: Eq. 10.
    """

    toe: ToeTask
    angular_momentum: AngularMomentumTask
    com: ComTask
    arm: ArmTask
    foot_pitch: FootPitchTask

    @property
    def in_row_order(self) -> tuple[Task, ...]:
        """The tasks in row order (`GROUND_TASKS`), from the highest level down."""
        return (self.toe, self.angular_momentum, self.com, self.arm, self.foot_pitch)


def ground_tasks(p: WholeBodyProblem, cfg: JumpgenConfig, takeoff_time_s: float) -> GroundTasks:
    """The ground step's tasks with the paper's priorities and the configured gains.

    The toe task's target (its initial position) is set here; the others get theirs at every
    step (`GroundStepper.step`).
    """
    wb = cfg.wholebody
    toe = ToeTask(wb.toe_gain_1_s, level=Level.HARD)
    toe.set_target(p.toe0_world)
    arm_v = (p.smap.role_v_index("shoulder"), p.smap.role_v_index("elbow"))
    return GroundTasks(
        toe=toe,
        angular_momentum=AngularMomentumTask(level=Level.HARD),
        com=ComTask(wb.com_gain_1_s, level=Level.COM),
        arm=ArmTask(arm_v, wb.arm_gain_1_s, level=Level.SECONDARY),
        foot_pitch=FootPitchTask(
            p, cfg.foot, takeoff_time_s, wb.foot_gain_1_s, level=Level.SECONDARY
        ),
    )


class TargetFeed:
    """Each step's task targets, from the reference samples (as plain floats, made once).

    Args:
        tasks: The tasks fed.
        rs: References on the output grid.

    Attributes:
        set_targets: ``set_targets(k)`` gives every task its target at sample ``k`` (the toe's
            is constant: set once, by `ground_tasks`).
    """

    def __init__(self, tasks: GroundTasks, rs: ReferenceSamples) -> None:
        t = rs.t.tolist()
        before = t[:1] + t[:-1]  # the time of the sample before (the first: its own)
        plan = (rs.phase.tolist(), rs.foot_pitch.tolist(), rs.foot_rate.tolist(), t)
        foot = map(FootPlan._make, zip(*plan, range(len(t)), before, strict=True))
        samples = list(
            zip(
                rs.L_y.tolist(),
                rs.com.tolist(),
                rs.com_vel.tolist(),
                rs.arm.tolist(),
                rs.arm_vel.tolist(),
                foot,
                strict=True,
            )
        )
        set_momentum = tasks.angular_momentum.set_target
        set_com, set_arm = tasks.com.set_target, tasks.arm.set_target
        set_foot = tasks.foot_pitch.set_target

        def set_targets(k: int) -> None:
            # a closure over locals: no attribute look-ups at every step
            L_y, com, com_vel, arm, arm_vel, foot = samples[k]
            set_momentum(L_y)
            set_com(com, com_vel)
            set_arm(arm, arm_vel)
            set_foot(foot)

        self.set_targets = set_targets


class GroundStepper:
    """One resolution step of the ground phase per call, outputs stored in preallocated arrays.

    Args:
        p: The static problem.
        cfg: Configuration (``wholebody`` gains, damping and limits, ``foot`` rule).
        rs: References on the output grid (each step's task targets).

    Attributes:
        tasks: The tasks of the step.
        solver: Their KKT system.
    """

    def __init__(self, p: WholeBodyProblem, cfg: JumpgenConfig, rs: ReferenceSamples) -> None:
        n = len(rs.t)
        self.kinematics = SagittalKinematics(p.model, p.smap, p.toe_frame_id)
        damping = RowDamping.from_com(p.damping_com)
        self.tasks = ground_tasks(p, cfg, float(rs.t[-1]))
        self.solver = KKTSolver(
            self.tasks.in_row_order, p.model.nv, damping, p.joint_weights, step_limits(p, cfg)
        )
        self._foot = self.tasks.foot_pitch
        self._set_targets = TargetFeed(self.tasks, rs).set_targets
        self._bounded_com_damping = damping.bounded_com
        self.states, self.rates = np.empty((n, N_STATE)), np.empty((n, N_STATE))
        self.task_jacobian = np.zeros((n, N_ROWS, N_STATE))
        self._solver_step = self.solver.step
        self._com3, self._toe3 = np.zeros((n, 3)), np.zeros((n, 3))  # x, y, z: no slicing
        self._foot_mode: list[str | None] = [None] * n  # lists: cheaper to write than numpy
        self._foot_error = [0.0] * n
        # per sample, views of its rows in the records, made once: writing into a view
        # (``row[...] = x``) costs less than indexing the array at every step
        self._records_at = list(
            zip(self.task_jacobian, self.states, self.rates, self._com3, self._toe3, strict=True)
        )
        self.bounded = np.zeros(n, dtype=np.int8)
        self.com_damping = np.full(n, damping.com)

    def step(self, k: int, s: np.ndarray) -> np.ndarray:
        """Resolve the rates ṡ at sample ``k`` and state ``s`` (Eqs. 4-10) and record them."""
        self._set_targets(k)
        kin = self.kinematics
        kin.update(s)
        task_jacobian, state, rate, com, toe = self._records_at[k]
        sd, bounded, active = self._solver_step(kin, task_jacobian)
        if bounded:
            self.bounded[k] = sum(1 << j for j in active)
            self.com_damping[k] = self._bounded_com_damping
        foot = self._foot.last_error
        self._foot_mode[k], self._foot_error[k] = foot.mode, foot.error[0]
        com[...], toe[...] = kin.com_world, kin.toe_world
        state[...], rate[...] = s, sd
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
            np.array(self._foot_mode, dtype=object),
            np.array(self._foot_error, dtype=float),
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
