"""Bad input of the planning, run, robot, sweep and report commands (the harness: `badinput`).

Each case runs the real `jumpgen` command in a sandbox and must exit 2 after one line naming
the bad input, with every file of the sandbox as it was. Cases about permissions run with the
effective user id of `nobody` (root ignores permissions); they are skipped, with the reason,
where that cannot be arranged.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from badinput import (
    Case,
    cfg,
    check_case,
    chmod,
    foreign_results,
    g1_edit,
    mjcf_break,
    one_text_cell,
    sim_csv,
    spec_edit,
    write,
)

PLAN = "plan --scenario arm-swing"
CASES = [
    # output folders: never a user's, the current, the home folder or the robot's own
    Case("out-dot", f"{PLAN} --out .", "current folder"),
    Case("out-dot-force", f"{PLAN} --out . --force", "current folder"),
    Case("out-empty", f"{PLAN} --out=", "empty path"),
    Case("out-parent-force", f"{PLAN} --out .. --force", "current folder"),
    Case("out-home-force", f"{PLAN} --out {{HOME}} --force", "home folder"),
    Case("out-user-folder", f"{PLAN} --out u", "did not write"),
    Case("run-user-folder", "run --scenario no-swing --out u", "did not write"),
    Case("reproduce-user-folder", "reproduce --out u", "did not write"),
    Case("out-robot-folder", f"{PLAN} --robot my/robot.toml --out my", "which this run uses"),
    Case(
        "out-robot-folder-force",
        f"{PLAN} --robot my/robot.toml --out my --force",
        "which this run uses",
    ),
    Case(
        "out-config-folder",
        f"{PLAN} --config cfgdir/c.toml --out cfgdir",
        "which this run uses",
        write("cfgdir/c.toml", ""),
    ),
    Case("out-symlink", f"{PLAN} --out link", "symbolic link"),
    Case("out-symlink-force", f"{PLAN} --out link --force", "symbolic link"),
    Case("out-file", f"{PLAN} --out u/thesis.txt --force", "not a folder"),
    Case(
        "out-under-read-only",
        f"{PLAN} --out ro/new",
        "permission denied",
        lambda s: ((s / "ro").mkdir(), (s / "ro").chmod(0o555)),
        unprivileged=True,
    ),
    Case(
        "out-read-only-results",
        f"{PLAN} --out res",
        "read-only",
        chmod("res", 0o555),
        unprivileged=True,
    ),
    # configuration files and values
    Case("config-missing", f"{PLAN} --config nope.toml --out o", "nope.toml"),
    Case("config-folder", f"{PLAN} --config u --out o", "--config"),
    Case(
        "config-unreadable",
        f"{PLAN} --config c.toml --out o",
        "c.toml",
        write("c.toml", "", mode=0o000),
        unprivileged=True,
    ),
    Case("config-bad-toml", f"{PLAN} --config c.toml --out o", "valid TOML", cfg("[slip\n")),
    Case(
        "config-unknown-key",
        f"{PLAN} --config c.toml --out o",
        "slip.stiffnes",
        cfg("[slip]\nstiffnes = 1\n"),
    ),
    Case(
        "config-max-flight",
        f"{PLAN} --config c.toml --out o",
        "sim.max_flight_s",
        cfg("[sim]\nmax_flight_s = 1e300\n"),
    ),
    Case(
        "config-stiffness",
        f"{PLAN} --config c.toml --out o",
        "slip.stiffness_n_per_m",
        cfg("[slip]\nstiffness_n_per_m = 1e300\n"),
    ),
    Case(
        "config-timestep",
        "run --scenario no-swing --config c.toml --out o",
        "sim.timestep_s",
        cfg("[sim]\ntimestep_s = 1e-9\n"),
    ),
    Case(
        "config-settle",
        "run --scenario no-swing --config c.toml --out o",
        "sim.settle_s",
        cfg("[sim]\nsettle_s = 1e9\n"),
    ),
    Case(
        "config-no-takeoff",
        f"{PLAN} --config c.toml --out res",
        "take-off",
        cfg("[slip]\nstroke_amplitude_m = 0.001\n"),
    ),
    # robot specs and models
    Case("spec-missing", f"{PLAN} --robot nope.toml --out o", "nope.toml"),
    Case(
        "spec-unreadable",
        f"{PLAN} --robot my/robot.toml --out o",
        "robot.toml",
        chmod("my/robot.toml", 0o000),
        unprivileged=True,
    ),
    Case(
        "spec-misspelt-table",
        f"{PLAN} --robot my/robot.toml --out o",
        "limit",
        spec_edit("[limits]", "[limit]"),
    ),
    Case("mjcf-error", f"{PLAN} --robot my/robot.toml --out o", "compact.xml", mjcf_break),
    Case(
        "urdf-unknown-link",
        "robot info --robot g1/robot.toml",
        "contacts.toe.left names link 'left_foot'",
        g1_edit('toe = { left = "left_ankle_roll_link"', 'toe = { left = "left_foot"'),
    ),
    Case(
        "urdf-contact-outside-foot",
        "robot info --robot g1/robot.toml",
        "contacts.heel.left point [-0.5, 0.0, -0.03] m lies 0.434 m outside link",
        g1_edit("point_m = [-0.05, 0.0, -0.03]", "point_m = [-0.5, 0.0, -0.03]"),
    ),
    Case(
        "urdf-missing-package-root",
        f"{PLAN} --robot g1/robot.toml --out o",
        "no package root holds package 'g1_robots'",
        g1_edit("package://example-robot-data/robots/", "package://g1_robots/"),
    ),
    Case(
        "urdf-package-root-not-a-folder",
        "robot info --robot g1/robot.toml",
        "package_roots entry 'ros_ws/src'",
        g1_edit('name = "g1"', 'name = "g1"\npackage_roots = ["ros_ws/src"]'),
    ),
    Case(
        "urdf-torque-unknown-joint",
        "robot info --robot g1/robot.toml",
        "limits.torque_nm.left_knee names joint 'left_knee'",
        g1_edit('ankle = "flat"', 'ankle = "flat"\n[limits]\ntorque_nm = { left_knee = 90.0 }'),
    ),
    Case(
        "init-out-exists",
        "robot init my/compact.xml --out u/thesis.txt",
        "u/thesis.txt exists; it is never replaced unless --force",
    ),
    Case("init-not-a-model", "robot init u/thesis.txt --out r.toml", "allowed: .urdf, .xml"),
    Case("init-model-missing", "robot init my/nope.urdf --out r.toml", "my/nope.urdf"),
    # sweeps
    Case("sweep-study-missing", "sweep nope.toml --out o", "nope.toml"),
    Case(
        "sweep-bad-key",
        "sweep s.toml --out o",
        "slip.stiffnes_n_per_m",
        write("s.toml", '[grid]\n"slip.stiffnes_n_per_m" = [1.0]\n'),
    ),
    Case(
        "sweep-into-a-users-folder",
        "sweep s.toml --out u",
        "holds files that jumpgen did not write",
        write("s.toml", '[grid]\n"slip.stiffness_n_per_m" = [5000.0]\n'),
    ),
    Case(
        "sweep-work-folder-not-ours",
        "sweep s.toml --out o",
        "was not written by jumpgen",
        lambda s: (
            write("s.toml", '[grid]\n"slip.stiffness_n_per_m" = [5000.0]\n')(s),
            write(".o.jumpgen-sweep/notes.txt", "mine")(s),
        ),
    ),
    Case(
        "sweep-no-workers",
        "sweep s.toml --out o --workers 0",
        "--workers = 0",
        write("s.toml", '[grid]\n"slip.stiffness_n_per_m" = [5000.0]\n'),
    ),
    # report of a results folder
    Case("report-missing", "report nope", "nope"),
    Case("report-not-results", "report u", ".jumpgen-results"),
    Case("report-foreign-results", "report u", ".jumpgen-results", foreign_results),
    Case("report-binary-csv", "report res", "sim.csv", sim_csv(lambda b: bytes(range(256)) * 40)),
    Case("report-text-cell", "report res", "sim.csv", sim_csv(one_text_cell)),
    Case("report-read-only", "report res", "res", chmod("res", 0o555), unprivileged=True),
    # usage errors
    Case("unknown-scenario", "plan --scenario moon-jump --out o", "moon-jump"),
    Case("missing-out", "plan --scenario no-swing", "--out"),
    Case("unknown-flag", f"{PLAN} --out o --fast", "--fast"),
]


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_bad_input_is_one_line_exit_2_and_touches_nothing(
    case: Case, sandbox: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    check_case(case, sandbox, capsys)
