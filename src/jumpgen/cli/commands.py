"""The `jumpgen` sub-commands (each imports its layers lazily, so `jumpgen config` is instant)."""

from __future__ import annotations

import argparse
import json
import logging
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from jumpgen.errors import ResultsError

logger = logging.getLogger(__name__)

if TYPE_CHECKING:
    from jumpgen.dynamics.feasibility import DynamicFeasibility
    from jumpgen.results import OutputTarget
    from jumpgen.robot import Robot


def _load(args: argparse.Namespace):  # type: ignore[no-untyped-def]
    """The robot and the configuration: ``--config``, else the robot's own, else defaults."""
    from jumpgen.config import load_config
    from jumpgen.robot import load_robot

    robot = load_robot(args.robot)
    if getattr(args, "config", None) is None and robot.spec.config_path is not None:
        args.config = str(robot.spec.config_path)
        logger.warning("using the robot's configuration %s (no --config given)", args.config)
    return robot, load_config(getattr(args, "config", None))


def _target(args: argparse.Namespace, robot: Robot) -> OutputTarget:
    """The checked ``--out`` folder: the robot files and the config in use are protected."""
    from jumpgen.results import check_output

    protected = list(robot.spec.files)
    if getattr(args, "config", None):
        protected.append(Path(args.config))
    return check_output(args.out, force=args.force, protected=protected, lock=True)


def cmd_robot(args: argparse.Namespace) -> int:
    """`jumpgen robot info [--robot PATH] [--json]` and `jumpgen robot init MODEL --out F`."""
    from rich.console import Console

    if args.robot_command == "init":
        return _robot_init(args)
    from jumpgen.robot import load_robot
    from jumpgen.robot.info import format_robot_info, robot_info

    info = robot_info(load_robot(args.robot))
    if args.json:
        sys.stdout.write(json.dumps(info, indent=2) + "\n")
    else:
        Console().print(format_robot_info(info), markup=False, highlight=False, soft_wrap=True)
    return 0


def _robot_init(args: argparse.Namespace) -> int:
    from rich.console import Console

    from jumpgen.errors import RobotSpecError
    from jumpgen.results.outfile import check_out_file, write_text_file
    from jumpgen.robot.draft import draft_file_text, draft_spec, parse_role_options
    from jumpgen.robot.draft_config import config_file_name
    from jumpgen.robot.urdf import Repairs

    if not 0.0 <= args.knee <= 2.0:
        raise RobotSpecError(f"robot init: --knee = {args.knee:g} rad; allowed: 0 to 2 rad")
    model = [] if "://" in args.model else [Path(args.model)]
    target = check_out_file(args.out, force=args.force, protected=model)
    config_target = check_out_file(
        target.path.parent / config_file_name(target.path), force=args.force, protected=model
    )
    roles = parse_role_options(args.role)
    repairs = Repairs(args.balance_inertia, args.fix_massless_joints, args.turn_base)
    console = Console(stderr=True)
    with console.status(f"drafting a spec for {args.model}"):
        draft = draft_spec(args.model, target.path, args.package_root, args.knee, roles, repairs)
    config_path = write_text_file(config_target, draft.config_text)
    path = write_text_file(target, draft_file_text(draft, target.path, args.package_root))
    st = draft.stance_rad
    cfg = draft.config
    console.print(
        f"wrote {path}: roles "
        + ", ".join(f"{r.role} {r.left}" for r in draft.roles)
        + f"; feet {draft.feet.left} / {draft.feet.right}, toe {list(draft.feet.toe_m)} m, "
        f"heel {list(draft.feet.heel_m)} m, radius {draft.feet.radius_m} m; stance hip "
        f"{st['hip']:+.4f}, knee {st['knee']:+.4f}, ankle {st['ankle']:+.4f} rad (COM "
        f"{draft.com_over_foot * 100:.0f} % from heel to toe); wrote {config_path}, the "
        f"experiment scaled to {cfg.mass_kg:.2f} kg (leg spring {cfg.stiffness_n_per_m:g} N/m, "
        f"knee target {cfg.knee_power_target_w:g} W, elbow keyframes "
        f"{list(cfg.elbow_keyframes_rad)} rad). Check it: jumpgen robot info --robot {args.out}",
        markup=False,
        highlight=False,
        soft_wrap=True,
    )
    return 0


