"""Joint motion in flight: each joint stopped, then brought to a target, within its limits.

After take-off a joint is first brought to rest: a quintic from its take-off angle, rate and
acceleration to rest at ``q_stop = q_to + v_to T_1 / 2`` (the distance of a uniform
deceleration over ``T_1``), with the shortest ``T_1`` on a geometric grid (`DURATION_GRID_S`)
that keeps the acceleration, the jerk and the power within their limits, the rate within
``max(|v_to|, limit)`` and the angle within the joint's range. The power cap is a cap on
``|rate × acceleration|`` [rad²/s³]: a joint's power over its effective inertia, ``P / I``
(``|τ ω| = I |q̈ q̇|`` for a joint driving its inertia alone). Then a rest-to-rest quintic
takes it to the target posture (the start of the landing), again with the shortest duration
within the rate, acceleration, jerk and power limits.

These motions are the flight's reference; `jumpgen.wholebody.flight` tracks them under the
coupled torque, power and clearance limits of the whole floating body.
A joint that cannot be stopped so (it leaves the ground too fast, too close to its range) gets
the gentlest stop that keeps its range and rate (its hard limits) and is reported
(``within_limits`` False), never clipped.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from jumpgen.planning.quintic import QuinticSegment, rest_to_rest
from jumpgen.planning.trajectory import FloatArray

DURATION_GRID_S = np.geomspace(0.01, 1.0, 80)
"""Durations tried for each part of a joint's flight motion, shortest first [s]."""
CHECK_SAMPLES = 101
"""Samples per part at which the limits are checked."""
REST_TO_REST_POWER = 6.694268727483557
"""Largest |rate × acceleration| of a rest-to-rest quintic of height h and duration T, over
h² / T³ (``max |30 s²(1−s)² · 60 s(1−s)(1−2s)|`` over s in [0, 1], numerically)."""


@dataclass(frozen=True)
class JointLimits:
    """The limits of one joint's flight motion.

    Attributes:
        rate_rad_s: Velocity limit [rad/s].
        acceleration_rad_s2: Acceleration limit [rad/s²].
        range_rad: (lower, upper) angle range [rad].
        jerk_rad_s3: Jerk limit [rad/s³] (keeps the acceleration from stepping between
            samples).
        power_rad2_s3: Cap on |rate × acceleration| [rad²/s³]: the power cap over the
            joint's effective inertia, ``P / I``.
    """

    rate_rad_s: float
    acceleration_rad_s2: float
    range_rad: tuple[float, float] = (-np.inf, np.inf)
    jerk_rad_s3: float = np.inf
    power_rad2_s3: float = np.inf


