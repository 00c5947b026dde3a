"""Bad input of `jumpgen export`, `jumpgen replay` and the single-file outputs (`robot init
--out`, `export --out`); the harness: `badinput`.

Each case runs the real command in a sandbox (``res/``: a No Swing results folder, whose
plan is infeasible) and must exit 2 after one line naming the bad input, with every file of
the sandbox as it was. Rates are refused before anything is allocated (`--rate 1e9` runs as
a child process, which must exit within the harness's time: a guard).
"""

from __future__ import annotations

import json
import os
import shutil
import stat
from collections.abc import Callable
from pathlib import Path

import pytest
from badinput import Case, check_case, write

from jumpgen.cli.main import main
from jumpgen.results import MARKER

EXPORT = "export res --scenario no-swing --allow-infeasible"
BUDGET = "budget of 5,000,000 values"


def exported(rel: str, *extra: str) -> Callable[[Path], None]:
    """A real export of the sandbox's results, written to `rel` (then edited by `extra`)."""

    def setup(s: Path) -> None:
        argv = [*EXPORT.split(), "--rate", "100", "--out", str(s / rel), *extra]
        assert main(argv) == 0

    return setup


def sidecar_edit(rel: str, key: str, value: object) -> Callable[[Path], None]:
    def setup(s: Path) -> None:
        exported(rel)(s)
        side = s / (rel + ".json")
        meta = json.loads(side.read_text(encoding="utf-8"))
        meta[key] = value
        side.write_text(json.dumps(meta), encoding="utf-8")

    return setup


