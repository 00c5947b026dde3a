"""Calibration of the dynamic method's scenarios to the knee target, on a budget.

The same parameter and target as the paper's method (`jumpgen.experiments.calibrate`:
``cfg.calibration.parameter``, ``knee_power_target_w``, ``tolerance``, ``bracket``), searched
by `jumpgen.experiments.knee_search.search_knee` in at most `MAX_SIMULATIONS` plan + simulate
evaluations. An evaluation counts as successful when the simulation jumps, the plan stays in
the joint ranges and velocity limits (``calibration.within_joint_limits_only``) and the plan
is feasible by its own checks (plan.json ``dynamics.feasible``): the dynamic plan is meant to
be feasible by construction, so a knee peak reached only by an infeasible plan is not one.
Each evaluation probes the jump alone (`run_scenario` with ``probe``: the plan up to its
touchdown, the simulation up to the jump's end); one within tolerance is planned with its
landing and simulated to its end (`complete_run`) and judged again, its landing's plan
included, and the run kept is always such a complete run.

Where the target is not reached, the run kept is the highest feasible knee peak, and the
record names the limit that binds (`binding_limit`): at a plateau, the joint torque at which
the COM task gave way (the plan's torque closest to the dynamic resolution's bound,
``dynamic.torque_share`` of the joint's limit, where its torque or braking rows are active);
at a failure, why the next larger value failed; at the bracket end, the bracket.
"""

from __future__ import annotations

import dataclasses
import itertools
import logging
import math

import numpy as np

from jumpgen.config import JumpgenConfig
from jumpgen.errors import CalibrationError, PlanError, WholeBodyError
from jumpgen.experiments.calibrate import Calibrated, joint_limit_failure, simulated_knee_w
from jumpgen.experiments.calibration_parameter import parameter_of
from jumpgen.experiments.knee_search import Probe, SearchOutcome, Stop, search_knee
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
from jumpgen.sim.run import jumping
from jumpgen.sim.settled import SettledStates

logger = logging.getLogger(__name__)

MAX_SIMULATIONS = 10
"""Plan + simulate evaluations a dynamic calibration may spend (issue 24: ≤ 10 each)."""
BINDING_SHARE = 0.99
"""A torque at this share of the resolution's bound or more counts as at the bound."""


def binding_torque(run: ScenarioRun) -> str:
    """The joint torque at which the dynamic plan's COM task gives way, as a sentence.

    Looks at the ground phase (the jump's start to take-off) where the resolution's torque or
    braking rows are active (trajectory extras ``limit_active``): the joint whose planned
    torque comes closest to its bound (``dynamic.torque_share`` × the actuator's limit).

    Returns:
        E.g. ``l_knee torque 90 % of its limit (the bound) at t = 1.790 s; COM task 5.0 mm
        off at 1.806 s; limits active 0.222 s``; empty when no row was active.
    """
    traj, dyn = run.planned.trajectory, run.planned.dynamics
    active = np.asarray(traj.extras.get("limit_active", np.zeros(len(traj.t), bool)), bool)
    ground = jumping(traj.phase) & (traj.t <= traj.takeoff_time_s)
    mask = active & ground
    res = traj.residuals
    shortfall = (
        f"COM task {res.com_max_m * 1e3:.1f} mm off at {res.com_max_time_s:.3f} s; "
        f"limits active {res.limits_active_s:.3f} s"
    )
    if not mask.any():
        return ""
    ratio = np.abs(dyn.joint_torques_nm[mask]) / run.planned.torque_limits_nm
    k, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    share = run.cfg.dynamic.torque_share
    at_bound = ratio[k, j] >= BINDING_SHARE * share
    where = "at the resolution's bound" if at_bound else "below the bound: braking rows active"
    t = float(traj.t[np.flatnonzero(mask)[k]])
    return (
        f"{traj.joint_names[j]} torque {ratio[k, j]:.0%} of its limit ({where}, bound "
        f"{share:.0%}) at t = {t:.3f} s; {shortfall}"
    )


def _failure(run: ScenarioRun, limits_only: bool) -> str:
    """Why a simulated evaluation does not count, empty when it does."""
    over = joint_limit_failure(run) if limits_only else ""
    if over:
        return over
    if not run.planned.feasibility.feasible:
        worst = run.planned.feasibility.violations
        kinds = sorted({v.kind.value for v in worst})
        return f"plan infeasible ({', '.join(kinds)})"
    if not run.sim.reached_apex:
        return f"{run.sim.status.value}: {run.sim.reason}"
    return ""


