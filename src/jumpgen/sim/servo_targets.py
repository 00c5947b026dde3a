"""Servo targets on the physics time grid, from a joint trajectory.

The position servo gives ``kp (ctrl - q) - kv q̇``; with ``ctrl = q_ref + (kv / kp) v_ref`` this
is ``kp (q_ref - q) + kv (v_ref - q̇)``: PD tracking with feed-forward velocity, while the
damping stays implicit in MuJoCo's ``implicitfast`` integrator.
"""

from __future__ import annotations

import logging

import numpy as np
import numpy.typing as npt

from jumpgen.errors import SimulationError
from jumpgen.robot.model import BASE_NQ, BASE_NV
from jumpgen.sim.motion import ServoMotion
from jumpgen.sim.setup import SimModel

logger = logging.getLogger(__name__)
FloatArray = npt.NDArray[np.float64]


def trajectory_columns(sm: SimModel, traj: ServoMotion) -> tuple[list[int], list[int]]:
    """Return, per actuator, the trajectory's q column and v column of its joint.

    Raises:
        SimulationError: An actuated joint is missing from the trajectory.
    """
    index = {n: k for k, n in enumerate(traj.joint_names)}
    missing = [n for n in sm.joint_names if n not in index]
    if missing:
        raise SimulationError(f"trajectory lacks actuated joints: {', '.join(missing)}")
    q_cols = [int(traj.joint_q_idx[index[n]]) for n in sm.joint_names]
    v_cols = [c - BASE_NQ + BASE_NV for c in q_cols]
    return q_cols, v_cols


def interpolate_columns(t_src: FloatArray, values: FloatArray, t_dst: FloatArray) -> FloatArray:
    """Linearly interpolate every column of ``values`` (n, k) from ``t_src`` to ``t_dst``.

    Beyond the ends the first / last sample is held.
    """
    idx = np.clip(np.searchsorted(t_src, t_dst, side="right") - 1, 0, len(t_src) - 2)
    span = t_src[idx + 1] - t_src[idx]
    w = np.clip((t_dst - t_src[idx]) / span, 0.0, 1.0)[:, None]
    return np.asarray(values[idx] * (1.0 - w) + values[idx + 1] * w)


def _warn_speed(sm: SimModel, traj: ServoMotion, peak: FloatArray) -> None:
    """Log the joints whose planned rate exceeds the servo's velocity limit (tracked anyway)."""
    over = peak > sm.velocity_limits
    if over.any():
        worst = int(np.argmax(peak / sm.velocity_limits))
        logger.warning(
            "trajectory exceeds the velocity limit on %d joints (worst %s: %.1f "
            "rad/s > %.1f); the servos saturate",
            int(over.sum()),
            sm.joint_names[worst],
            peak[worst],
            sm.velocity_limits[worst],
        )


def servo_controls(
    sm: SimModel,
    traj: ServoMotion,
    n_steps: int,
    feedforward_nm: FloatArray | None = None,
) -> FloatArray:
    """Return the actuator controls of motion steps 0 .. n_steps-1, shape (n_steps, nu).

    Step k applies the reference at motion time ``k * dt`` (the trajectory's time shifted to
    start at 0); after the trajectory's end its last posture is held with zero velocity.
    A feed-forward torque is folded into the position target like the velocity,
    ``ctrl = q_ref + (kv v_ref + τ_ff) / kp``, so the servo's force range still bounds the total.

    Args:
        sm: The simulation model.
        traj: The joint trajectory.
        n_steps: Number of physics steps.
        feedforward_nm: Optional (n_samples, n_joints) joint torques of the plan, in the
            trajectory's joint order [N·m]; zero after the trajectory's end.

    Raises:
        SimulationError: The trajectory has fewer than two samples, non-increasing time or
            non-finite values, or the feed-forward torques do not fit it.
    """
    t = np.asarray(traj.t, dtype=float) - float(traj.t[0])
    if t.size < 2 or np.any(np.diff(t) <= 0):
        raise SimulationError("trajectory time must have >= 2 strictly increasing samples")
    q_cols, v_cols = trajectory_columns(sm, traj)
    q_src = np.asarray(traj.q, dtype=float)[:, q_cols]
    v_src = np.asarray(traj.v, dtype=float)[:, v_cols]
    if not (np.isfinite(q_src).all() and np.isfinite(v_src).all()):
        raise SimulationError("trajectory has non-finite joint positions or rates")
    _warn_speed(sm, traj, np.abs(v_src).max(axis=0))
    t_phys = np.arange(n_steps, dtype=np.float64) * sm.timestep_s
    q_ref = interpolate_columns(t, q_src, t_phys)
    v_ref = interpolate_columns(t, v_src, t_phys)
    v_ref[t_phys > t[-1]] = 0.0
    ctrl = q_ref + v_ref * (sm.kv / sm.kp)
    if feedforward_nm is not None:
        ctrl += _feedforward(sm, traj, feedforward_nm, t, t_phys) / sm.kp
    return np.asarray(ctrl)


def _feedforward(
    sm: SimModel, traj: ServoMotion, tau: FloatArray, t: FloatArray, t_phys: FloatArray
) -> FloatArray:
    """The feed-forward torques per actuator on the physics time grid [N·m]."""
    tau = np.asarray(tau, dtype=float)
    if tau.shape != (len(t), len(traj.joint_names)) or not np.isfinite(tau).all():
        raise SimulationError(
            f"feed-forward torques of shape {tau.shape} do not fit the trajectory "
            f"({len(t)} samples x {len(traj.joint_names)} joints) or are not finite"
        )
    index = {n: k for k, n in enumerate(traj.joint_names)}
    out = interpolate_columns(t, tau[:, [index[n] for n in sm.joint_names]], t_phys)
    out[t_phys > t[-1]] = 0.0
    return out
