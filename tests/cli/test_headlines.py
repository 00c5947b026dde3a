"""What a user reads is what happened: headlines name the broken limits the saved files list,
the measured take-off is checked against sim.csv, `jumpgen plan` prints one violation per line
with units, and the timing line is the whole command's.

One real `jumpgen run --scenario no-swing` (uncalibrated, no report) and one `jumpgen plan`
serve the whole module.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import re
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from unittest import mock

import numpy as np
import pytest

from jumpgen.cli.main import main
from jumpgen.config import default_config
from jumpgen.report.durations import format_duration
from jumpgen.results import read_csv

UNITS = {"pull": "N", "cop": "m", "friction": "N", "torque": "N·m", "flight_power": "W"}
UNITS["clearance"] = "m"
"""The unit of each violation kind's worst value and limit (docs/results-format.md)."""


def parse_duration(text: str) -> float:
    """The seconds of a `format_duration` text (its inverse, to the shown precision).

    Raises:
        ValueError: `text` is not one `format_duration` writes.
    """
    parts = text.split()
    units = {"h": 3600.0, "min": 60.0, "s": 1.0}
    if not parts or len(parts) % 2 or any(u not in units for u in parts[1::2]):
        raise ValueError(f"not a duration: {text!r}")
    return sum(float(v) * units[u] for v, u in zip(parts[::2], parts[1::2], strict=True))


@dataclass(frozen=True)
class Command:
    """A command run in-process: its folder, its stderr and the time measured around it."""

    out: Path
    stderr: str
    outer_s: float


def _run(argv: list[str]) -> Command:
    buffer = io.StringIO()
    t0 = time.perf_counter()
    # wide enough that rich wraps no table cell
    with contextlib.redirect_stderr(buffer), mock.patch.dict(os.environ, {"COLUMNS": "300"}):
        code = main(argv)
    outer = time.perf_counter() - t0
    assert code == 0, buffer.getvalue()
    return Command(Path(argv[argv.index("--out") + 1]), buffer.getvalue(), outer)


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> Command:
    """A real `jumpgen run --scenario no-swing --no-report`, timed from outside."""
    out = tmp_path_factory.mktemp("headlines") / "res"
    return _run(["run", "--scenario", "no-swing", "--no-report", "--out", str(out)])


def _json(path: Path) -> Any:
    return json.loads(path.read_text(encoding="utf-8"))


def _shown(x: float) -> str:
    """A value as an independent reader would write it: whole from 100, else 3 digits."""
    return f"{x:.0f}" if abs(x) >= 100 else f"{x:.3g}"


@pytest.mark.slow
def test_tables_name_each_violation_of_plan_json_and_the_saturation(run: Command) -> None:
    plan = _json(run.out / "no_swing" / "plan.json")
    entry = _json(run.out / "summary.json")["scenarios"]["no_swing"]
    violations = plan["dynamics"]["violations"]
    assert violations and not plan["dynamics"]["feasible"]  # this run has broken limits
    tables = (run.out / "tables.md").read_text(encoding="utf-8")
    rows = {line.split(" | ")[0].strip("| "): line for line in tables.splitlines()}
    status, broken = rows["Status"], rows["Broken limits"]
    assert "| jumped |" not in status and "plan infeasible" in status
    for v in violations:
        unit = UNITS[v["kind"]]
        numbers = f"{_shown(v['worst'])} {unit}", f"{_shown(v['limit'])} {unit}"
        assert all(n in broken for n in numbers), (v, broken)
        if v["where"] != "contacts":
            assert v["where"] in broken
        if v["kind"] == "torque":
            assert f"{v['where']} torque {numbers[0]} > {numbers[1]}" in broken
    ratio, joint = entry["tracking"]["torque_ratio_max"], entry["tracking"]["torque_ratio_joint"]
    saturated = ratio >= 0.999
    assert ("servo saturated" in status) == saturated
    if saturated:
        assert f"servo: {joint} torque at {ratio * 100:.0f} % of its limit" in broken
    # the CLI's summary table says the same
    assert "plan infeasible" in run.stderr and violations[0]["kind"] != ""
    torque = [v for v in violations if v["kind"] == "torque"]
    if torque:
        assert f"{_shown(torque[0]['worst'])} N·m > {_shown(torque[0]['limit'])} N·m" in run.stderr


