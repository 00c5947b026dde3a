"""The `jumpgen` sub-commands (each imports its layers lazily, so `jumpgen config` is instant)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def _load(args: argparse.Namespace):  # type: ignore[no-untyped-def]
    from jumpgen.config import load_config
    from jumpgen.robot import load_robot

    return load_robot(args.robot), load_config(getattr(args, "config", None))


def cmd_robot(args: argparse.Namespace) -> int:
    """`jumpgen robot info [--robot PATH] [--json]`."""
    from rich.console import Console

    from jumpgen.robot import load_robot
    from jumpgen.robot.info import format_robot_info, robot_info

    info = robot_info(load_robot(args.robot))
    if args.json:
        sys.stdout.write(json.dumps(info, indent=2) + "\n")
    else:
        Console().print(format_robot_info(info))
    return 0


def cmd_plan(args: argparse.Namespace) -> int:
    """`jumpgen plan --scenario S --out DIR`: references.csv, trajectory.csv, plan.json."""
    from rich.console import Console

    from jumpgen.experiments.outdir import atomic_dir
    from jumpgen.experiments.pipeline import plan_jump
    from jumpgen.experiments.save import write_plan
    from jumpgen.planning.scenarios import parse_scenario

    robot, cfg = _load(args)
    scenario = parse_scenario(args.scenario)
    console = Console(stderr=True)
    with console.status(f"planning {scenario.cli_name}"):
        planned = plan_jump(robot, cfg, scenario)
    with atomic_dir(args.out) as tmp:
        write_plan(tmp, planned, cfg)
    res = planned.trajectory.residuals
    tl = planned.references.timeline
    console.print(
        f"[bold]{scenario.cli_name}[/]: take-off at {tl.t_takeoff:.3f} s, "
        f"v_z = {planned.references.takeoff_velocity.vz:.3f} m/s; "
        f"COM error {res.com_max_m * 1e3:.3f} mm, toe drift "
        f"{res.toe_drift_max_m * 1e3:.3f} mm, "
        f"{res.limits_active_s:.3f} s at a joint-rate limit, "
        f"{len(res.joint_limit_violations)} joint-range and "
        f"{len(res.joint_speed_violations)} joint-speed violation(s) -> {Path(args.out)}"
    )
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    """`jumpgen run --scenario S --out DIR [--calibrate]`: plan and simulate one scenario."""
    from jumpgen.experiments.reproduce import run_command

    robot, cfg = _load(args)
    return run_command(
        robot,
        cfg,
        args.scenario,
        Path(args.out),
        calibrate=args.calibrate,
        report=not args.no_report,
    )


def cmd_reproduce(args: argparse.Namespace) -> int:
    """`jumpgen reproduce --out DIR`: the paper's three scenarios, calibrated, with a report."""
    from jumpgen.experiments.reproduce import reproduce_command

    robot, cfg = _load(args)
    return reproduce_command(robot, cfg, Path(args.out), report=not args.no_report)


def cmd_report(args: argparse.Namespace) -> int:
    """`jumpgen report DIR`: tables, figures and report.html from saved results only."""
    from jumpgen.report import write_report

    write_report(Path(args.dir))
    return 0
