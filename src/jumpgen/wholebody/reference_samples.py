"""The task-space references sampled on the output time grid of the ground phase."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from jumpgen.planning.references import References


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
        phase: The phase per sample (`Phase`, from the phase plan).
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


def sample_references(
    refs: References, rate_hz: float, hold_arms: bool, t_end_s: float | None = None
) -> ReferenceSamples:
    """Sample the references from 0 to ``t_end_s`` (inclusive) every ``1 / rate_hz``.

    ``t_end_s`` [s] is the end of the ground stretch of the phase plan (the planned take-off
    when None).
    """
    t_to = refs.phase_plan.t_takeoff if t_end_s is None else t_end_s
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
        phase=refs.phase_plan.phases_at(t),
    )
