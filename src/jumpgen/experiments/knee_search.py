"""A knee-peak search on a budget, with the plateau rule (the dynamic method's calibration).

The dynamic resolution (``wholebody.method = "dynamic"``) gives way where the torque limits
bind: as the stroke grows, its knee peak may stop rising (a plateau), or the plan stops being
feasible, before the knee reaches the target. `search_knee` looks for the target on one
parameter within a budget of evaluations and, where it cannot be reached, stops with the
highest feasible knee peak and the reason:

1. From the configured value (clipped into the bracket), each step aims at the target on a
   power law ``knee ∝ x^p`` through the last two successful evaluations (``p`` = `FIRST_EXPONENT`
   before there are two); once the target is bracketed by two successful evaluations, the
   step is the Illinois variant of the secant of ``log(knee / target)`` against ``log(x)``
   between them (exact on a power law; an end kept twice counts half, so a knee peak that
   rises in a step is closed in about as fast as by bisection). The bracket is a pair of
   neighbouring successes across the target (a knee peak that is not monotonic crosses it
   more than once: the pair whose ends are nearest the target).
1a. Steps and scatter. A crossing narrower than `JUMP_SHARE` of the range, or narrower than
   `SCATTER_SHARE` and steeper than `STEP_EXPONENT`, is a step of the knee peak, not a slope
   (the simulated knee peak of the dynamic plans steps by 5-15 % from one 0.1 mm of stroke to
   the next: docs/method.md, "Calibration to the knee target"). From the first step on, or
   once neighbouring successes fall by more than twice the tolerance as x rises (no
   monotonic trend does), the values are sampled around the crossing of the trend (a power
   law fitted by least squares to the successes within a factor 2 of the target): first a
   nudge of at most `JUMP_SHARE` of the range from the success nearest the target (inside
   its continuous segment), then a grid `HOP_SHARE` of the range apart, nearest first, until
   one is within tolerance (`Stop.REACHED`), the budget is spent (`Stop.BUDGET`) or the
   window of five `SCATTER_SHARE` is (`Stop.JUMP`); `SearchOutcome.steps` lists the steps.
2. A failed evaluation (no plan, no jump, a plan over a limit) bounds the search on its side:
   the next value is half-way between it and the nearest success. When the two are closer
   than `MIN_STEP_SHARE` of the bracket, the limit binds (`Stop.LIMIT`), unless a success
   above the target lies past the failures: the failures are then a window, and the search
   goes on between the window's far edge and that success (half-way, until they too are
   closer than `MIN_STEP_SHARE`).
3. Plateau (`Stop.PLATEAU`): the three largest successful values below the target, whose knee
   peak rises between each two less than `PLATEAU_ELASTICITY` times as fast (relative) as the
   parameter, or falls. After the first such flat pair, the next value is the bracket's end
   (half-way to the nearest failure beyond, if any), so that a knee peak that is flat and then
   jumps is not taken for a plateau; two above the target that fall so little are followed
   by the low end the same way.
4. The bracket end reached below the target (above it at the low end): `Stop.BRACKET`.
5. `budget` evaluations spent: `Stop.BUDGET`.

The search is pure (any ``evaluate(x) -> Probe``), so it is tested on synthetic functions;
`jumpgen.experiments.calibrate_dynamic` runs it on plan + simulate.
"""

from __future__ import annotations

import enum
import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass, field

