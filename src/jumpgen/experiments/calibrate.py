"""Calibration of one motion parameter to the knee power target of §III.

The paper adjusts every scenario so that the maximum instantaneous knee output is about
400 W. Here the parameter named by ``cfg.calibration.parameter`` (the SLIP stroke amplitude, a
typed `CalibrationParameter` of `jumpgen.experiments.calibration_parameter`) is adjusted
until the *simulated* knee peak power (``metrics.peak_power_w["knee"]``, ground phase, larger
side) is within ``cfg.calibration.tolerance`` of
``cfg.calibration.knee_power_target_w``:

1. From the configured value (clipped into the bracket ``cfg.calibration.bracket``): it is
   evaluated, then the bracket end on the other side of the target (or, where that end fails,
   the first of `INWARD_STEPS` points toward the configured value that succeeds). A sign change
   between the two is refined with `scipy.optimize.brentq` (below); a knee peak that rises
   smoothly with the stroke is so calibrated in a handful of simulations.
2. Otherwise the bracket is scanned on a coarse grid from the low end (the first value within
   tolerance ends the search), reusing every evaluation already made. Values whose plan fails
   (`PlanError`, `WholeBodyError`: e.g. no take-off at a small amplitude, a leg that unloads
   while still sinking at a large one) or whose simulation does not end in ``jumped`` count
   as failed evaluations and are skipped.
3. Each sub-bracket where knee peak minus target changes sign between two successful
   neighbours (smallest jump of the knee peak first) is refined with `scipy.optimize.brentq`;
   the search stops as soon as an evaluation is within tolerance. A failed evaluation inside a
   sub-bracket triggers one finer scan of that sub-bracket. With
   ``cfg.calibration.within_joint_limits_only`` (default), a value whose plan leaves a joint
   range or exceeds a joint velocity limit also counts as failed: a knee peak reached only by
   a plan the robot cannot execute (e.g. the knee straightening at 50 rad/s into the
   straight-knee singularity just before take-off) is not a calibration. This checks the
   joint limits only, not the plan's dynamics verdict (plan.json ``dynamics.feasible``:
   torques, centre of pressure, friction, flight power), which the summary reports. A
   sub-bracket that refines to a discontinuity (root outside the tolerance) is given up for
   the next one.
4. No sign change, or none that refines to a value within tolerance, raise `CalibrationError`.

Every scenario is calibrated on its own knee peak, including Add Swing: its plan is the No
Swing plan with the arm swing added, so its knee peak differs from No Swing's at the same
amplitude and its amplitude is searched separately (as the paper adjusts "each movement").
Evaluations are cached by value. Each is a probe of the jump alone (`run_scenario` with
``probe``: with the landing simulated, the plan up to its touchdown and the simulation up to
the jump's end, the full run's own first samples and rows); an evaluation within tolerance,
and the closest one kept where none is, is completed with its landing (`complete_run`) and
judged again on that run, which is the one returned.
"""

from __future__ import annotations

import dataclasses
import itertools
import logging
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from jumpgen.config import JumpgenConfig
from jumpgen.errors import CalibrationError, PlanError, WholeBodyError
from jumpgen.experiments.calibration_parameter import CalibrationParameter, parameter_of
from jumpgen.experiments.scenario_run import (
    CalibrationRecord,
    CalibrationStep,
    ProgressFn,
    ScenarioRun,
    complete_run,
    notify,
    run_scenario,
)
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.sim.settled import SettledStates

logger = logging.getLogger(__name__)

SCAN_POINTS = 9
"""Grid points of the coarse scan of the bracket (and of a refining scan)."""
INWARD_STEPS = 3
"""Points tried between a failing bracket end and the configured value (step 1)."""
XTOL_REL = 1e-4
"""Absolute brentq tolerance on the parameter, as a share of the bracket width."""


@dataclass(frozen=True)
class Calibrated:
    """A calibrated scenario.

    Attributes:
        cfg: The configuration with the calibrated parameter value.
        run: The plan and simulation at that value (``run.calibration`` is `record`).
        record: Parameter, value, evaluations spent and the knee peak reached.
    """

    cfg: JumpgenConfig
    run: ScenarioRun
    record: CalibrationRecord


@dataclass(frozen=True)
class _Evaluation:
    value: float
    run: ScenarioRun | None
    knee_w: float
    failure: str

    @property
    def ok(self) -> bool:
        return self.run is not None and math.isfinite(self.knee_w)


