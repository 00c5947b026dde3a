"""Killed, terminated and interrupted commands: old results survive, no process outlives them.

Each test runs the real `jumpgen` command in a child process. The swap tests inject the crash
at an exact instant (a SIGKILL of the child right after a given rename or during the removal
of the old folder, by wrapping `os.replace` / `shutil.rmtree` in the child only); the
reproduce tests kill it from outside while its worker processes calibrate.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time
import uuid
from collections.abc import Iterator
from pathlib import Path

import pytest

from jumpgen.results import MARKER

PLAN_FILES = {MARKER, "plan.json", "references.csv", "trajectory.csv"}
HANG_GUARD_S = 120.0
"""Only a guard against a hung child (never a speed claim: those live in benchmarks/)."""
ORPHAN_GUARD_S = 10.0
"""How long the kernel may take to deliver the workers' parent-death SIGKILL. Not a speed
claim: an orphaned worker would calibrate on for tens of seconds, a killed one is gone at once."""

CHILD = textwrap.dedent(
    """
    import os, shutil, signal, sys
    from jumpgen.results import outdir

    mode, at = sys.argv[1], int(sys.argv[2])
    calls = []
    real_replace, real_rmtree = os.replace, shutil.rmtree

    def die():
        os.kill(os.getpid(), signal.SIGKILL)

    def replace(src, dst, *a, **k):
        real_replace(src, dst, *a, **k)
        if ".jumpgen-" in os.fspath(src) + os.fspath(dst):
            calls.append(src)
            if mode == "replace" and len(calls) == at:
                die()

    def rmtree(path, *a, **k):
        if mode == "rmtree" and ".jumpgen-" in os.fspath(path):
            victims = sorted(p for p in os.listdir(path) if p != outdir.MARKER)
            for name in victims[: len(victims) // 2]:
                p = os.path.join(path, name)
                real_rmtree(p) if os.path.isdir(p) else os.remove(p)
            die()
        return real_rmtree(path, *a, **k)

    def exchange(a, b):
        done = real_exchange(a, b)
        if done and mode == "exchange":
            die()
        return done

    real_exchange = outdir._exchange
    os.replace, shutil.rmtree = replace, rmtree
    if mode in ("replace", "rmtree"):
        outdir._exchange = lambda a, b: False  # the two-rename fallback
    else:
        outdir._exchange = exchange
    from jumpgen.cli.main import main
    raise SystemExit(main(sys.argv[3:]))
    """
)


def _tree(folder: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()
    }


def _jumpgen(*argv: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "jumpgen.cli.main", *argv],
        capture_output=True,
        text=True,
        timeout=HANG_GUARD_S,
        env=env,
        check=False,
    )


def _debris(parent: Path) -> list[str]:
    return sorted(p.name for p in parent.iterdir() if ".jumpgen-" in p.name)


@pytest.fixture(scope="module")
def planned_once(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real `jumpgen plan --scenario no-swing` folder, written once per module (read only)."""
    out = tmp_path_factory.mktemp("old") / "results"
    done = _jumpgen("plan", "--scenario", "no-swing", "--out", str(out))
    assert done.returncode == 0, done.stderr
    return out


@pytest.fixture
def old_results(planned_once: Path, tmp_path: Path) -> Iterator[tuple[Path, dict[str, bytes]]]:
    """A results folder from an earlier run (No Swing plan) and its exact content.

    A copy of `planned_once`: a folder jumpgen wrote is its files and its marker (relative
    names only), so each test gets the same earlier output a plan of its own would write,
    without a child process planning it again for every test.
    """
    out = Path(shutil.copytree(planned_once, tmp_path / "results"))
    yield out, _tree(out)


def _is_complete_new(folder: Path) -> bool:
    names = {p.name for p in folder.iterdir()}
    return names >= PLAN_FILES and "arm_swing" in (folder / "plan.json").read_text()


@pytest.mark.slow
@pytest.mark.parametrize(
    ("mode", "at"),
    [("exchange", 0), ("replace", 1), ("replace", 2), ("rmtree", 0)],
    ids=["after-exchange", "after-first-rename", "after-second-rename", "during-removal"],
)
def test_sigkill_during_the_swap(
    old_results: tuple[Path, dict[str, bytes]], mode: str, at: int
) -> None:
    out, before = old_results
    child = subprocess.run(
        [
            sys.executable,
            "-c",
            CHILD,
            mode,
            str(at),
            "plan",
            "--scenario",
            "arm-swing",
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=HANG_GUARD_S,
        check=False,
    )
    if mode == "exchange" and child.returncode == 0:
        pytest.skip("renameat2(RENAME_EXCHANGE) is not supported on this filesystem")
    assert child.returncode == -signal.SIGKILL, child.stderr
    # Right after the crash: the complete old or the complete new results, or (between the two
    # renames) none at the path, the old ones aside for the next run to restore.
    if out.exists():
        assert _tree(out) == before or _is_complete_new(out)
    else:
        assert (mode, at) == ("replace", 1)
    # The next command on the folder restores / cleans up before doing anything else; `report`
    # then refuses the plan-only folder, so what is left is exactly what it recovered.
    report = _jumpgen("report", str(out))
    assert report.returncode == 2 and "summary.json" in report.stderr
    if (mode, at) == ("replace", 1):
        assert _tree(out) == before  # the old results, restored
    else:
        assert _is_complete_new(out)
    assert _debris(out.parent) == []


def _token_env(token: str) -> dict[str, str]:
    return {**os.environ, "JUMPGEN_TEST_TOKEN": token, "MUJOCO_GL": "egl"}


def _processes_with(token: str) -> list[int]:
    """Live processes (not zombies) whose environment carries `token`."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            environ = (entry / "environ").read_bytes()
            state = (entry / "stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if f"JUMPGEN_TEST_TOKEN={token}".encode() in environ and state != "Z":
            found.append(int(entry.name))
    return found


def _wait_for(predicate: object, what: str, guard_s: float = HANG_GUARD_S) -> None:
    deadline = time.monotonic() + guard_s
    while not predicate():  # type: ignore[operator]
        if time.monotonic() > deadline:
            pytest.fail(f"never happened: {what}")
        time.sleep(0.05)


def _tmp_folder(out: Path) -> Path | None:
    found = [p for p in out.parent.iterdir() if p.name.startswith(f".{out.name}.jumpgen-tmp-")]
    return found[0] if found else None


def _start_reproduce(out: Path, token: str) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "jumpgen.cli.main", "reproduce", "--no-report", "--out", str(out)],
        env=_token_env(token),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )


def _no_survivors(token: str) -> bool:
    return not _processes_with(token)


@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_sigkill_of_reproduce_leaves_old_results_and_no_orphans(
    old_results: tuple[Path, dict[str, bytes]],
) -> None:
    out, before = old_results
    token = uuid.uuid4().hex
    proc = _start_reproduce(out, token)
    _wait_for(lambda: len(_processes_with(token)) >= 3, "the workers started")
    _wait_for(
        lambda: (t := _tmp_folder(out)) is not None and any(p.is_dir() for p in t.iterdir()),
        "the first scenario folder appeared",
    )
    proc.kill()
    proc.wait(timeout=HANG_GUARD_S)
    _wait_for(lambda: _no_survivors(token), "no worker survives", ORPHAN_GUARD_S)
    assert _tree(out) == before
    again = _jumpgen("plan", "--scenario", "no-swing", "--out", str(out))
    assert again.returncode == 0, again.stderr
    assert _debris(out.parent) == []


@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.parametrize(
    ("signum", "code"), [(signal.SIGTERM, 143), (signal.SIGINT, 130)], ids=["SIGTERM", "SIGINT"]
)
def test_signal_to_the_main_process_alone_stops_it_cleanly(
    old_results: tuple[Path, dict[str, bytes]], signum: int, code: int
) -> None:
    out, before = old_results
    token = uuid.uuid4().hex
    proc = _start_reproduce(out, token)
    _wait_for(lambda: len(_processes_with(token)) >= 3, "the workers started")
    proc.send_signal(signum)
    _, err = proc.communicate(timeout=HANG_GUARD_S)
    assert proc.returncode == code, err
    assert "Traceback" not in err
    _wait_for(lambda: _no_survivors(token), "no worker survives", ORPHAN_GUARD_S)
    assert _tree(out) == before
    assert _debris(out.parent) == []  # cleaned up by the command itself
