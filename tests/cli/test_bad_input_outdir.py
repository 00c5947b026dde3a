"""Bad output folders: invalid markers, a user's files in earlier results, locks, full disks.

The `Case` entries run the real `jumpgen` command in a sandbox (the harness: `badinput`) and
must exit 2 after one line naming the bad input, with every file of the sandbox as it was.
The write-error tests run the command in a child whose file-size limit (``RLIMIT_FSIZE``)
makes a write fail part-way, as a full disk does; the lock tests hold an output's lock in a
child process while the command runs.
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from badinput import Case, check_case, snapshot, write

from jumpgen.cli.main import main
from jumpgen.results import outdir, users_files

PLAN = "plan --scenario no-swing"
CHILD_GUARD_S = 120.0
"""A guard against a hung child (never a speed claim)."""


def export_controller(s: Path) -> None:
    """A controller file written into the saved results by the real ``jumpgen export``."""
    assert (
        main(["export", "res", "--scenario", "no-swing", "--rate", "500", "--allow-infeasible"])
        == 0
    )


CASES = [
    # the marker must be jumpgen's
    Case(
        "out-empty-marker",
        f"{PLAN} --out e",
        "holds files that jumpgen did not write (an empty or invalid .jumpgen-results file)",
        lambda s: (write("e/.jumpgen-results", "")(s), write("e/data.csv", "1")(s)),
    ),
    Case(
        "out-foreign-marker",
        f"{PLAN} --out e --config c.toml",
        "an empty or invalid .jumpgen-results file",
        lambda s: (
            write("e/.jumpgen-results", '{"written_by": "someone"}')(s),
            write("e/data.csv", "1")(s),
            write("c.toml", "")(s),
        ),
    ),
    Case(
        "report-empty-marker",
        "report e",
        ".jumpgen-results",
        lambda s: (write("e/.jumpgen-results", "")(s), write("e/summary.json", "{}")(s)),
    ),
    # earlier results holding files that jumpgen did not write
    Case(
        "rerun-with-notes",
        f"{PLAN} --out res",
        "--out 'res': holds files that jumpgen did not write: notes.txt (not in its "
        ".jumpgen-results list); move them out, name another folder, or pass --force",
        write("res/notes.txt", "years of work"),
    ),
    Case(
        "run-with-notes-in-a-scenario",
        "run --scenario no-swing --no-report --out res",
        "no_swing/notes.md",
        write("res/no_swing/notes.md", "tried kp 300"),
    ),
    Case(
        "reproduce-with-exported-controller",
        "reproduce --out res",
        "did not write: no_swing/controller_500",
        export_controller,
    ),
    # paths that cannot be an output folder
    Case(
        "out-under-a-file",
        f"{PLAN} --out u/thesis.txt/sub",
        "u/thesis.txt is a file, not a folder; name a folder",
    ),
    Case(
        "out-not-utf8",
        ("plan", "--scenario", "no-swing", "--out", "o\udcff"),
        "--out 'o\\xff': the name is not valid UTF-8",
    ),
]


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_bad_output_is_one_line_exit_2_and_touches_nothing(
    case: Case, sandbox: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    check_case(case, sandbox, capsys)


def test_users_files_are_replaced_only_with_force(sandbox: Path) -> None:
    (sandbox / "res" / "notes.txt").write_text("mine", encoding="utf-8")
    assert users_files(sandbox / "res") == ["notes.txt"]
    assert main(["plan", "--scenario", "no-swing", "--out", "res", "--force"]) == 0
    assert not (sandbox / "res" / "notes.txt").exists()
    assert users_files(sandbox / "res") == []


# --- one writer at a time -------------------------------------------------------------------

HOLDER = textwrap.dedent(
    """
    import sys, time
    from jumpgen.results import check_output
    check_output(sys.argv[1], lock=True)
    print("held", flush=True)
    time.sleep(120)
    """
)


@pytest.fixture
def held_res(sandbox: Path) -> Iterator[int]:
    """Another process holds the lock of ``res`` (as a running command does); its PID."""
    holder = subprocess.Popen(
        [sys.executable, "-c", HOLDER, "res"], cwd=sandbox, stdout=subprocess.PIPE, text=True
    )
    try:
        assert holder.stdout is not None and holder.stdout.readline() == "held\n"
        yield holder.pid
    finally:
        holder.kill()
        holder.wait()


@pytest.mark.parametrize(
    "argv",
    ["reproduce --out res", "run --scenario no-swing --out res --force", "report res"],
    ids=["reproduce", "run-force", "report"],
)
def test_a_second_writer_is_refused_at_once_naming_the_first(
    held_res: int, sandbox: Path, capsys: pytest.CaptureFixture[str], argv: str
) -> None:
    needle = f"another jumpgen command is writing it now (PID {held_res}: jumpgen"
    check_case(Case("locked", argv, needle), sandbox, capsys)


@pytest.mark.slow
def test_two_commands_at_once_the_second_is_refused(sandbox: Path) -> None:
    """The real race: the second command is refused in one line; the first one's result stays.

    The first (a run: planning and simulation) holds the lock from its output check to its
    swap; the second starts once the lock file names the first.
    """
    (sandbox / "c.toml").write_text("[slip]\nstiffness_n_per_m = 6000\n", encoding="utf-8")
    cmd = [sys.executable, "-m", "jumpgen.cli.main"]
    first = subprocess.Popen(
        [*cmd, "run", "--scenario", "no-swing", "--no-report", "--out", "same"],
        cwd=sandbox,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    lock = outdir._lock_file(outdir.final_path(str(sandbox / "same")))
    try:
        while not _held_by(lock, first.pid):  # the first has checked its output
            assert first.poll() is None, first.communicate()[1]
            time.sleep(0.01)
        second = subprocess.run(
            [*cmd, "plan", "--scenario", "no-swing", "--config", "c.toml", "--out", "same"],
            cwd=sandbox,
            capture_output=True,
            text=True,
            timeout=CHILD_GUARD_S,
            check=False,
        )
    finally:
        _, first_err = first.communicate(timeout=CHILD_GUARD_S)
    assert first.returncode == 0, first_err
    assert second.returncode == 2, second.stderr
    assert second.stderr.count("\n") == 1, second.stderr
    assert f"(PID {first.pid}: jumpgen run --scenario no-swing --no-report --out same)" in (
        second.stderr
    )
    plan = json.loads((sandbox / "same" / "no_swing" / "plan.json").read_text(encoding="utf-8"))
    assert plan["config"]["slip"]["stiffness_n_per_m"] != 6000  # the first's, not the second's


def _held_by(lock: Path, pid: int) -> bool:
    try:
        return bool(json.loads(lock.read_text(encoding="utf-8"))["pid"] == pid)
    except (OSError, ValueError, KeyError):
        return False


# --- write errors: the old files stay whole, the message names the file ---------------------

LIMITED = textwrap.dedent(
    """
    import resource, sys
    limit = int(sys.argv[1])
    resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    from jumpgen.cli.main import main
    raise SystemExit(main(sys.argv[2:]))
    """
)


def _limited(sandbox: Path, limit_bytes: int, *argv: str) -> tuple[int, str]:
    """Run `jumpgen` in a child whose files may not grow beyond `limit_bytes`."""
    done = subprocess.run(
        [sys.executable, "-c", LIMITED, str(limit_bytes), *argv],
        cwd=sandbox,
        capture_output=True,
        text=True,
        timeout=CHILD_GUARD_S,
        check=False,
    )
    return done.returncode, done.stderr


@pytest.mark.slow
def test_a_report_that_cannot_be_written_leaves_the_old_report_whole(sandbox: Path) -> None:
    assert main(["report", "res"]) == 0
    html = sandbox / "res" / "report.html"
    limit = html.stat().st_size - 1  # every other file of the report is smaller
    before = snapshot(sandbox / "res")  # (the child's matplotlib caches into the home folder)
    code, err = _limited(sandbox, limit, "report", "res")
    assert code == 2, err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert "res: cannot write report.html (File too large); nothing was replaced" in err
    assert snapshot(sandbox / "res") == before
    # the report's files are jumpgen's: a new run may replace the folder
    assert users_files(sandbox / "res") == []
    assert main(["plan", "--scenario", "no-swing", "--out", "res"]) == 0


def test_a_run_that_cannot_write_names_the_file(sandbox: Path) -> None:
    before = snapshot(sandbox)
    code, err = _limited(sandbox, 200_000, "plan", "--scenario", "no-swing", "--out", "res")
    assert code == 2, err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert "--out 'res': cannot write " in err and ".csv in it (File too large)" in err
    assert snapshot(sandbox) == before
