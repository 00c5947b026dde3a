"""The default arm swing (§II-D) against the built-in robot's limits and the quintic closed form."""

from __future__ import annotations

import numpy as np

from jumpgen.config.params import ArmParams, JumpgenConfig
from jumpgen.planning.arm import arm_swing
from jumpgen.planning.body import ArmHeightTrajectory, arm_com
from jumpgen.robot import Robot
from jumpgen.robot.spec import ROLES
from jumpgen.wholebody.body_model import planning_body

# A rest-to-rest quintic over Δq in T peaks at (15/8) Δq / T (mid-segment) and
# (10/√3) Δq / T² (at s = 1/2 ∓ √3/6).
PEAK_RATE = 15.0 / 8.0
PEAK_ACC = 10.0 / np.sqrt(3.0)


def _segments(keys: tuple[float, float, float], a: ArmParams) -> list[tuple[float, float]]:
    times = (0.0, a.low_time_s, a.top_time_s)
    return [(keys[i + 1] - keys[i], times[i + 1] - times[i]) for i in range(2)]


def test_default_swing_rates_match_the_quintic_closed_form(robot: Robot) -> None:
    a = ArmParams()
    ref = arm_swing(a, planning_body(robot, JumpgenConfig()))
    t = np.linspace(0.0, a.top_time_s + 0.1, 70001)
    for traj, keys in (
        (ref.shoulder, a.shoulder_keyframes_rad),
        (ref.elbow, a.elbow_keyframes_rad),
    ):
        np.testing.assert_allclose(traj.pos(np.array([0.0, a.low_time_s, a.top_time_s])), keys)
        for k, (dq, dt) in enumerate(_segments(keys, a)):
            t0 = (0.0, a.low_time_s)[k]
            seg = t[(t >= t0) & (t <= t0 + dt)]
            np.testing.assert_allclose(
                np.abs(traj.vel(seg)).max(), PEAK_RATE * abs(dq) / dt, rtol=1e-6
            )
            np.testing.assert_allclose(
                np.abs(traj.acc(seg)).max(), PEAK_ACC * abs(dq) / dt**2, rtol=1e-4
            )
        assert traj.vel(a.top_time_s + 0.05) == 0.0  # held after the top


def test_default_swing_within_the_builtin_robot_limits(robot: Robot) -> None:
    """Keyframes inside the MJCF ranges, peak rates under the spec's velocity limits."""
    a = ArmParams()
    for role, keys in (("shoulder", a.shoulder_keyframes_rad), ("elbow", a.elbow_keyframes_rad)):
        for j in robot.role_indices[ROLES.index(role)]:
            lo, hi = robot.joint_ranges_rad[j]
            assert all(lo < q < hi for q in keys), (role, keys, (lo, hi))
            peak = max(PEAK_RATE * abs(dq) / dt for dq, dt in _segments(keys, a))
            assert peak < 0.9 * robot.velocity_limits_rad_s[j], (role, peak)


def test_default_swing_shape() -> None:
    """Back with the elbow straightening, then forward-up with the elbow flexing."""
    s, e = ArmParams().shoulder_keyframes_rad, ArmParams().elbow_keyframes_rad
    assert s[1] > s[0] > s[2]  # + is backward: behind, then in front and up
    assert e[0] < e[1] and e[2] < e[0]  # - is flexion: straightens, then flexes


def test_arm_height_is_arm_com_vertical_part(robot: Robot) -> None:
    """`ArmHeightTrajectory` (one order computed) against `arm_com`'s z, vz, az, bit for bit."""
    body = planning_body(robot, JumpgenConfig())
    swing = arm_swing(ArmParams(), body)
    height = ArmHeightTrajectory(body.arm, swing.shoulder, swing.elbow)
    t = np.linspace(0.0, height.t_end, 257)
    s, e = swing.shoulder.sample(t), swing.elbow.sample(t)
    k = arm_com(body.arm, s.pos, e.pos, s.vel, e.vel, s.acc, e.acc)
    got = height.sample(t)
    np.testing.assert_array_equal(got.pos, k.z)
    np.testing.assert_array_equal(got.vel, k.vz)
    np.testing.assert_array_equal(got.acc, k.az)
    for i in (0, 100, 256):  # the scalar calls the SLIP's ODE makes
        assert height.acc(float(t[i])) == k.az[i] and height.vel(float(t[i])) == k.vz[i]
