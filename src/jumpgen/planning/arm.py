"""Arm swing: shoulder and elbow pitch through three keyframes (§II-D)."""

from __future__ import annotations

from dataclasses import dataclass

from jumpgen.config.params import ArmParams
from jumpgen.errors import ConfigError
from jumpgen.planning.body import PlanningBody
from jumpgen.planning.spline import PiecewiseQuintic
from jumpgen.planning.trajectory import ConstantTrajectory, Trajectory


@dataclass(frozen=True)
class ArmReference:
    """Shoulder and elbow pitch references [rad] (both arms alike).

    Attributes:
        shoulder: Shoulder pitch trajectory [rad].
        elbow: Elbow pitch trajectory [rad].
    """

    shoulder: Trajectory
    elbow: Trajectory


def _check_range(key: str, values: tuple[float, ...], rng: tuple[float, float]) -> None:
    lo, hi = rng
    for v in values:
        if not lo <= v <= hi:
            raise ConfigError(
                key,
                list(values),
                f"every keyframe within the robot's joint range [{lo:g}, {hi:g}] [rad]",
            )


def check_arm_keyframes(params: ArmParams, body: PlanningBody) -> None:
    """Check keyframes against the joint ranges and the keyframe times.

    Raises:
        ConfigError: A keyframe is outside the joint range, or the times are not increasing.
    """
    _check_range(
        "arm.shoulder_keyframes_rad", params.shoulder_keyframes_rad, body.shoulder_range_rad
    )
    _check_range("arm.elbow_keyframes_rad", params.elbow_keyframes_rad, body.elbow_range_rad)
    if not 0.0 < params.low_time_s < params.top_time_s:
        raise ConfigError(
            "arm.top_time_s",
            params.top_time_s,
            f"later than arm.low_time_s = {params.low_time_s:g} > 0 [s]",
        )


def arm_swing(params: ArmParams, body: PlanningBody) -> ArmReference:
    """Quintic rest-to-rest segments initial → lowest → top, held after the top.

    Args:
        params: Keyframes [rad] and their times [s].
        body: Joint ranges [rad].

    Raises:
        ConfigError: A keyframe is outside the joint range (names the key).
    """
    check_arm_keyframes(params, body)
    times = (0.0, params.low_time_s, params.top_time_s)
    return ArmReference(
        PiecewiseQuintic(times, params.shoulder_keyframes_rad),
        PiecewiseQuintic(times, params.elbow_keyframes_rad),
    )


def arm_fixed(params: ArmParams, body: PlanningBody, t_end: float) -> ArmReference:
    """Arms held at the initial keyframe on ``[0, t_end]`` (No Swing).

    Only the initial keyframes are read (and checked): the rest of the swing plays no part.

    Raises:
        ConfigError: The initial keyframe is outside the joint range.
    """
    shoulder, elbow = params.shoulder_keyframes_rad[0], params.elbow_keyframes_rad[0]
    _check_range("arm.shoulder_keyframes_rad[0]", (shoulder,), body.shoulder_range_rad)
    _check_range("arm.elbow_keyframes_rad[0]", (elbow,), body.elbow_range_rad)
    return ArmReference(
        ConstantTrajectory(shoulder, 0.0, t_end),
        ConstantTrajectory(elbow, 0.0, t_end),
    )