FIRST_EXPONENT = 3.0
"""Exponent ``p`` of ``knee ∝ x^p`` assumed for the first step (one evaluation only)."""
MAX_EXPONENT = 12.0
"""Largest exponent a step believes (a steeper secant is clipped to it)."""
MIN_STEP_SHARE = 0.01
"""Failed and successful evaluations closer than this share of the search range end it."""
JUMP_SHARE = 0.002
"""Two evaluations across the target closer than this share of the range end the search: the
knee peak jumps (0.11 mm of stroke on the default bracket; a power law of exponent 8 still
has a window 0.19 mm wide within 2 % of the target at 37 mm)."""
STEP_EXPONENT = 24.0
"""A crossing steeper than this (``d ln knee / d ln x``, twice `MAX_EXPONENT`) and narrower
than `SCATTER_SHARE` of the range is a step of the knee peak, not a slope."""
SCATTER_SHARE = 0.01
"""Width (share of the range) below which a steep crossing is a step (0.55 mm of stroke on the
default bracket); five times it is the window sampled around the trend's crossing."""
HOP_SHARE = 0.004
"""Where the knee peak steps, the values sampled are this share of the range apart (0.22 mm
of stroke on the default bracket: about one contact event's segment of the simulated knee
peak)."""
PLATEAU_ELASTICITY = 0.25
"""``d ln(knee) / d ln(x)`` below which two evaluations under the target are a plateau."""


class Stop(enum.StrEnum):
    """Why the search stopped (``calibration.stop`` in summary.json)."""

    REACHED = "reached"
    PLATEAU = "plateau"
    LIMIT = "limit"
    BRACKET = "bracket"
    BUDGET = "budget"
    JUMP = "jump"
    NO_SUCCESS = "no_success"


@dataclass(frozen=True)
class Probe:
    """One evaluation as the search sees it.

    Attributes:
        value: The parameter value.
        knee_w: Knee peak [W] (NaN when the evaluation failed).
        failure: Why it failed, empty when it succeeded.
    """

    value: float
    knee_w: float
    failure: str = ""

    @property
    def ok(self) -> bool:
        """Whether the evaluation succeeded with a finite knee peak."""
        return not self.failure and math.isfinite(self.knee_w) and self.knee_w > 0.0


@dataclass(frozen=True)
class SearchOutcome:
    """Where the search stopped.

    Attributes:
        stop: Why it stopped.
        chosen: The evaluation kept: within tolerance (`Stop.REACHED`), else the successful
            one closest to the target (the highest feasible knee peak below it); None when
            none succeeded.
        probes: Every evaluation, in the order made.
        bound: The failed evaluation that bounded the search at `Stop.LIMIT` (None otherwise).
        steps: The neighbouring evaluations across the target taken for steps of the knee
            peak (`_is_step`), in value order: where the knee peak scatters, the values
            after the first step were sampled around its trend's crossing.
    """

    stop: Stop
    chosen: Probe | None
    probes: tuple[Probe, ...]
    bound: Probe | None = None
    steps: tuple[tuple[Probe, Probe], ...] = ()


@dataclass
class _State:
    target: float
    tol_w: float
    lo: float
    hi: float
    probes: list[Probe]
    sides: list[str] = field(default_factory=list)
    weight: dict[float, float] = field(default_factory=dict)

    def good(self) -> list[Probe]:
        return sorted((p for p in self.probes if p.ok), key=lambda p: p.value)

    def below(self) -> Probe | None:
        under = [p for p in self.good() if p.knee_w < self.target]
        return under[-1] if under else None

    def above(self) -> Probe | None:
        over = [p for p in self.good() if p.knee_w > self.target]
        return over[0] if over else None

    def failed_between(self, a: float, b: float) -> list[Probe]:
        return sorted(
            (p for p in self.probes if not p.ok and a < p.value < b), key=lambda p: p.value
        )

    def tried(self, x: float) -> bool:
        step = MIN_STEP_SHARE * (self.hi - self.lo)
        return any(abs(p.value - x) < 0.5 * step for p in self.probes)

    def closest(self) -> Probe | None:
        good = self.good()
        return min(good, key=lambda p: abs(p.knee_w - self.target)) if good else None


def _exponent(a: Probe, b: Probe) -> float | None:
    """``d ln(knee) / d ln(x)`` between two successes (None when they coincide)."""
    if a.value <= 0.0 or b.value <= 0.0 or a.value == b.value:
        return None
    return math.log(b.knee_w / a.knee_w) / math.log(b.value / a.value)


def _power_step(near: Probe, exponent: float, target: float) -> float:
    """The value where ``knee ∝ x^p`` through `near` reaches `target`."""
    p = min(max(exponent, 1.0 / MAX_EXPONENT), MAX_EXPONENT)
    return float(near.value * (target / near.knee_w) ** (1.0 / p))


