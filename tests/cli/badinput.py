"""The bad-input harness: a case, its sandbox and the one check every case must pass.

A case builds its input inside a sandbox folder (a user's folder ``u/``, a robot ``my/``, saved
results ``res/``, a link ``link``, a home folder), runs the real `jumpgen` command (in-process,
or as a child process for the cases about hangs and leftover processes) and passes when it
exits with code 2 after one line on stderr naming the bad input, with every file and folder
of the sandbox (hidden ones included) as it was. Each area's cases live in a
``test_bad_input*.py`` file of their own; the fixtures are in ``conftest.py``.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest

from jumpgen.cli.main import main
from jumpgen.results import MARKER
from processes import session_members
from unprivileged import unprivileged

COMPACT = Path(__file__).resolve().parents[1] / "data" / "compact"
G1_SPEC = Path(__file__).resolve().parents[2] / "robots" / "g1" / "robot.toml"
G1_CONFIG_LINE = 'config = "../../configs/g1.toml"\n'  # relative: not valid in a copy
CHILD_GUARD_S = 60.0
"""A child case that has not exited by then hangs (a guard, never a speed claim)."""


@dataclass(frozen=True)
class Case:
    """One bad input.

    Attributes:
        name: Test id.
        argv: The command line; ``{S}`` stands for the sandbox folder.
        needle: Text the one error line must contain.
        setup: Prepares the sandbox (beyond the common content).
        unprivileged: Run as a non-root user (the case is about permissions).
        child: Run as a child process (the case is about a hang or a leftover process): it
            must exit within `CHILD_GUARD_S` and leave no process of its group behind.
        env: Environment variables set for the command.
    """

    name: str
    argv: str | tuple[str, ...]
    needle: str
    setup: Callable[[Path], None] | None = None
    unprivileged: bool = False
    child: bool = False
    env: tuple[tuple[str, str], ...] = ()

    def arguments(self, home: str) -> list[str]:
        """The command line: a string split on spaces (``{HOME}`` replaced), or the tuple."""
        if isinstance(self.argv, tuple):
            return list(self.argv)
        return [a for a in self.argv.replace("{HOME}", home).split(" ") if a]


def write(rel: str, text: str | bytes, mode: int | None = None) -> Callable[[Path], None]:
    def setup(s: Path) -> None:
        p = s / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(text, bytes):
            p.write_bytes(text)
        else:
            p.write_text(text, encoding="utf-8")
        if mode is not None:
            p.chmod(mode)

    return setup


def chmod(rel: str, mode: int) -> Callable[[Path], None]:
    return lambda s: (s / rel).chmod(mode)


def file_edit(rel: str, old: str, new: str) -> Callable[[Path], None]:
    """The sandbox file `rel` with its text `old` (which must be there) replaced by `new`."""

    def setup(s: Path) -> None:
        path = s / rel
        text = path.read_text(encoding="utf-8")
        assert old in text
        path.write_text(text.replace(old, new), encoding="utf-8")

    return setup


def spec_edit(old: str, new: str) -> Callable[[Path], None]:
    """The sandbox robot's spec (``my/robot.toml``) with one edit."""
    return file_edit("my/robot.toml", old, new)


def g1_edit(old: str, new: str) -> Callable[[Path], None]:
    """The G1's spec (a maker's URDF) in ``g1/robot.toml``, with one edit."""

    def setup(s: Path) -> None:
        text = G1_SPEC.read_text(encoding="utf-8").replace(G1_CONFIG_LINE, "")
        assert old in text
        (s / "g1").mkdir()
        (s / "g1" / "robot.toml").write_text(text.replace(old, new), encoding="utf-8")

    return setup


def mjcf_break(s: Path) -> None:
    mjcf = s / "my" / "compact.xml"
    mjcf.write_text(mjcf.read_text(encoding="utf-8").replace("<body ", "<bdoy ", 1))


def sim_csv(edit: Callable[[bytes], bytes]) -> Callable[[Path], None]:
    def setup(s: Path) -> None:
        p = s / "res" / "no_swing" / "sim.csv"
        p.write_bytes(edit(p.read_bytes()))

    return setup


def one_text_cell(data: bytes) -> bytes:
    lines = data.split(b"\n")
    cells = lines[5].split(b",")
    cells[3] = b"oops"
    lines[5] = b",".join(cells)
    return b"\n".join(lines)


def foreign_results(s: Path) -> None:
    """A copy of real results' files in a folder jumpgen did not write (no marker)."""
    for p in (s / "res").iterdir():
        if p.is_file() and p.name != MARKER:
            shutil.copy(p, s / "u")


def cfg(text: str) -> Callable[[Path], None]:
    return write("c.toml", text)


def snapshot(folder: Path) -> dict[str, object]:
    """Every entry below `folder`: files by content, links by target, folders by mode."""
    snap: dict[str, object] = {}
    for p in sorted(folder.rglob("*")):
        rel = str(p.relative_to(folder))
        if p.is_symlink():
            snap[rel] = ("link", os.readlink(p))
        elif p.is_dir():
            snap[rel] = ("dir", p.stat().st_mode)
        else:
            snap[rel] = ("file", p.stat().st_mode, p.read_bytes())
    return snap


def _run_in_process(
    case: Case, argv: list[str], capsys: pytest.CaptureFixture[str]
) -> tuple[int, str]:
    capsys.readouterr()
    with pytest.MonkeyPatch.context() as mp:
        for key, value in case.env:
            mp.setenv(key, value)
        with unprivileged(case.unprivileged):
            try:
                code = main(argv)
            except SystemExit as exc:  # argparse usage errors
                code = exc.code  # type: ignore[assignment]
    return int(code), capsys.readouterr().err


def _run_child(case: Case, argv: list[str], sandbox: Path) -> tuple[int, str]:
    # matplotlib's font cache goes outside the sandbox (a cache, not the user's files)
    mpl = os.path.join(tempfile.gettempdir(), "jumpgen-test-mplconfig")
    env = {**os.environ, "MPLCONFIGDIR": mpl, **dict(case.env)}
    proc = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "from jumpgen.cli.main import main; raise SystemExit(main())",
            *argv,
        ],
        cwd=sandbox,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )
    try:
        _, err = proc.communicate(timeout=CHILD_GUARD_S)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, 9)
        proc.communicate()
        pytest.fail(f"{case.name}: no exit within {CHILD_GUARD_S:.0f} s (a hang)")
    leftover = session_members(proc.pid)
    if leftover:
        os.killpg(proc.pid, 9)
    assert not leftover, f"{case.name}: processes left behind: {leftover}"
    return proc.returncode, err.decode("utf-8", "replace")


def check_case(case: Case, sandbox: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Run `case` in `sandbox`: exit 2, one line naming ``case.needle``, the sandbox unchanged."""
    if case.setup is not None:
        case.setup(sandbox)
    argv = case.arguments(os.environ["HOME"])
    before = snapshot(sandbox)
    assert (sandbox / "res" / MARKER).is_file()
    if case.child:
        code, err = _run_child(case, argv, sandbox)
    else:
        code, err = _run_in_process(case, argv, capsys)
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err and case.needle in lines[0], err
    assert snapshot(sandbox) == before
