"""Flight joint motions: stopped from the take-off state, then to the target, within limits."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jumpgen.planning.flight_joints import JointLimits, joint_flight, sample_flights

LIMITS = JointLimits(15.0, 400.0, (-2.5, 2.5))


@settings(max_examples=100, deadline=None)
@given(
    pos=st.floats(-1.5, 1.5),
    rate=st.floats(-14.0, 14.0),
    acc=st.floats(-50.0, 50.0),
    target=st.floats(-1.5, 1.5),
)
def test_from_take_off_to_rest_at_the_target_within_limits(
    pos: float, rate: float, acc: float, target: float
) -> None:
    f = joint_flight(1.0, pos, rate, acc, target, LIMITS)
    ts = np.linspace(1.0, 1.0 + f.duration_s, 4001)
    q, v, a = f.sample(ts)
    assert q[0] == pytest.approx(pos, abs=1e-12) and v[0] == pytest.approx(rate, abs=1e-9)
    assert a[0] == pytest.approx(acc, abs=1e-6)  # continuous acceleration at take-off
    assert q[-1] == pytest.approx(target, abs=1e-9) and abs(v[-1]) < 1e-7
    assert np.all(np.abs(np.diff(v)) < 1.0)  # no step in the rate
    assert f.within_limits  # from these states a stop within 400 rad/s² always fits
    assert np.abs(v).max() <= max(abs(rate), 15.0) * (1 + 1e-3)
    assert np.abs(a).max() <= 400.0 * 1.02 + abs(acc)
    assert q.min() >= -2.5 - 1e-9 and q.max() <= 2.5 + 1e-9


def test_a_stop_that_would_leave_the_range_is_reported_not_clipped() -> None:
    # 14 rad/s toward the upper limit 0.2 rad away: no stop within 400 rad/s² stays in range.
    f = joint_flight(0.0, 2.3, 14.0, 0.0, 0.0, LIMITS)
    assert not f.within_limits and f.peak_acceleration > 400.0
    q, v, _ = f.sample(np.linspace(0.0, f.duration_s, 2001))
    assert q.max() <= 2.5 + 1e-9 and np.abs(v).max() <= 15.0 + 1e-6  # range and rate kept
    # 0.05 rad away, even the shortest stop leaves the range: reported, and it shows.
    g = joint_flight(0.0, 2.45, 14.0, 0.0, 0.0, LIMITS)
    assert not g.within_limits and g.sample(np.array([g.stop.t_end]))[0][0] > 2.5


def test_the_move_uses_the_closed_form_peaks() -> None:
    f = joint_flight(0.0, 0.0, 0.0, 0.0, 1.0, JointLimits(2.0, 1000.0))
    assert f.move.t_end - f.move.t_start == pytest.approx(1.875 / 2.0)  # rate-bound
    assert f.peak_rate == pytest.approx(2.0, rel=1e-3)


def test_sampling_many_joints() -> None:
    flights = [joint_flight(0.0, p, 1.0, 0.0, 0.0, LIMITS) for p in (0.1, -0.2, 0.3)]
    pos, vel, acc = sample_flights(flights, np.array([0.0, 0.05, 5.0]))
    assert pos.shape == vel.shape == acc.shape == (3, 3)
    np.testing.assert_allclose(pos[0], [0.1, -0.2, 0.3])
    np.testing.assert_allclose(pos[-1], 0.0, atol=1e-12)  # held at the target after its end


def test_the_stop_keeps_the_power_cap_on_the_sampled_quintic() -> None:
    # |rate × acceleration| ≤ P / I: 2000 rad²/s³ from 10 rad/s, far from the range ends.
    capped = JointLimits(15.0, 400.0, (-2.5, 2.5), np.inf, 2000.0)
    f = joint_flight(0.0, 0.0, 10.0, 0.0, 0.0, capped)
    assert f.within_limits
    ts = np.linspace(0.0, f.duration_s, 20001)
    _, v, a = f.sample(ts)
    assert np.max(np.abs(v * a)) <= 2000.0 * 1.01  # checked on 101 samples per part
    free = joint_flight(0.0, 0.0, 10.0, 0.0, 0.0, LIMITS)
    assert f.stop.t_end - f.stop.t_start > free.stop.t_end - free.stop.t_start  # gentler


def test_the_move_keeps_the_power_cap_in_closed_form() -> None:
    # rest to rest over h = 1 rad: |v a| peaks at 6.6943 h² / T³ (REST_TO_REST_POWER)
    f = joint_flight(0.0, 0.0, 0.0, 0.0, 1.0, JointLimits(100.0, 1e6, power_rad2_s3=50.0))
    duration = f.move.t_end - f.move.t_start
    assert duration == pytest.approx(np.cbrt(6.694268727483557 / 50.0), rel=1e-9)
    _, v, a = f.sample(np.linspace(0.0, duration, 200001))
    assert np.max(np.abs(v * a)) == pytest.approx(50.0, rel=1e-4)


def test_the_stop_keeps_the_jerk_limit_on_the_sampled_quintic() -> None:
    limits = JointLimits(15.0, 400.0, (-2.5, 2.5), 5000.0)
    f = joint_flight(0.0, 0.0, 5.0, 20.0, 0.0, limits)
    assert f.within_limits
    ts = np.linspace(0.0, f.stop.t_end, 20001)
    jerk = np.diff(f.sample(ts)[2]) / np.diff(ts)
    assert np.max(np.abs(jerk)) <= 5000.0 * 1.01
