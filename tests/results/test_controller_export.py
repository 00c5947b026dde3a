"""``jumpgen export``: the plan at a controller's rate, checked against the saved plan, finite
differences and the simulator (an exported file replays to the same jump)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from jumpgen.cli.main import main
from jumpgen.config import load_config
from jumpgen.errors import ResultsError
from jumpgen.experiments.replay import replay
from jumpgen.results import read_csv
from jumpgen.results.controller_export import export_track, read_track, write_track
from jumpgen.robot import Robot, load_robot


@pytest.fixture(scope="module")
def saved(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real `jumpgen run --scenario arm-swing --no-report` results folder, made once."""
    out = tmp_path_factory.mktemp("run") / "res"
    assert main(["run", "--scenario", "arm-swing", "--no-report", "--out", str(out)]) == 0
    return out


def test_at_the_plans_rate_it_is_the_plan(saved: Path, robot: Robot) -> None:
    """At 1 kHz every sample is the saved one: positions, torques; rates by differences."""
    plan = read_csv(saved / "arm_swing" / "trajectory.csv")
    track = export_track(saved, "arm_swing", 1000.0)
    assert len(track.t) == len(plan["t"]) and track.joint_names == robot.joint_names
    q = np.column_stack([plan[j] for j in robot.joint_names])
    tau = np.column_stack([plan[f"tau:{j}"] for j in robot.joint_names])
    assert np.abs(track.q_rad - q).max() < 1e-12
    assert np.abs(track.tau_nm - tau).max() < 1e-9
    # central differences of the saved positions agree with the spline's derivatives to
    # O(dt²) where the motion is smooth; at its few kinks (a rate limit reached, the take-off)
    # both are one-sided guesses, so the bound there is the kink's O(dt |Δa|)
    dt = 1e-3
    fd_v = (q[2:] - q[:-2]) / (2 * dt)
    fd_a = (q[2:] - 2 * q[1:-1] + q[:-2]) / dt**2
    dv, da = np.abs(track.v_rad_s[1:-1] - fd_v), np.abs(track.a_rad_s2[1:-1] - fd_a)
    scale_v, scale_a = np.abs(fd_v).max(), np.abs(fd_a).max()
    assert np.percentile(dv, 99) < 1e-4 * scale_v and dv.max() < 2e-3 * scale_v
    assert np.percentile(da, 99) < 1e-3 * scale_a and da.max() < 0.2 * scale_a
    quat = np.column_stack([plan[f"base_q{c}"] for c in "wxyz"])
    assert np.abs(np.abs(np.sum(track.base_quat_wxyz * quat, axis=1)) - 1).max() < 1e-9


def test_schedule_and_limits(saved: Path, robot: Robot) -> None:
    track = export_track(saved, "arm_swing", 250.0)
    assert track.t[1] - track.t[0] == pytest.approx(0.004)
    meta = track.meta
    knee = meta["joints"]["l_knee"]
    i = robot.joint_index("l_knee")
    assert knee == {
        "range_rad": list(robot.joint_ranges_rad[i]),
        "velocity_limit_rad_s": robot.velocity_limits_rad_s[i],
        "torque_limit_nm": robot.torque_limits_nm[i],
    }
    plan = read_csv(saved / "arm_swing" / "trajectory.csv")
    for k, site in enumerate(track.contact_points):
        loaded = np.asarray(plan[f"grf:{site}_z"]) > 0
        spans = meta["contact_intervals_s"][site]
        assert sum(1 for _ in spans) >= 1 and spans[0][0] == 0.0
        # the resampled schedule holds the plan's state of the last sample before each time
        src = np.searchsorted(np.asarray(plan["t"]), track.t + 1e-12, side="right") - 1
        assert np.array_equal(track.contact[:, k], loaded[src])
    assert set(track.phase) >= {"sinking", "flight"}


@pytest.mark.parametrize("fmt", ["csv", "npz"])
def test_file_round_trip(saved: Path, tmp_path: Path, fmt: str) -> None:
    track = export_track(saved, "arm_swing", 500.0)
    files = write_track(track, tmp_path / f"x.{fmt}", fmt)
    back = read_track(files[0])
    for name in ("t", "base_pos_m", "base_quat_wxyz", "q_rad", "v_rad_s", "a_rad_s2", "tau_nm"):
        assert np.array_equal(getattr(back, name), getattr(track, name)), name
    assert np.array_equal(back.contact, track.contact) and np.array_equal(back.phase, track.phase)
    assert back.meta == json.loads(json.dumps(track.meta))


@pytest.mark.slow
@pytest.mark.parametrize(("rate", "fmt"), [(500.0, "csv"), (250.0, "npz")])
def test_replay_gives_the_same_jump(saved: Path, tmp_path: Path, rate: float, fmt: str) -> None:
    """The exported file alone, replayed in the simulator: within 1 cm and 5 ms."""
    files = write_track(export_track(saved, "arm_swing", rate), tmp_path / f"x.{fmt}", fmt)
    robot = load_robot(saved / "robot" / "robot.toml")
    result = replay(robot, read_track(files[0]), load_config(saved / "config.toml"))
    original = json.loads((saved / "summary.json").read_text(encoding="utf-8"))
    s = original["scenarios"]["arm_swing"]
    assert result.status.value == s["status"] == "jumped"
    assert abs(result.metrics.jump_height_m - s["jump_height_m"]) < 0.01
    assert abs(result.metrics.takeoff_time_s - s["takeoff_time_s"]) <= 0.005


def test_cli_export_never_replaces_without_force(
    saved: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["export", str(saved), "--scenario", "arm-swing", "--rate", "200"]
    assert main(argv) == 0
    out = saved / "arm_swing" / "controller_200hz.csv"
    assert out.is_file() and out.with_name(out.name + ".json").is_file()
    stamp = out.stat().st_mtime_ns
    capsys.readouterr()
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "exists; it is replaced only with --force" in err and len(err.splitlines()) == 1
    assert out.stat().st_mtime_ns == stamp
    assert main([*argv, "--force"]) == 0


def test_bad_rate(saved: Path) -> None:
    with pytest.raises(ResultsError, match="rate > 0"):
        export_track(saved, "arm_swing", 0.0)