def _illinois(s: _State, a: Probe, b: Probe) -> float:
    """The Illinois step between `a` and `b`: a secant of ``log(knee/target)`` in ``log x``.

    An end kept twice in a row counts half each further time, so a step of the knee peak is
    closed in about as fast as by bisection, and a smooth one superlinearly.
    """
    last = s.probes[-1]
    if last.ok and last.value in (a.value, b.value):
        side = "a" if last.value == a.value else "b"
        s.sides.append(side)
        if len(s.sides) >= 2 and s.sides[-2] == side:  # the other end was kept twice
            kept = b if side == "a" else a
            s.weight[kept.value] = 0.5 * s.weight.get(kept.value, 1.0)
    fa = math.log(a.knee_w / s.target) * s.weight.get(a.value, 1.0)
    fb = math.log(b.knee_w / s.target) * s.weight.get(b.value, 1.0)
    xa, xb = math.log(a.value), math.log(b.value)
    x = math.exp(xa - fa * (xb - xa) / (fb - fa))
    w = b.value - a.value
    return min(max(x, a.value + 1e-3 * w), b.value - 1e-3 * w)


def _crossings(s: _State) -> list[tuple[Probe, Probe]]:
    """Neighbouring successes (in value order, no failure between) across the target."""
    return [
        (a, b)
        for a, b in itertools.pairwise(s.good())
        if (a.knee_w - s.target) * (b.knee_w - s.target) < 0.0
        and not s.failed_between(a.value, b.value)
    ]


def _is_step(s: _State, a: Probe, b: Probe) -> bool:
    """Whether a crossing is a step of the knee peak rather than a slope to close in on.

    Narrower than `JUMP_SHARE` of the range, or narrower than `SCATTER_SHARE` of it and
    steeper than `STEP_EXPONENT` (no smooth knee peak rises so fast).
    """
    width = b.value - a.value
    if width <= JUMP_SHARE * (s.hi - s.lo) * (1.0 + 1e-9):
        return True
    e = _exponent(a, b)
    return width <= SCATTER_SHARE * (s.hi - s.lo) and e is not None and abs(e) > STEP_EXPONENT


def _falls(s: _State) -> bool:
    """Whether neighbouring successes fall by more than twice the tolerance as x rises.

    Where the target is crossed, such a fall is the knee peak's scatter, not its trend.
    """
    return any(b.knee_w < a.knee_w - 2.0 * s.tol_w for a, b in itertools.pairwise(s.good()))


def _miss(s: _State, a: Probe, b: Probe) -> float:
    """How far a crossing's ends are from the target (the larger ``|ln(knee / target)|``)."""
    return max(abs(math.log(a.knee_w / s.target)), abs(math.log(b.knee_w / s.target)))


def _trend(s: _State, near: float) -> tuple[float, float]:
    """``(root, p)`` of ``ln knee = c + p ln x`` fitted to the successes near the target.

    The successes within a factor 2 of the target (least squares); the root, where the fit
    meets the target, is kept within five `SCATTER_SHARE` of the range of `near`; ``(near,
    0)`` when they do not rise with x.
    """
    window = 5.0 * SCATTER_SHARE * (s.hi - s.lo)
    pts = [p for p in s.good() if abs(math.log(p.knee_w / s.target)) < math.log(2.0)]
    if len({p.value for p in pts}) < 2:
        return near, 0.0
    lx = [math.log(p.value) for p in pts]
    ly = [math.log(p.knee_w) for p in pts]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    sxx = sum((v - mx) ** 2 for v in lx)
    slope = sum((u - mx) * (v - my) for u, v in zip(lx, ly, strict=True)) / sxx
    if slope <= 0.0:
        return near, 0.0
    # clamped in the log domain: a nearly flat fit puts the root out of float range
    log_root = mx + (math.log(s.target) - my) / slope
    lo, hi = math.log(max(near - window, 1e-300)), math.log(near + window)
    return math.exp(min(max(log_root, lo), hi)), slope


