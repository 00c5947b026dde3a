"""The paper's experiment (§III) end to end: `reproduce` (three scenarios) and `run_one`.

Library functions only: they write a results folder laid out as docs/results-format.md into
a given folder and report progress through a ``progress(message)`` callback. The commands
(`jumpgen.cli.experiment_commands`) add the atomic output folder, the report, the progress
display and the closing summary table.

`reproduce` runs the three scenarios with each method asked for (``wholebody.method``: the
paper's ``kinematic`` and the project's ``dynamic``), each scenario calibrated to the knee
target (the paper's method by `jumpgen.experiments.calibrate`, the dynamic one by
`jumpgen.experiments.calibrate_dynamic`), as six independent jobs in the worker pool, longest
first. It writes one folder per method, ``<method>/``, each a complete results folder of one
method (its own summary.json, config.toml, robot files and scenario folders, as
`run_one` writes), and at the top a summary.json whose ``methods`` holds both
(`methods_summary_dict`).
"""

from __future__ import annotations

import logging
import platform
import time
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from jumpgen import __version__
from jumpgen.config import JumpgenConfig, config_to_dict, dump_config
from jumpgen.experiments.calibrate import calibrate
from jumpgen.experiments.calibrate_dynamic import calibrate_dynamic
from jumpgen.experiments.scenario_run import (
    CalibrationStep,
    ProgressEvent,
    ProgressFn,
    notify,
    run_scenario,
    scenario_summary,
    write_scenario,
)
from jumpgen.experiments.workers import Job, run_jobs
from jumpgen.planning.scenarios import Scenario
from jumpgen.results import CONFIG_TOML, SUMMARY_JSON, mark_folder, write_json
from jumpgen.results.robot_files import ROBOT_DIR, SPEC_NAME, copy_robot_files
from jumpgen.robot import Robot, load_robot

logger = logging.getLogger(__name__)

WORKERS = 2
"""Worker processes of `reproduce` (the scenarios are independent)."""
KINEMATIC = "kinematic"
"""``wholebody.method`` of the paper's Eqs. 4-10."""
DYNAMIC = "dynamic"
"""``wholebody.method`` of the project's dynamic resolution."""
METHODS = (KINEMATIC, DYNAMIC)
"""The methods `reproduce` runs by default, in display order (each its own folder)."""
METHODS_LAYOUT = "methods"
"""summary.json ``layout`` of a folder holding one sub-folder per method."""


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
        "robot": robot_entry(robot),
        "method": cfg.wholebody.method,
        "knee_power_target_w": cfg.calibration.knee_power_target_w,
        "experiment_wall_time_s": wall_time_s,
        "versions": versions(),
        "config": config_to_dict(cfg),
        "scenarios": scenarios,
    }


def robot_entry(robot: Robot) -> dict[str, Any]:
    """summary.json ``robot``: name, mass, DOF, the copied spec and where it came from."""
    return {
        "name": robot.name,
        "mass_kg": robot.mass_kg,
        "dof": robot.dof,
        "spec": f"{ROBOT_DIR}/{SPEC_NAME}",
        "source_spec_path": str(robot.spec.spec_path),
    }


def methods_summary_dict(
    robot: Robot,
    cfg: JumpgenConfig,
    methods: dict[str, dict[str, Any]],
    wall_time_s: float,
) -> dict[str, Any]:
    """The top summary.json of a two-method folder (docs/results-format.md).

    Args:
        robot: The robot.
        cfg: The configuration as given (its ``wholebody.method`` is not used: each method's
            folder holds its own configuration).
        methods: Method -> its folder's summary (`summary_dict`).
        wall_time_s: Wall time of all the methods' jobs together [s].
    """
    return {
        "layout": METHODS_LAYOUT,
        "robot": robot_entry(robot),
        "knee_power_target_w": cfg.calibration.knee_power_target_w,
        "experiment_wall_time_s": wall_time_s,
        "versions": versions(),
        "config": config_to_dict(cfg),
        "methods": {
            m: {
                "method": m,
                "folder": m,
                "experiment_wall_time_s": summary["experiment_wall_time_s"],
                "scenarios": summary["scenarios"],
            }
            for m, summary in methods.items()
        },
    }


