"""The phase plan: the motion as an ordered list of segments, each with its contacts.

A `Segment` is one phase over a time span, with the set of foot contact points (names of the
foot model, the same on both feet) closed in it and the kind of resolver that plans it
(`SegmentKind`: on the ground or in flight). `PhasePlan` is the contiguous list of them plus the
event times of the jump that the references are built on.

`plan_phases` builds today's jump from the SLIP events: shift before ``t_jump``, sinking before
``t_lowest``, push-off, tiptoe from ``t_tiptoe`` (overriding the push-off, or the sinking should
the tiptoe start first), flight from take-off. `PhasePlan.with_pause` inserts a segment during
which the motion holds still (e.g. a stand before the jump), delaying everything after it.
Adding a phase is one segment here and, when it needs one, one resolver in
`jumpgen.wholebody.resolution`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, replace
from enum import StrEnum
from typing import Any

import numpy as np
from numpy.typing import NDArray

from jumpgen.errors import PlanError
from jumpgen.planning.trajectory import FloatArray
from jumpgen.vocabulary import Phase


class SegmentKind(StrEnum):
    """Which resolver plans a segment.

    Attributes:
        GROUND: Feet on the floor (contact points closed): the ground resolver (Eqs. 4-10).
        FLIGHT: No contact: the ballistic flight part.
    """

    GROUND = "ground"
    FLIGHT = "flight"


def kind_of(contacts: frozenset[str]) -> SegmentKind:
    """The kind of a segment with these closed contacts: ground when any, else flight."""
    return SegmentKind.GROUND if contacts else SegmentKind.FLIGHT


@dataclass(frozen=True)
class Segment:
    """One phase over a time span.

    Attributes:
        phase: The phase.
        t_start_s: Start [s] (inclusive).
        t_end_s: End [s] (the next segment's start).
        contacts: Names of the foot contact points closed in it, on both feet (e.g.
            ``{"toe", "heel"}``); empty in flight.
        kind: Which resolver plans it (`kind_of` the contacts unless given).
    """

    phase: Phase
    t_start_s: float
    t_end_s: float
    contacts: frozenset[str]
    kind: SegmentKind

    def __post_init__(self) -> None:
        if not self.t_end_s >= self.t_start_s:
            raise PlanError(
                f"phase {self.phase}: segment ends at {self.t_end_s} s before it starts "
                f"at {self.t_start_s} s"
            )
        if (self.kind is SegmentKind.FLIGHT) != (not self.contacts):
            raise PlanError(
                f"phase {self.phase}: a {self.kind} segment with contacts {sorted(self.contacts)}"
            )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (an entry of plan.json ``phase_plan``)."""
        return {
            "phase": str(self.phase),
            "t_start_s": self.t_start_s,
            "t_end_s": self.t_end_s,
            "contacts": sorted(self.contacts),
            "kind": str(self.kind),
        }


def segment(phase: Phase, t_start_s: float, t_end_s: float, contacts: Iterable[str]) -> Segment:
    """A `Segment` whose kind follows from its contacts (`kind_of`)."""
    closed = frozenset(contacts)
    return Segment(phase, t_start_s, t_end_s, closed, kind_of(closed))


@dataclass(frozen=True)
class JumpEvents:
    """The event times of the jump on the plan's clock.

    Attributes:
        t_jump: Start of the jumping motion (after the preparation) [s].
        t_lowest: COM lowest, end of the sinking [s].
        t_tiptoe: Start of the tiptoe phase [s].
        t_takeoff: Planned take-off (the spring unloads) [s].
    """

    t_jump: float
    t_lowest: float
    t_tiptoe: float
    t_takeoff: float

    def delayed(self, from_s: float, by_s: float) -> JumpEvents:
        """The events at or after ``from_s`` [s] delayed by ``by_s`` [s]."""
        return JumpEvents(*(t + by_s if t >= from_s else t for t in self.as_tuple()))

    def as_tuple(self) -> tuple[float, float, float, float]:
        """(t_jump, t_lowest, t_tiptoe, t_takeoff) [s]."""
        return (self.t_jump, self.t_lowest, self.t_tiptoe, self.t_takeoff)


@dataclass(frozen=True)
class Stretch:
    """Consecutive segments of one kind: what one resolver call plans.

    Attributes:
        kind: Their kind.
        segments: The segments, in order.
    """

    kind: SegmentKind
    segments: tuple[Segment, ...]

    @property
    def t_start_s(self) -> float:
        """Start of the first segment [s]."""
        return self.segments[0].t_start_s

    @property
    def t_end_s(self) -> float:
        """End of the last segment [s]."""
        return self.segments[-1].t_end_s


@dataclass(frozen=True)
class Pause:
    """A segment during which the motion holds still, inserted into a plan.

    Attributes:
        phase: Its phase (e.g. `Phase.STAND`).
        at_s: Where it starts on the plan's clock [s]; everything from there on is delayed.
        duration_s: Its length [s], > 0.
        contacts: The contact points closed in it; None: those of the motion at ``at_s``.
    """

    phase: Phase
    at_s: float
    duration_s: float
    contacts: frozenset[str] | None = None


@dataclass(frozen=True)
class PhasePlan:
    """The motion as contiguous segments, and the event times of the jump.

    A time belongs to the last segment starting at or before it; times before the first
    segment belong to the first, times after the last to the last.

    Attributes:
        segments: The segments in time order, each starting where the previous one ends.
        events: The jump's event times on the same clock [s].
    """

    segments: tuple[Segment, ...]
    events: JumpEvents

    def __post_init__(self) -> None:
        if not self.segments:
            raise PlanError("a phase plan needs at least one segment")
        for a, b in zip(self.segments, self.segments[1:], strict=False):
            if a.t_end_s != b.t_start_s:
                raise PlanError(
                    f"phase plan: {a.phase} ends at {a.t_end_s} s but {b.phase} starts at "
                    f"{b.t_start_s} s (segments must be contiguous)"
                )

    @property
    def t_start(self) -> float:
        """Start of the planned motion [s]."""
        return self.segments[0].t_start_s

    @property
    def t_end(self) -> float:
        """End of the last segment [s]."""
        return self.segments[-1].t_end_s

    @property
    def t_jump(self) -> float:
        """Start of the jumping motion [s] (after the preparation: stand, COM shift)."""
        return self.events.t_jump

    @property
    def t_lowest(self) -> float:
        """COM lowest, end of the sinking [s]."""
        return self.events.t_lowest

    @property
    def t_tiptoe(self) -> float:
        """Start of the tiptoe phase [s]."""
        return self.events.t_tiptoe

    @property
    def t_takeoff(self) -> float:
        """Planned take-off [s]."""
        return self.events.t_takeoff

    @property
    def phases(self) -> tuple[Phase, ...]:
        """The phases of the segments, in order (a phase may repeat)."""
        return tuple(s.phase for s in self.segments)

    def index_at(self, ts: FloatArray) -> NDArray[np.intp]:
        """Index of the segment at each time of ``ts`` [s]."""
        starts = np.array([s.t_start_s for s in self.segments])
        k = np.searchsorted(starts, np.asarray(ts, dtype=float), side="right") - 1
        return np.clip(k, 0, len(self.segments) - 1)

    def segment_at(self, t: float) -> Segment:
        """The segment at time ``t`` [s]."""
        return self.segments[int(self.index_at(np.array([t]))[0])]

    def phase_at(self, t: float) -> Phase:
        """The phase at time ``t`` [s]."""
        return self.segment_at(t).phase

    def phases_at(self, ts: FloatArray) -> NDArray[np.object_]:
        """The phase at each time of ``ts`` [s] (`Phase` members, an object array)."""
        table = np.empty(len(self.segments), dtype=object)
        table[:] = self.phases
        return np.asarray(table[self.index_at(ts)], dtype=object)

    def contacts_at(self, ts: FloatArray, names: tuple[str, ...]) -> NDArray[np.bool_]:
        """Whether each of ``names`` is closed at each time of ``ts`` [s], (n, len(names))."""
        table = np.array([[n in s.contacts for n in names] for s in self.segments], dtype=bool)
        return np.asarray(table.reshape(len(self.segments), len(names))[self.index_at(ts)])

    def on_ground(self, phases: NDArray[np.object_]) -> NDArray[np.bool_]:
        """Whether each of ``phases`` (per sample) is one of the plan's ground segments."""
        ground = [str(s.phase) for s in self.segments if s.kind is SegmentKind.GROUND]
        return np.isin(np.asarray(phases).astype(str), ground)

    def stretches(self) -> tuple[Stretch, ...]:
        """The segments grouped into maximal runs of one kind, in order."""
        runs: list[list[Segment]] = []
        for s in self.segments:
            if runs and runs[-1][-1].kind is s.kind:
                runs[-1].append(s)
            else:
                runs.append([s])
        return tuple(Stretch(run[0].kind, tuple(run)) for run in runs)

    def with_pause(self, pause: Pause) -> PhasePlan:
        """This plan with ``pause`` inserted at ``pause.at_s``, everything after it delayed.

        A segment running through ``at_s`` is split around the pause.

        Raises:
            PlanError: The pause is not inside the plan or its duration is not positive.
        """
        at, dt = pause.at_s, pause.duration_s
        if not (dt > 0.0 and math.isfinite(dt)):
            raise PlanError(f"a pause lasts a positive time, not {dt} s")
        if not self.t_start <= at <= self.t_end:
            raise PlanError(
                f"a pause at {at} s is outside the plan [{self.t_start}, {self.t_end}] s"
            )
        before = [s for s in self.segments if s.t_start_s < at]
        held = before[-1] if before else self.segments[0]
        contacts = held.contacts if pause.contacts is None else pause.contacts
        out: list[Segment] = []
        for s in self.segments:
            if s.t_end_s <= at and s.t_start_s < at:
                out.append(s)
            elif s.t_start_s >= at:
                out.append(replace(s, t_start_s=s.t_start_s + dt, t_end_s=s.t_end_s + dt))
            else:  # runs through the pause: split it
                out.append(replace(s, t_end_s=at))
                out.append(replace(s, t_start_s=at + dt, t_end_s=s.t_end_s + dt))
        k = next((i for i, s in enumerate(out) if s.t_start_s >= at + dt), len(out))
        out.insert(k, segment(pause.phase, at, at + dt, contacts))
        return PhasePlan(tuple(out), self.events.delayed(at, dt))

    def with_flight_from(self, t_flight_s: float, t_end_s: float) -> PhasePlan:
        """The plan as resolved: the ground segments cut at ``t_flight_s`` [s], flight after.

        The whole-body resolution may leave the ground before the planned take-off (where
        the floor stops pushing); the flight segment then starts at ``t_flight_s`` and ends
        at ``t_end_s`` [s]. The events stay those planned.
        """
        flight = next(s for s in self.segments if s.kind is SegmentKind.FLIGHT)
        ground = [
            replace(s, t_end_s=min(s.t_end_s, t_flight_s))
            for s in self.segments
            if s.kind is SegmentKind.GROUND and s.t_start_s < t_flight_s
        ]
        last = replace(flight, t_start_s=t_flight_s, t_end_s=max(t_end_s, t_flight_s))
        return PhasePlan((*ground, last), self.events)

    def with_landing(
        self, spans: Iterable[tuple[Phase, float, float]], contacts: Iterable[str]
    ) -> PhasePlan:
        """This plan with ground segments appended after its flight (a planned landing).

        Args:
            spans: ``(phase, t_start, t_end)`` of each segment [s], contiguous, the first
                starting where the plan ends (the touchdown ends the flight).
            contacts: The contact points closed in them (every point: flat feet).

        Raises:
            PlanError: The plan does not end in flight, or the spans are not contiguous.
        """
        if self.segments[-1].kind is not SegmentKind.FLIGHT:
            raise PlanError("a landing follows a flight: the phase plan does not end in one")
        closed = frozenset(contacts)
        landing = tuple(segment(p, lo, hi, closed) for p, lo, hi in spans)
        return PhasePlan((*self.segments, *landing), self.events)

    @property
    def touchdown_s(self) -> float | None:
        """Start of the first ground segment after a flight (the touchdown) [s]; None."""
        for a, b in zip(self.segments, self.segments[1:], strict=False):
            if a.kind is SegmentKind.FLIGHT and b.kind is SegmentKind.GROUND:
                return b.t_start_s
        return None

    def to_list(self) -> list[dict[str, Any]]:
        """JSON-ready form (plan.json ``phase_plan``)."""
        return [s.to_dict() for s in self.segments]


@dataclass(frozen=True)
class ContactNames:
    """The foot model's contact point names, as the phase plan needs them.

    Attributes:
        all: Every contact point name (on each foot), e.g. ``("toe", "heel")``.
        tiptoe: Those that stay closed on the tiptoe, e.g. ``("toe",)``.
    """

    all: tuple[str, ...]
    tiptoe: tuple[str, ...]


def _jump_phase(t: float, ev: JumpEvents) -> Phase:
    """The jump's rule: flight from take-off, tiptoe from its start, shift, sinking, push-off."""
    if t >= ev.t_takeoff:
        return Phase.FLIGHT
    if t >= ev.t_tiptoe:
        return Phase.TIPTOE
    if t < ev.t_jump:
        return Phase.SHIFT
    if t < ev.t_lowest:
        return Phase.SINKING
    return Phase.PUSH_OFF


def _contacts(phase: Phase, names: ContactNames) -> tuple[str, ...]:
    if phase is Phase.FLIGHT:
        return ()
    return names.tiptoe if phase is Phase.TIPTOE else names.all


def plan_phases(events: JumpEvents, names: ContactNames, flight_s: float) -> PhasePlan:
    """The jump's phase plan from its events, starting at 0.

    Each time span between consecutive event times takes the phase `_jump_phase` gives it;
    neighbours of one phase merge and empty spans are left out, except the flight, which runs
    from take-off for ``flight_s`` [s].

    Args:
        events: The jump's event times [s], each >= 0.
        names: The contact point names: all of them, and those kept on the tiptoe.
        flight_s: Length of the planned flight [s].
    """
    cuts = sorted({0.0, *events.as_tuple()})
    ends = [*cuts[1:], math.inf]
    spans: list[tuple[Phase, float, float]] = []
    for lo, hi in zip(cuts, ends, strict=True):
        phase = _jump_phase(lo, events)
        if spans and spans[-1][0] is phase:
            spans[-1] = (phase, spans[-1][1], hi)
        elif hi > lo:
            spans.append((phase, lo, hi))
    ground = [s for s in spans if s[0] is not Phase.FLIGHT]
    t_to = ground[-1][2] if ground else 0.0
    segments = [segment(p, lo, hi, _contacts(p, names)) for p, lo, hi in ground]
    segments.append(segment(Phase.FLIGHT, t_to, t_to + flight_s, ()))
    return PhasePlan(tuple(segments), events)


def make_events(
    t_lowest: float, t_takeoff: float, tiptoe_fraction: float, t_jump: float = 0.0
) -> JumpEvents:
    """The jump's events from the SLIP's and the tiptoe share of the jumping motion.

    Args:
        t_lowest: Time of the lowest COM [s].
        t_takeoff: Take-off time [s].
        tiptoe_fraction: Share of ``[t_jump, t_takeoff]`` spent on the tiptoe, in (0, 1).
        t_jump: Start of the jumping motion (after the preparatory COM shift) [s].
    """
    t_tiptoe = t_takeoff - tiptoe_fraction * (t_takeoff - t_jump)
    return JumpEvents(t_jump, t_lowest, t_tiptoe, t_takeoff)