CASES = [
    # the rate: refused before any work, the budget named
    *(
        Case(
            f"rate-{name}",
            f"{EXPORT} --rate {value} --upsample",
            BUDGET,
            child=value == "1e9",  # grew to 22.7 GB before: a guard against a hang
        )
        for name, value in (
            ("1e300", "1e300"),
            ("1e9", "1e9"),
            ("1e7", "1e7"),
            ("nan", "nan"),
            ("inf", "inf"),
            ("zero", "0"),
            ("negative", "-1"),
        )
    ),
    Case("rate-above-plan", f"{EXPORT} --rate 1001", "above the plan's own rate of 1000 Hz"),
    Case("rate-text", f"{EXPORT} --rate fast", "--rate: invalid float value: 'fast'"),
    Case("rate-1e308", f"{EXPORT} --rate 1e308 --upsample", BUDGET),
    Case(
        "replay-sidecar-broken",
        "replay u/c.csv",
        "no valid 'rate_hz'",
        sidecar_edit("u/c.csv", "rate_hz", "fast"),
    ),
    Case(
        "replay-sidecar-not-json",
        "replay u/c.csv",
        "not a readable controller export",
        lambda s: (exported("u/c.csv")(s), (s / "u" / "c.csv.json").write_text("{")),
    ),
    # the verdict
    Case(
        "infeasible-torques",
        "export res --scenario no-swing --rate 100",
        "no_swing's plan is infeasible (plan.json): cop",
    ),
    Case(  # the layout `jumpgen plan --out pf` writes: the plan's files at the top
        "plan-folder",
        "export pf --scenario no-swing --rate 100",
        "is a `jumpgen plan` folder",
        lambda s: (
            shutil.copytree(s / "res" / "no_swing", s / "pf"),
            shutil.copy(s / "res" / MARKER, s / "pf"),
        ),
    ),
    Case("no-results-folder", "export u --scenario no-swing --rate 100", "not a jumpgen results"),
    Case(
        "scenario-not-in-results",
        "export res --scenario arm-swing --rate 100 --allow-infeasible",
        "holds no arm_swing plan",
    ),
    # export --out: a single file, never the results' own, a device, a folder or a link
    Case(
        "export-out-trajectory",
        f"{EXPORT} --rate 100 --out res/no_swing/trajectory.csv --force",
        "is a file of the results folder",
    ),
    Case(
        "export-out-plan-json",
        f"{EXPORT} --rate 100 --out res/no_swing/plan.json --force",
        "is a file of the results folder",
    ),
    Case(
        "export-out-robot-copy",
        f"{EXPORT} --rate 100 --out res/robot/robot.toml --force",
        "is a file of the results folder",
    ),
    Case(
        "export-out-sidecar-clobbers-results",
        f"{EXPORT} --rate 100 --out res/summary --force",
        "is a file of the results folder",
    ),
    Case(
        "export-out-user-note-in-results",
        f"{EXPORT} --rate 100 --out res/notes.txt --force",
        "is a file of the results folder",
        write("res/notes.txt", "my notes"),
    ),
    Case(
        "export-out-exists",
        f"{EXPORT} --rate 100 --out u/thesis.txt",
        "u/thesis.txt exists; it is never replaced unless --force",
    ),
    Case("export-out-folder", f"{EXPORT} --rate 100 --out u --force", "is a folder"),
    Case("export-out-link", f"{EXPORT} --rate 100 --out link --force", "symbolic link"),
    Case(
        "export-out-link-to-file",
        f"{EXPORT} --rate 100 --out u/l.csv --force",
        "symbolic link",
        lambda s: (s / "u" / "l.csv").symlink_to("thesis.txt"),
    ),
    Case("export-out-no-folder", f"{EXPORT} --rate 100 --out nope/x.csv", "does not exist"),
    Case("export-out-under-file", f"{EXPORT} --rate 100 --out u/thesis.txt/x", "not a folder"),
    Case("export-out-dev-full", f"{EXPORT} --rate 100 --out /dev/full --force", "device"),
    Case("export-out-dev-null", f"{EXPORT} --rate 100 --out /dev/null --force", "device"),
    Case("export-out-empty", f"{EXPORT} --rate 100 --out=", "an empty path"),
    Case(
        "export-out-read-only",
        f"{EXPORT} --rate 100 --out ro/x.csv",
        "permission denied",
        lambda s: ((s / "ro").mkdir(), (s / "ro").chmod(0o555)),
        unprivileged=True,
    ),
    # robot init --out: never the maker's model, a results file, a device
    Case(
        "init-out-is-the-model",
        "robot init my/compact.xml --out my/compact.xml --force",
        "which this command reads",
    ),
    Case(
        "init-out-is-the-model-hard-link",
        "robot init my/compact.xml --out my/hard.xml --force",
        "which this command reads",
        lambda s: os.link(s / "my" / "compact.xml", s / "my" / "hard.xml"),
    ),
    Case(
        "init-out-results-file",
        "robot init my/compact.xml --out res/robot/robot.toml --force",
        "is a file of the results folder",
    ),
    Case("init-out-dev-full", "robot init my/compact.xml --out /dev/full --force", "device"),
    Case("init-out-folder", "robot init my/compact.xml --out u --force", "is a folder"),
    Case("init-out-no-folder", "robot init my/compact.xml --out nope/r.toml", "does not exist"),
    Case(  # the draft is loaded beside --out: the message names --out, not the temporary file
        "init-draft-fails-names-out",
        "robot init my/compact.xml --out u/r.toml --knee 2",
        "u/r.toml: stance.hip",
    ),
    # replay
    Case("replay-missing", "replay nope.csv", "nope.csv: file not found"),
    Case("replay-folder", "replay u", "a folder, not a controller export"),
    Case("replay-not-an-export", "replay u/thesis.txt", "no sidecar thesis.txt.json"),
    Case(
        "replay-broken-npz",
        "replay u/x.npz",
        "not a readable controller export",
        write("u/x.npz", b"PK\x03\x04 broken"),
    ),
    Case(
        "replay-old-format",
        "replay u/c.csv",
        "format version 1",
        sidecar_edit("u/c.csv", "format_version", 1),
    ),
    Case(
        "replay-robot-unknown",
        "replay u/c.csv",
        "pass --robot SPEC",
        sidecar_edit("u/c.csv", "source", "/nonexistent/res"),
    ),
    Case(
        "replay-robot-missing",
        "replay u/c.csv --robot nope.toml",
        "nope.toml",
        exported("u/c.csv"),
    ),
    Case(
        "replay-other-robot",
        "replay u/c.csv --robot my/robot.toml",
        "are not robot",
        exported("u/c.csv"),
    ),
    Case(
        "replay-out-user-folder",
        "replay res/no_swing/c.csv --out u",
        "did not write",
        exported("res/no_swing/c.csv"),
    ),
    Case(
        "replay-out-holds-the-export",
        "replay res/no_swing/c.csv --out res --force",
        "which this run uses",
        exported("res/no_swing/c.csv"),
    ),
    Case(
        "replay-config-missing",
        "replay u/c.csv --config nope.toml",
        "nope.toml",
        exported("u/c.csv"),
    ),
]


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_bad_input(case: Case, sandbox: Path, capsys: pytest.CaptureFixture[str]) -> None:
    check_case(case, sandbox, capsys)


@pytest.mark.parametrize("command", ["export", "init"])
def test_a_fifo_is_never_replaced(
    command: str, sandbox: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A named pipe (outside the sandbox, whose snapshot would block reading it)."""
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    argv = (
        (*EXPORT.split(), "--rate", "100", "--out", str(fifo), "--force")
        if command == "export"
        else ("robot", "init", "my/compact.xml", "--out", str(fifo), "--force")
    )
    check_case(Case(f"{command}-out-fifo", argv, "fifo"), sandbox, capsys)
    assert stat.S_ISFIFO(fifo.stat().st_mode)


def test_root_cannot_replace_a_device(
    sandbox: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """As root, a device node of its own (a copy of /dev/null's numbers) stays a device."""
    if os.geteuid() != 0:
        pytest.skip("only root can make a device node")
    node = tmp_path / "null"
    os.mknod(node, 0o666 | stat.S_IFCHR, os.stat("/dev/null").st_rdev)
    argv = (*EXPORT.split(), "--rate", "100", "--out", str(node), "--force")
    check_case(Case("export-out-device", argv, "character device"), sandbox, capsys)
    assert stat.S_ISCHR(node.stat().st_mode)
