"""One scenario end to end with physics: plan, simulate, summarise, write its folder."""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from jumpgen.config import JumpgenConfig
from jumpgen.experiments.pipeline import PlannedJump, plan_jump
from jumpgen.experiments.save import plan_summary, write_plan
from jumpgen.planning.scenarios import Scenario
from jumpgen.results import SIM_CSV, write_csv
from jumpgen.robot import Robot
from jumpgen.sim import SimResult, simulate

logger = logging.getLogger(__name__)

ProgressFn = Callable[[str], None]
"""Progress callback: receives one short line per step (shown by the command layer)."""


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
    """

    parameter: str
    value: float
    iterations: int
    knee_peak_w: float
    reached: bool = True
    message: str = ""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (the ``calibration`` entry of summary.json)."""
        return {
            "parameter": self.parameter,
            "value": self.value,
            "iterations": self.iterations,
            "knee_peak_w": self.knee_peak_w,
            "reached": self.reached,
            "message": self.message,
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
    """

    scenario: Scenario
    cfg: JumpgenConfig
    planned: PlannedJump
    sim: SimResult
    calibration: CalibrationRecord | None = None


def notify(progress: ProgressFn | None, message: str) -> None:
    """Log `message` and pass it to `progress` when given."""
    logger.info(message)
    if progress is not None:
        progress(message)


def run_scenario(robot: Robot, cfg: JumpgenConfig, scenario: Scenario) -> ScenarioRun:
    """Plan one scenario with `cfg` and simulate it.

    A simulation that does not jump is not an error: its status is in ``run.sim.status``.

    Raises:
        ConfigError: A configuration value does not fit the robot.
        PlanError: The references cannot be planned (e.g. no take-off).
        WholeBodyError: The whole-body resolution failed.
        SimulationError: The simulation could not be set up.
    """
    planned = plan_jump(robot, cfg, scenario)
    sim = simulate(robot, planned.trajectory, cfg)
    logger.info(
        "%s: %s, knee peak %.0f W, jump height %.3f m (%s)",
        scenario.key,
        sim.status.value,
        sim.metrics.peak_power_w.get("knee", float("nan")),
        sim.metrics.jump_height_m,
        sim.reason,
    )
    return ScenarioRun(scenario, cfg, planned, sim)


def scenario_summary(run: ScenarioRun) -> dict[str, Any]:
    """The summary.json entry of one scenario (docs/results-format.md).

    Returns:
        ``sim.metrics.to_dict()`` plus ``status_reason`` (why the simulation ended so),
        ``calibration`` (or None), ``planned`` (take-off time,
        vertical take-off velocity and jump height of the plan) and ``residuals``.
    """
    plan = plan_summary(run.planned, run.cfg)
    out = run.sim.metrics.to_dict()
    out["status_reason"] = run.sim.reason
    out["calibration"] = None if run.calibration is None else run.calibration.to_dict()
    out["planned"] = {
        "takeoff_time_s": plan["takeoff_time_s"],
        "takeoff_velocity_mps": plan["takeoff_velocity_mps"]["z"],
        "jump_height_m": plan["planned_jump_height_m"],
    }
    out["residuals"] = plan["residuals"]
    return out


def write_scenario(folder: Path, run: ScenarioRun) -> Path:
    """Write ``folder/<scenario key>/``: references.csv, trajectory.csv, plan.json, sim.csv.

    Returns:
        The scenario folder.
    """
    sub = Path(folder) / run.scenario.key
    write_plan(sub, run.planned, run.cfg)
    write_csv(sub / SIM_CSV.file_name, SIM_CSV, run.sim.table)
    return sub
