"""`simulate`: play a joint trajectory on the MuJoCo model with position servos and measure."""

from __future__ import annotations

import logging
import math
import time

import mujoco
import numpy as np

from jumpgen.config.params import JumpgenConfig, SimParams
from jumpgen.errors import SimulationError
from jumpgen.robot import Robot, pin_to_mj_qpos
from jumpgen.sim.events import Monitor
from jumpgen.sim.landing_control import LandingController, loaded_points
from jumpgen.sim.landing_metrics import LandingInputs, LandingMetrics, landing_metrics
from jumpgen.sim.landing_record import LandingRecord
from jumpgen.sim.measured_columns import build_table
from jumpgen.sim.measured_state import StateMap
from jumpgen.sim.metrics import MetricInputs, compute_metrics, empty_metrics
from jumpgen.sim.motion import ServoMotion
from jumpgen.sim.planned_landing import PlannedLanding
from jumpgen.sim.push import Push
from jumpgen.sim.recorder import Recorder, base_pitch
from jumpgen.sim.result import SimResult
from jumpgen.sim.servo_targets import servo_controls, trajectory_columns
from jumpgen.sim.settled import SettledStates, settle_key
from jumpgen.sim.setup import (
    SimModel,
    build_sim_model,
    damping_control,
    restore_implicit_damping,
)
from jumpgen.sim.stability import unstable
from jumpgen.sim.status import SimStatus
from jumpgen.vocabulary import PREPARATION_PHASES, Phase

logger = logging.getLogger(__name__)
BLOCK_SAMPLES = 50
"""Samples stepped between two evaluations of the status rules (`Monitor.scan`). The run
then stops at the sample the rules name; the at most ``BLOCK_SAMPLES - 1`` samples stepped
after it are dropped, so the result does not depend on this number."""


def servo_damping_sampled(cfg: JumpgenConfig) -> bool:
    """Whether the servos' damping is applied from each step's velocity (``sim.servo_damping``).

    ``auto`` samples it for a dynamic plan with soft contacts: its contact forces are MuJoCo's
    soft law, which the constraint solver states for the acceleration of the undamped mass
    matrix; with the servo damping integrated implicitly the step does not take that
    acceleration, and the feet do not carry the planned load (docs/simulation.md, "Servo
    damping"). A kinematic or rigid-contact plan carries no such law: implicit.
    """
    mode = cfg.sim.servo_damping
    if mode == "auto":
        return cfg.wholebody.method == "dynamic" and cfg.dynamic.contact_model == "soft"
    return mode == "sampled"


def initial_state(sm: SimModel, traj: ServoMotion) -> tuple[np.ndarray, np.ndarray]:
    """Return the MuJoCo qpos of the trajectory's first sample and the servo hold targets."""
    qpos = pin_to_mj_qpos(np.asarray(traj.q[0], dtype=float))
    if qpos.shape != (sm.model.nq,):
        raise SimulationError(f"trajectory q has {qpos.size} entries, model nq = {sm.model.nq}")
    q_cols, _ = trajectory_columns(sm, traj)
    return qpos, np.asarray(traj.q[0], dtype=float)[q_cols]


def settle(sm: SimModel, data: mujoco.MjData, hold: np.ndarray, duration_s: float) -> None:
    """Step `duration_s` with the servos holding `hold`, base free on the floor."""
    data.ctrl[:] = hold
    sampled = bool(sm.sampled_damping.any())
    for _ in range(round(duration_s / sm.timestep_s)):
        if sampled:
            data.ctrl[:] = damping_control(sm, hold, data.qvel)
        mujoco.mj_step(sm.model, data)


def record_stride(traj: ServoMotion, timestep_s: float) -> int:
    """Physics steps per trajectory sample (the table is recorded at the trajectory's rate)."""
    dt_traj = float(traj.t[1] - traj.t[0])
    return max(1, round(dt_traj / timestep_s))


