"""One scenario end to end with physics: plan, simulate, summarise, write its folder."""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from jumpgen.config import JumpgenConfig, plans_landing
from jumpgen.experiments.pipeline import PlannedJump, plan_jump
from jumpgen.experiments.save import plan_outcome, write_plan
from jumpgen.planning.phase_plan import Pause
from jumpgen.planning.scenarios import Scenario
from jumpgen.results import SIM_CSV, write_csv
from jumpgen.robot import Robot
from jumpgen.sim import SimResult, simulate
from jumpgen.sim.run import jumping
from jumpgen.sim.settled import SettledStates
from jumpgen.sim.tracking import PlannedMotion, Tracking, tracking

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class CalibrationStep:
    """One plan + simulate evaluation of a calibration, as it is reported.

    Attributes:
        scenario: The scenario key.
        iteration: 1 for the first evaluation, counting every value tried.
        parameter: The dotted key adjusted, e.g. ``slip.stroke_amplitude_m``.
        unit: Its unit, e.g. ``m``.
        value: The value tried.
        outcome: The simulation status (``jumped``, ``fell``, ...), ``no plan``, or why the
            plan was skipped (``outside the joint limits: ...``).
        knee_peak_w: Simulated knee peak power [W] (NaN: not simulated).
        target_w: The knee power target [W].
    """

    scenario: str
    iteration: int
    parameter: str
    unit: str
    value: float
    outcome: str
    knee_peak_w: float
    target_w: float

    def __str__(self) -> str:
        knee = "" if math.isnan(self.knee_peak_w) else f", knee {self.knee_peak_w:.0f} W"
        return (
            f"{self.scenario}: run {self.iteration}: {self.parameter} = {self.value:.5g} "
            f"{self.unit}: {self.outcome}{knee} (target {self.target_w:.0f} W)"
        )


ProgressEvent = str | CalibrationStep
"""What a progress callback receives: a short line, or a calibration step."""
ProgressFn = Callable[[ProgressEvent], None]
"""Progress callback: receives one event per step (drawn by the command layer)."""


