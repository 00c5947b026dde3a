"""Bad input of ``jumpgen sweep``, ``jumpgen optimise`` and ``jumpgen report`` on a sweep.

Each case runs the real command in the sandbox of `badinput` and must exit 2 after one line
naming the bad input, with every file of the sandbox as it was (a sweep's work folder is not
created). The cluster options are checked by one function for both commands, so each address
case runs against both. Cases that hung before (a server that is not Dask, more workers than
cores) run as child processes: they must exit within the harness's guard and leave no process.
"""

from __future__ import annotations

import http.server
import json
import socket
import threading
from collections.abc import Iterator
from pathlib import Path

import pytest
from badinput import Case, check_case, write

from jumpgen.experiments.study import MAX_POINTS
from jumpgen.experiments.sweep import local_cores
from jumpgen.results.sweep_table import SWEEP_JSON, SWEEP_PARQUET, write_sweep_table

STUDY = '[grid]\n"slip.stiffness_n_per_m" = [5000.0]\n'
LANDING_STUDY = '[grid]\n"slip.stiffness_n_per_m" = [5000.0]\n"sim.landing" = ["controlled"]\n'
NO_LANDING_STUDY = '[grid]\n"slip.stiffness_n_per_m" = [5000.0]\n"sim.landing" = ["none"]\n'
"""A study with the jump-only verification (the default simulates the landing)."""
PROBLEM = """scenario = "arm-swing"
[parameters]
"arm.top_time_s" = [0.45, 0.75]
[caps.peak_power_w]
knee = 400.0
[optimiser]
maxiter = 1
popsize = 2
"""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


HTTP_PORT = _free_port()
"""An HTTP server listens here during these tests (`http_server`): not a Dask scheduler."""
CLOSED_PORT = _free_port()
"""Nothing listens here."""


@pytest.fixture(scope="module", autouse=True)
def http_server() -> Iterator[None]:
    """A plain HTTP server on 127.0.0.1:`HTTP_PORT` (in a thread of the test process)."""

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, format: str, *args: object) -> None:
            pass

    server = http.server.ThreadingHTTPServer(("127.0.0.1", HTTP_PORT), Quiet)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield
    finally:
        server.shutdown()
        server.server_close()


def _sweep_folder(edit: dict[str, object]) -> object:
    """A sweep folder ``sw/`` written by the sweep's table writer, one cell edited."""

    def setup(s: Path) -> None:
        folder = s / "sw"
        folder.mkdir()
        row = {
            "point": 0,
            "run_id": "a",
            "robot": "r",
            "scenario": "no_swing",
            "calibrate": False,
            "slip.stiffness_n_per_m": 5000.0,
            "status": "jumped",
            "message": "",
            "jump_height_m": 0.1,
            **edit,
        }
        write_sweep_table(folder / SWEEP_PARQUET, [row], ["slip.stiffness_n_per_m"])
        info = {"study": "t", "keys": ["slip.stiffness_n_per_m"], "scenarios": ["no_swing"]}
        (folder / SWEEP_JSON).write_text(json.dumps(info), encoding="utf-8")

    return setup


def _both(name: str, options: tuple[str, ...], needle: str, child: bool = False) -> list[Case]:
    """The same cluster options given to sweep and to optimise."""
    return [
        Case(
            f"sweep-{name}",
            ("sweep", "s.toml", "--out", "o", *options),
            needle,
            write("s.toml", STUDY),
            child=child,
        ),
        Case(
            f"optimise-{name}",
            ("optimise", "p.toml", "--out", "o", *options),
            needle,
            write("p.toml", PROBLEM),
            child=child,
        ),
    ]


def _problem(old: str, new: str) -> object:
    assert old in PROBLEM
    return write("p.toml", PROBLEM.replace(old, new))


def _no_landing_problem(caps: str) -> object:
    """An optimise problem whose configuration (nl.toml) has the jump-only verification."""
    problem = write(
        "p.toml",
        'config = "nl.toml"\n'
        + PROBLEM.replace("[caps.peak_power_w]", caps + "[caps.peak_power_w]"),
    )
    config = write("nl.toml", '[sim]\nlanding = "none"\n')

    def setup(s: Path) -> None:
        config(s)
        problem(s)

    return setup


