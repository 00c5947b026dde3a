"""Bad input of `jumpgen view` (the harness: `badinput`).

The port, the host and the start time are checked before the server starts: a port out of
range once printed a thread's traceback and kept running; a host that is not this machine's
(or no host at all) kept retrying for minutes in silence, or bound every interface; a start
time outside the motion was accepted. Each is now one line and exit code 2. The cases about a
hang or a thread left running run as a child process, which must exit within the harness's
guard and leave no process behind.
"""

from __future__ import annotations

import os
import select
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest
from badinput import Case, check_case

VIEW = "view res --port 0"
MAIN = "from jumpgen.cli.main import main; raise SystemExit(main())"
MPL = (("MPLCONFIGDIR", os.path.join(tempfile.gettempdir(), "jumpgen-test-mplconfig")),)
"""A child's matplotlib writes its font cache here, not into the sandbox's home folder."""
CASES = [
    Case("view-not-results", "view u --port 0", "not a jumpgen results folder"),
    Case(
        "view-port-too-big",
        "view res --port 70000",
        "--port 70000: not a TCP port",
        child=True,
        env=MPL,
    ),
    Case(
        "view-port-negative", "view res --port -1", "--port -1: not a TCP port", child=True, env=MPL
    ),
    Case("view-time-negative", f"{VIEW} --time -5", "--time -5.0: not a time of the motion"),
    Case("view-time-nan", f"{VIEW} --time nan", "--time nan: not a time of the motion"),
    Case("view-time-huge", f"{VIEW} --time 1e300", "--time 1e+300: not a time of the motion"),
    Case("view-scenario-absent", f"{VIEW} --scenario arm-swing", "--scenario 'arm-swing': not in"),
    Case(
        "view-host-not-this-machine",
        f"{VIEW} --host 8.8.8.8",
        "--host '8.8.8.8': cannot listen on 8.8.8.8",
        child=True,
        env=MPL,
    ),
    Case(
        "view-host-not-a-name",
        ("view", "res", "--port", "0", "--host", "not a host"),
        "--host 'not a host': does not resolve",
        child=True,
        env=MPL,
    ),
    Case("view-host-empty", f"{VIEW} --host=", "--host '': empty", child=True, env=MPL),
]


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_bad_input_is_one_line_exit_2_and_touches_nothing(
    case: Case, sandbox: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    check_case(case, sandbox, capsys)


def test_the_allowed_times_are_the_motion_s(
    sandbox: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The time error names the range: from 0 to the duration of the saved motion."""
    from jumpgen.cli.main import main

    assert main(["view", "res", "--port", "0", "--time", "-5"]) == 2
    err = capsys.readouterr().err
    assert "allowed 0 to " in err and "s (the duration of No Swing in res)" in err


def _ipv6_loopback() -> bool:
    try:
        with socket.socket(socket.AF_INET6, socket.SOCK_STREAM) as s:
            s.bind(("::1", 0))
    except OSError:
        return False
    return True


@pytest.mark.skipif(not _ipv6_loopback(), reason="no IPv6 loopback on this machine")
def test_ipv6_loopback_is_called_loopback(sandbox: Path) -> None:
    """`--host ::1` serves this machine only, and says so (with the address in brackets)."""
    proc = subprocess.Popen(
        [sys.executable, "-c", MAIN, "view", "res", "--port", "0", "--host", "::1"],
        cwd=sandbox,
        env={**os.environ, **dict(MPL)},
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )
    assert proc.stderr is not None
    try:
        line = b""
        deadline = time.monotonic() + 60.0  # a guard, never a speed claim
        while b"\n" not in line and time.monotonic() < deadline:
            if select.select([proc.stderr], [], [], 1.0)[0]:
                chunk = os.read(proc.stderr.fileno(), 4096)
                if not chunk:
                    break
                line += chunk
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=60.0)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    first = line.decode().splitlines()[0]
    assert first.startswith("jumpgen view: http://[::1]:") and "(loopback only;" in first
