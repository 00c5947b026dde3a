"""`search_knee` (the dynamic method's calibration) on synthetic knee-peak curves.

Power laws ``knee = a·x^p`` reach the target; capped ones plateau below it; curves whose
evaluations fail beyond a value stop at the highest feasible one. Every search stays within
its budget and never evaluates a value twice.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from jumpgen.experiments import knee_search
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
@example(start=0.0625, step_at=0.046875, low=237.5, high=1411.0)  # a near-flat trend
def test_a_knee_peak_that_jumps_over_the_target_is_found_as_a_jump(
    start: float, step_at: float, low: float, high: float
) -> None:
    out = _search(lambda x: low if x < step_at else high, start)
    assert {p.knee_w for p in out.probes} == {low, high}  # the step was found
    below = max(p.value for p in out.probes if p.knee_w == low)
    above = min(p.value for p in out.probes if p.knee_w == high)
    assert below < step_at <= above
    assert out.stop in (Stop.JUMP, Stop.BUDGET)
    if out.steps:  # the step is named (a jump, or the scatter sampled beside it)
        assert [(a.value, b.value) for a, b in out.steps] == [(below, above)]
        width = knee_search.SCATTER_SHARE * (BRACKET[1] - BRACKET[0])
        assert above - below <= width * (1 + 1e-9)
    else:  # closing in on it may take more than the budget
        assert out.stop is Stop.BUDGET


@settings(max_examples=100, deadline=None)
@given(start=starts, centre=roots, width=st.floats(2e-3, 5e-3))
def test_a_steep_rise_is_still_reached(start: float, centre: float, width: float) -> None:
    """A knee peak that rises from 150 W to 700 W over 8-20 mm of stroke (a logistic)."""
    out = _search(lambda x: 150.0 + 550.0 / (1.0 + math.exp(-(x - centre) / width)), start)
    assert out.stop is Stop.REACHED


def _scattered(seed: int, scatter: float) -> Callable[[float], float]:
    """A power law (exponent 3.5) times a relative offset constant on segments 0.1-0.5 mm wide.

    The model of the built-in robot's simulated knee peak near 400 W (docs/method.md: it steps
    by 5-15 % between strokes 0.1 mm apart, sd about 25 W, continuous in between).
    """
    rng = np.random.default_rng(seed)
    root = rng.uniform(0.05, 0.085)
    widths = rng.uniform(1e-4, 5e-4, 600)
    edges = BRACKET[0] + np.concatenate(([0.0], np.cumsum(widths)))
    offsets = rng.normal(0.0, scatter, len(edges))

    def curve(x: float) -> float:
        segment = int(np.searchsorted(edges, x, side="right")) - 1
        return float(TARGET_W * (x / root) ** 3.5 * (1.0 + offsets[segment]))

    return curve


@pytest.mark.parametrize(("scatter", "share"), [(0.03, 0.92), (0.06, 0.78)])
def test_a_scattered_knee_peak_is_reached_beside_its_steps(scatter: float, share: float) -> None:
    """200 scattered curves from the default stroke: most are reached within the budget.

    Measured on these 200: 189 (3 %) and 159 (6 %) reached; with the rule before the scatter
    sampling (closing in on a step down to 0.2 % of the range, then `Stop.JUMP`) 179 and 143.
    """
    outs = [_search(_scattered(seed, scatter), 0.05) for seed in range(200)]
    reached = [o for o in outs if o.stop is Stop.REACHED]
    assert len(reached) >= share * len(outs)
    for o in outs:
        assert o.stop in (Stop.REACHED, Stop.BUDGET, Stop.JUMP, Stop.BRACKET)
        if o.stop is not Stop.REACHED and o.chosen is not None:
            best = min(abs(p.knee_w - TARGET_W) for p in o.probes if p.ok)
            assert abs(o.chosen.knee_w - TARGET_W) == best  # the closest run is kept


def test_a_window_of_failures_below_the_crossing_is_looked_past() -> None:
    """The G1 No Swing's case: values fail in a window, the knee peak crosses the target past it.

    The search's own order on the G1 (0.05, 0.0615, 0.0692 over the target, 0.0639, then the
    window 0.0649-0.0658) closed in on the window's near edge and stopped `limit`; a success
    above the target beyond the window means the window does not bound the search there.
    """

    def curve(x: float) -> float | None:  # scaled to TARGET_W from the G1's 222 W
        if 0.0645 < x < 0.0660:
            return None  # e.g. a joint leaves its range
        if x <= 0.0645:
            return TARGET_W * 120.0 / 222.0 * (x / 0.05) ** 1.9  # 177 of 222 W at 0.0615
        return TARGET_W * (x / 0.0672) ** 15.8  # 353 of 222 W at 0.0692

    out = _search(curve, 0.05)
    assert out.stop is Stop.REACHED, out
    assert out.chosen is not None and out.chosen.value > 0.0660
    assert abs(out.chosen.knee_w - TARGET_W) <= TOL_W
