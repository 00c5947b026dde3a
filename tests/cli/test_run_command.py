"""`run_command` writes the results layout of docs/results-format.md (its schema), atomically."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from jumpgen.cli.experiment_commands import run_command
from jumpgen.config import default_config, with_value
from jumpgen.errors import ConfigError
from jumpgen.results import BASE_COLUMNS, MARKER, SIM_CSV, TRAJECTORY_CSV
from jumpgen.results.csvfile import header_items
from jumpgen.robot import Robot

SUMMARY_KEYS = {
    "robot",
    "method",
    "knee_power_target_w",
    "experiment_wall_time_s",
    "versions",
    "config",
    "scenarios",
}
SCENARIO_KEYS = {
    "status",
    "jump_height_m",
    "foot_clearance_m",
    "flight_time_s",
    "takeoff_time_s",
    "takeoff_velocity_mps",
    "sink_depth_m",
    "peak_power_w",
    "peak_power_flight_w",
    "tiptoe_fraction",
    "heel_penetration_m",
    "zmp_in_support",
    "takeoff_pitch_rate_rad_s",
    "calibration",
    "planned",
    "residuals",
}


def _header(path: Path) -> list[str]:
    with path.open(newline="") as fh:
        return next(csv.reader(fh))


def test_run_command_writes_the_results_schema(robot: Robot, tmp_path: Path) -> None:
    out = tmp_path / "out"
    assert run_command(robot, default_config(), "no-swing", out, calibrate=False, report=False) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary) == SUMMARY_KEYS
    assert (
        summary["method"] == summary["scenarios"]["no_swing"]["method"] == "kinematic"
    )  # `jumpgen run` keeps the config's
    assert set(summary["robot"]) == {"name", "mass_kg", "dof", "spec", "source_spec_path"}
    assert summary["robot"]["spec"] == "robot/robot.toml"
    assert (out / "robot" / "robot.toml").is_file() and (out / "robot" / "wathlete.xml").is_file()
    assert {"jumpgen", "python", "numpy", "scipy", "pinocchio", "mujoco"} <= set(
        summary["versions"]
    )
    sc = summary["scenarios"]["no_swing"]
    assert set(sc) >= SCENARIO_KEYS
    assert sc["calibration"] is None
    assert set(sc["planned"]) == {
        "takeoff_time_s",
        "takeoff_velocity_mps",
        "takeoff_velocity_x_mps",
        "jump_height_m",
    }
    assert (out / "config.toml").is_file() and (out / "tables.md").is_file()
    folder = out / "no_swing"
    for name in ("references.csv", "trajectory.csv", "plan.json", "sim.csv"):
        assert (folder / name).is_file(), name
    joints, sites = header_items(SIM_CSV, _header(folder / "sim.csv"))
    assert set(joints) == set(robot.joint_names) and len(sites) == 4
    traj = _header(folder / "trajectory.csv")
    assert traj == TRAJECTORY_CSV.header(robot.joint_names, sites)
    assert traj[1:8] == list(BASE_COLUMNS)
    assert not list(tmp_path.glob(".out.*"))


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def test_failing_run_leaves_out_untouched(robot: Robot, tmp_path: Path) -> None:
    out = tmp_path / "out"
    (out / "no_swing").mkdir(parents=True)
    (out / MARKER).write_text('{"written_by": "jumpgen"}\n')  # an earlier result
    (out / "summary.json").write_text('{"old": true}\n')
    (out / "no_swing" / "sim.csv").write_bytes(b"t\n0\n")
    before = _snapshot(out)
    cfg = with_value(default_config(), "calibration.bracket", [0.3, 0.6])  # 0.6 > le=0.5
    with pytest.raises(ConfigError):
        run_command(robot, cfg, "no-swing", out, calibrate=True, report=False)
    assert _snapshot(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_unknown_scenario_is_a_config_error(robot: Robot, tmp_path: Path) -> None:
    with pytest.raises(ConfigError):
        run_command(robot, default_config(), "hop", tmp_path / "o", calibrate=False, report=False)
    assert not (tmp_path / "o").exists()