CORES = local_cores()
CASES = [
    # study files
    Case(
        "study-num-1e18",
        "sweep s.toml --out o",
        f"num from 1 to {MAX_POINTS}",
        write("s.toml", '[grid]\n"slip.stiffness_n_per_m" = {start=4e3, stop=8e3, num=1e18}\n'),
    ),
    Case(
        "study-num-10-to-the-18",
        "sweep s.toml --out o",
        f"num from 1 to {MAX_POINTS}",
        write(
            "s.toml",
            '[grid]\n"slip.stiffness_n_per_m" = {start=4e3, stop=8e3, num=10_000_000_000_000}\n',
        ),
    ),
    Case(
        "study-a-million-points",
        "sweep s.toml --out o",
        f"1000000 points (100 x 100 x 100 values x 1 robot(s)): allowed: at most {MAX_POINTS}",
        write(
            "s.toml",
            "[grid]\n"
            '"slip.stiffness_n_per_m" = { start = 4000.0, stop = 8000.0, num = 100 }\n'
            '"slip.stroke_amplitude_m" = { start = 0.04, stop = 0.08, num = 100 }\n'
            '"tiptoe.fraction" = { start = 0.2, stop = 0.4, num = 100 }\n',
        ),
        child=True,
    ),
    Case("study-empty", "sweep s.toml --out o", "no [grid]", write("s.toml", "")),
    Case(
        "study-empty-grid",
        "sweep s.toml --out o",
        "no [grid]",
        write("s.toml", 'name = "x"\n[grid]\n'),
    ),
    Case(
        "study-key-twice",
        "sweep s.toml --out o",
        "grid.slip.stiffness_n_per_m is given twice",
        write(
            "s.toml",
            '[grid]\n"slip.stiffness_n_per_m" = [4000.0]\n[grid.slip]\nstiffness_n_per_m = [5e3]\n',
        ),
    ),
    # landing caps (a study's [caps], an optimise problem's): field, value, what is allowed
    Case(
        "study-cap-unknown",
        "sweep s.toml --out o",
        "unknown caps ['max_landing_force']; known: must_land, max_landing_force_bw,",
        write("s.toml", LANDING_STUDY + "[caps]\nmax_landing_force = 8.0\n"),
    ),
    Case(
        "study-cap-negative",
        "sweep s.toml --out o",
        "caps.max_landing_force_bw = -1.0: allowed: a number > 0 and at most 1000 [BW]",
        write("s.toml", LANDING_STUDY + "[caps]\nmax_landing_force_bw = -1.0\n"),
    ),
    Case(
        "study-cap-power-too-big",
        "sweep s.toml --out o",
        "caps.max_landing_joint_power_w = 1000000.0: allowed: a number > 0 and at most 100000 [W]",
        write("s.toml", LANDING_STUDY + "[caps]\nmax_landing_joint_power_w = 1e6\n"),
    ),
    Case(
        "study-cap-torque-share-text",
        "sweep s.toml --out o",
        "caps.max_landing_torque_share = '1': allowed: a number > 0 and at most 10 [-]",
        write("s.toml", LANDING_STUDY + '[caps]\nmax_landing_torque_share = "1"\n'),
    ),
    Case(
        "study-must-land-not-a-flag",
        "sweep s.toml --out o",
        "caps.must_land = 1: allowed: true or false",
        write("s.toml", LANDING_STUDY + "[caps]\nmust_land = 1\n"),
    ),
    Case(
        "study-cap-without-a-landing",
        "sweep s.toml --out o",
        "bound the landing, but point {'slip.stiffness_n_per_m': 5000.0, 'sim.landing': 'none'} "
        "simulates none (sim.landing = 'none'): allowed: sim.landing = \"controlled\"",
        write("s.toml", NO_LANDING_STUDY + "[caps]\nmust_land = true\n"),
    ),
    Case(
        "optimise-cap-without-a-landing",
        "optimise p.toml --out o",
        "bound the landing, but the configuration simulates none (sim.landing = 'none')",
        _no_landing_problem("[caps]\nmax_landing_force_bw = 8.0\n"),
    ),
    Case(
        "optimise-cap-zero",
        "optimise p.toml --out o",
        "caps.max_landing_torque_share = 0: allowed: a number > 0 and at most 10 [-]",
        _problem(
            "[caps.peak_power_w]", "[caps]\nmax_landing_torque_share = 0\n[caps.peak_power_w]"
        ),
    ),
    # cluster options, one check for both commands
    *_both("scheduler-garbage", ("--scheduler", "garbage"), "--scheduler 'garbage': not HOST:PORT"),
    *_both("scheduler-empty", ("--scheduler", ""), "--scheduler '': not HOST:PORT"),
    *_both(
        "scheduler-http",
        ("--scheduler", f"http://127.0.0.1:{HTTP_PORT}"),
        "http:// is not supported",
    ),
    *_both("scheduler-inproc", ("--scheduler", "inproc://x"), "inproc:// is not supported"),
    *_both(
        "scheduler-port-99999",
        ("--scheduler", "tcp://127.0.0.1:99999"),
        "invalid port 99999: allowed: 1 to 65535",
    ),
    *_both(
        "scheduler-nothing-listens",
        ("--scheduler", f"tcp://127.0.0.1:{CLOSED_PORT}"),
        f"nothing answers at 127.0.0.1:{CLOSED_PORT}",
    ),
    *_both(
        "scheduler-not-dask",
        ("--scheduler", f"tcp://127.0.0.1:{HTTP_PORT}"),
        "is not a Dask scheduler",
        child=True,
    ),
    *_both(
        "workers-above-cores",
        ("--workers", str(CORES + 62)),
        f"--workers = {CORES + 62}: allowed: 1 to {CORES} worker processes",
        child=True,
    ),
    *_both(
        "workers-with-scheduler",
        ("--workers", "1", "--scheduler", f"tcp://127.0.0.1:{CLOSED_PORT}"),
        "--workers = 1 with --scheduler",
    ),
    # optimise problems: validated before any work
    Case(
        "optimise-popsize-0",
        "optimise p.toml --out o",
        "optimiser.popsize = 0: allowed: a whole number from 1 to 100",
        _problem("popsize = 2", "popsize = 0"),
    ),
    Case(
        "optimise-tol-negative",
        "optimise p.toml --out o",
        "optimiser.tol = -1: allowed: a number from 0 to 1",
        _problem("popsize = 2", "popsize = 2\ntol = -1"),
    ),
    Case(
        "optimise-seed-too-big",
        "optimise p.toml --out o",
        "optimiser.seed = 4294967296",
        _problem("popsize = 2", "popsize = 2\nseed = 4294967296"),
    ),
    Case(
        "optimise-budget",
        "optimise p.toml --out o",
        "evaluations: allowed: at most",
        _problem("maxiter = 1\npopsize = 2", "maxiter = 1000\npopsize = 100"),
    ),
    Case(
        "optimise-nan-cap",
        "optimise p.toml --out o",
        "caps.peak_power_w.knee = nan: allowed: a power > 0",
        _problem("knee = 400.0", "knee = nan"),
        child=True,
    ),
    Case(
        "optimise-knee-cap-not-a-target",
        "optimise p.toml --out o",
        "caps.peak_power_w.knee = 200000.0",
        _problem("knee = 400.0", "knee = 2e5"),
    ),
    # report of a sweep folder
    Case(
        "report-sweep-text-in-a-number-column",
        "report sw",
        "jump_height_m = 'oops': allowed: a number",
        _sweep_folder({"jump_height_m": "oops"}),
    ),
    Case(
        "report-sweep-point-not-a-number",
        "report sw",
        "point = 'x': a whole number",
        _sweep_folder({"point": "x"}),
    ),
]


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_bad_sweep_input_is_one_line_exit_2_and_touches_nothing(
    case: Case, sandbox: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    check_case(case, sandbox, capsys)
