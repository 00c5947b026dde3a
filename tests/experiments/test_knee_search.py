"""`search_knee` (the dynamic method's calibration) on synthetic knee-peak curves.

Power laws ``knee = a·x^p`` reach the target; capped ones plateau below it; curves whose
evaluations fail beyond a value stop at the highest feasible one. Every search stays within
its budget and never evaluates a value twice.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from hypothesis import given, settings
from hypothesis import strategies as st

from jumpgen.experiments.knee_search import Probe, SearchOutcome, Stop, search_knee

BRACKET = (0.035, 0.09)
TARGET_W = 400.0
TOL_W = 8.0  # the default 2 %
BUDGET = 10


def _search(curve: Callable[[float], float | None], start: float) -> SearchOutcome:
    seen: list[float] = []

    def evaluate(x: float) -> Probe:
        assert BRACKET[0] <= x <= BRACKET[1], f"{x} outside the bracket"
        assert x not in seen, f"{x} evaluated twice"
        seen.append(x)
        knee = curve(x)
        return Probe(x, math.nan, "failed") if knee is None else Probe(x, knee)

    out = search_knee(evaluate, start, BRACKET, TARGET_W, TOL_W, BUDGET)
    assert len(out.probes) == len(seen) <= BUDGET
    return out


starts = st.floats(BRACKET[0], BRACKET[1])
exponents = st.floats(1.0, 8.0)
roots = st.floats(BRACKET[0] + 0.002, BRACKET[1] - 0.002)


@settings(max_examples=150, deadline=None)
@given(start=starts, p=exponents, root=roots)
def test_a_power_law_reaches_the_target_within_the_budget(
    start: float, p: float, root: float
) -> None:
    out = _search(lambda x: TARGET_W * (x / root) ** p, start)
    assert out.stop is Stop.REACHED
    assert out.chosen is not None and abs(out.chosen.knee_w - TARGET_W) <= TOL_W


@settings(max_examples=150, deadline=None)
@given(start=starts, p=exponents, cap_share=st.floats(0.3, 0.95), reach=st.floats(0.2, 0.8))
def test_a_capped_curve_stops_at_its_plateau(
    start: float, p: float, cap_share: float, reach: float
) -> None:
    """The knee rises as x^p until a cap below the target (where the limit binds)."""
    cap = cap_share * (TARGET_W - TOL_W)
    x_cap = BRACKET[0] + reach * (BRACKET[1] - BRACKET[0])

    def curve(x: float) -> float:
        return min(cap * (x / x_cap) ** p, cap)

    out = _search(curve, start)
    assert out.stop in (Stop.PLATEAU, Stop.BRACKET)
    assert out.chosen is not None and out.chosen.knee_w == cap  # the highest feasible peak


@settings(max_examples=150, deadline=None)
@given(start=starts, p=exponents, fail_share=st.floats(0.2, 0.8))
def test_failures_above_a_value_stop_at_the_highest_feasible_one(
    start: float, p: float, fail_share: float
) -> None:
    """Evaluations beyond x_fail fail (no plan, infeasible) before the knee reaches 400 W."""
    x_fail = BRACKET[0] + fail_share * (BRACKET[1] - BRACKET[0])
    knee_at_fail = 0.8 * TARGET_W

    def curve(x: float) -> float | None:
        return knee_at_fail * (x / x_fail) ** p if x < x_fail else None

    out = _search(curve, start)
    if out.stop is Stop.NO_SUCCESS:  # every value tried failed: the start and the grid
        assert all(not q.ok for q in out.probes)
        return
    assert out.chosen is not None and out.chosen.value < x_fail
    assert out.stop in (Stop.LIMIT, Stop.BUDGET)
    if out.stop is Stop.LIMIT:
        assert out.bound is not None and out.bound.value >= x_fail
        width = BRACKET[1] - BRACKET[0]
        assert out.bound.value - out.chosen.value < 0.011 * width


def test_a_knee_too_high_at_the_low_end_stops_there() -> None:
    out = _search(lambda x: 2000.0 * (x / 0.05) ** 2, 0.05)
    assert out.stop is Stop.BRACKET
    assert out.chosen is not None and out.chosen.value == BRACKET[0]


def test_a_flat_curve_is_a_plateau_after_three_evaluations() -> None:
    out = _search(lambda x: 250.0, 0.05)
    assert out.stop is Stop.PLATEAU and len(out.probes) == 3


@settings(max_examples=100, deadline=None)
@given(start=starts, step_at=roots, low=st.floats(50.0, 300.0), high=st.floats(420.0, 2000.0))
def test_a_knee_peak_that_jumps_over_the_target_is_found_as_a_jump(
    start: float, step_at: float, low: float, high: float
) -> None:
    out = _search(lambda x: low if x < step_at else high, start)
    assert {p.knee_w for p in out.probes} == {low, high}  # the step was found
    below = max(p.value for p in out.probes if p.knee_w == low)
    above = min(p.value for p in out.probes if p.knee_w == high)
    assert below < step_at <= above
    width = BRACKET[1] - BRACKET[0]
    if out.stop is Stop.JUMP:
        assert above - below <= 0.00201 * width
    else:  # closing in on a jump down to 0.2 % of the range may take more than the budget
        assert out.stop is Stop.BUDGET


@settings(max_examples=100, deadline=None)
@given(start=starts, centre=roots, width=st.floats(2e-3, 5e-3))
def test_a_steep_rise_is_still_reached(start: float, centre: float, width: float) -> None:
    """A knee peak that rises from 150 W to 700 W over 8-20 mm of stroke (a logistic)."""
    out = _search(lambda x: 150.0 + 550.0 / (1.0 + math.exp(-(x - centre) / width)), start)
    assert out.stop is Stop.REACHED
