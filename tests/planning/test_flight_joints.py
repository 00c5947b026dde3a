"""Flight joint motions: from the take-off state to the target at rest, within the limits."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jumpgen.planning.flight_joints import DURATION_GRID_S, joint_flight, sample_flights
from jumpgen.planning.quintic import QuinticSegment


@settings(max_examples=100, deadline=None)
@given(
    pos=st.floats(-1.5, 1.5),
    rate=st.floats(-14.0, 14.0),
    target=st.floats(-1.5, 1.5),
    a_lim=st.floats(50.0, 2000.0),
)
def test_starts_at_take_off_ends_at_rest_within_limits(
    pos: float, rate: float, target: float, a_lim: float
) -> None:
    f = joint_flight(1.0, pos, rate, 0.0, target, 15.0, a_lim)
    s0, s1 = f.segment.sample(np.array([1.0])), f.segment.sample(np.array([1.0 + f.duration_s]))
    assert s0.pos[0] == pytest.approx(pos, abs=1e-12) and s0.vel[0] == pytest.approx(rate, abs=1e-9)
    assert s1.pos[0] == pytest.approx(target, abs=1e-9) and abs(s1.vel[0]) < 1e-8
    ts = np.linspace(1.0, 1.0 + f.duration_s, 2001)
    dense = f.segment.sample(ts)
    if f.within_limits:
        assert np.abs(dense.vel).max() <= 15.0 * (1 + 1e-3)
        assert np.abs(dense.acc).max() <= a_lim * (1 + 1e-2)
        shorter = [d for d in DURATION_GRID_S if d < f.duration_s]
        if shorter:  # the duration is the shortest on the grid that fits
            prev = QuinticSegment(1.0, 1.0 + shorter[-1], pos, rate, 0.0, target, 0.0, 0.0)
            p = prev.sample(np.linspace(1.0, 1.0 + shorter[-1], 2001))
            assert np.abs(p.vel).max() > 15.0 or np.abs(p.acc).max() > a_lim * (1 - 1e-2)
    else:
        assert f.duration_s == DURATION_GRID_S[-1]


def test_too_fast_a_take_off_is_reported_not_clipped() -> None:
    f = joint_flight(0.0, 0.0, 20.0, 0.0, 0.0, 15.0, 1e4)
    assert not f.within_limits and f.peak_rate >= 20.0


def test_sampling_many_joints() -> None:
    flights = [joint_flight(0.0, p, 1.0, 0.0, 0.0, 15.0, 500.0) for p in (0.1, -0.2, 0.3)]
    pos, vel, acc = sample_flights(flights, np.array([0.0, 0.05, 5.0]))
    assert pos.shape == vel.shape == acc.shape == (3, 3)
    np.testing.assert_allclose(pos[0], [0.1, -0.2, 0.3])
    np.testing.assert_allclose(pos[-1], 0.0, atol=1e-12)  # held at the target after its end
