"""``jumpgen sweep`` on real Dask clusters: a LocalCluster, and a scheduler with two workers
started as separate processes on 127.0.0.1, give the same table; a killed sweep resumes.

The sweeps run on the session's LocalCluster (`dask_scheduler`), except the resumed one's
first, killed, half and the one that starts a LocalCluster of its own (`--workers 1`).
The study is small (8 points x 2 scenarios, uncalibrated) and includes points that cannot be
planned (a 1 mm stroke): their rows say so. One row is checked against the same run done
directly, so the sweep adds nothing to the numbers.
"""

from __future__ import annotations

import json
import math
import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from jumpgen.cli.main import main
from jumpgen.config import config_from_dict
from jumpgen.experiments.scenario_run import run_scenario, scenario_summary
from jumpgen.experiments.study import load_study
from jumpgen.experiments.sweep import ROWS_DIR, work_folder
from jumpgen.planning.scenarios import Scenario
from jumpgen.results import check_output
from jumpgen.results.sweep_table import SWEEP_PARQUET, flatten, read_sweep_table
from jumpgen.robot import Robot

pytestmark = pytest.mark.slow

JUMP_ONLY = """# the sweep's machinery is tested, not the landing: each run stops 20 ms after its
# apex (the jump-only verification), as every run did before the landing was on by default
[sim]
landing = "none"
"""
"""The base configuration of this module's studies (``config = "base.toml"`` beside them)."""

STUDY = """name = "small"
config = "base.toml"
scenarios = ["no-swing", "arm-swing"]
calibrate = false
[grid]
"slip.stroke_amplitude_m" = [0.001, 0.05, 0.06, 0.07]
"slip.stiffness_n_per_m" = [4000.0, 8000.0]
"""
BIN = Path(sys.executable).parent


