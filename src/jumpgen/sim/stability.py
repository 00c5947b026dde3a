"""The divergence rule: when a stepped MuJoCo state is unusable, and its wording."""

from __future__ import annotations

import math

import mujoco
import numpy as np

BADQACC = int(mujoco.mjtWarning.mjWARN_BADQACC)
BADCTRL = int(mujoco.mjtWarning.mjWARN_BADCTRL)


def unstable_reason(
    badqacc: int, badctrl: int, speed: float, finite: bool, max_speed: float
) -> str | None:
    """Return why a state is unusable, else None.

    Unusable: MuJoCo's reset warning (``mjWARN_BADQACC``; MuJoCo resets the state itself, so
    NaN alone would go unnoticed), its huge-control warning, a non-finite state, or a speed
    beyond `max_speed` (a numerically unstable servo flails within its force range without
    ever producing NaN).

    Args:
        badqacc: MuJoCo's ``mjWARN_BADQACC`` counter.
        badctrl: MuJoCo's ``mjWARN_BADCTRL`` counter.
        speed: Largest absolute generalised velocity [rad/s or m/s].
        finite: Whether the positions and velocities are finite.
        max_speed: Divergence speed [rad/s or m/s].
    """
    if badqacc > 0:
        return "MuJoCo mjWARN_BADQACC (unstable acceleration)"
    if badctrl > 0:
        return "MuJoCo mjWARN_BADCTRL (huge control)"
    if not finite:
        return "non-finite state"
    if speed > max_speed:
        return f"speed {speed:.0f} beyond {max_speed:g} (rad/s or m/s)"
    return None


def unstable(data: mujoco.MjData, max_speed: float) -> str | None:
    """Return why the current state of `data` is unusable, else None (`unstable_reason`)."""
    speed = float(np.max(np.abs(data.qvel)))
    finite = math.isfinite(speed) and math.isfinite(float(np.sum(data.qpos)))
    return unstable_reason(
        int(data.warning[BADQACC].number),
        int(data.warning[BADCTRL].number),
        speed,
        finite,
        max_speed,
    )
