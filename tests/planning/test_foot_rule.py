import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jumpgen.config.params import FootParams
from jumpgen.planning.foot_rule import FootState, excess_ramp, foot_target, rate_blend

P = FootParams()
LIMIT = -0.6
THR = LIMIT + P.ankle_threshold_margin_rad
TOL = P.heel_contact_tolerance_m
ENTRY = P.ankle_entry_band_rad
#: Where the ankle-limit branch starts (half the entry band before the threshold).
ENTRY_START = THR + ENTRY / 2
ankle_ok = st.floats(ENTRY_START, 0.8)
pitch = st.floats(-0.5, 1.0)
h = st.floats(0.0, 0.1)
stance = st.sampled_from(["sinking", "push_off"])


@settings(max_examples=100)
@given(a=st.floats(-1.0, 0.8), fp=pitch, hh=h, th=h, pp=pitch, pr=st.floats(-5, 5))
def test_tiptoe_follows_plan(
    a: float, fp: float, hh: float, th: float, pp: float, pr: float
) -> None:
    t = foot_target(FootState("tiptoe", a, fp, hh, th, pp, pr), P, LIMIT)
    assert (t.mode, t.pitch_rad, t.rate_rad_s) == ("tiptoe", pp, pr)


@given(a=st.floats(-1.0, 0.8), fp=pitch, hh=h, th=h)
def test_flight_free(a: float, fp: float, hh: float, th: float) -> None:
    t = foot_target(FootState("flight", a, fp, hh, th), P, LIMIT)
    assert t.mode == "free" and math.isnan(t.pitch_rad) and not t.controlled


@given(ph=stance, excess=st.floats(ENTRY / 2, 0.5), fp=pitch, hh=h, th=h)
def test_ankle_limit_raises_heel_by_excess(
    ph: str, excess: float, fp: float, hh: float, th: float
) -> None:
    """Beyond the entry band: the paper's rule, heel raised by the excess."""
    t = foot_target(FootState(ph, THR - excess, fp, hh, th), P, LIMIT)
    assert t.mode == "ankle_limit"
    assert abs(t.pitch_rad - (fp + excess)) < 1e-9 and t.rate_rad_s == 0.0


@given(ph=stance, u=st.floats(1e-6, 1.0), fp=pitch, hh=h, th=h)
def test_ankle_limit_heel_raise_ramps_in_over_the_entry_band(
    ph: str, u: float, fp: float, hh: float, th: float
) -> None:
    """Within the entry band the raise is ``(x + b/2)² / (2b)``: at least the paper's
    ``max(0, x)``, at most ``b/8`` more (at the threshold)."""
    excess = (u - 0.5) * ENTRY
    t = foot_target(FootState(ph, THR - excess, fp, hh, th), P, LIMIT)
    raise_rad = t.pitch_rad - fp
    assert t.mode == "ankle_limit" and t.rate_rad_s == 0.0
    assert raise_rad == pytest.approx(u * u * ENTRY / 2, abs=1e-12)
    assert max(0.0, excess) - 1e-12 <= raise_rad <= max(0.0, excess) + ENTRY / 8 + 1e-12


@pytest.mark.parametrize("edge", [-ENTRY / 2, ENTRY / 2])
def test_heel_raise_is_c1_at_the_entry_band_ends(edge: float) -> None:
    """Value and slope of the raise match ``max(0, x)`` at both band ends (one-sided finite
    differences from each side), so the commanded heel rate has no kink there."""
    eps = 1e-7
    for side in (-1.0, 1.0):
        x1, x2 = edge + side * eps, edge + 2 * side * eps
        slope = (excess_ramp(x2, ENTRY) - excess_ramp(x1, ENTRY)) / (side * eps)
        assert slope == pytest.approx(0.0 if edge < 0 else 1.0, abs=1e-4)
        assert excess_ramp(x1, ENTRY) == pytest.approx(max(0.0, x1), abs=1e-9)
    assert excess_ramp(0.3, 0.0) == 0.3 and excess_ramp(-1e-9, 0.0) == 0.0


@given(ph=stance, a=ankle_ok, fp=pitch, hh=st.floats(0.0, 0.05), gap=st.floats(1.001, 50))
def test_parallel_when_heel_below_toe(ph: str, a: float, fp: float, hh: float, gap: float) -> None:
    t = foot_target(FootState(ph, a, fp, hh, hh + gap * TOL), P, LIMIT)
    assert (t.mode, t.pitch_rad, t.rate_rad_s) == ("parallel", 0.0, 0.0)


@given(ph=stance, a=ankle_ok, fp=pitch, hh=st.floats(0.0, TOL), th=st.floats(0.0, TOL))
def test_flat_when_heel_on_ground(ph: str, a: float, fp: float, hh: float, th: float) -> None:
    t = foot_target(FootState(ph, a, fp, hh, th), P, LIMIT)
    assert (t.mode, t.pitch_rad, t.rate_rad_s) == ("flat", 0.0, 0.0)


BAND = P.ankle_release_band_rad


@given(ph=stance, a=st.floats(ENTRY_START + BAND, 0.8), fp=pitch, hh=st.floats(1.001 * TOL, 0.1))
def test_free_when_heel_up(ph: str, a: float, fp: float, hh: float) -> None:
    t = foot_target(FootState(ph, a, fp, hh, hh), P, LIMIT)
    assert t.mode == "free" and math.isnan(t.rate_rad_s)