def _pitch_rate_world_y(t: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Central differences of the base quaternion (w, x, y, z): world-frame ω_y at rows 1..n-2.

    The rotation from row k-1 to k+1 in the world frame is q[k+1] q[k-1]^-1; its rotation
    vector over the time between them is the angular velocity.
    """
    a, b = q[2:], q[:-2] * np.array([1.0, -1.0, -1.0, -1.0])
    w1, x1, y1, z1 = a.T
    w2, x2, y2, z2 = b.T
    d = np.stack(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ],
        axis=1,
    )
    d *= np.sign(d[:, :1])
    sin = np.linalg.norm(d[:, 1:], axis=1)
    angle = 2.0 * np.arctan2(sin, d[:, 0])
    axis_y = np.where(sin > 0, d[:, 2] / np.maximum(sin, 1e-300), 0.0)
    return np.asarray(axis_y * angle / (t[2:] - t[:-2]))


@pytest.mark.slow
def test_takeoff_horizontal_velocity_and_pitch_rate_match_sim_csv(run: Command) -> None:
    entry = _json(run.out / "summary.json")["scenarios"]["no_swing"]
    plan = _json(run.out / "no_swing" / "plan.json")
    sim = read_csv(run.out / "no_swing" / "sim.csv")
    t = np.asarray(sim["t"], dtype=float)
    i = int(np.flatnonzero(np.isclose(t, entry["takeoff_time_s"], atol=1e-9))[0])
    x = np.asarray(sim["com_x"], dtype=float)
    vx = (x[i + 1] - x[i - 1]) / (t[i + 1] - t[i - 1])
    assert entry["takeoff_velocity_x_mps"] == pytest.approx(vx, abs=0.01)
    assert entry["planned"]["takeoff_velocity_x_mps"] == plan["takeoff_velocity_mps"]["x"]
    q = np.column_stack([np.asarray(sim[f"base_q{c}"], dtype=float) for c in "wxyz"])
    wy = _pitch_rate_world_y(t, q)  # wy[k] is row k + 1
    assert entry["takeoff_pitch_rate_rad_s"] == pytest.approx(wy[i - 1], abs=0.02)
    # the jump's rows: to the apex plus its margin (sim.csv goes on through the landing)
    end = entry["apex_time_s"] + default_config().sim.apex_margin_s + 1e-9
    k = int(np.argmax(np.abs(wy[: int(np.searchsorted(t, end, side="right")) - 1])))
    assert entry["peak_pitch_rate_rad_s"] == pytest.approx(wy[k], rel=0.02, abs=0.02)
    assert abs(entry["peak_pitch_rate_time_s"] - t[k + 1]) <= 0.002
    tables = (run.out / "tables.md").read_text(encoding="utf-8")
    assert f"| Take-off horizontal velocity [m/s] | {entry['takeoff_velocity_x_mps']:.3f} |" in (
        tables
    )
    assert f"| Largest base pitch rate [rad/s] | {entry['peak_pitch_rate_rad_s']:.3f} |" in tables


TIMING = re.compile(
    r"wall time of the command (?P<command>[\d.]+ (?:s|min \d+ s|h \d+ min)) \(of which "
    r"planning, simulation and calibration (?P<library>[\d.]+ (?:s|min \d+ s|h \d+ min))\)"
)


@pytest.mark.slow
def test_timing_line_is_the_whole_command(run: Command) -> None:
    """The printed time lies between the library's and the time measured around the call."""
    found = TIMING.search(" ".join(run.stderr.split()))
    assert found is not None, run.stderr
    command, library = parse_duration(found["command"]), parse_duration(found["library"])
    saved = _json(run.out / "summary.json")["experiment_wall_time_s"]
    assert format_duration(saved) == found["library"]
    rounding = 0.5 if "min" in found["command"] else 0.05
    assert library - rounding <= command <= run.outer_s + rounding
    assert saved <= command + rounding  # the command includes the library's work


@pytest.mark.parametrize(
    ("seconds", "text"),
    [(0.8412, "0.84 s"), (14.54, "14.5 s"), (140.2, "2 min 20 s"), (3725.0, "1 h 02 min")],
)
def test_durations_read_as_a_person_writes_them(seconds: float, text: str) -> None:
    assert format_duration(seconds) == text
    assert parse_duration(text) == pytest.approx(seconds, abs=30 if "h" in text.split() else 0.5)


@pytest.mark.slow
def test_plan_prints_one_violation_per_line_with_units(tmp_path: Path) -> None:
    cmd = _run(["plan", "--scenario", "no-swing", "--out", str(tmp_path / "plan")])
    violations = _json(cmd.out / "plan.json")["dynamics"]["violations"]
    assert violations
    lines = cmd.stderr.splitlines()
    head = lines.index(f"dynamics: infeasible, {len(violations)} violations:")
    listed = lines[head + 1 : head + 1 + len(violations)]
    assert all(line.startswith("  - ") for line in listed)
    for v, line in zip(violations, listed, strict=True):
        unit = UNITS[v["kind"]]
        assert line.startswith(f"  - {v['kind']} at {v['where']} from {v['time_s']:.3f} s")
        assert f"worst {_shown(v['worst'])} {unit}" in line
        assert f"allowed {_shown(v['limit'])} {unit}" in line


@pytest.mark.slow
def test_report_and_viewer_say_the_same_as_the_tables(run: Command) -> None:
    """report.html's first section and the viewer's panel carry the same verdict."""
    from jumpgen.report.html import verdict_html
    from jumpgen.report.verdict import read_plans, summary_verdicts
    from jumpgen.report.viewer import motions_of

    summary = _json(run.out / "summary.json")
    plans = read_plans(run.out, ["no_swing"])
    verdict = summary_verdicts(summary, plans)["no_swing"]
    assert verdict.limits and verdict.headline != "jumped"
    section = verdict_html(summary, plans)
    numbers = motions_of(run.out)["no_swing"].numbers
    assert numbers[0] == f"status: {verdict.headline}"
    for text in verdict.limits:
        assert text.replace(">", "&gt;").replace("<", "&lt;") in section
        assert f"broken: {text}" in numbers


def test_progress_lines_of_a_calibration_and_a_search() -> None:
    from jumpgen.cli.progress import event_line
    from jumpgen.experiments.optimise import SearchProgress
    from jumpgen.experiments.scenario_run import CalibrationStep

    step = CalibrationStep(
        "arm_swing", 3, "slip.stroke_amplitude_m", "m", 0.0672, "jumped", 399.4, 400
    )
    row, text = event_line(step)
    assert row == "calibration arm_swing"
    assert text == (
        "arm_swing: run 3: slip.stroke_amplitude_m = 0.0672 m: jumped, knee 399 W (target 400 W)"
    )
    assert event_line("writing the report") == ("", "writing the report")
    search = str(SearchProgress(1, 10, 20, 3, 0.2514))
    assert search == "generation 1, 10 of at most 20 evaluations (3 valid), best 0.251 m"
    assert "none valid yet" in str(SearchProgress(0, 5, 20, 0, float("nan")))
