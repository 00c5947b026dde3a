"""The phase plan: segment lookup against the old timeline rule, pauses, the resolved flight."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jumpgen.errors import PlanError
from jumpgen.planning.phase_plan import (
    ContactNames,
    JumpEvents,
    Pause,
    PhasePlan,
    Segment,
    SegmentKind,
    make_events,
    plan_phases,
    segment,
)
from jumpgen.vocabulary import Phase

NAMES = ContactNames(("toe", "heel"), ("toe",))


def first(plan: PhasePlan, phase: Phase) -> Segment:
    """The plan's first segment of ``phase``."""
    return next(s for s in plan.segments if s.phase is phase)


def old_rule(ts: np.ndarray, ev: JumpEvents) -> np.ndarray:
    """The hard-wired rule of the former planning/timeline.py (its ``phases_at``, verbatim)."""
    out = np.full(ts.shape, "push_off", dtype="<U8")
    out[ts < ev.t_lowest] = "sinking"
    out[ts < ev.t_jump] = "shift"
    out[ts >= ev.t_tiptoe] = "tiptoe"
    out[ts >= ev.t_takeoff] = "flight"
    return out


times = st.floats(0.0, 3.0, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(times, times, times, times, st.lists(st.floats(0.0, 4.0), min_size=1, max_size=40))
def test_lookup_matches_the_old_rule_for_any_event_times(
    t_jump: float, t_lowest: float, t_tiptoe: float, t_takeoff: float, probe: list[float]
) -> None:
    ev = JumpEvents(t_jump, t_lowest, t_tiptoe, t_takeoff)
    plan = plan_phases(ev, NAMES, 0.5)
    # probe the event times themselves and their neighbours too: the boundaries (the plan
    # starts at 0: the motion has no time before it)
    edges = [max(t + d, 0.0) for t in ev.as_tuple() for d in (-1e-12, 0.0, 1e-12)]
    ts = np.array([*probe, *edges])
    assert list(plan.phases_at(ts)) == list(old_rule(ts, ev))
    assert [plan.phase_at(float(t)) for t in ts] == list(old_rule(ts, ev))


@settings(max_examples=200, deadline=None)
@given(
    st.floats(0.0, 1.5),
    st.floats(0.05, 1.0),
    st.floats(0.05, 1.0),
    st.floats(0.01, 0.99),
)
def test_planned_events_give_the_five_phases_in_order(
    d: float, sink: float, rise: float, fraction: float
) -> None:
    ev = make_events(d + sink, d + sink + rise, fraction, d)
    plan = plan_phases(ev, NAMES, 0.3)
    phases = plan.phases
    assert phases[-1] is Phase.FLIGHT and plan.segments[-1].t_start_s == ev.t_takeoff
    assert list(phases) == sorted(phases, key=list(Phase).index)  # in jump order, no repeats
    assert (Phase.SHIFT in phases) == (d > 0.0)
    assert first(plan, Phase.TIPTOE).t_start_s == ev.t_tiptoe
    for a, b in zip(plan.segments, plan.segments[1:], strict=False):
        assert a.t_end_s == b.t_start_s and a.t_end_s > a.t_start_s


def test_contacts_and_kinds_of_the_jump() -> None:
    plan = plan_phases(make_events(1.5, 1.8, 0.3, 1.25), NAMES, 0.5)
    by_phase = {s.phase: s for s in plan.segments}
    assert by_phase[Phase.SHIFT].contacts == {"toe", "heel"}
    assert by_phase[Phase.PUSH_OFF].contacts == {"toe", "heel"}
    assert by_phase[Phase.TIPTOE].contacts == {"toe"}
    assert by_phase[Phase.FLIGHT].contacts == frozenset()
    assert [s.kind for s in plan.stretches()] == [SegmentKind.GROUND, SegmentKind.FLIGHT]
    mask = plan.contacts_at(np.array([0.1, 1.7, 1.9]), ("toe", "heel"))
    assert mask.tolist() == [[True, True], [True, False], [False, False]]
    assert plan.on_ground(plan.phases_at(np.array([0.1, 1.79, 1.8]))).tolist() == [
        True,
        True,
        False,
    ]


def test_phases_are_members_not_fixed_width_strings() -> None:
    # the former timeline returned "<U8" strings: a longer phase name would have been cut
    plan = plan_phases(make_events(1.5, 1.8, 0.3, 1.25), NAMES, 0.5)
    out = plan.phases_at(np.array([0.1, 1.6, 1.9]))
    assert out.dtype == object
    assert [p is q for p, q in zip(out, (Phase.SHIFT, Phase.PUSH_OFF, Phase.FLIGHT), strict=True)]
    assert all(isinstance(p, Phase) for p in out)


def test_pause_delays_everything_after_it() -> None:
    plan = plan_phases(make_events(1.5, 1.8, 0.3, 1.25), NAMES, 0.5)
    paused = plan.with_pause(Pause(Phase.STAND, 1.25, 0.2))
    assert paused.phases == (
        Phase.SHIFT,
        Phase.STAND,
        Phase.SINKING,
        Phase.PUSH_OFF,
        Phase.TIPTOE,
        Phase.FLIGHT,
    )
    stand = first(paused, Phase.STAND)
    assert (stand.t_start_s, stand.t_end_s) == (1.25, 1.45)
    assert stand.contacts == {"toe", "heel"} and stand.kind is SegmentKind.GROUND
    assert paused.t_jump == 1.45 and math.isclose(paused.t_takeoff, 2.0)
    assert paused.t_end == pytest.approx(plan.t_end + 0.2)
    # inside a segment: the segment is split around the pause
    split = plan.with_pause(Pause(Phase.STAND, 0.5, 0.1))
    assert split.phases[:3] == (Phase.SHIFT, Phase.STAND, Phase.SHIFT)
    assert split.t_jump == pytest.approx(1.35)


def test_bad_plans_are_refused() -> None:
    plan = plan_phases(make_events(1.5, 1.8, 0.3, 1.25), NAMES, 0.5)
    with pytest.raises(PlanError, match="positive time"):
        plan.with_pause(Pause(Phase.STAND, 1.0, 0.0))
    with pytest.raises(PlanError, match="outside the plan"):
        plan.with_pause(Pause(Phase.STAND, 9.0, 0.1))
    with pytest.raises(PlanError, match="contiguous"):
        PhasePlan(
            (segment(Phase.SHIFT, 0.0, 1.0, ("toe",)), segment(Phase.FLIGHT, 1.1, 2.0, ())),
            plan.events,
        )
    with pytest.raises(PlanError, match="flight segment with contacts"):
        Segment(Phase.FLIGHT, 0.0, 1.0, frozenset({"toe"}), SegmentKind.FLIGHT)


def test_resolved_flight_starts_at_the_earlier_take_off() -> None:
    plan = plan_phases(make_events(1.5, 1.8, 0.3, 1.25), NAMES, 0.5)
    resolved = plan.with_flight_from(1.79, 2.2)
    assert resolved.phases[-1] is Phase.FLIGHT
    assert resolved.segments[-1].t_start_s == 1.79 and resolved.t_end == 2.2
    assert first(resolved, Phase.TIPTOE).t_end_s == 1.79
    assert resolved.events == plan.events