def _nudge(s: _State, slope: float) -> float | None:
    """A short step from the success nearest the target toward it, inside its segment.

    Between its steps the knee peak is continuous and follows the trend: from the success
    within twice the tolerance of the target, the value where ``knee ∝ x^p`` through it (``p``
    of the trend) meets the target, at most `JUMP_SHARE` of the range away (less than the
    segments between steps); None when that was tried or there is no such success.
    """
    best = s.closest()
    if best is None or slope <= 0.0 or abs(best.knee_w - s.target) > 2.0 * s.tol_w:
        return None
    limit = JUMP_SHARE * (s.hi - s.lo)
    x = _power_step(best, slope, s.target)
    x = min(max(x, best.value - limit), best.value + limit)
    if not s.lo <= x <= s.hi or any(abs(p.value - x) < 0.25 * limit for p in s.probes):
        return None
    return x


def _scatter_sample(s: _State, steps: list[tuple[Probe, Probe]]) -> float | None:
    """The next value where the knee peak scatters: near its trend's crossing, a hop apart.

    First a nudge (`_nudge`); then the grid ``root + k · HOP_SHARE · range`` (k = 0, 1, −1, 2,
    −2, …) around the crossing of the trend (`_trend`), skipping values within half a hop of
    an evaluation; None when the window (five `SCATTER_SHARE` of the range around the
    crossing nearest the target) is spent.
    """
    a, b = min(steps, key=lambda ab: _miss(s, *ab))
    centre = 0.5 * (a.value + b.value)
    root, slope = _trend(s, centre)
    hop = HOP_SHARE * (s.hi - s.lo)
    window = 5.0 * SCATTER_SHARE * (s.hi - s.lo)
    nudge = _nudge(s, slope)
    if nudge is not None:
        return nudge
    for k in range(int(2 * window / hop) + 2):
        x = root + hop * ((k + 1) // 2) * (1 if k % 2 else -1)
        if not s.lo <= x <= s.hi or abs(x - centre) > window:
            continue
        if not any(abs(p.value - x) < 0.5 * hop for p in s.probes):
            return x
    return None


def _next_value(s: _State) -> float | Stop:
    """The next value to evaluate, or why the search stops."""
    below, above = s.below(), s.above()
    step = MIN_STEP_SHARE * (s.hi - s.lo)
    crossings = _crossings(s)
    if crossings and below is not None and above is not None:
        # a knee peak that is not monotonic in x crosses the target more than once; one
        # that steps across it (the simulated take-off's instant moves by a contact event)
        # is looked past, beside the step, for a crossing where it is continuous
        steps = [ab for ab in crossings if _is_step(s, *ab)]
        if not steps and not _falls(s):
            return _illinois(s, *min(crossings, key=lambda ab: _miss(s, *ab)))
        x = _scatter_sample(s, steps or crossings)
        return Stop.JUMP if x is None else x
    if below is not None and above is not None:
        a, b = sorted((below, above), key=lambda p: p.value)
        failed = s.failed_between(a.value, b.value)
        if not failed:
            if b.value - a.value <= JUMP_SHARE * (s.hi - s.lo) * (1.0 + 1e-9):
                return Stop.JUMP
            return _illinois(s, a, b)
        # the failures split the bracket: close in on the success nearest to one from its side
        f = failed[0] if a is below else failed[-1]
        if abs(f.value - below.value) >= step:
            return 0.5 * (f.value + below.value)
        # closed there; the success above the target lies past the failures' window: the
        # crossing may lie between the window and it
        g = failed[-1] if a is below else failed[0]
        if abs(above.value - g.value) < step:
            return Stop.LIMIT
        return 0.5 * (g.value + above.value)
    if below is None and above is None:
        return _untried_grid_point(s)
    rising = below is not None
    near = below if below is not None else above
    assert near is not None
    good = s.good()
    same_side = [p for p in good if (p.knee_w < s.target) == rising]
    exponent = FIRST_EXPONENT
    flat = False
    if len(same_side) >= 2:
        pair = same_side[-2:] if rising else same_side[:2]
        e = _exponent(*pair)
        flat = e is not None and e < PLATEAU_ELASTICITY
        if flat and rising and len(same_side) >= 3:
            before = _exponent(*same_side[-3:-1])
            if before is not None and before < PLATEAU_ELASTICITY:
                return Stop.PLATEAU  # flat twice: confirmed
        if e is not None and e > 0.0:
            exponent = e
    end = s.hi if rising else s.lo
    if abs(near.value - end) < 0.5 * step:
        return Stop.BRACKET
    # flat so far: look at the far end at once (a failure beyond halves the way)
    x = end if flat else _power_step(near, exponent, s.target)
    x = min(x, s.hi) if rising else max(x, s.lo)
    beyond = [
        p
        for p in s.probes
        if not p.ok and ((p.value > near.value) if rising else (p.value < near.value))
    ]
    if beyond:
        f = min(beyond, key=lambda p: abs(p.value - near.value))
        if abs(f.value - near.value) <= step * (1.0 + 1e-9):
            return Stop.LIMIT
        if ((x >= f.value) if rising else (x <= f.value)) or s.tried(x):
            x = 0.5 * (near.value + f.value)
    if s.tried(x):
        if beyond:
            return Stop.LIMIT
        x = near.value + (step if rising else -step)
        x = min(max(x, s.lo), s.hi)
        if s.tried(x):
            return Stop.BRACKET
    return x


GRID_POINTS = 5
"""Points of the grid tried, nearest the start first, while no evaluation has succeeded."""


def _untried_grid_point(s: _State) -> float | Stop:
    start = s.probes[0].value
    grid = [s.lo + (s.hi - s.lo) * k / (GRID_POINTS - 1) for k in range(GRID_POINTS)]
    for x in sorted(grid, key=lambda g: abs(g - start)):
        if not s.tried(x):
            return x
    return Stop.NO_SUCCESS


def _bound(s: _State, chosen: Probe | None) -> Probe | None:
    """The failed evaluation nearest the chosen one on the target's side."""
    if chosen is None:
        return None
    rising = chosen.knee_w < s.target
    side = [
        p
        for p in s.probes
        if not p.ok and ((p.value > chosen.value) if rising else (p.value < chosen.value))
    ]
    return min(side, key=lambda p: abs(p.value - chosen.value)) if side else None


def search_knee(
    evaluate: Callable[[float], Probe],
    start: float,
    bracket: tuple[float, float],
    target_w: float,
    tol_w: float,
    budget: int,
) -> SearchOutcome:
    """Find a value whose knee peak is within `tol_w` of `target_w`, in `budget` evaluations.

    Args:
        evaluate: One evaluation at a parameter value (called at most `budget` times, never
            twice at one value).
        start: The first value (clipped into `bracket`).
        bracket: ``(lo, hi)``, the values allowed.
        target_w: The knee peak target [W].
        tol_w: The tolerance [W].
        budget: The most evaluations.

    Returns:
        Where and why the search stopped (module docstring).
    """
    lo, hi = (float(v) for v in bracket)
    s = _State(target_w, tol_w, lo, hi, [])
    x: float | Stop = min(max(float(start), lo), hi)
    while True:
        if isinstance(x, Stop):
            chosen = s.closest()
            stop = x if chosen is not None else Stop.NO_SUCCESS
            bound = _bound(s, chosen) if stop is Stop.LIMIT else None
            return SearchOutcome(stop, chosen, tuple(s.probes), bound, _steps(s))
        probe = evaluate(x)
        s.probes.append(probe)
        if probe.ok and abs(probe.knee_w - target_w) <= tol_w:
            return SearchOutcome(Stop.REACHED, probe, tuple(s.probes), steps=_steps(s))
        x = Stop.BUDGET if len(s.probes) >= budget else _next_value(s)


def _steps(s: _State) -> tuple[tuple[Probe, Probe], ...]:
    return tuple(ab for ab in _crossings(s) if _is_step(s, *ab))
