"""The paper's experiment (§III) end to end and the `run` / `reproduce` commands.

Library functions (`reproduce`, `run_one`, `write_summary`) write a results folder laid out as
docs/results-format.md and report progress through a ``progress(message)`` callback; the
command functions (`run_command`, `reproduce_command`) add the atomic output folder, the
report, a rich progress display and the closing summary table.
"""

from __future__ import annotations

import logging
import platform
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from jumpgen import __version__
from jumpgen.config import JumpgenConfig, config_to_dict, dump_config
from jumpgen.experiments.calibrate import calibrate
from jumpgen.experiments.save import write_json
from jumpgen.experiments.scenario_run import (
    ProgressFn,
    notify,
    run_scenario,
    scenario_summary,
    write_scenario,
)
from jumpgen.experiments.workers import Job, run_jobs
from jumpgen.planning.scenarios import Scenario, parse_scenario
from jumpgen.results import OutputTarget, atomic_dir, check_output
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
    """The content of summary.json (docs/results-format.md)."""
    return {
        "robot": {
            "name": robot.name,
            "mass_kg": robot.mass_kg,
            "dof": robot.dof,
            "spec": f"{ROBOT_DIR}/{SPEC_NAME}",
            "source_spec_path": str(robot.spec.spec_path),
        },
        "knee_power_target_w": cfg.calibration.knee_power_target_w,
        "wall_time_s": wall_time_s,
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
    (folder / "config.toml").write_text(dump_config(cfg), encoding="utf-8")
    write_json(folder / "summary.json", summary)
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


# ----------------------------------------------------------------------------- commands


@contextmanager
def _progress_display(label: str) -> Iterator[Callable[[str], None]]:
    from rich.console import Console
    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    with Progress(
        SpinnerColumn(),
        TextColumn("{task.description}"),
        TimeElapsedColumn(),
        console=Console(stderr=True),
        transient=True,
    ) as bar:
        task = bar.add_task(label, total=None)

        def update(message: str) -> None:
            bar.update(task, description=f"{label}: {message}")

        yield update


def _finish(tmp: Path, report: bool, progress: ProgressFn) -> None:
    from jumpgen.report import write_report, write_tables

    write_tables(tmp)
    if report:
        progress("writing the report")
        write_report(tmp, progress=progress)


def _fmt(x: Any, spec: str) -> str:
    return "-" if x is None else format(x, spec)


def print_summary(summary: dict[str, Any], out: Path) -> None:
    """Print one row per scenario (status, jump height, knee peak, calibration) to stderr."""
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"{out} ({summary['wall_time_s']:.1f} s)")
    for col in ("scenario", "status", "jump height [m]", "knee peak [W]", "calibration"):
        table.add_column(col)
    for key, s in summary["scenarios"].items():
        cal = s["calibration"]
        table.add_row(
            key,
            s["status"],
            _fmt(s["jump_height_m"], ".3f"),
            _fmt(s["peak_power_w"].get("knee"), ".0f"),
            "-"
            if cal is None
            else f"{cal['parameter']} = {cal['value']:.5g} ({cal['iterations']} runs)",
        )
    Console(stderr=True).print(table)


def _target(out: OutputTarget | str | Path, robot: Robot) -> OutputTarget:
    """`out` checked by the output-folder rule, the robot's files protected."""
    if isinstance(out, OutputTarget):
        return out
    return check_output(out, protected=(robot.spec.spec_path, robot.spec.mjcf_path))


def run_command(
    robot: Robot,
    cfg: JumpgenConfig,
    scenario_name: str,
    out: OutputTarget | str | Path,
    calibrate: bool,
    report: bool,
) -> int:
    """`jumpgen run`: one scenario (calibrated or as configured) into `out`, atomically.

    A simulation that does not jump is reported in the summary, not raised.

    Returns:
        0.

    Raises:
        JumpgenError: Unknown scenario, planning or calibration failure; `out` is untouched.
    """
    scenario = parse_scenario(scenario_name)
    target = _target(out, robot)
    with _progress_display(scenario.cli_name) as progress, atomic_dir(target) as tmp:
        summary = run_one(robot, cfg, scenario, tmp, calibrate, progress)
        _finish(tmp, report, progress)
    print_summary(summary, target.path)
    return 0


def reproduce_command(
    robot: Robot, cfg: JumpgenConfig, out: OutputTarget | str | Path, report: bool
) -> int:
    """`jumpgen reproduce`: the three calibrated scenarios into `out`, atomically.

    Returns:
        0.

    Raises:
        JumpgenError: A scenario could not be calibrated; `out` is untouched.
    """
    target = _target(out, robot)
    with _progress_display("reproduce") as progress, atomic_dir(target) as tmp:
        summary = reproduce(robot, cfg, tmp, progress)
        _finish(tmp, report, progress)
    print_summary(summary, target.path)
    return 0