def _push_steps(push: Push | None, dt: float) -> tuple[int, int]:
    if push is None:
        return -1, -1
    k0 = round(push.start_s / dt)
    return k0, k0 + max(1, round(push.duration_s / dt))


class _Lander:
    """The landing controller's hook in the stepping loop: apex, touchdown, one QP a period.

    From the plan's take-off step on it applies the monitor's take-off and apex rules to
    the recorded rows: a foot point is loaded when the previous physics step's contact
    force on it exceeds ``sim.contact_force_threshold_n``; a contact-free interval that
    starts with the COM rising is a take-off (forgotten when a contact returns), its first
    row with the COM descending the apex. ``margin_s`` after the apex (the jump's
    measurements end at the apex plus ``sim.apex_margin_s``: the controller starts two
    periods after that, so they are the run's without a landing; a short hop may have
    touched down by then) the controller takes over, first in flight (the joints to the
    stance, the soles flat, the feet under the COM), and from the first recorded row with a
    point loaded (the touchdown) with the landing's tasks. Every recorded row (one control
    period, the trajectory's rate) solves the controller on the measured state and returns
    the controls of the period's physics steps.
    """

    def __init__(
        self,
        controller: LandingController,
        state_map: StateMap,
        sm: SimModel,
        from_step: int,
        margin_s: float,
        threshold_n: float,
    ) -> None:
        self.controller, self.state_map, self.sm = controller, state_map, sm
        self.from_step = from_step
        self.threshold_n = threshold_n
        self._loaded: tuple[int, ...] = ()
        self.margin_s = margin_s
        self.apex_s = math.nan
        self.airborne = False
        self.flying = False
        self.active = False
        self.landed = False
        self.record = LandingRecord()

    def observe(self, data: mujoco.MjData) -> None:
        """Read the loaded foot points before a recorded step's ``mj_step1``."""
        self._loaded = loaded_points(self.sm, data, self.threshold_n)

    def tick(self, t_s: float, data: mujoco.MjData, n_sub: int) -> np.ndarray | None:
        """The controls of the period starting at ``t_s`` (None before the apex)."""
        touching = self._loaded
        if not self.active:
            if math.isnan(self.apex_s):
                vz = float(data.subtree_linvel[self.sm.root_body, 2])
                if touching:  # on the floor: a take-off is forgotten (the monitor's rule)
                    self.airborne = self.flying = False
                    return None
                if not self.airborne:  # a contact-free interval starts: rising = take-off
                    self.airborne, self.flying = True, vz > 0.0
                if not self.flying or vz >= 0.0:
                    return None
                self.apex_s = t_s
            if t_s < self.apex_s + self.margin_s:  # touched down already or not
                return None
            self.active = True
            self.record.apex_s = t_s
        state = self.state_map.to_pinocchio(data.qpos, data.qvel)
        if touching and not self.landed:
            self.landed = True
            self.record.touchdown_s = t_s
            self.controller.start(t_s, state)
            self.controller.use_landing_gains()
        step = self.controller.solve(t_s, state, touching if self.landed else ())
        self.record.add(t_s, step, touching)
        return self.controller.controls(state, step, n_sub)