@given(ph=stance, u=st.floats(0.0, 0.999), fp=pitch, hh=st.floats(2 * TOL, 0.1))
def test_ankle_limit_hold_fades_over_the_release_band(
    ph: str, u: float, fp: float, hh: float
) -> None:
    """Heel up, ankle a share u into the release band (after the entry band): hold the
    current pitch with weight ``(1 - u)² (1 + 2u)`` (1 at the entry band's end, → 0 at the
    release band's end, where "free" starts)."""
    t = foot_target(FootState(ph, ENTRY_START + u * BAND, fp, hh, hh), P, LIMIT)
    assert (t.mode, t.pitch_rad, t.rate_rad_s) == ("ankle_limit", fp, 0.0)
    assert t.weight == pytest.approx((1.0 - u) ** 2 * (1.0 + 2.0 * u), abs=1e-9)


@given(ph=stance, fp=pitch, hh=st.floats(2 * TOL, 0.1), eps=st.floats(1e-9, 1e-6))
def test_weight_continuous_at_both_band_ends(ph: str, fp: float, hh: float, eps: float) -> None:
    below = foot_target(FootState(ph, ENTRY_START - eps, fp, hh, hh), P, LIMIT)
    above = foot_target(FootState(ph, ENTRY_START + eps, fp, hh, hh), P, LIMIT)
    assert below.weight == 1.0 and above.weight == pytest.approx(1.0, abs=1e-4)
    inside = foot_target(FootState(ph, ENTRY_START + BAND - eps, fp, hh, hh), P, LIMIT)
    assert inside.weight == pytest.approx(0.0, abs=1e-4)


@pytest.mark.parametrize("u", [0.0, 1.0])
def test_weight_has_zero_slope_at_both_band_ends(u: float) -> None:
    """The fade's weight starts and ends with zero slope in the ankle (finite differences):
    a linear fade stepped the planned accelerations where it began and ended."""
    hh, d = 2 * TOL, 1e-6 * BAND
    inner = u + (d if u == 0.0 else -d) / BAND
    w_in = foot_target(FootState("sinking", ENTRY_START + inner * BAND, 0.0, hh, hh), P, LIMIT)
    w_edge = 1.0 - u  # 1 where the fade starts, 0 (free) where it ends
    assert abs(w_in.weight - w_edge) / d < 1e-3


@given(w0=st.floats(-5, 5), T=st.floats(0.05, 1.0), a0=st.floats(-100, 100))
def test_rate_blend_boundary_conditions(w0: float, T: float, a0: float) -> None:
    """Offset 0 at both ends, rate ω0 and acceleration α0 at the start, rate and acceleration
    0 at the end (accelerations by one-sided finite differences of the rate)."""
    assert rate_blend(w0, 0.0, T, a0) == (0.0, w0)
    off, rate = rate_blend(w0, T, T, a0)
    assert abs(off) < 1e-12 and abs(rate) < 1e-12
    assert rate_blend(w0, 2 * T, T, a0) == rate_blend(w0, T, T, a0)  # held after the end
    d = 1e-6 * T
    acc_start = (rate_blend(w0, d, T, a0)[1] - w0) / d
    acc_end = (rate - rate_blend(w0, T - d, T, a0)[1]) / d
    scale = 1 + abs(a0) + abs(w0) / T
    assert abs(acc_start - a0) < 1e-4 * scale and abs(acc_end) < 1e-4 * scale


@given(
    w0=st.floats(-5, 5), T=st.floats(0.05, 1.0), frac=st.floats(0.01, 0.99), a0=st.floats(-100, 100)
)
def test_rate_blend_rate_is_derivative_of_offset(
    w0: float, T: float, frac: float, a0: float
) -> None:
    """The blend's rate is the time derivative of its offset (central difference)."""
    e, dt = frac * T, 1e-6 * T
    fd = (rate_blend(w0, e + dt, T, a0)[0] - rate_blend(w0, e - dt, T, a0)[0]) / (2 * dt)
    assert abs(fd - rate_blend(w0, e, T, a0)[1]) < 1e-6 * (1 + abs(w0) + abs(a0) * T)


@given(
    phi0=st.floats(0.01, 0.6), w0=st.floats(-3, 3), T=st.floats(0.1, 0.5), tip=st.floats(0.7, 1.0)
)
def test_tiptoe_target_continuous_at_start_and_planned_at_takeoff(
    phi0: float, w0: float, T: float, tip: float
) -> None:
    """At the tiptoe start the target is the current pitch and rate; at take-off the plan's."""
    start = FootState("tiptoe", 0.0, phi0, 0.0, 0.0, 0.0, 0.0, phi0, tip, w0, 0.0, T)
    t0 = foot_target(start, P, LIMIT)
    assert abs(t0.pitch_rad - phi0) < 1e-12 and abs(t0.rate_rad_s - w0) < 1e-12
    end = FootState("tiptoe", 0.0, tip, 0.0, 0.0, tip, 0.0, phi0, tip, w0, T, T)
    t1 = foot_target(end, P, LIMIT)
    assert abs(t1.pitch_rad - tip) < 1e-9 and abs(t1.rate_rad_s) < 1e-9


@given(phi0=st.floats(0.01, 0.6), w0=st.floats(-3, 3), a0=st.floats(-60, 60), T=st.floats(0.1, 0.5))
def test_tiptoe_target_keeps_the_start_acceleration(
    phi0: float, w0: float, a0: float, T: float
) -> None:
    """The target's rate starts with the foot's acceleration at the tiptoe start (the planned
    quintic starts at rest), by a forward difference of the target rate."""
    d = 1e-6

    def rate(e: float) -> float:
        st_ = FootState("tiptoe", 0.0, phi0, 0.0, 0.0, 0.0, 0.0, phi0, 0.85, w0, e, T, a0)
        return foot_target(st_, P, LIMIT).rate_rad_s

    fd = (-3.0 * rate(0.0) + 4.0 * rate(d) - rate(2 * d)) / (2 * d)  # second-order forward
    assert fd == pytest.approx(a0, abs=1e-3 * (1 + abs(a0)))
