"""Argument parser of the `jumpgen` command with one-line usage errors (exit code 2)."""

from __future__ import annotations

import argparse
import sys
from typing import NoReturn


class OneLineParser(argparse.ArgumentParser):
    """An `ArgumentParser` whose usage errors are a single line on stderr and exit code 2."""

    def error(self, message: str) -> NoReturn:
        """Print ``jumpgen <cmd>: error: <message>`` and exit with code 2."""
        sys.stderr.write(f"{self.prog}: error: {message} (see {self.prog} --help)\n")
        raise SystemExit(2)


SCENARIO_CHOICES = ("no-swing", "add-swing", "arm-swing")
REPRODUCE_METHODS = ("both", "kinematic", "dynamic")
"""`jumpgen reproduce --method`: both methods side by side (default), or one."""


def build_parser() -> argparse.ArgumentParser:
    """Return the parser of every `jumpgen` sub-command."""
    p = OneLineParser(
        prog="jumpgen",
        description=(
            "Whole-body vertical jumping motions for humanoid robots (arm swing, recoil "
            "sinking, tiptoe), verified in MuJoCo."
        ),
    )
    sub = p.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    sub.add_parser("config", help="print the default configuration as commented TOML")

    robot = sub.add_parser("robot", help="robot model commands")
    rsub = robot.add_subparsers(dest="robot_command", required=True, parser_class=OneLineParser)
    info = rsub.add_parser("info", help="name, mass, height, DOF and joints of a robot")
    _add_robot(info)
    info.add_argument("--json", action="store_true", help="print one JSON object")
    init = rsub.add_parser(
        "init", help="draft a robot spec (roles, feet, stance) from a maker's URDF or MJCF"
    )
    init.add_argument("model", metavar="MODEL", help="the maker's .urdf or MJCF (or package://)")
    init.add_argument("--out", required=True, metavar="FILE", help="the spec TOML to write")
    init.add_argument(
        "--package-root",
        action="append",
        default=[],
        metavar="DIR",
        help="a folder holding packages that package:// paths name (repeatable; an "
        "installed example-robot-data is found by itself)",
    )
    init.add_argument(
        "--knee",
        type=float,
        default=0.75,
        metavar="RAD",
        help="stance knee bend [rad] in the knee's flexion direction (default 0.75)",
    )
    init.add_argument(
        "--role",
        action="append",
        default=[],
        metavar="ROLE=JOINT",
        help="name a pitch role's joint: shoulder=arm_left_2_joint (the other side found by "
        "mirroring the name), or per side shoulder.left=... and shoulder.right=...; "
        "repeatable (roles not named are guessed)",
    )
    init.add_argument(
        "--balance-inertia",
        action="store_true",
        help="repair the URDF's physically invalid inertias in both models "
        "([model] balance_inertia = true)",
    )
    init.add_argument(
        "--fix-massless-joints",
        action="store_true",
        help="make URDF joints that move no mass fixed in both models "
        "([model] fix_massless_joints = true)",
    )
    init.add_argument(
        "--turn-base",
        action="store_true",
        help="turn a URDF base frame that faces -x half a turn about z in both models "
        "([model] turn_base = true)",
    )
    init.add_argument("--force", action="store_true", help="replace an existing --out file")

    plan = sub.add_parser("plan", help="task-space references and joint trajectory")
    _add_common(plan)
    plan.add_argument("--scenario", required=True, choices=SCENARIO_CHOICES)

    run = sub.add_parser("run", help="plan and simulate one scenario")
    _add_common(run)
    run.add_argument("--scenario", required=True, choices=SCENARIO_CHOICES)
    run.add_argument(
        "--calibrate",
        action="store_true",
        help="adjust the calibration parameter to the knee power target first",
    )
    run.add_argument("--no-report", action="store_true", help="skip the figures and HTML")

    rep = sub.add_parser("reproduce", help="the paper's experiment: three scenarios, calibrated")
    _add_common(rep)
    rep.add_argument(
        "--method",
        choices=REPRODUCE_METHODS,
        default="both",
        help="the whole-body method: the paper's (kinematic, Eqs. 4-10), the dynamic "
        "resolution (dynamic), or both side by side (both, the default); each into "
        "DIR/<method>/",
    )
    rep.add_argument("--no-report", action="store_true", help="skip the figures and HTML")

    sweep = sub.add_parser("sweep", help="a design study: many points on a Dask cluster")
    sweep.add_argument("study", metavar="STUDY", help="study TOML (keys and values to sweep)")
    sweep.add_argument(
        "--out",
        required=True,
        metavar="DIR",
        help="output folder (sweep.parquet, rows/); the same --out resumes a killed sweep",
    )
    sweep.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="a running Dask scheduler (tcp://host:8786), checked to answer within 5 s; "
        "default: a local cluster here",
    )
    sweep.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="local worker processes, 1 to the cores of this machine (default: one per core)",
    )
    sweep.add_argument(
        "--keep-points", action="store_true", help="also write each run's result folder"
    )
    _add_dry_run(sweep, "runs")
    sweep.add_argument(
        "--force", action="store_true", help="replace a non-empty folder jumpgen did not write"
    )

    opt = sub.add_parser("optimise", help="the highest jump within power caps (on Dask)")
    opt.add_argument("problem", metavar="PROBLEM", help="problem TOML (parameters, bounds, caps)")
    opt.add_argument("--out", required=True, metavar="DIR", help="output folder (the best point)")
    opt.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="a running Dask scheduler (tcp://host:8786); default: a local cluster here",
    )
    opt.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="local worker processes, 1 to the cores of this machine (default: one per core)",
    )
    opt.add_argument("--no-report", action="store_true", help="skip the figures and HTML")
    _add_dry_run(opt, "evaluations")
    opt.add_argument(
        "--force", action="store_true", help="replace a non-empty folder jumpgen did not write"
    )

    exp = sub.add_parser("export", help="a scenario's plan for a joint-level controller")
    exp.add_argument("dir", help="a results folder written by reproduce or run")
    exp.add_argument("--scenario", required=True, choices=SCENARIO_CHOICES)
    exp.add_argument(
        "--rate",
        type=float,
        required=True,
        metavar="HZ",
        help="controller rate [Hz], at most the plan's own (see --upsample)",
    )
    exp.add_argument("--format", choices=("csv", "npz"), default="csv")
    exp.add_argument(
        "--out",
        default=None,
        metavar="FILE",
        help="default: DIR/<scenario>/controller_<rate>hz.<format> (never a file the results "
        "folder holds, a folder, a device or a link)",
    )
    exp.add_argument("--force", action="store_true", help="replace an existing export file")
    exp.add_argument(
        "--upsample",
        action="store_true",
        help="allow a rate above the plan's own (samples between the plan's are the spline's)",
    )
    exp.add_argument(
        "--allow-infeasible",
        action="store_true",
        help="export a plan whose dynamics verdict (plan.json) is infeasible; the file says so",
    )

    rpl = sub.add_parser(
        "replay", help="simulate a controller export through the servos that verified the plan"
    )
    rpl.add_argument("export", metavar="EXPORT", help="a jumpgen export file (.csv or .npz)")
    rpl.add_argument(
        "--robot",
        default=None,
        metavar="PATH",
        help="robot spec TOML (default: the robot copy of the results folder the export is in "
        "or came from)",
    )
    rpl.add_argument(
        "--config",
        default=None,
        metavar="FILE",
        help="configuration TOML, servo gains included (default: the export's results "
        "folder's, with the export's servo gains)",
    )
    rpl.add_argument(
        "--out", default=None, metavar="DIR", help="also write summary.json and sim.csv here"
    )
    rpl.add_argument(
        "--force",
        action="store_true",
        help="replace a non-empty --out folder that jumpgen did not write",
    )

    view = sub.add_parser("view", help="the plan and the simulation in a browser (3D)")
    view.add_argument(
        "dirs",
        nargs="+",
        metavar="DIR",
        help="results folders, or a folder of `jumpgen plan` (one robot menu entry each)",
    )
    view.add_argument(
        "--host",
        default="127.0.0.1",
        help="a name or address of this machine to bind (default 127.0.0.1, loopback only; "
        "0.0.0.0: every interface)",
    )
    view.add_argument(
        "--port", type=int, default=8080, help="port, 0 to 65535 (0: any free one; default 8080)"
    )
    view.add_argument("--scenario", default=None, choices=SCENARIO_CHOICES)
    view.add_argument(
        "--time",
        type=float,
        default=0.0,
        metavar="S",
        help="start position [s], from 0 to the motion's duration",
    )

    report = sub.add_parser("report", help="draw tables, figures and HTML from saved results")
    report.add_argument("dir", help="a results folder written by reproduce or run")
    return p


def _add_dry_run(p: argparse.ArgumentParser, what: str) -> None:
    p.add_argument(
        "--dry-run",
        action="store_true",
        help=f"check every input (the file, each point's configuration, the robots, --out, the "
        f"cluster options) and count the {what}; compute and write nothing",
    )


def _add_robot(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--robot",
        default=None,
        metavar="PATH",
        help="robot spec TOML (default: the built-in WATHLETE-1-class humanoid)",
    )


def _add_common(p: argparse.ArgumentParser) -> None:
    _add_robot(p)
    p.add_argument("--config", default=None, metavar="FILE", help="configuration TOML")
    p.add_argument(
        "--out",
        required=True,
        metavar="DIR",
        help="output folder: written whole, then swapped in; an existing one is replaced only "
        "if it is empty or was written by jumpgen",
    )
    p.add_argument(
        "--force",
        action="store_true",
        help="also replace a non-empty --out folder that jumpgen did not write (never the "
        "current or home folder, one holding them, or one holding the robot files in use)",
    )