class _Found(Exception):  # noqa: N818 - control flow, not an error
    def __init__(self, ev: _Evaluation) -> None:
        self.ev = ev


class _Failed(Exception):  # noqa: N818 - control flow, not an error
    def __init__(self, ev: _Evaluation) -> None:
        self.ev = ev


class _Evaluator:
    """Plan + simulate at one parameter value, cached by value."""

    def __init__(
        self, robot: Robot, cfg: JumpgenConfig, scenario: Scenario, progress: ProgressFn | None
    ) -> None:
        self.robot = robot
        self.cfg = cfg
        self.scenario = scenario
        self.progress = progress
        self.parameter: CalibrationParameter = parameter_of(cfg)
        self.key = self.parameter.key
        self.target = cfg.calibration.knee_power_target_w
        self.tol_w = cfg.calibration.tolerance * self.target
        self.cache: dict[float, _Evaluation] = {}
        self.settled = SettledStates()  # every value settles the same standing pose

    def __call__(self, x: float) -> _Evaluation:
        x = float(x)
        if x not in self.cache:
            self.cache[x] = self._evaluate(x)
        return self.cache[x]

    def _step(self, x: float, outcome: str, knee_w: float = math.nan) -> None:
        """Report one evaluation (the cache does not hold it yet: it is number len + 1)."""
        notify(
            self.progress,
            CalibrationStep(
                self.scenario.key,
                len(self.cache) + 1,
                self.key,
                self.parameter.unit,
                x,
                outcome,
                knee_w,
                self.target,
            ),
        )

    def _evaluate(self, x: float) -> _Evaluation:
        """A probe of the jump at ``x``; within tolerance, the run with its landing."""
        cfg = self.parameter.apply(self.cfg, x)
        try:
            run = run_scenario(self.robot, cfg, self.scenario, settled=self.settled, probe=True)
            ev = self._judged(x, run)
            if self.meets(ev):  # the value kept: planned and simulated with its landing
                ev = self._judged(x, complete_run(self.robot, run, self.settled))
        except (PlanError, WholeBodyError) as exc:
            self._step(x, "no plan")
            logger.debug("%s: %s = %g: %s", self.scenario.key, self.key, x, exc)
            return _Evaluation(x, None, math.nan, f"{type(exc).__name__}: {exc}")
        if ev.run is None:
            self._step(x, ev.failure)
        else:
            self._step(x, ev.run.sim.status.value, simulated_knee_w(ev.run))
        return ev

    def _judged(self, x: float, run: ScenarioRun) -> _Evaluation:
        """Whether the run at ``x`` counts, and its knee peak."""
        limits_only = self.cfg.calibration.within_joint_limits_only
        infeasible = joint_limit_failure(run) if limits_only else ""
        if infeasible:
            return _Evaluation(x, None, math.nan, infeasible)
        if not run.sim.reached_apex:
            return _Evaluation(x, run, math.nan, f"{run.sim.status.value}: {run.sim.reason}")
        return _Evaluation(x, run, simulated_knee_w(run), "")

    def meets(self, ev: _Evaluation) -> bool:
        """Whether a successful evaluation is within tolerance of the target."""
        return ev.ok and abs(ev.knee_w - self.target) <= self.tol_w

    def residual(self, x: float) -> float:
        """Knee peak minus target; raises `_Found` within tolerance, `_Failed` on failure."""
        ev = self(x)
        if not ev.ok:
            raise _Failed(ev)
        f = ev.knee_w - self.target
        if abs(f) <= self.tol_w:
            raise _Found(ev)
        return f