@dataclass(frozen=True)
class JointFlight:
    """One joint's flight motion: a stop, then a move to the target.

    Attributes:
        stop: Quintic from the take-off state to rest.
        move: Rest-to-rest quintic from there to the target.
        peak_rate: Largest |rate| on the way [rad/s].
        peak_acceleration: Largest |acceleration| on the way [rad/s²].
        within_limits: Whether the motion keeps the limits (rate, acceleration, range).
    """

    stop: QuinticSegment
    move: QuinticSegment
    peak_rate: float
    peak_acceleration: float
    within_limits: bool

    @property
    def duration_s(self) -> float:
        """From take-off to rest at the target [s]."""
        return self.move.t_end - self.stop.t_start

    def sample(self, ts: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Angle, rate and acceleration at times ``ts`` (held at the target afterwards)."""
        first = ts < self.stop.t_end
        a, b = self.stop.sample(ts), self.move.sample(ts)
        return (
            np.where(first, a.pos, b.pos),
            np.where(first, a.vel, b.vel),
            np.where(first, a.acc, b.acc),
        )


def _peaks(seg: QuinticSegment) -> tuple[float, float, float, float, float, float]:
    """Peak |rate|, |acceleration|, min and max angle, peak |jerk| and |rate × acceleration|."""
    ts = np.linspace(seg.t_start, seg.t_end, CHECK_SAMPLES)
    s = seg.sample(ts)
    jerk = np.polynomial.polynomial.polyval(ts - seg.t_start, seg.derivative_coeffs(3))
    return (
        float(np.max(np.abs(s.vel))),
        float(np.max(np.abs(s.acc))),
        float(s.pos.min()),
        float(s.pos.max()),
        float(np.max(np.abs(jerk))),
        float(np.max(np.abs(s.vel * s.acc))),
    )


def _stop(
    t0: float, pos: float, rate: float, acc: float, limits: JointLimits
) -> tuple[QuinticSegment, bool]:
    """The stop, and whether it keeps every limit.

    The shortest duration that keeps the range, the rate, the acceleration, the jerk and the
    power cap;
    where none does, the gentlest (longest) one that keeps the range and the rate (the
    joint's hard limits), else the gentlest that keeps the range. Longer stops are gentler
    but go farther, so the grid is bisected: first for the longest stop within the range,
    then, below it, for the shortest that keeps the other limits.
    """
    rate_cap = max(abs(rate), limits.rate_rad_s) * (1 + 1e-9)
    power_cap = max(abs(rate * acc), limits.power_rad2_s3) * (1 + 1e-9)  # from where it is
    lo, hi = limits.range_rad

    def segment(i: int) -> QuinticSegment:
        d = float(DURATION_GRID_S[i])
        return QuinticSegment(t0, t0 + d, pos, rate, acc, pos + 0.5 * rate * d, 0.0, 0.0)

    def in_range(i: int) -> bool:
        _, _, q_min, q_max, _, _ = _peaks(segment(i))
        return q_min >= min(lo, pos) and q_max <= max(hi, pos)

    def gentle(i: int) -> bool:
        peak_v, peak_a, _, _, peak_j, peak_p = _peaks(segment(i))
        return (
            peak_v <= rate_cap
            and peak_a <= limits.acceleration_rad_s2
            and peak_j <= limits.jerk_rad_s3
            and peak_p <= power_cap
        )

    last = _last_true(in_range, len(DURATION_GRID_S))
    if last < 0:  # nothing stays in range: the shortest stop, reported
        return segment(0), False
    first = _first_true(gentle, last + 1)
    if first <= last:
        return segment(first), True
    rate_ok = _last_true(lambda i: _peaks(segment(i))[0] <= rate_cap, last + 1)
    return segment(rate_ok if rate_ok >= 0 else last), False


def _last_true(predicate: Callable[[int], bool], n: int) -> int:
    """Largest i < n with predicate(i), for a predicate true up to some index (-1: none)."""
    lo, hi = -1, n - 1
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if predicate(mid):
            lo = mid
        else:
            hi = mid - 1
    return lo if lo >= 0 and predicate(lo) else -1


def _first_true(predicate: Callable[[int], bool], n: int) -> int:
    """Smallest i < n with predicate(i), for a predicate true from some index on (n: none)."""
    lo, hi = 0, n
    while lo < hi:
        mid = (lo + hi) // 2
        if predicate(mid):
            hi = mid
        else:
            lo = mid + 1
    return lo


def _move(t0: float, start: float, target: float, limits: JointLimits) -> QuinticSegment:
    # Rest to rest: peak rate 1.875 h/T, acceleration 5.7735 h/T², jerk 60 h/T³ (closed form),
    # |rate × acceleration| REST_TO_REST_POWER h²/T³.
    h = abs(target - start)
    duration = max(
        1.875 * h / limits.rate_rad_s,
        float(np.sqrt(5.7735 * h / limits.acceleration_rad_s2)),
        float(np.cbrt(60.0 * h / limits.jerk_rad_s3)),
        float(np.cbrt(REST_TO_REST_POWER * h**2 / limits.power_rad2_s3)),
        float(DURATION_GRID_S[0]),
    )
    return rest_to_rest(t0, t0 + duration, start, target)


def joint_flight(
    t_takeoff: float,
    pos: float,
    rate: float,
    acceleration: float,
    target: float,
    limits: JointLimits,
) -> JointFlight:
    """One joint's flight motion: stopped within its limits, then brought to `target`.

    Args:
        t_takeoff: Take-off time [s].
        pos: Angle at take-off [rad].
        rate: Rate at take-off [rad/s].
        acceleration: Acceleration at take-off [rad/s²] (the motion starts from it, so the
            acceleration is continuous at take-off).
        target: Target angle, reached at rest [rad].
        limits: The joint's rate, acceleration, jerk, power and range limits.

    Returns:
        The motion; ``within_limits`` is False when the stop cannot keep the limits.
    """
    stop, ok = _stop(t_takeoff, pos, rate, acceleration, limits)
    q_stop = float(stop.pos(stop.t_end))
    move = _move(stop.t_end, q_stop, target, limits)
    v1, a1, _, _, _, _ = _peaks(stop)
    v2, a2, _, _, _, _ = _peaks(move)
    return JointFlight(stop, move, max(v1, v2), max(a1, a2), ok)


def sample_flights(flights: list[JointFlight], ts: FloatArray) -> tuple[FloatArray, ...]:
    """Angles, rates and accelerations of every joint at times ``ts``, each (len(ts), n)."""
    samples = [f.sample(ts) for f in flights]
    return tuple(np.column_stack([s[k] for s in samples]) for k in range(3))
