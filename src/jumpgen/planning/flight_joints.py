"""Joint motion in flight: each joint brought from its take-off state to a target, within limits.

After take-off every joint follows a quintic from its take-off angle, rate and acceleration to
the target posture (the start of the landing) at rest. Its duration is the shortest on a
geometric grid (`DURATION_GRID_S`) for which the joint stays within its velocity limit and an
acceleration limit (the torque limit over the joint's inertia, which the caller supplies, so
the joint decelerates "scaled to its limit"). A joint that no duration can keep within its
limits (it leaves the ground faster than its velocity limit) gets the longest duration and is
reported, never clipped.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from jumpgen.planning.quintic import QuinticSegment
from jumpgen.planning.trajectory import FloatArray

DURATION_GRID_S = np.geomspace(0.02, 1.0, 60)
"""Durations tried for a joint's flight motion, shortest first [s]."""
CHECK_SAMPLES = 201
"""Samples per duration at which the velocity and acceleration limits are checked."""


@dataclass(frozen=True)
class JointFlight:
    """One joint's flight motion.

    Attributes:
        segment: The quintic from the take-off state to the target at rest.
        duration_s: Its duration [s].
        peak_rate: Largest |rate| on the way [rad/s].
        peak_acceleration: Largest |acceleration| on the way [rad/s²].
        within_limits: Whether both stay within the limits given.
    """

    segment: QuinticSegment
    duration_s: float
    peak_rate: float
    peak_acceleration: float
    within_limits: bool


def _peaks(segment: QuinticSegment) -> tuple[float, float]:
    ts = np.linspace(segment.t_start, segment.t_end, CHECK_SAMPLES)
    s = segment.sample(ts)
    return float(np.max(np.abs(s.vel))), float(np.max(np.abs(s.acc)))


def joint_flight(
    t_takeoff: float,
    pos: float,
    rate: float,
    acceleration: float,
    target: float,
    rate_limit: float,
    acceleration_limit: float,
) -> JointFlight:
    """The shortest flight motion of one joint within its limits.

    Args:
        t_takeoff: Take-off time [s].
        pos: Angle at take-off [rad].
        rate: Rate at take-off [rad/s].
        acceleration: Acceleration at take-off [rad/s²] (0 for a jerk-free start is not
            required: the quintic starts from the given value, so the acceleration is continuous).
        target: Target angle, reached at rest [rad].
        rate_limit: Velocity limit [rad/s].
        acceleration_limit: Acceleration limit [rad/s²].

    Returns:
        The motion; ``within_limits`` is False when no duration keeps both limits.
    """
    best: JointFlight | None = None
    for duration in DURATION_GRID_S:
        seg = QuinticSegment(
            t_takeoff, t_takeoff + float(duration), pos, rate, acceleration, target, 0.0, 0.0
        )
        peak_v, peak_a = _peaks(seg)
        ok = peak_v <= rate_limit and peak_a <= acceleration_limit
        best = JointFlight(seg, float(duration), peak_v, peak_a, ok)
        if ok:
            return best
    assert best is not None
    return best


def sample_flights(flights: list[JointFlight], ts: FloatArray) -> tuple[FloatArray, ...]:
    """Angles, rates and accelerations of every joint at times ``ts``, each (len(ts), n)."""
    samples = [f.segment.sample(ts) for f in flights]
    return tuple(np.column_stack([getattr(s, k) for s in samples]) for k in ("pos", "vel", "acc"))
