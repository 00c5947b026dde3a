"""The paper's experiment (§III) end to end: `reproduce` (three scenarios) and `run_one`.

Library functions only: they write a results folder laid out as docs/results-format.md into
a given folder and report progress through a ``progress(message)`` callback. The commands
(`jumpgen.cli.experiment_commands`) add the atomic output folder, the report, the progress
display and the closing summary table.
"""

from __future__ import annotations

import logging
import platform
import time
from pathlib import Path
from typing import Any

from jumpgen import __version__
from jumpgen.config import JumpgenConfig, config_to_dict, dump_config
from jumpgen.experiments.calibrate import calibrate
from jumpgen.experiments.scenario_run import (
    ProgressFn,
    notify,
    run_scenario,
    scenario_summary,
    write_scenario,
)
from jumpgen.experiments.workers import Job, run_jobs
from jumpgen.planning.scenarios import Scenario
from jumpgen.results import CONFIG_TOML, SUMMARY_JSON, write_json
from jumpgen.results.robot_files import ROBOT_DIR, SPEC_NAME, copy_robot_files
from jumpgen.robot import Robot, load_robot

logger = logging.getLogger(__name__)

WORKERS = 2
"""Worker processes of `reproduce` (the three scenarios are independent)."""


def versions() -> dict[str, str]:
    """Versions of jumpgen, Python and the numerical libraries."""
    import mujoco
    import numpy
    import pinocchio
    import scipy

    return {
        "jumpgen": __version__,
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "pinocchio": str(pinocchio.__version__),
        "mujoco": mujoco.__version__,
    }


def summary_dict(
    robot: Robot, cfg: JumpgenConfig, scenarios: dict[str, Any], wall_time_s: float
) -> dict[str, Any]:
    """The content of summary.json (docs/results-format.md).

    Args:
        robot: The robot.
        cfg: The configuration.
        scenarios: Scenario key -> its entry.
        wall_time_s: Wall time of the experiment in the library (planning, simulation and
            calibration of every scenario; not the command's loading, tables or report)
            [s], saved as ``experiment_wall_time_s``.
    """
    return {
        "robot": {
            "name": robot.name,
            "mass_kg": robot.mass_kg,
            "dof": robot.dof,
            "spec": f"{ROBOT_DIR}/{SPEC_NAME}",
            "source_spec_path": str(robot.spec.spec_path),
        },
        "knee_power_target_w": cfg.calibration.knee_power_target_w,
        "experiment_wall_time_s": wall_time_s,
        "versions": versions(),
        "config": config_to_dict(cfg),
        "scenarios": scenarios,
    }


def write_summary(
    folder: Path, robot: Robot, cfg: JumpgenConfig, scenarios: dict[str, Any], wall_time_s: float
) -> dict[str, Any]:
    """Write ``config.toml``, ``summary.json`` and the robot's files into `folder`.

    Returns:
        The summary.

    Raises:
        ResultsError: The robot files cannot be copied.
    """
    copy_robot_files(robot.spec, folder)
    summary = summary_dict(robot, cfg, scenarios, wall_time_s)
    (folder / CONFIG_TOML).write_text(dump_config(cfg), encoding="utf-8")
    write_json(folder / SUMMARY_JSON, summary)
    return summary


def scenario_result(
    robot: Robot,
    cfg: JumpgenConfig,
    scenario: Scenario,
    folder: Path,
    calibrated: bool,
    progress: ProgressFn | None = None,
) -> dict[str, Any]:
    """Plan and simulate (calibrated or not) one scenario, write its folder, summarise it.

    Raises:
        JumpgenError: Planning, simulation or calibration failed.
    """
    if calibrated:
        notify(progress, f"{scenario.key}: calibrating {cfg.calibration.parameter}")
        run = calibrate(robot, cfg, scenario, progress).run
    else:
        notify(progress, f"{scenario.key}: planning and simulating")
        run = run_scenario(robot, cfg, scenario)
    write_scenario(folder, run)
    notify(progress, f"{scenario.key}: {run.sim.status.value}")
    return scenario_summary(run)


def run_one(
    robot: Robot,
    cfg: JumpgenConfig,
    scenario: Scenario,
    folder: Path,
    calibrated: bool,
    progress: ProgressFn | None = None,
) -> dict[str, Any]:
    """Write a results folder holding one scenario (`jumpgen run`); return the summary.

    Raises:
        JumpgenError: Planning, simulation or calibration failed.
    """
    t0 = time.perf_counter()
    entry = scenario_result(robot, cfg, scenario, folder, calibrated, progress)
    return write_summary(folder, robot, cfg, {scenario.key: entry}, time.perf_counter() - t0)


def reproduce(
    robot: Robot,
    cfg: JumpgenConfig,
    folder: Path,
    progress: ProgressFn | None = None,
    workers: int = WORKERS,
) -> dict[str, Any]:
    """Calibrate the three scenarios, write their folders, config.toml and summary.json.

    Args:
        robot: The robot (worker processes reload it from ``robot.spec.spec_path``).
        cfg: Configuration; each scenario is calibrated on its own knee peak.
        folder: An existing, empty folder to write into.
        progress: Called with one line per evaluation.
        workers: Worker processes; 1 runs the scenarios one after the other in-process.

    Returns:
        The summary (as written to summary.json).

    Raises:
        JumpgenError: A scenario could not be planned, simulated or calibrated.
    """
    t0 = time.perf_counter()
    order = list(Scenario)
    if workers <= 1:
        entries = {s.key: scenario_result(robot, cfg, s, folder, True, progress) for s in order}
    else:
        entries = _reproduce_parallel(robot, cfg, folder, progress, workers)
    scenarios = {s.key: entries[s.key] for s in order}
    return write_summary(folder, robot, cfg, scenarios, time.perf_counter() - t0)


def _scenario_job(
    spec_path: str, cfg: JumpgenConfig, scenario: Scenario, folder: str, progress: ProgressFn
) -> dict[str, Any]:
    """Worker-process body: one calibrated scenario (the robot reloaded from its spec)."""
    return scenario_result(load_robot(spec_path), cfg, scenario, Path(folder), True, progress)


def _reproduce_parallel(
    robot: Robot, cfg: JumpgenConfig, folder: Path, progress: ProgressFn | None, workers: int
) -> dict[str, Any]:
    spec = str(robot.spec.spec_path)
    jobs = [
        Job(s.key, _scenario_job, (spec, cfg, s, str(folder)))
        for s in sorted(Scenario, key=lambda s: not s.arm_in_slip)  # longest first
    ]
    return run_jobs(jobs, workers, progress)