@dataclass(frozen=True)
class CalibrationRecord:
    """How a scenario was calibrated to the knee power target.

    Attributes:
        parameter: Dotted configuration key that was adjusted, e.g. ``slip.stroke_amplitude_m``.
        value: The value found.
        iterations: Number of plan + simulate evaluations spent (scan and root finding).
        knee_peak_w: Simulated knee peak power at `value` [W].
        reached: Whether the knee peak is within the tolerance of the target; when not
            (``calibration.if_unreached = "closest"``), `value` is the closest one tried.
        message: Why the target was not reached (empty when it was).
        stop: Why the search stopped (the dynamic method's search,
            `jumpgen.experiments.knee_search.Stop`; empty for the paper's method).
        binding_limit: Where the target was not reached: the limit that binds (the joint
            torque at which the COM task gave way, the failure of the next larger value, the
            bracket end); empty when reached or not known.
    """

    parameter: str
    value: float
    iterations: int
    knee_peak_w: float
    reached: bool = True
    message: str = ""
    stop: str = ""
    binding_limit: str = ""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (the ``calibration`` entry of summary.json)."""
        return {
            "parameter": self.parameter,
            "value": self.value,
            "iterations": self.iterations,
            "knee_peak_w": self.knee_peak_w,
            "reached": self.reached,
            "message": self.message,
            "stop": self.stop,
            "binding_limit": self.binding_limit,
        }


@dataclass(frozen=True)
class ScenarioRun:
    """One planned and simulated scenario.

    Attributes:
        scenario: The scenario.
        cfg: The configuration used (after calibration, when calibrated).
        planned: The plan (references and joint trajectory).
        sim: The MuJoCo verification of the plan.
        calibration: How `cfg` was calibrated, None when it was used as given.
        probe: A calibration's probe (`run_scenario` with ``probe``): the plan without its
            landing, the simulation stopped where the jump's measurements end; `complete_run`
            makes it the run with the landing.
    """

    scenario: Scenario
    cfg: JumpgenConfig
    planned: PlannedJump
    sim: SimResult
    calibration: CalibrationRecord | None = None
    probe: bool = False


def notify(progress: ProgressFn | None, message: ProgressEvent) -> None:
    """Log `message` and pass it to `progress` when given."""
    logger.info("%s", message)
    if progress is not None:
        progress(message)


def run_scenario(
    robot: Robot,
    cfg: JumpgenConfig,
    scenario: Scenario,
    pauses: Sequence[Pause] = (),
    settled: SettledStates | None = None,
    probe: bool = False,
) -> ScenarioRun:
    """Plan one scenario with `cfg` and simulate it.

    ``pauses`` are segments inserted into the phase plan (`jumpgen.experiments.plan_jump`).
    ``settled``: the caller's settled states (`jumpgen.sim.settled`; a calibration's
    simulations all settle the same standing pose).
    ``probe``: with a simulated landing (``sim.landing = "controlled"``), a calibration's
    probe of the jump alone: the plan ends in flight before its planned landing and the
    simulation stops where the jump's measurements end (the apex plus
    ``sim.apex_margin_s``). Its jump metrics are those of the run with the landing
    (`complete_run`): the plan's steps and the simulation's rows before are the same.

    A simulation that does not jump is not an error: its status is in ``run.sim.status``.

    Raises:
        ConfigError: A configuration value does not fit the robot.
        PlanError: The references cannot be planned (e.g. no take-off).
        WholeBodyError: The whole-body resolution failed.
        SimulationError: The simulation could not be set up.
    """
    probe = probe and cfg.sim.landing == "controlled"
    planned = plan_jump(robot, cfg, scenario, pauses, until_touchdown=probe)
    sim = _simulate_plan(robot, cfg, planned, settled, probe)
    return _logged(ScenarioRun(scenario, cfg, planned, sim, probe=probe))


def complete_run(
    robot: Robot, run: ScenarioRun, settled: SettledStates | None = None
) -> ScenarioRun:
    """The run a calibration keeps: its probe planned with the landing and simulated to its end.

    A run that is no probe is returned as it is. The plan is made again when the dynamic
    method plans a landing (the probe's ended before it), else the probe's plan is simulated
    again with the landing. Its jump metrics are the probe's (a warning says when not).

    Raises:
        PlanError: The references cannot be planned.
        WholeBodyError: The whole-body resolution failed.
        SimulationError: The simulation could not be set up.
    """
    if not run.probe:
        return run
    cfg = run.cfg
    planned = plan_jump(robot, cfg, run.scenario) if plans_landing(cfg) else run.planned
    sim = _simulate_plan(robot, cfg, planned, settled, jump_only=False)
    kept = _logged(ScenarioRun(run.scenario, cfg, planned, sim, run.calibration))
    probe, full = run.sim.metrics.to_dict(), sim.metrics.to_dict()
    changed = sorted(k for k in probe if k != "status" and probe[k] != full[k])
    if changed:
        logger.warning(
            "%s: the run with the landing measures another jump than its probe (%s%s)",
            run.scenario.key,
            ", ".join(changed),
            f"; {planned.trajectory.landing_failure}" if planned.trajectory.landing_failure else "",
        )
    return kept


def _simulate_plan(
    robot: Robot,
    cfg: JumpgenConfig,
    planned: PlannedJump,
    settled: SettledStates | None,
    jump_only: bool,
) -> SimResult:
    """Simulate a plan with its feed-forward torques and its landing references."""
    torques = planned.dynamics.joint_torques_nm if cfg.sim.feedforward == "plan" else None
    return simulate(
        robot,
        planned.trajectory,
        cfg,
        feedforward_nm=torques,
        planned_landing=planned.trajectory.landing_reference,
        settled=settled,
        jump_only=jump_only,
    )


def _logged(run: ScenarioRun) -> ScenarioRun:
    sim = run.sim
    logger.info(
        "%s: %s, knee peak %.0f W, jump height %.3f m (%s)",
        run.scenario.key,
        sim.status.value,
        sim.metrics.peak_power_w.get("knee", float("nan")),
        sim.metrics.jump_height_m,
        sim.reason,
    )
    return run


def scenario_summary(run: ScenarioRun) -> dict[str, Any]:
    """The summary.json entry of one scenario (docs/results-format.md).

    Returns:
        ``sim.metrics.to_dict()`` plus ``status_reason`` (why the simulation ended so),
        ``jump_complete`` (the jump measured to the apex plus ``sim.apex_margin_s``
        without a fall: `SimResult.reached_apex`), ``landing`` (its metrics, or None),
        ``method`` (``wholebody.method`` of the plan: ``kinematic`` or ``dynamic``),
        ``calibration`` (or None), ``planned`` (take-off time,
        vertical and horizontal take-off velocity and jump height of the plan),
        ``residuals``, ``dynamics`` (the plan's verdict, as plan.json) and ``tracking``.
    """
    plan = plan_outcome(run.planned)
    out = run.sim.metrics.to_dict()
    out["status_reason"] = run.sim.reason
    out["jump_complete"] = run.sim.reached_apex
    out["landing"] = None if run.sim.landing is None else run.sim.landing.to_dict()
    out["method"] = run.cfg.wholebody.method
    out["calibration"] = None if run.calibration is None else run.calibration.to_dict()
    out["planned"] = {
        "takeoff_time_s": plan["takeoff_time_s"],
        "takeoff_velocity_mps": plan["takeoff_velocity_mps"]["z"],
        "takeoff_velocity_x_mps": plan["takeoff_velocity_mps"]["x"],
        "jump_height_m": plan["planned_jump_height_m"],
    }
    out["residuals"] = plan["residuals"]
    out["dynamics"] = plan["dynamics"]
    out["tracking"] = scenario_tracking(run).to_dict()
    return out


def planned_motion(planned: PlannedJump) -> PlannedMotion:
    """What the plan says, for the tracking figures (`jumpgen.sim.tracking`)."""
    traj, dyn = planned.trajectory, planned.dynamics
    joints = traj.q[:, list(traj.joint_q_idx)]
    com = np.column_stack((traj.extras["com_x"], traj.extras["com_z"]))
    after_shift = jumping(traj.phase)
    raised_up = after_shift & ~dyn.loaded[:, dyn.raised_points].any(axis=1)
    heel_off = float(traj.t[np.flatnonzero(raised_up)[0]]) if raised_up.any() else math.nan
    return PlannedMotion(
        t=traj.t,
        joints_rad=joints,
        joint_names=traj.joint_names,
        com_world=com,
        takeoff_time_s=traj.takeoff_time_s,
        takeoff_vz_mps=traj.takeoff_com_velocity_mps[1],
        heel_off_s=heel_off,
        point_names=planned.body.contact_names,
        raised_points=tuple(
            n for n in planned.body.contact_names if n not in planned.body.tiptoe_names
        ),
    )


def scenario_tracking(run: ScenarioRun) -> Tracking:
    """The simulated motion against its plan (``tracking`` in summary.json)."""
    traj = run.planned.trajectory
    after = np.flatnonzero(jumping(traj.phase))
    jump_start = float(traj.t[after[0]]) if after.size else 0.0
    limits = dict(zip(traj.joint_names, run.planned.torque_limits_nm.tolist(), strict=True))
    return tracking(
        run.sim.jump_table,
        planned_motion(run.planned),
        run.sim.takeoff_index,
        limits,
        run.cfg.sim.contact_force_threshold_n,
        jump_start,
    )


def write_scenario(folder: Path, run: ScenarioRun) -> Path:
    """Write ``folder/<scenario key>/``: references.csv, trajectory.csv, plan.json, sim.csv.

    Returns:
        The scenario folder.
    """
    sub = Path(folder) / run.scenario.key
    write_plan(sub, run.planned, run.cfg)
    write_csv(sub / SIM_CSV.file_name, SIM_CSV, run.sim.table)
    return sub