@pytest.fixture(scope="module")
def study_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("study") / "small.toml"
    path.write_text(STUDY, encoding="utf-8")
    (path.parent / "base.toml").write_text(JUMP_ONLY, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def local_table(
    study_file: Path, tmp_path_factory: pytest.TempPathFactory, dask_scheduler: str
) -> Path:
    """The study on the session's LocalCluster."""
    out = tmp_path_factory.mktemp("local") / "sweep"
    assert main(["sweep", str(study_file), "--out", str(out), "--scheduler", dask_scheduler]) == 0
    return out / SWEEP_PARQUET


def test_local_cluster_table(local_table: Path, study_file: Path, robot: Robot) -> None:
    rows = read_sweep_table(local_table)
    assert len(rows) == 16
    assert [(r["point"], r["scenario"]) for r in rows] == [
        (p, s) for p in range(8) for s in ("no_swing", "arm_swing")
    ]
    failed = [r for r in rows if r["status"] == "failed"]
    assert {r["slip.stroke_amplitude_m"] for r in failed} == {0.001}
    assert all("take-off" in r["message"] and r["jump_height_m"] is None for r in failed)
    assert len(failed) == 4
    # one row against the same run done directly
    study = load_study(study_file)
    point = study.points[5]
    direct = run_scenario(robot, config_from_dict(dict(point.config)), Scenario.ARM_SWING)
    row = rows[11]  # point 5: stroke 0.06 m, 8000 N/m; Arm Swing
    assert row["status"] == direct.sim.status.value
    assert row["jump_height_m"] == direct.sim.metrics.jump_height_m
    assert row["peak_power_w.knee"] == direct.sim.metrics.peak_power_w["knee"]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture
def dask_cluster() -> Iterator[str]:
    """A ``dask scheduler`` and two ``dask worker`` processes on 127.0.0.1; stopped after."""
    from distributed import Client

    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    common = {"env": env, "stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    procs = [
        subprocess.Popen(
            [
                str(BIN / "dask"),
                "scheduler",
                "--host",
                "127.0.0.1",
                "--port",
                str(port),
                "--no-dashboard",
            ],
            **common,
        )
    ]
    try:
        with Client(address, timeout="30s") as client:
            for _ in range(2):
                procs.append(
                    subprocess.Popen(
                        [
                            str(BIN / "dask"),
                            "worker",
                            address,
                            "--nthreads",
                            "1",
                            "--host",
                            "127.0.0.1",
                            "--no-dashboard",
                        ],
                        **common,
                    )
                )
            client.wait_for_workers(2, timeout=60)
        yield address
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()


def test_scheduler_and_two_workers_give_the_same_table(
    dask_cluster: str, study_file: Path, local_table: Path, tmp_path: Path
) -> None:
    out = tmp_path / "remote"
    assert main(["sweep", str(study_file), "--out", str(out), "--scheduler", dask_cluster]) == 0
    assert pq.read_table(out / SWEEP_PARQUET).equals(pq.read_table(local_table))


def _rows_done(rows: Path) -> list[Path]:
    """The finished row files (a row being written is a hidden ``.row-*.json`` until renamed)."""
    return [p for p in rows.glob("*.json") if not p.name.startswith(".")]


def test_a_killed_sweep_resumes(
    study_file: Path, local_table: Path, tmp_path: Path, dask_scheduler: str
) -> None:
    out = tmp_path / "resumed"
    rows = work_folder(check_output(str(out))) / ROWS_DIR
    proc = subprocess.Popen(
        [str(BIN / "jumpgen"), "sweep", str(study_file), "--out", str(out), "--workers", "1"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and len(_rows_done(rows)) < 4:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    done_before = {p.name for p in _rows_done(rows)}
    assert 4 <= len(done_before) < 16, "the sweep finished before it could be killed"
    assert not out.exists()  # nothing swapped in: the output is written whole or not at all
    before = {p.name: p.read_text(encoding="utf-8") for p in _rows_done(rows)}
    # a kill during a row's write leaves its hidden temporary file, half written, behind
    (rows / ".row-killed.json").write_text('{"run_id": "0123', encoding="utf-8")
    assert main(["sweep", str(study_file), "--out", str(out), "--scheduler", dask_scheduler]) == 0
    assert pq.read_table(out / SWEEP_PARQUET).equals(pq.read_table(local_table))
    # the output's rows/ holds the 16 finished rows and nothing half written
    assert len(_rows_done(out / ROWS_DIR)) == 16
    assert sorted(p.name for p in (out / ROWS_DIR).iterdir()) == sorted(
        p.name for p in _rows_done(out / ROWS_DIR)
    )
    # the rows done before the kill are kept as they were (their wall times too): not rerun
    for name, text in before.items():
        assert (out / ROWS_DIR / name).read_text(encoding="utf-8") == text
    info = json.loads((out / "sweep.json").read_text(encoding="utf-8"))
    assert info["reused"] == len(done_before) and info["ran"] == 16 - len(done_before)
    assert not work_folder(check_output(str(out))).exists()


def test_report_draws_a_sweep(local_table: Path, tmp_path: Path) -> None:
    """``jumpgen report`` on a sweep: two figures per swept key and report.html with them and
    every row; the ratios from the rows."""
    import shutil

    from jumpgen.report.sweep_figures import load_sweep, points

    folder = tmp_path / "drawn"
    shutil.copytree(local_table.parent, folder)
    assert main(["report", str(folder)]) == 0
    drawn = sorted(p.name for p in (folder / "figures").glob("*.png"))
    assert drawn == [
        "sweep_metrics_slip_stiffness_n_per_m.png",
        "sweep_metrics_slip_stroke_amplitude_m.png",
        "sweep_slip_stiffness_n_per_m.png",
        "sweep_slip_stroke_amplitude_m.png",
    ]
    rows = read_sweep_table(local_table)
    page = (folder / "report.html").read_text(encoding="utf-8")
    assert page.count("<tr><td>") == len(rows) == 16
    assert page.count('<img src="data:image/png;base64,') == 4
    entries = points(load_sweep(folder))
    # A ratio needs both jumps and a No Swing apex above the standing COM: with the built-in
    # robot's -0.8 rad ankle the No Swing run at 0.05 m and 4000 N/m "jumps" (its feet leave
    # the floor) with its apex 13 mm below the standing COM, and has no ratio.
    ratios = 0
    for entry, no, arm in zip(entries, rows[0::2], rows[1::2], strict=True):
        jumped = no["status"] == "jumped" and arm["status"] == "jumped"
        if jumped and no["jump_height_m"] > 0:
            assert entry["ratio"]["arm_swing"] == arm["jump_height_m"] / no["jump_height_m"]
            ratios += 1
        else:
            assert entry["ratio"]["arm_swing"] != entry["ratio"]["arm_swing"]  # NaN
    assert ratios >= 4


def test_keep_points_writes_each_runs_folder(tmp_path: Path) -> None:
    study = tmp_path / "one.toml"
    study.write_text(
        'scenarios = ["no-swing"]\ncalibrate = false\n[grid]\n"slip.stroke_amplitude_m" = [0.05]\n',
        encoding="utf-8",
    )
    out = tmp_path / "kept"
    argv = ["sweep", str(study), "--out", str(out), "--workers", "1", "--keep-points"]
    assert main(argv) == 0
    (row,) = read_sweep_table(out / SWEEP_PARQUET)
    kept = out / "points" / row["run_id"]
    assert kept.is_dir() and any(kept.rglob("sim.csv")) and any(kept.rglob("plan.json"))


DEDUP = """name = "dedup"
config = "base.toml"
scenarios = ["no-swing", "arm-swing"]
calibrate = false
[grid]
"arm.top_time_s" = [0.55, 0.65]
"""


def _same_cell(cell: object, value: object) -> bool:
    """A table cell against the summary's value (the table stores non-finite numbers as null)."""
    if isinstance(value, float) and not math.isfinite(value):
        return cell is None
    if isinstance(value, list):
        return cell == json.dumps(value)
    return cell == value


def test_each_distinct_run_is_computed_once(
    tmp_path: Path, robot: Robot, dask_scheduler: str
) -> None:
    """No Swing reads no ``arm.top_time_s``: one No Swing run for two points, both rows there.

    The shared row equals the same run done directly at its own point, entry by entry; a
    second sweep into the same folder with one more point computes only its Arm Swing.
    """
    study_path = tmp_path / "dedup.toml"
    study_path.write_text(DEDUP, encoding="utf-8")
    (tmp_path / "base.toml").write_text(JUMP_ONLY, encoding="utf-8")
    out = tmp_path / "out"
    assert main(["sweep", str(study_path), "--out", str(out), "--scheduler", dask_scheduler]) == 0
    info = json.loads((out / "sweep.json").read_text(encoding="utf-8"))
    assert (info["ran"], info["shared"], info["reused"]) == (3, 1, 0)
    rows = pq.read_table(out / SWEEP_PARQUET).to_pylist()
    assert [(r["point"], r["scenario"]) for r in rows] == [
        (0, "no_swing"),
        (0, "arm_swing"),
        (1, "no_swing"),
        (1, "arm_swing"),
    ]
    assert [r["shared_with"] for r in rows] == [None, None, rows[0]["run_id"], None]
    assert rows[2]["run_id"] != rows[0]["run_id"] and rows[2]["arm.top_time_s"] == 0.65
    assert rows[1]["jump_height_m"] != rows[3]["jump_height_m"]  # Arm Swing does read it
    study = load_study(study_path)
    direct = run_scenario(robot, config_from_dict(dict(study.points[1].config)), Scenario.NO_SWING)
    summary = scenario_summary(direct)
    assert rows[2]["status"] == summary.pop("status")
    assert rows[2]["message"] == summary.pop("status_reason")
    flat = flatten(summary)
    assert flat and all(_same_cell(rows[2][k], v) for k, v in flat.items())

    study_path.write_text(DEDUP.replace("0.65]", "0.65, 0.75]"), encoding="utf-8")
    assert main(["sweep", str(study_path), "--out", str(out), "--scheduler", dask_scheduler]) == 0
    info = json.loads((out / "sweep.json").read_text(encoding="utf-8"))
    assert (info["ran"], info["shared"], info["reused"]) == (1, 1, 4)
    rows = pq.read_table(out / SWEEP_PARQUET).to_pylist()
    assert rows[4]["shared_with"] == rows[0]["run_id"] and rows[5]["shared_with"] is None


DOCS = Path(__file__).resolve().parents[2] / "docs" / "sweeps.md"
NO_PANDAS = """import importlib.abc, sys
class NoPandas(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name.split(".")[0] == "pandas":
            raise ModuleNotFoundError(f"No module named {name!r} (blocked by the test)")
sys.meta_path.insert(0, NoPandas())
"""
"""Run first: every import of pandas fails, as where it is not installed."""


def test_the_documented_way_to_read_the_table_needs_no_pandas(local_table: Path) -> None:
    """docs/sweeps.md's "Reading the table" block, run on a real table with pandas blocked,
    prints what the row files (JSON, written apart from the table) say."""
    text = DOCS.read_text(encoding="utf-8").split("## Reading the table", 1)[1]
    block = text.split("```python\n", 1)[1].split("```", 1)[0]
    assert '"results-arm-gain/sweep.parquet"' in block
    code = NO_PANDAS + block.replace("results-arm-gain/sweep.parquet", str(local_table))
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    rows = [
        json.loads(p.read_text(encoding="utf-8"))
        for p in (local_table.parent / ROWS_DIR).glob("*.json")
    ]
    measured = [r for r in rows if r.get("jump_complete")]  # a failed run's file has no key
    assert measured and all(r["status"] == "jumped" for r in measured)  # the landing off
    best = max(measured, key=lambda r: r["jump_height_m"])
    assert out == (
        f"{len(rows)} rows, {len(measured)} jumps measured; highest: point {best['point']}, "
        f"{best['scenario']}, {best['jump_height_m']:.3f} m\n"
    )
    assert len(rows) == 16