def _run_motion(
    sm: SimModel,
    data: mujoco.MjData,
    ctrl: np.ndarray,
    stride: int,
    monitor: Monitor,
    push: Push | None,
    implicit_from: int,
    lander: _Lander | None = None,
) -> Recorder:
    """Step through the motion, recording every `stride` steps, until the monitor stops.

    The sampled servo damping (`damping_control`) is applied until step `implicit_from`,
    MuJoCo's implicit one from there (`restore_implicit_damping`).

    A recorded step is split (``mj_step1``, record the state, the control, ``mj_step2``,
    record the forces), the others are one ``mj_step`` each (the same computation). Every
    `BLOCK_SAMPLES` samples the divergence rule and the status rules are applied to the
    block, vectorised (`Recorder.first_unstable`, `Monitor.scan`).
    """
    m, dt = sm.model, sm.timestep_s
    rec = Recorder(sm, data, ctrl.shape[0] // stride + 1)
    k_on, k_off = _push_steps(push, dt)
    push_force = (0.0, 0.0, 0.0) if push is None else push.force_n
    xfrc = data.xfrc_applied[sm.root_body, :3]
    ctrl_in, qvel = data.ctrl, data.qvel
    sampled = bool(sm.sampled_damping.any())
    step, step1, step2 = mujoco.mj_step, mujoco.mj_step1, mujoco.mj_step2
    checked = 0
    block: np.ndarray | None = None  # the landing controller's controls of this period
    for k in range(ctrl.shape[0]):
        if k == implicit_from and sampled:
            restore_implicit_damping(sm)
            sampled = False
        if k == k_on:
            xfrc[:] = push_force
        elif k == k_off:
            xfrc[:] = 0.0
        if k % stride:
            c = ctrl[k] if block is None else block[k % stride]
            ctrl_in[:] = damping_control(sm, c, qvel) if sampled else c
            step(m, data)
            continue
        if lander is not None and k >= lander.from_step:
            lander.observe(data)
        step1(m, data)
        rec.record_state(k * dt)
        if lander is not None and k >= lander.from_step:
            block = lander.tick(k * dt, data, stride)
        c = ctrl[k] if block is None else block[0]
        ctrl_in[:] = damping_control(sm, c, qvel) if sampled else c
        step2(m, data)
        rec.record_forces()
        if rec.n - checked == BLOCK_SAMPLES:
            if _check_block(rec, monitor, checked):
                break
            checked = rec.n
    else:
        _check_block(rec, monitor, checked)
    monitor.finish()
    return rec


def _check_block(rec: Recorder, monitor: Monitor, start: int) -> bool:
    """Apply the divergence and status rules to samples ``start .. rec.n - 1``.

    A diverged sample is dropped (its state is unusable); the sample that decides a status is
    kept. On a stop the recording is truncated there.

    Returns:
        Whether the run stops.
    """
    bad = rec.first_unstable(start, rec.n, monitor.diverge_speed)
    end = rec.n if bad is None else bad.index
    stop = monitor.scan(rec.batch(start, end))
    if stop is not None:
        rec.truncate(stop + 1)
        return True
    if bad is not None:
        monitor.diverged(float(rec.t[bad.index]), bad.reason)
        rec.truncate(bad.index)
        return True
    return False


def _standing_com_z(sm: SimModel, data: mujoco.MjData) -> float:
    mujoco.mj_kinematics(sm.model, data)
    mujoco.mj_comPos(sm.model, data)
    return float(data.subtree_com[sm.root_body, 2])


def simulate(
    robot: Robot,
    traj: ServoMotion,
    cfg: JumpgenConfig,
    push: Push | None = None,
    feedforward_nm: np.ndarray | None = None,
    planned_landing: PlannedLanding | None = None,
    settled: SettledStates | None = None,
    jump_only: bool = False,
) -> SimResult:
    """Simulate a joint trajectory in MuJoCo and measure the jump from the simulation.

    The first configuration is settled on the floor for ``cfg.sim.settle_s`` (servos holding
    it), then motion time 0 starts: the position servos track the trajectory (linearly
    interpolated to the physics step, feed-forward velocity folded into the target) until a
    little after the flight apex (the motion's end when it lands: `ServoMotion.ends_in_flight`),
    a fall, a divergence, or the end (see docs/simulation.md).
    Falls and divergences are reported in the status, never raised.

    Args:
        robot: The robot (its MuJoCo model is copied, not changed).
        traj: The joint motion (Pinocchio conventions): a `resolve_wholebody` trajectory or
            any `ServoMotion` (e.g. a replayed controller export).
        cfg: Configuration; ``cfg.sim`` holds the timestep, gains and status thresholds.
        push: Optional external force on the base during the motion (robustness tests).
        feedforward_nm: Optional joint torques of the plan (n_samples, n_joints), trajectory
            joint order [N·m], added to the servos' (see `servo_controls`).
        planned_landing: The plan's landing references (``sim.landing = "controlled"``
            only): the controller follows them from the measured touchdown
            (`jumpgen.sim.planned_landing`); None: references from the measured touchdown.
        settled: Settled states kept by the caller (`SettledStates`, e.g. one calibration's
            simulations): a settling done before with the same inputs is not done again.
        jump_only: Stop where the jump's measurements end (the apex plus
            ``sim.apex_margin_s``), status ``jumped``, without the landing controller: a
            calibration's probe. With ``sim.landing = "controlled"`` its rows and metrics are
            the first ones of the run with the landing (the controller takes over after them).

    Returns:
        The status, the measured metrics and the recorded table.

    Raises:
        SimulationError: The trajectory does not fit the model.
    """
    wall0 = time.perf_counter()
    p: SimParams = cfg.sim
    sampled = servo_damping_sampled(cfg)
    sm = build_sim_model(robot, p, sampled)
    qpos0, hold = initial_state(sm, traj)

    def settled_data() -> mujoco.MjData:
        fresh = mujoco.MjData(sm.model)
        fresh.qpos[:] = qpos0
        settle(sm, fresh, hold, p.settle_s)
        return fresh

    if settled is None:
        data = settled_data()
    else:
        data = settled.settled(settle_key(robot, p, sampled, qpos0, hold), settled_data)
    motion_end = float(traj.t[-1] - traj.t[0])
    landing = p.landing == "controlled"
    controlled = landing and not jump_only  # the landing controller takes over
    run_s = motion_end + p.max_flight_s + (p.landing_time_cap_s if controlled else 0.0)
    n_steps = math.ceil(run_s / sm.timestep_s) + 1
    ctrl = servo_controls(sm, traj, n_steps, feedforward_nm)
    stride = record_stride(traj, sm.timestep_s)
    monitor = Monitor(
        p,
        _standing_com_z(sm, data),
        motion_end,
        traj.ends_in_flight,
        landing=landing,
        stance_pitch_rad=float(base_pitch(data.xmat[sm.root_body].reshape(1, 9))[0]),
        jump_only=jump_only,
    )
    bad = unstable(data, p.diverge_speed)
    lander = None
    if bad is not None:
        monitor.diverged(0.0, bad + " while settling")
        rec = Recorder(sm, data, 1)
    else:
        data.time = 0.0
        implicit_from = round(_flight_start_s(traj) / sm.timestep_s)
        if controlled:
            controller = LandingController(robot, cfg, sm, planned_landing)
            margin = p.apex_margin_s + 2.0 * controller.period_s
            lander = _Lander(
                controller,
                StateMap(robot, sm.model),
                sm,
                implicit_from,
                margin,
                p.contact_force_threshold_n,
            )
        rec = _run_motion(sm, data, ctrl, stride, monitor, push, implicit_from, lander)
    record = None if lander is None else lander.record
    return _result(robot, sm, rec, monitor, stride, p, wall0, _jump_start_s(traj), record)


def jumping(phases: np.ndarray) -> np.ndarray:
    """Per sample: whether its phase is part of the jump (not a preparation: stand, shift)."""
    return ~np.isin(np.asarray(phases).astype(str), [str(p) for p in PREPARATION_PHASES])


def _flight_start_s(traj: ServoMotion) -> float:
    """Motion time of the plan's take-off: its first flight sample (the end if none)."""
    flight = np.nonzero(np.asarray(traj.phase).astype(str) == str(Phase.FLIGHT))[0]
    return float(traj.t[flight[0] if flight.size else -1] - traj.t[0])


def _jump_start_s(traj: ServoMotion) -> float:
    """Motion time where the jumping motion starts: the first sample after the preparation."""
    after = np.nonzero(jumping(traj.phase))[0]
    return float(traj.t[after[0]] - traj.t[0]) if after.size else 0.0


def _result(
    robot: Robot,
    sm: SimModel,
    rec: Recorder,
    monitor: Monitor,
    stride: int,
    p: SimParams,
    wall0: float,
    jump_start_s: float,
    landing: LandingRecord | None = None,
) -> SimResult:
    """Build the table and the metrics of a finished run.

    The jump's metrics are measured on the rows up to the monitor's `jump_end_index` (where
    a run without a landing stops), the landing's from the touchdown to the end.
    """
    status = monitor.status if monitor.status is not None else SimStatus.NO_FLIGHT
    table = build_table(sm, rec, p.contact_force_threshold_n)
    roles = {
        role: (sm.joint_names[a], sm.joint_names[b]) for role, (a, b) in sm.role_actuators.items()
    }
    n = rec.n
    takeoff = (
        monitor.takeoff_index
        if monitor.takeoff_index is not None and monitor.takeoff_index < n
        else None
    )
    apex = monitor.apex_index if monitor.apex_index is not None and monitor.apex_index < n else None
    inputs = MetricInputs(
        status=status,
        takeoff_index=takeoff,
        apex_index=apex,
        roles=roles,
        sites=sm.sphere_sites,
        raised_sites=sm.foot.raised_sites,
        tiptoe_points=sm.foot.tiptoe_names,
        raised_points=sm.foot.raised_names,
        radius_m=sm.radius_m,
        threshold_n=p.contact_force_threshold_n,
        zmp_tolerance_m=p.zmp_tolerance_m,
        jump_start_index=int(np.searchsorted(table["t"], jump_start_s - 1e-9)) if n else 0,
        heel_lift_m=p.heel_lift_m,
    )
    end = monitor.jump_end_index
    jump_end = end if end is not None and end < n else (n - 1 if landing is not None else None)
    jump_table = table if jump_end is None else {k: v[: jump_end + 1] for k, v in table.items()}
    metrics = compute_metrics(jump_table, inputs) if n > 0 else empty_metrics(status)
    landed = None if landing is None else _landing_metrics(robot, sm, table, monitor, landing)
    wall = time.perf_counter() - wall0
    logger.info(
        "simulated %s: %s (%s), jump height %.4f m, %d samples in %.3f s",
        robot.name,
        status.value,
        monitor.reason,
        metrics.jump_height_m,
        n,
        wall,
    )
    return SimResult(
        status=status,
        reason=monitor.reason,
        metrics=metrics,
        table=table,
        takeoff_index=takeoff,
        apex_index=apex,
        timestep_s=sm.timestep_s,
        record_stride=stride,
        kp_nm_per_rad=sm.kp.copy(),
        kv_nms_per_rad=sm.kv.copy(),
        wall_time_s=wall,
        jump_end_index=jump_end,
        landing=landed,
        jump_complete=monitor.jump_complete,
    )


def _landing_metrics(
    robot: Robot,
    sm: SimModel,
    table: dict[str, np.ndarray],
    monitor: Monitor,
    record: LandingRecord,
) -> LandingMetrics | None:
    """The landing's measurements of a run with a simulated landing."""
    limits = {n: float(robot.torque_limits_nm[robot.joint_index(n)]) for n in sm.joint_names}
    ranges = {
        n: float(np.max(np.abs(sm.model.actuator_forcerange[a])))
        if sm.model.actuator_forcelimited[a]
        else math.inf
        for a, n in enumerate(sm.joint_names)
    }
    inputs = LandingInputs(
        touchdown_index=monitor.touchdown_index,
        standstill_s=monitor.standstill_s,
        mass_kg=float(np.sum(sm.model.body_mass)),
        points=sm.foot.names,
        torque_limits_nm=limits,
        force_range_nm=ranges,
        stance_pitch_rad=monitor.stance_pitch_rad,
        given_way_share=record.given_way_share(),
        largest_com_error_m=record.largest_com_error_m(),
    )
    return landing_metrics(table, inputs)