def calibrate(
    robot: Robot, cfg: JumpgenConfig, scenario: Scenario, progress: ProgressFn | None = None
) -> Calibrated:
    """Adjust ``cfg.calibration.parameter`` until the simulated knee peak meets the target.

    Args:
        robot: The robot.
        cfg: Configuration; ``cfg.calibration`` holds the target, tolerance, parameter,
            bracket and iteration limit.
        scenario: The scenario to calibrate.
        progress: Called with a `CalibrationStep` per plan + simulate evaluation (its
            ``iteration`` counts 1, 2, ... up to the record's ``iterations``).

    Returns:
        The calibrated configuration, its run and the calibration record.

    Raises:
        ConfigError: A bracket end is not an allowed value of the parameter.
        CalibrationError: The target is not reached in the bracket (the message names the
            scenario, the parameter, the range and the knee peaks found).
    """
    p = cfg.calibration
    parameter = parameter_of(cfg)
    lo, hi = (float(v) for v in p.bracket)
    for end in (lo, hi):
        parameter.apply(cfg, end)  # ConfigError before any simulation
    ev_of = _Evaluator(robot, cfg, scenario, progress)
    message = ""
    try:
        found = _anchored(ev_of, lo, hi) or _search(ev_of, lo, hi, depth=0)
    except CalibrationError as exc:
        closest = _closest(ev_of)
        if p.if_unreached == "error":
            raise
        if closest is not None:
            message = f"{exc}; using the closest value {closest.value:.5g}"
        else:
            closest = _nearest_simulated(ev_of)
            if closest is None:
                raise
            assert closest.run is not None
            message = (
                f"{exc}; no evaluation jumped, so the run at {closest.value:.5g} (the simulated "
                f"value nearest the configured one) is shown: {closest.run.sim.status.value}"
            )
        logger.warning("%s", message)
        found = closest
    assert found.run is not None  # simulated evaluations only
    kept = complete_run(robot, found.run, ev_of.settled)  # the closest: with its landing
    knee = found.knee_w if math.isnan(found.knee_w) else simulated_knee_w(kept)
    record = CalibrationRecord(
        parameter.key, found.value, len(ev_of.cache), knee, not message, message
    )
    run = dataclasses.replace(kept, calibration=record)
    logger.info(
        "%s: calibrated %s = %.5g (knee %.1f W, %d evaluations)",
        scenario.key,
        parameter.key,
        found.value,
        found.knee_w,
        record.iterations,
    )
    return Calibrated(run.cfg, run, record)


def simulated_knee_w(run: ScenarioRun) -> float:
    """The simulated knee peak power of a run [W] (NaN: none measured)."""
    return float(run.sim.metrics.peak_power_w.get("knee", math.nan))


OVER_JOINT_LIMITS = "plan outside the joint limits"
"""How an evaluation skipped by ``calibration.within_joint_limits_only`` begins its reason."""


def joint_limit_failure(run: ScenarioRun) -> str:
    """Why the plan of ``run`` breaks a joint range or velocity limit, "" when it does not."""
    res = run.planned.trajectory.residuals
    if res.joint_limit_violations:
        v = res.joint_limit_violations[0]
        return f"{OVER_JOINT_LIMITS}: {v.joint} leaves its range at t = {v.time_s:.3f} s"
    if res.joint_speed_violations:
        w = max(res.joint_speed_violations, key=lambda w: w.rate_rad_s / w.limit_rad_s)
        return (
            f"{OVER_JOINT_LIMITS}: {w.joint} at {w.rate_rad_s:.1f} rad/s "
            f"(limit {w.limit_rad_s:.1f} rad/s) at t = {w.time_s:.3f} s"
        )
    return ""


def _closest(ev_of: _Evaluator) -> _Evaluation | None:
    """The successful evaluation whose knee peak is closest to the target, if any."""
    good = [e for e in ev_of.cache.values() if e.ok]
    return min(good, key=lambda e: abs(e.knee_w - ev_of.target)) if good else None


def _nearest_simulated(ev_of: _Evaluator) -> _Evaluation | None:
    """The simulated evaluation (fell, diverged, no flight) nearest the configured value.

    When no value jumps, the scenario is still a result: this run is written and shown.
    """
    configured = ev_of.parameter.value_in(ev_of.cfg)
    simulated = [e for e in ev_of.cache.values() if e.run is not None]
    return min(simulated, key=lambda e: abs(e.value - configured)) if simulated else None


def _anchored(ev_of: _Evaluator, lo: float, hi: float) -> _Evaluation | None:
    """Brentq between the configured value and the bracket end across the target (step 1).

    Returns:
        An evaluation within tolerance, or None when this start does not find one (the scan
        of `_search` follows, with every evaluation made here cached).
    """
    start = ev_of(min(max(ev_of.parameter.value_in(ev_of.cfg), lo), hi))
    if ev_of.meets(start):
        return start
    if not start.ok:
        return None
    end = hi if start.knee_w < ev_of.target else lo
    for k in range(INWARD_STEPS + 1):
        x = end + (start.value - end) * k / (INWARD_STEPS + 1)
        if x == start.value:
            return None
        other = ev_of(x)
        if ev_of.meets(other):
            return other
        if other.ok:
            if (other.knee_w - ev_of.target) * (start.knee_w - ev_of.target) >= 0:
                return None  # the target is not between them: the scan decides
            a, b = sorted((start, other), key=lambda e: e.value)
            return _refine(ev_of, a, b, depth=1)  # depth 1: no scan inside, `_search` follows
    return None


