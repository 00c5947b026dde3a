"""The `jumpgen run` and `jumpgen reproduce` commands: library run, atomic folder, report, table.

The experiments layer writes the results into a folder; these commands add what only a
command needs: the output-folder rule (`jumpgen.results.outdir`), the tables and report
(`jumpgen.report`), the progress display and the closing summary table.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from jumpgen.cli.progress import print_summary, progress_display
from jumpgen.results import OutputTarget, atomic_dir, check_output

if TYPE_CHECKING:
    from jumpgen.config import JumpgenConfig
    from jumpgen.experiments.scenario_run import ProgressFn
    from jumpgen.robot import Robot


def finish(tmp: Path, report: bool, progress: ProgressFn) -> None:
    """Write the tables (always) and the report (when asked) into the finished results folder.

    A two-method folder's method folders are marked again afterwards (their marker lists
    the report's files too).
    """
    from jumpgen.report import write_report, write_tables
    from jumpgen.report.load import load_methods_summary
    from jumpgen.report.methods import method_folders
    from jumpgen.results import mark_folder

    write_tables(tmp)
    if report:
        progress("writing the report")
        write_report(tmp, progress=progress)
    top = load_methods_summary(tmp)
    if top is not None:
        for sub in method_folders(tmp, top).values():
            mark_folder(sub)


def _target(out: OutputTarget | str | Path, robot: Robot) -> OutputTarget:
    """`out` checked by the output-folder rule, the robot's files protected."""
    if isinstance(out, OutputTarget):
        return out
    return check_output(out, protected=robot.spec.files, lock=True)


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
    from jumpgen.experiments.reproduce import run_one
    from jumpgen.planning.scenarios import parse_scenario

    scenario = parse_scenario(scenario_name)
    target = _target(out, robot)
    with progress_display(scenario.cli_name) as progress, atomic_dir(target) as tmp:
        summary = run_one(robot, cfg, scenario, tmp, calibrate, progress)
        finish(tmp, report, progress)
    print_summary(summary, target.path)
    return 0


def reproduce_command(
    robot: Robot,
    cfg: JumpgenConfig,
    out: OutputTarget | str | Path,
    report: bool,
    method: str = "both",
) -> int:
    """`jumpgen reproduce`: the three calibrated scenarios of each method into `out`, atomically.

    Args:
        robot: The robot.
        cfg: The configuration (its ``wholebody.method`` is set per method).
        out: The output folder.
        report: Also draw the figures, frames and HTML.
        method: ``both`` (the paper's and the dynamic method side by side), ``kinematic``
            or ``dynamic``: each into ``out/<method>/``.

    Returns:
        0.

    Raises:
        JumpgenError: A scenario could not be calibrated; `out` is untouched.
        ValueError: `method` is none of the three.
    """
    from jumpgen.experiments.reproduce import METHODS, reproduce

    methods = METHODS if method == "both" else (method,)
    target = _target(out, robot)
    with progress_display("reproduce") as progress, atomic_dir(target) as tmp:
        summary = reproduce(robot, cfg, tmp, progress, methods=methods)
        finish(tmp, report, progress)
    print_summary(summary, target.path)
    return 0
