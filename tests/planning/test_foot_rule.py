import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jumpgen.config.params import FootParams
from jumpgen.planning.foot_rule import FootState, foot_target, rate_blend

P = FootParams()
LIMIT = -0.6
THR = LIMIT + P.ankle_threshold_margin_rad
TOL = P.heel_contact_tolerance_m
ankle_ok = st.floats(THR, 0.8)
pitch = st.floats(-0.5, 1.0)
h = st.floats(0.0, 0.1)
stance = st.sampled_from(["sinking", "push_off"])


@settings(max_examples=100)
@given(a=st.floats(-1.0, 0.8), fp=pitch, hh=h, th=h, pp=pitch, pr=st.floats(-5, 5))
def test_tiptoe_follows_plan(a, fp, hh, th, pp, pr):
    t = foot_target(FootState("tiptoe", a, fp, hh, th, pp, pr), P, LIMIT)
    assert (t.mode, t.pitch_rad, t.rate_rad_s) == ("tiptoe", pp, pr)


@given(a=st.floats(-1.0, 0.8), fp=pitch, hh=h, th=h)
def test_flight_free(a, fp, hh, th):
    t = foot_target(FootState("flight", a, fp, hh, th), P, LIMIT)
    assert t.mode == "free" and math.isnan(t.pitch_rad) and not t.controlled


@given(ph=stance, excess=st.floats(1e-6, 0.5), fp=pitch, hh=h, th=h)
def test_ankle_limit_raises_heel_by_excess(ph, excess, fp, hh, th):
    t = foot_target(FootState(ph, THR - excess, fp, hh, th), P, LIMIT)
    assert t.mode == "ankle_limit"
    assert abs(t.pitch_rad - (fp + excess)) < 1e-9 and t.rate_rad_s == 0.0


@given(ph=stance, a=ankle_ok, fp=pitch, hh=st.floats(0.0, 0.05), gap=st.floats(1.001, 50))
def test_parallel_when_heel_below_toe(ph, a, fp, hh, gap):
    t = foot_target(FootState(ph, a, fp, hh, hh + gap * TOL), P, LIMIT)
    assert (t.mode, t.pitch_rad, t.rate_rad_s) == ("parallel", 0.0, 0.0)


@given(ph=stance, a=ankle_ok, fp=pitch, hh=st.floats(0.0, TOL), th=st.floats(0.0, TOL))
def test_flat_when_heel_on_ground(ph, a, fp, hh, th):
    t = foot_target(FootState(ph, a, fp, hh, th), P, LIMIT)
    assert (t.mode, t.pitch_rad, t.rate_rad_s) == ("flat", 0.0, 0.0)


BAND = P.ankle_release_band_rad


@given(ph=stance, a=st.floats(THR + BAND, 0.8), fp=pitch, hh=st.floats(1.001 * TOL, 0.1))
def test_free_when_heel_up(ph, a, fp, hh):
    t = foot_target(FootState(ph, a, fp, hh, hh), P, LIMIT)
    assert t.mode == "free" and math.isnan(t.rate_rad_s)


@given(ph=stance, u=st.floats(0.0, 0.999), fp=pitch, hh=st.floats(2 * TOL, 0.1))
def test_ankle_limit_hold_fades_over_the_release_band(ph, u, fp, hh):
    """Heel up, ankle a share u into the band above the threshold: hold the current pitch
    with weight 1 - u (1 at the threshold, → 0 at the band's end, where "free" starts)."""
    t = foot_target(FootState(ph, THR + u * BAND, fp, hh, hh), P, LIMIT)
    assert (t.mode, t.pitch_rad, t.rate_rad_s) == ("ankle_limit", fp, 0.0)
    assert t.weight == pytest.approx(1.0 - u, abs=1e-9)


@given(ph=stance, fp=pitch, hh=st.floats(2 * TOL, 0.1), eps=st.floats(1e-9, 1e-6))
def test_weight_continuous_at_both_band_ends(ph, fp, hh, eps):
    below = foot_target(FootState(ph, THR - eps, fp, hh, hh), P, LIMIT)
    above = foot_target(FootState(ph, THR + eps, fp, hh, hh), P, LIMIT)
    assert below.weight == 1.0 and above.weight == pytest.approx(1.0, abs=1e-4)
    inside = foot_target(FootState(ph, THR + BAND - eps, fp, hh, hh), P, LIMIT)
    assert inside.weight == pytest.approx(0.0, abs=1e-4)


@given(w0=st.floats(-5, 5), T=st.floats(0.05, 1.0))
def test_rate_blend_boundary_conditions(w0, T):
    """Offset 0 at both ends, rate ω0 at the start and 0 at the end."""
    assert rate_blend(w0, 0.0, T) == (0.0, w0)
    off, rate = rate_blend(w0, T, T)
    assert abs(off) < 1e-12 and abs(rate) < 1e-12
    assert rate_blend(w0, 2 * T, T) == rate_blend(w0, T, T)  # held after the end


@given(w0=st.floats(-5, 5), T=st.floats(0.05, 1.0), frac=st.floats(0.01, 0.99))
def test_rate_blend_rate_is_derivative_of_offset(w0, T, frac):
    """The blend's rate is the time derivative of its offset (central difference)."""
    e, dt = frac * T, 1e-6 * T
    fd = (rate_blend(w0, e + dt, T)[0] - rate_blend(w0, e - dt, T)[0]) / (2 * dt)
    assert abs(fd - rate_blend(w0, e, T)[1]) < 1e-6 * (1 + abs(w0))


@given(
    phi0=st.floats(0.01, 0.6), w0=st.floats(-3, 3), T=st.floats(0.1, 0.5), tip=st.floats(0.7, 1.0)
)
def test_tiptoe_target_continuous_at_start_and_planned_at_takeoff(phi0, w0, T, tip):
    """At the tiptoe start the target is the current pitch and rate; at take-off the plan's."""
    start = FootState("tiptoe", 0.0, phi0, 0.0, 0.0, 0.0, 0.0, phi0, tip, w0, 0.0, T)
    t0 = foot_target(start, P, LIMIT)
    assert abs(t0.pitch_rad - phi0) < 1e-12 and abs(t0.rate_rad_s - w0) < 1e-12
    end = FootState("tiptoe", 0.0, tip, 0.0, 0.0, tip, 0.0, phi0, tip, w0, T, T)
    t1 = foot_target(end, P, LIMIT)
    assert abs(t1.pitch_rad - tip) < 1e-9 and abs(t1.rate_rad_s) < 1e-9