def _search(ev_of: _Evaluator, lo: float, hi: float, depth: int) -> _Evaluation:
    """Scan [lo, hi], then refine sign changes with brentq until one meets the tolerance.

    Sign changes are tried smallest knee-peak jump first (a jump of thousands of watts
    between neighbours is more likely a discontinuity of the plan than a crossing).

    Raises:
        CalibrationError: No sign change, or none refines to a value within tolerance.
    """
    good: list[_Evaluation] = []
    for x in np.linspace(lo, hi, SCAN_POINTS):
        ev = ev_of(x)
        if ev_of.meets(ev):
            return ev  # the first scan point within tolerance ends the search
        if ev.ok:
            good.append(ev)
    pairs = _sign_changes(good, ev_of.target)
    c = ev_of.cfg.calibration
    if not pairs:
        raise CalibrationError(_unreached_message(ev_of, *c.bracket, "no sign change"))
    for a, b in pairs:
        refined = _refine(ev_of, a, b, depth)
        if refined is not None:
            return refined
    spans = ", ".join(f"[{a.value:.5g}, {b.value:.5g}]" for a, b in pairs)
    raise CalibrationError(
        _unreached_message(
            ev_of, *c.bracket, f"the sign changes in {spans} refine to no value within tolerance"
        )
    )


def _refine(ev_of: _Evaluator, a: _Evaluation, b: _Evaluation, depth: int) -> _Evaluation | None:
    """Brentq on [a, b]; a failed evaluation inside triggers one finer scan of [a, b]."""
    c = ev_of.cfg.calibration
    try:
        root = brentq(
            ev_of.residual,
            a.value,
            b.value,
            xtol=XTOL_REL * (c.bracket[1] - c.bracket[0]),
            maxiter=c.max_iterations,
        )
    except _Found as hit:
        return hit.ev
    except _Failed:
        if depth >= 1:
            return None
        try:
            return _search(ev_of, a.value, b.value, depth + 1)
        except CalibrationError:
            return None
    except RuntimeError as exc:  # brentq did not converge within maxiter
        logger.info("%s: brentq on [%g, %g]: %s", ev_of.scenario.key, a.value, b.value, exc)
        return None
    ev = ev_of(float(root))
    return ev if ev.ok and ev_of.meets(ev) else None


def _sign_changes(good: list[_Evaluation], target: float) -> list[tuple[_Evaluation, _Evaluation]]:
    pairs = [
        (a, b) for a, b in itertools.pairwise(good) if (a.knee_w - target) * (b.knee_w - target) < 0
    ]
    return sorted(pairs, key=lambda p: abs(p[1].knee_w - p[0].knee_w))


def _unreached_message(ev_of: _Evaluator, lo: float, hi: float, why: str) -> str:
    """One line: scenario, target, parameter and range, knee peaks found, failed values."""
    unit = ev_of.parameter.unit
    evs = sorted(ev_of.cache.values(), key=lambda e: e.value)
    knees = [e.knee_w for e in evs if e.ok]
    over = OVER_JOINT_LIMITS
    failed = [f"{e.value:.4g}" for e in evs if not e.ok and not e.failure.startswith(over)]
    infeasible = [f"{e.value:.4g}" for e in evs if e.failure.startswith(over)]
    peaks = (
        f"simulated knee peaks {min(knees):.0f}-{max(knees):.0f} W" if knees else "no value jumped"
    )
    notes = [f"no jump at {', '.join(failed)} {unit}"] if failed else []
    if infeasible:
        notes.append(f"plans over the joint limits at {', '.join(infeasible)} {unit}")
    extra = f" ({'; '.join(notes)})" if notes else ""
    return (
        f"{ev_of.scenario.key}: knee peak power {ev_of.target:g} W not reachable with "
        f"{ev_of.key} in [{lo:g}, {hi:g}] {unit}: {peaks}{extra}; {why}"
    )