def with_method(cfg: JumpgenConfig, method: str) -> JumpgenConfig:
    """`cfg` with ``wholebody.method = method``."""
    return replace(cfg, wholebody=replace(cfg.wholebody, method=method))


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
        search = calibrate_dynamic if cfg.wholebody.method == DYNAMIC else calibrate
        run = search(robot, cfg, scenario, progress).run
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
    methods: Sequence[str] = METHODS,
) -> dict[str, Any]:
    """Calibrate the three scenarios with each method; write ``<method>/`` and summary.json.

    Args:
        robot: The robot (worker processes reload it from ``robot.spec.spec_path``).
        cfg: Configuration; each scenario of each method is calibrated on its own knee peak
            (``wholebody.method`` is set per method).
        folder: An existing, empty folder to write into.
        progress: Called with one line per evaluation (prefixed with the method).
        workers: Worker processes; 1 runs the jobs one after the other in-process.
        methods: The methods, e.g. ``("kinematic", "dynamic")`` (order kept).

    Returns:
        The top summary (as written to summary.json: ``methods`` -> each method's scenarios).

    Raises:
        ValueError: `methods` is empty or names an unknown method.
        JumpgenError: A scenario could not be planned, simulated or calibrated.
    """
    if not methods or any(m not in METHODS for m in methods):
        raise ValueError(f"methods {list(methods)}: each one of {', '.join(METHODS)}")
    t0 = time.perf_counter()
    jobs = [(m, s) for m in dict.fromkeys(methods) for s in Scenario]
    for m in dict.fromkeys(methods):
        (folder / m).mkdir(exist_ok=True)  # the layout from the start (each job writes into it)
    if workers <= 1:
        entries = {
            _job_key(m, s): _method_job(
                str(robot.spec.spec_path), cfg, m, s, str(folder), progress, robot
            )
            for m, s in jobs
        }
    else:
        entries = _reproduce_parallel(robot, cfg, folder, progress, workers, jobs)
    summaries = {}
    for m in dict.fromkeys(methods):
        scenarios = {s.key: entries[_job_key(m, s)] for s in Scenario}
        wall = sum(float(e.pop("wall_time_s")) for e in scenarios.values())
        summaries[m] = write_summary(folder / m, robot, with_method(cfg, m), scenarios, wall)
        mark_folder(folder / m)  # a results folder of its own (report, export, view)
    top = methods_summary_dict(robot, cfg, summaries, time.perf_counter() - t0)
    copy_robot_files(robot.spec, folder)
    (folder / CONFIG_TOML).write_text(dump_config(cfg), encoding="utf-8")
    write_json(folder / SUMMARY_JSON, top)
    return top


def _job_key(method: str, scenario: Scenario) -> str:
    return f"{method}/{scenario.key}"


def _labelled(method: str, progress: ProgressFn | None) -> ProgressFn | None:
    """`progress` with each event naming the method (two calibrations of one scenario run)."""
    if progress is None:
        return None

    def relay(event: ProgressEvent) -> None:
        if isinstance(event, CalibrationStep):
            progress(replace(event, scenario=f"{method} {event.scenario}"))
        else:
            progress(f"{method} {event}")

    return relay


def _method_job(
    spec_path: str,
    cfg: JumpgenConfig,
    method: str,
    scenario: Scenario,
    folder: str,
    progress: ProgressFn | None,
    robot: Robot | None = None,
) -> dict[str, Any]:
    """One calibrated scenario of one method into ``folder/<method>/`` (also a worker's body).

    Returns:
        Its summary entry with ``wall_time_s``, the job's wall time [s] (popped by the caller).
    """
    t0 = time.perf_counter()
    robot = robot if robot is not None else load_robot(spec_path)
    entry = scenario_result(
        robot,
        with_method(cfg, method),
        scenario,
        Path(folder) / method,
        True,
        _labelled(method, progress),
    )
    entry["wall_time_s"] = time.perf_counter() - t0
    return entry


def _longest_first(job: tuple[str, Scenario]) -> tuple[bool, bool]:
    method, scenario = job
    return (method != DYNAMIC, not scenario.arm_in_slip)


def _reproduce_parallel(
    robot: Robot,
    cfg: JumpgenConfig,
    folder: Path,
    progress: ProgressFn | None,
    workers: int,
    jobs: list[tuple[str, Scenario]],
) -> dict[str, Any]:
    spec = str(robot.spec.spec_path)
    return run_jobs(
        [
            Job(_job_key(m, s), _method_job, (spec, cfg, m, s, str(folder)))
            for m, s in sorted(jobs, key=_longest_first)  # the dynamic plans are the longest
        ],
        workers,
        progress,
    )