class _DynamicEvaluator:
    """Plan + simulate at one value; keeps every run (the search never asks twice)."""

    def __init__(
        self, robot: Robot, cfg: JumpgenConfig, scenario: Scenario, progress: ProgressFn | None
    ) -> None:
        self.robot, self.cfg, self.scenario, self.progress = robot, cfg, scenario, progress
        self.parameter = parameter_of(cfg)
        self.runs: dict[float, ScenarioRun] = {}
        self.count = 0
        self.settled = SettledStates()  # every value settles the same standing pose

    def __call__(self, x: float) -> Probe:
        """A probe of the jump at ``x``; within tolerance, the run with its landing."""
        self.count += 1
        cfg = self.parameter.apply(self.cfg, x)
        c = self.cfg.calibration
        target = c.knee_power_target_w
        try:
            run = run_scenario(self.robot, cfg, self.scenario, settled=self.settled, probe=True)
            knee, failure = simulated_knee_w(run), _failure(run, c.within_joint_limits_only)
            if not failure and abs(knee - target) <= c.tolerance * target:
                # the value kept: planned and simulated with its landing, judged again
                run = complete_run(self.robot, run, self.settled)
                knee, failure = simulated_knee_w(run), _failure(run, c.within_joint_limits_only)
        except (PlanError, WholeBodyError) as exc:
            self._step(x, "no plan")
            logger.debug("%s: %s = %g: %s", self.scenario.key, self.parameter.key, x, exc)
            return Probe(x, math.nan, f"no plan: {type(exc).__name__}: {exc}")
        self.runs[x] = run
        self._step(x, failure or run.sim.status.value, knee)
        return Probe(x, knee if not failure else math.nan, failure)

    def _step(self, x: float, outcome: str, knee_w: float = math.nan) -> None:
        notify(
            self.progress,
            CalibrationStep(
                self.scenario.key,
                self.count,
                self.parameter.key,
                self.parameter.unit,
                x,
                outcome,
                knee_w,
                self.cfg.calibration.knee_power_target_w,
            ),
        )


def _binding(
    outcome: SearchOutcome, run: ScenarioRun, bracket: tuple[float, float], target: float
) -> str:
    """The binding limit of a search that did not reach the target."""
    if outcome.stop is Stop.PLATEAU:
        return binding_torque(run) or "knee peak plateau (no torque or braking row active)"
    if outcome.stop is Stop.LIMIT and outcome.bound is not None:
        return f"at {outcome.bound.value:.5g}: {outcome.bound.failure}"
    if outcome.steps and outcome.stop in (Stop.JUMP, Stop.BUDGET):
        return "none found; " + _scatter(outcome)
    if outcome.stop is Stop.JUMP:
        return _jump(outcome, target)
    if outcome.stop is Stop.BUDGET:  # where the search was closing in
        gap = _jump(outcome, target, "rises", "the budget spent in between")
        pair = _narrowest_crossing(outcome, target)
        return gap if pair and _failed_between(outcome, *pair) else "none found; " + gap
    if outcome.stop is Stop.BRACKET:
        return f"the calibration bracket [{bracket[0]:g}, {bracket[1]:g}]"
    return ""


def _narrowest_crossing(outcome: SearchOutcome, target: float) -> tuple[Probe, Probe] | None:
    """The neighbouring successes across the target closest to each other (None: no crossing)."""
    good = sorted((p for p in outcome.probes if p.ok), key=lambda p: p.value)
    pairs = [
        (a, b)
        for a, b in itertools.pairwise(good)
        if (a.knee_w - target) * (b.knee_w - target) <= 0.0
    ]
    return min(pairs, key=lambda ab: ab[1].value - ab[0].value) if pairs else None


def _failed_between(outcome: SearchOutcome, a: Probe, b: Probe) -> list[Probe]:
    """The failed evaluations between two values, by value."""
    return sorted(
        (p for p in outcome.probes if not p.ok and a.value < p.value < b.value),
        key=lambda p: p.value,
    )


def _jump(
    outcome: SearchOutcome,
    target: float,
    verb: str = "jumps",
    why: str = "no value in between within the tolerance",
) -> str:
    """The narrowest pair of successes across the target, as a sentence."""
    pair = _narrowest_crossing(outcome, target)
    if pair is None:
        return f"the knee peak {verb} across the target (not bracketed)"
    a, b = pair
    failed = _failed_between(outcome, a, b)
    window = (
        f"; between them {len(failed)} values fail, {failed[0].value:.5g} to "
        f"{failed[-1].value:.5g} ({failed[0].failure})"
        if failed
        else ""
    )
    return (
        f"the knee peak {verb} from {a.knee_w:.0f} W at {a.value:.5g} to {b.knee_w:.0f} W at "
        f"{b.value:.5g} ({why}){window}"
    )