def cmd_plan(args: argparse.Namespace) -> int:
    """`jumpgen plan --scenario S --out DIR`: references.csv, trajectory.csv, plan.json."""
    from rich.console import Console

    from jumpgen.experiments.pipeline import plan_jump
    from jumpgen.experiments.save import write_plan
    from jumpgen.planning.scenarios import parse_scenario
    from jumpgen.results import atomic_dir
    from jumpgen.results.robot_files import copy_robot_files

    robot, cfg = _load(args)
    target = _target(args, robot)
    scenario = parse_scenario(args.scenario)
    console = Console(stderr=True)
    with console.status(f"planning {scenario.cli_name}"):
        planned = plan_jump(robot, cfg, scenario)
    with atomic_dir(target) as tmp:
        write_plan(tmp, planned, cfg)
        copy_robot_files(robot.spec, tmp)
    res = planned.trajectory.residuals
    console.print(
        f"[bold]{scenario.cli_name}[/]: take-off at {planned.trajectory.takeoff_time_s:.3f} s, "
        f"v_z = {planned.references.takeoff_velocity.vz:.3f} m/s; "
        f"COM error {res.com_max_m * 1e3:.3f} mm, toe drift "
        f"{res.toe_drift_max_m * 1e3:.3f} mm, "
        f"{res.limits_active_s:.3f} s at a joint-rate limit, "
        f"{len(res.joint_limit_violations)} joint-range and "
        f"{len(res.joint_speed_violations)} joint-speed violation(s) -> {Path(args.out)}"
    )
    for line in dynamics_lines(planned.feasibility):
        console.print(line, markup=False, highlight=False, soft_wrap=True)
    return 0


def dynamics_lines(feasibility: DynamicFeasibility) -> list[str]:
    """The plan's contact and torque verdict (plan.json ``dynamics``), as printed.

    A headline, then one line per violation with its time and both bounds in units.
    """
    from jumpgen.report.verdict import violation_line

    if feasibility.feasible:
        return [
            f"dynamics: feasible (largest torque {feasibility.torque_ratio_max:.0%} of its limit)"
        ]
    n = len(feasibility.violations)
    head = f"dynamics: infeasible, {n} violation{'s' if n != 1 else ''}:"
    return [head, *(f"  - {violation_line(v.to_dict())}" for v in feasibility.violations)]


def cmd_run(args: argparse.Namespace) -> int:
    """`jumpgen run --scenario S --out DIR [--calibrate]`: plan and simulate one scenario."""
    from jumpgen import check_gl_backend
    from jumpgen.cli.experiment_commands import run_command

    if not args.no_report:
        check_gl_backend()  # the report's frames need it: refused before any work
    robot, cfg = _load(args)
    return run_command(
        robot,
        cfg,
        args.scenario,
        _target(args, robot),
        calibrate=args.calibrate,
        report=not args.no_report,
    )


def cmd_reproduce(args: argparse.Namespace) -> int:
    """`jumpgen reproduce --out DIR`: the paper's three scenarios, calibrated, with a report."""
    from jumpgen import check_gl_backend
    from jumpgen.cli.experiment_commands import reproduce_command

    if not args.no_report:
        check_gl_backend()  # the report's frames need it: refused before any work
    robot, cfg = _load(args)
    return reproduce_command(
        robot, cfg, _target(args, robot), report=not args.no_report, method=args.method
    )


def cmd_report(args: argparse.Namespace) -> int:
    """`jumpgen report DIR`: tables, figures and report.html from saved results only.

    A ``jumpgen sweep`` folder gets its sweep figures (`jumpgen.report.sweep_figures`).
    """
    from jumpgen import check_gl_backend
    from jumpgen.results import recover, staged_files
    from jumpgen.results.outdir import final_path, take_lock
    from jumpgen.results.sweep_table import SWEEP_JSON

    folder = Path(args.dir)
    take_lock(final_path(str(folder)), str(folder), "")  # no run may swap it while it is drawn
    try:
        recover(folder.absolute())
    except OSError as exc:
        raise ResultsError(f"{folder}: cannot clean up after an earlier run ({exc})") from None
    if (folder / SWEEP_JSON).is_file():  # a sweep: figures only, nothing is rendered
        from jumpgen.report.sweep_figures import write_sweep_report

        paths = write_sweep_report(folder)
        _record(folder, paths)
        for path in paths:
            sys.stderr.write(f"{path}\n")
        return 0
    check_gl_backend()  # before the report's modules are imported (matplotlib's cache)
    from jumpgen.report import write_report
    from jumpgen.report.load import load_methods_summary, load_summary
    from jumpgen.report.optimise_figure import is_optimisation, write_optimise_figure

    if is_optimisation(folder) and not (folder / "summary.json").exists():
        _record(folder, [write_optimise_figure(folder)])  # a search without a valid point
        return 0
    if load_methods_summary(folder) is None:  # a two-method folder: its method folders, too
        load_summary(folder)  # refused, with the reason, before anything is written
    with staged_files(folder) as stage:
        write_report(folder, into=stage)
    if is_optimisation(folder):
        _record(folder, [write_optimise_figure(folder)])
    return 0


def _record(folder: Path, paths: Sequence[Path]) -> None:
    """List the files a report command wrote into `folder` in its marker (as jumpgen's)."""
    from jumpgen.results import record_files

    top = folder.absolute()
    record_files(folder, [Path(p).absolute().relative_to(top).as_posix() for p in paths])
