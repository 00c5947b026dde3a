"""The landing's status rules (`Monitor` with ``landing``) on constructed sample sequences.

A ballistic hop from T_TAKEOFF lands at T_TOUCHDOWN; after it each case feeds what a
landing looks like: a COM that settles (landed), a base that pitches over (fell), the feet
that leave the floor again (bounced), a COM that keeps moving (unsettled).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import pytest

from jumpgen.config.params import SimParams
from jumpgen.sim.events import Monitor, Sample
from jumpgen.sim.status import SimStatus

G = 9.81
DT = 0.001
STAND_Z = 0.9
T_TAKEOFF, V_TAKEOFF = 0.5, 1.0
T_TOUCHDOWN = T_TAKEOFF + 2 * V_TAKEOFF / G
MOTION_END = 1.0
STANCE_PITCH = 0.02
#: After the touchdown: (force [N], COM speed [m/s], base pitch [rad]) at time since it [s].
Landing = Callable[[float], tuple[float, float, float]]


def settles(tau: float) -> tuple[float, float, float]:
    """The COM speed decays from 2 m/s with a 0.1 s time constant; pitch back to the stance."""
    return 600.0, 2.0 * math.exp(-tau / 0.1), STANCE_PITCH + 0.2 * math.exp(-tau / 0.1)


def run(monitor: Monitor, landing: Landing, until_s: float = 8.0) -> float:
    """A hop, then ``landing``; returns the last sample's time [s]."""
    t = 0.0
    for k in range(round(until_s / DT)):
        t = k * DT
        tau = t - T_TAKEOFF
        if t < T_TAKEOFF:
            force, z, vz, speed, pitch = 600.0, STAND_Z, 0.0, 0.0, STANCE_PITCH
        elif t < T_TOUCHDOWN:
            z, vz = STAND_Z + V_TAKEOFF * tau - 0.5 * G * tau**2, V_TAKEOFF - G * tau
            force, speed, pitch = 0.0, abs(vz), STANCE_PITCH
        else:
            force, speed, pitch = landing(t - T_TOUCHDOWN)
            z, vz = STAND_Z, 0.0
        if monitor.update(Sample(k, t, force, z, vz, 0.0, False, speed, pitch)):
            break
    monitor.finish()
    return t


def monitor(p: SimParams | None = None) -> Monitor:
    return Monitor(p or SimParams(), STAND_Z, MOTION_END, True, True, STANCE_PITCH)


def test_a_landing_that_settles_is_landed_after_a_second_still() -> None:
    p = SimParams()
    m = monitor(p)
    t_last = run(m, settles)
    # still: speed < 0.05 from tau = 0.1 ln(40) = 0.369 s, pitch within 0.1 from 0.069 s
    still_from = T_TOUCHDOWN + 0.1 * math.log(2.0 / p.standstill_speed_mps)
    assert m.status is SimStatus.LANDED
    assert m.touchdown_s == pytest.approx(T_TOUCHDOWN, abs=DT)
    assert m.standstill_s == pytest.approx(still_from, abs=2 * DT)
    assert t_last == pytest.approx(still_from + p.standstill_s, abs=2 * DT)
    # the jump's measurements end where a run without a landing stops
    apex = T_TAKEOFF + V_TAKEOFF / G
    assert m.jump_end_index is not None
    assert m.jump_end_index * DT == pytest.approx(apex + p.apex_margin_s, abs=2 * DT)
    assert m.jump_complete  # what a run without a landing calls jumped


def test_without_a_landing_the_same_run_stops_jumped_at_the_same_row() -> None:
    p = SimParams()
    plain = Monitor(p, STAND_Z, MOTION_END)
    t_last = run(plain, settles)
    landing = monitor(p)
    run(landing, settles)
    assert plain.status is SimStatus.JUMPED
    assert plain.jump_end_index == landing.jump_end_index == round(t_last / DT)


def test_a_motion_that_lands_by_plan_ends_its_jump_at_the_apex_too() -> None:
    """A plan with its own landing (not ``until_apex``): the controller takes over all the same."""
    p = SimParams()
    m = Monitor(p, STAND_Z, MOTION_END, False, True, STANCE_PITCH)
    run(m, settles)
    apex = T_TAKEOFF + V_TAKEOFF / G
    assert m.status is SimStatus.LANDED and m.jump_end_index is not None
    assert m.jump_end_index * DT == pytest.approx(apex + p.apex_margin_s, abs=2 * DT)


def test_a_base_that_pitches_over_fell() -> None:
    m = monitor()
    run(m, lambda tau: (600.0, 0.3, STANCE_PITCH - 2.0 * tau))  # backward at 2 rad/s
    assert m.status is SimStatus.FELL
    assert "base pitch" in m.reason and f"t = {T_TOUCHDOWN + 0.3:.2f}" in m.reason
    assert m.jump_complete  # it fell after the jump: the jump's numbers are whole


def test_a_fall_before_the_apex_margin_is_no_complete_jump() -> None:
    m = monitor()
    t = 0.0
    for k in range(round(2.0 / DT)):
        t = k * DT
        tau = t - T_TAKEOFF
        airborne = tau >= 0.0
        z = STAND_Z + V_TAKEOFF * tau - 0.5 * G * tau**2 if airborne else STAND_Z
        vz = V_TAKEOFF - G * tau if airborne else 0.0
        tilt = 1.5 if tau > V_TAKEOFF / G + 0.01 else 0.0  # 10 ms after the apex
        if m.update(Sample(k, t, 0.0 if airborne else 600.0, z, vz, tilt, False, 1.0, 0.0)):
            break
    assert m.status is SimStatus.FELL and not m.jump_complete


def test_feet_off_the_floor_again_bounced() -> None:
    p = SimParams()
    m = monitor(p)
    # loaded for 0.15 s, then airborne: bounced bounce_s later; a 5 ms gap before is not one
    gap = lambda tau: 0.0 if 0.05 <= tau < 0.055 or tau >= 0.15 else 600.0  # noqa: E731
    t_last = run(m, lambda tau: (gap(tau), 1.0, STANCE_PITCH))
    assert m.status is SimStatus.BOUNCED
    assert t_last == pytest.approx(T_TOUCHDOWN + 0.15 + p.bounce_s, abs=2 * DT)


def test_a_landing_never_still_is_unsettled_at_the_cap() -> None:
    p = SimParams()
    m = monitor(p)
    t_last = run(m, lambda tau: (600.0, 0.2, STANCE_PITCH))
    assert m.status is SimStatus.UNSETTLED
    assert t_last == pytest.approx(T_TOUCHDOWN + p.landing_time_cap_s, abs=2 * DT)