def _scatter(outcome: SearchOutcome) -> str:
    """The steps of a knee peak that scatters across the target, as a sentence."""
    steps = "; ".join(
        f"{a.knee_w:.0f} W at {a.value:.5g} to {b.knee_w:.0f} W at {b.value:.5g}"
        for a, b in outcome.steps
    )
    first = min(max(outcome.probes.index(a), outcome.probes.index(b)) for a, b in outcome.steps)
    sampled = len(outcome.probes) - 1 - first
    return (
        f"the knee peak scatters across the target, stepping between neighbouring values "
        f"({steps}); {sampled} values sampled around its trend's crossing after the first step"
    )


def _message(outcome: SearchOutcome, target_w: float, binding: str) -> str:
    chosen = outcome.chosen
    assert chosen is not None
    what = {
        Stop.PLATEAU: "the knee peak stops rising (plateau)",
        Stop.LIMIT: "a limit binds before the target",
        Stop.BRACKET: "the bracket ends before the target",
        Stop.BUDGET: f"{MAX_SIMULATIONS} simulations spent",
        Stop.JUMP: "the knee peak jumps across the target"
        + (", and scatters beside it" if outcome.steps else ""),
    }.get(outcome.stop, outcome.stop.value)
    highest = outcome.stop in (Stop.PLATEAU, Stop.LIMIT) or (
        outcome.stop is Stop.BRACKET and chosen.knee_w < target_w
    )
    kept = "the highest feasible" if highest else "the closest"
    text = (
        f"knee peak {target_w:g} W not reached: {what}; {kept} knee peak "
        f"{chosen.knee_w:.0f} W at {chosen.value:.5g}"
    )
    return text + (f" (binding: {binding})" if binding else "")


def calibrate_dynamic(
    robot: Robot, cfg: JumpgenConfig, scenario: Scenario, progress: ProgressFn | None = None
) -> Calibrated:
    """Calibrate one scenario of the dynamic method (module docstring).

    Args:
        robot: The robot.
        cfg: Configuration (``wholebody.method = "dynamic"``; ``cfg.calibration`` as for the
            paper's method).
        scenario: The scenario.
        progress: Called with a `CalibrationStep` per evaluation.

    Returns:
        The calibrated configuration, its run and the record (``stop``, ``binding_limit``).

    Raises:
        ConfigError: A bracket end is not an allowed value of the parameter.
        CalibrationError: No evaluation could be simulated at all.
    """
    c = cfg.calibration
    parameter = parameter_of(cfg)
    bracket = (float(c.bracket[0]), float(c.bracket[1]))
    for end in bracket:
        parameter.apply(cfg, end)  # ConfigError before any simulation
    ev = _DynamicEvaluator(robot, cfg, scenario, progress)
    target = c.knee_power_target_w
    outcome = search_knee(
        ev, parameter.value_in(cfg), bracket, target, c.tolerance * target, MAX_SIMULATIONS
    )
    if outcome.chosen is not None:  # with its landing (a run within tolerance has it)
        run = complete_run(robot, ev.runs[outcome.chosen.value], ev.settled)
        knee = simulated_knee_w(run)
    else:  # nothing counted: show the simulated run nearest the configured value
        if not ev.runs:
            failures = "; ".join(f"{p.value:.4g}: {p.failure}" for p in outcome.probes)
            raise CalibrationError(f"{scenario.key}: no value could be simulated ({failures})")
        start = parameter.value_in(cfg)
        x = min(ev.runs, key=lambda v: abs(v - start))
        run = complete_run(robot, ev.runs[x], ev.settled)
        knee = simulated_knee_w(run)
    reached = outcome.stop is Stop.REACHED
    binding = "" if reached else _binding(outcome, run, bracket, target)
    if outcome.chosen is None and outcome.probes:  # every value failed: the first one's why
        binding = (
            f"every value failed; at {outcome.probes[0].value:.5g}: {outcome.probes[0].failure}"
        )
    if reached:
        message = ""
    elif outcome.chosen is None:
        failures = "; ".join(f"{p.value:.4g}: {p.failure}" for p in outcome.probes)
        message = (
            f"knee peak {target:g} W not reached: no evaluation counted ({failures}); the "
            f"simulated run nearest the configured value is shown"
        )
    else:
        message = _message(outcome, target, binding)
    if message:
        logger.warning("%s: %s", scenario.key, message)
    elif outcome.steps:
        logger.info("%s: reached where %s", scenario.key, _scatter(outcome))
    value = float(parameter.value_in(run.cfg))
    record = CalibrationRecord(
        parameter.key,
        value,
        len(outcome.probes),
        knee,
        reached,
        message,
        stop=outcome.stop.value,
        binding_limit=binding,
    )
    run = dataclasses.replace(run, calibration=record)
    return Calibrated(run.cfg, run, record)
