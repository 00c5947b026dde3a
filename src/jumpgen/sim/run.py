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
from jumpgen.sim.measured_columns import build_table
from jumpgen.sim.metrics import MetricInputs, compute_metrics, empty_metrics
from jumpgen.sim.motion import ServoMotion
from jumpgen.sim.push import Push
from jumpgen.sim.recorder import Recorder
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


def _run_motion(
    sm: SimModel,
    data: mujoco.MjData,
    ctrl: np.ndarray,
    stride: int,
    monitor: Monitor,
    push: Push | None,
    implicit_from: int,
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
    for k in range(ctrl.shape[0]):
        if k == implicit_from and sampled:
            restore_implicit_damping(sm)
            sampled = False
        if k == k_on:
            xfrc[:] = push_force
        elif k == k_off:
            xfrc[:] = 0.0
        if k % stride:
            ctrl_in[:] = damping_control(sm, ctrl[k], qvel) if sampled else ctrl[k]
            step(m, data)
            continue
        step1(m, data)
        rec.record_state(k * dt)
        ctrl_in[:] = damping_control(sm, ctrl[k], qvel) if sampled else ctrl[k]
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
    settled: SettledStates | None = None,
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
        settled: Settled states kept by the caller (`SettledStates`, e.g. one calibration's
            simulations): a settling done before with the same inputs is not done again.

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
    n_steps = math.ceil((motion_end + p.max_flight_s) / sm.timestep_s) + 1
    ctrl = servo_controls(sm, traj, n_steps, feedforward_nm)
    stride = record_stride(traj, sm.timestep_s)
    monitor = Monitor(p, _standing_com_z(sm, data), motion_end, traj.ends_in_flight)
    bad = unstable(data, p.diverge_speed)
    if bad is not None:
        monitor.diverged(0.0, bad + " while settling")
        rec = Recorder(sm, data, 1)
    else:
        data.time = 0.0
        implicit_from = round(_flight_start_s(traj) / sm.timestep_s)
        rec = _run_motion(sm, data, ctrl, stride, monitor, push, implicit_from)
    return _result(robot, sm, rec, monitor, stride, p, wall0, _jump_start_s(traj))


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
) -> SimResult:
    """Build the table and the metrics of a finished run."""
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
    metrics = compute_metrics(table, inputs) if n > 0 else empty_metrics(status)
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
    )
