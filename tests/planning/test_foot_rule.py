import math

from hypothesis import given, settings
from hypothesis import strategies as st

from jumpgen.config.params import FootParams
from jumpgen.planning.foot_rule import FootState, foot_target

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


@given(ph=stance, a=ankle_ok, fp=pitch, hh=st.floats(1.001 * TOL, 0.1))
def test_free_when_heel_up(ph, a, fp, hh):
    t = foot_target(FootState(ph, a, fp, hh, hh), P, LIMIT)
    assert t.mode == "free" and math.isnan(t.rate_rad_s)
