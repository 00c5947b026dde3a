"""``jumpgen export`` and ``jumpgen replay``: the plan at a controller's rate, checked against
the saved plan, finite differences, Pinocchio and the simulator (an exported file replays to
the same jump)."""

from __future__ import annotations

import json
import re
import resource
import shutil
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from jumpgen.cli.main import main
from jumpgen.config import load_config
from jumpgen.errors import OutputDirError, ResultsError
from jumpgen.experiments.replay import replay, replay_config
from jumpgen.results import read_csv
from jumpgen.results.controller_export import (
    MAX_VALUES,
    REFERENCE_COLUMNS,
    ControllerTrack,
    export_track,
    read_track,
    write_track,
)
from jumpgen.results.outfile import check_out_file
from jumpgen.results.schema import CONTROLLER_CSV
from jumpgen.robot import Robot, load_robot
from jumpgen.sim.setup import build_sim_model

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = "arm_swing"


@pytest.fixture(scope="module")
def saved(arm_swing_run: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real `jumpgen run --scenario arm-swing --no-report` results folder, made once per
    session; this module's own copy (its tests export into it)."""
    return Path(shutil.copytree(arm_swing_run, tmp_path_factory.mktemp("run") / "res"))


@pytest.fixture(scope="module")
def at_plan_rate(saved: Path) -> ControllerTrack:
    """The export at 1 kHz, the plan's own rate (the built-in plan is infeasible)."""
    return export_track(saved, SCENARIO, 1000.0, allow_infeasible=True)


def _plan(saved: Path) -> dict[str, np.ndarray]:
    return read_csv(saved / SCENARIO / "trajectory.csv")


def _out(path: Path, force: bool = False) -> object:
    return check_out_file(path, force=force)


def test_at_the_plans_rate_it_is_the_plan(
    saved: Path, robot: Robot, at_plan_rate: ControllerTrack
) -> None:
    """At 1 kHz every sample is the saved one: positions, torques; rates by differences."""
    plan = _plan(saved)
    track = at_plan_rate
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
    base = np.column_stack([plan[f"base_{c}"] for c in "xyz"])
    assert np.abs(track.base_pos_m - base).max() < 1e-12


def test_base_twist_is_the_derivative_of_the_exported_pose(saved: Path) -> None:
    """The base velocities and accelerations (world frame) against central differences of
    the exported base position and orientation, sampled finely (4 kHz, --upsample)."""
    track = export_track(saved, SCENARIO, 4000.0, allow_infeasible=True, upsample=True)
    dt = 1 / 4000
    pos = track.base_pos_m
    fd_v = (pos[2:] - pos[:-2]) / (2 * dt)
    fd_a = (track.base_vel_mps[2:] - track.base_vel_mps[:-2]) / (2 * dt)
    rot = Rotation.from_quat(track.base_quat_wxyz[:, [1, 2, 3, 0]])
    # world-frame angular velocity: the rotation from k-1 to k+1, expressed in the world
    fd_w = (rot[2:] * rot[:-2].inv()).as_rotvec() / (2 * dt)
    fd_wd = (track.base_omega_rad_s[2:] - track.base_omega_rad_s[:-2]) / (2 * dt)
    for exported, fd in (
        (track.base_vel_mps[1:-1], fd_v),
        (track.base_omega_rad_s[1:-1], fd_w),
        (track.base_acc_mps2[1:-1], fd_a),
        (track.base_omega_dot_rad_s2[1:-1], fd_wd),
    ):
        scale = np.abs(fd).max()
        assert scale > 0.1  # the base moves and turns
        err = np.abs(exported - fd)
        assert np.percentile(err, 99) < 1e-3 * scale and err.max() < 0.05 * scale
    # a sagittal plan: the base turns about y only, and never moves sideways
    assert np.abs(track.base_omega_rad_s[:, [0, 2]]).max() < 1e-9
    assert np.abs(track.base_vel_mps[:, 1]).max() < 1e-9


def test_contact_forces_and_positions(
    saved: Path, robot: Robot, at_plan_rate: ControllerTrack
) -> None:
    """Forces are the plan's at its samples (y: 0, a sagittal plan); positions are the
    contact sites' by Pinocchio's forward kinematics of the exported pose."""
    plan = _plan(saved)
    track = at_plan_rate
    assert track.contact_points == tuple(s.site for s in robot.foot.points)
    for k, site in enumerate(track.contact_points):
        assert np.array_equal(track.contact_force_n[:, k, 0], plan[f"grf:{site}_x"])
        assert np.array_equal(track.contact_force_n[:, k, 2], plan[f"grf:{site}_z"])
    assert np.all(track.contact_force_n[:, :, 1] == 0)
    # between the plan's samples (250 Hz is every 4th, 300 Hz falls between) the force stays
    # within its neighbours (PCHIP) and a point without load carries none
    other = export_track(saved, SCENARIO, 300.0, allow_infeasible=True)
    assert np.all(other.contact_force_n[:, :, 2] >= 0)
    assert np.all(other.contact_force_n[~other.contact][:, 2] == 0)
    for k in range(0, len(track.t), 97):
        q = np.concatenate(
            [track.base_pos_m[k], track.base_quat_wxyz[k, [1, 2, 3, 0]], track.q_rad[k]]
        )
        assert np.abs(track.contact_pos_m[k] - robot.contact_points_world(q)).max() < 1e-9
    # while a point carries load, its sphere touches the floor (centre one radius up)
    loaded = track.contact_pos_m[:, :, 2][track.contact]
    assert np.abs(loaded - robot.contact_radius_m).max() < 2e-3


def test_com_and_momentum_references(saved: Path, at_plan_rate: ControllerTrack) -> None:
    """references.csv up to the planned take-off, then the ballistic flight (-g, L_y kept)."""
    refs = read_csv(saved / SCENARIO / "references.csv")
    takeoff = json.loads((saved / SCENARIO / "plan.json").read_text())["takeoff_time_s"]
    track = at_plan_rate
    exported = np.column_stack([track.com_m, track.com_vel_mps, track.angular_momentum_y])
    ground = np.asarray(refs["t"]) <= takeoff + 1e-9
    rows = np.searchsorted(track.t, np.asarray(refs["t"])[ground] - 1e-9)
    assert np.allclose(track.t[rows], np.asarray(refs["t"])[ground], atol=1e-12, rtol=0)
    for k, name in enumerate(REFERENCE_COLUMNS):
        assert np.abs(exported[rows, k] - np.asarray(refs[name])[ground]).max() < 1e-12, name
    flying = track.t > takeoff + 1e-9
    assert flying.sum() > 100
    dt = 1e-3
    g = track.meta["gravity_mps2"]
    assert g == pytest.approx(9.81)
    assert np.allclose(np.diff(track.com_vel_mps[flying, 1]) / dt, -g, atol=1e-9, rtol=0)
    assert np.allclose(np.diff(track.com_m[flying, 1], 2) / dt**2, -g, atol=1e-6, rtol=0)
    assert np.ptp(track.angular_momentum_y[flying]) == 0
    assert np.ptp(track.com_vel_mps[flying, 0]) == 0


def test_verdict_servo_gains_and_limits(saved: Path, robot: Robot) -> None:
    track = export_track(saved, SCENARIO, 250.0, allow_infeasible=True)
    assert track.t[1] - track.t[0] == pytest.approx(0.004)
    meta = track.meta
    plan = json.loads((saved / SCENARIO / "plan.json").read_text(encoding="utf-8"))["dynamics"]
    verdict = meta["verdict"]
    assert verdict["feasible"] is plan["feasible"] is False and verdict["exported_anyway"]
    assert [{k: v[k] for k in plan["violations"][0]} for v in verdict["violations"]] == plan[
        "violations"
    ]
    torque = next(v for v in verdict["violations"] if v["kind"] == "torque")
    assert (
        torque["unit"] == "N·m"
        and torque["limit"] == robot.torque_limits_nm[robot.joint_index(torque["where"])]
    )
    # the gains of the simulation's own servo model, joint by joint
    sm = build_sim_model(robot, load_config(saved / "config.toml").sim)
    for name, kp, kv in zip(sm.joint_names, sm.kp, sm.kv, strict=True):
        assert meta["servo"]["kp_nm_per_rad"][name] == kp
        assert meta["servo"]["kd_nms_per_rad"][name] == kv
    assert meta["servo"]["timestep_s"] == sm.timestep_s
    knee = meta["joints"]["l_knee"]
    i = robot.joint_index("l_knee")
    assert knee == {
        "range_rad": list(robot.joint_ranges_rad[i]),
        "velocity_limit_rad_s": robot.velocity_limits_rad_s[i],
        "torque_limit_nm": robot.torque_limits_nm[i],
    }
    plan_t = _plan(saved)
    for k, site in enumerate(track.contact_points):
        loaded = np.asarray(plan_t[f"grf:{site}_z"]) > 0
        spans = meta["contact_intervals_s"][site]
        assert len(spans) >= 1 and spans[0][0] == 0.0
        # the resampled schedule holds the plan's state of the last sample before each time
        src = np.searchsorted(np.asarray(plan_t["t"]), track.t + 1e-12, side="right") - 1
        assert np.array_equal(track.contact[:, k], loaded[src])
    assert set(track.phase) >= {"sinking", "flight"}


def test_an_infeasible_plan_is_refused_without_the_flag(saved: Path) -> None:
    with pytest.raises(ResultsError) as err:
        export_track(saved, SCENARIO, 500.0)
    text = str(err.value)
    assert "--allow-infeasible" in text and "torque (waist_pitch: 306.3 N·m > 150 N·m)" in text


def test_a_feasible_plan_is_exported_without_the_flag(saved: Path, tmp_path: Path) -> None:
    """The same folder with plan.json's verdict feasible: no flag needed, the file says so."""
    copy = tmp_path / "res"
    shutil.copytree(saved, copy)
    plan_json = copy / SCENARIO / "plan.json"
    plan = json.loads(plan_json.read_text(encoding="utf-8"))
    plan["dynamics"].update(feasible=True, violations=[])
    plan_json.write_text(json.dumps(plan), encoding="utf-8")
    track = export_track(copy, SCENARIO, 100.0)
    assert track.meta["verdict"]["feasible"] and not track.meta["verdict"]["exported_anyway"]


@pytest.mark.parametrize("fmt", ["csv", "npz"])
def test_file_round_trip(saved: Path, tmp_path: Path, fmt: str) -> None:
    track = export_track(saved, SCENARIO, 500.0, allow_infeasible=True)
    files = write_track(track, check_out_file(tmp_path / f"x.{fmt}"), fmt)
    back = read_track(files[0])
    for name in ControllerTrack.__dataclass_fields__:
        if name != "meta":
            assert np.array_equal(getattr(back, name), getattr(track, name)), name
    assert back.meta == json.loads(json.dumps(track.meta))
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(f.name for f in files)


def test_the_doc_lists_the_controller_columns() -> None:
    text = (ROOT / "docs" / "results-format.md").read_text(encoding="utf-8")
    start = text.index("\n## Controller export")
    section = text[start : text.find("\n## ", start + 1)]
    rows = re.findall(r"^\| ((?:`[^`]+`(?:, )?)+) \| ([^|]*) \|", section, flags=re.M)
    documented = [  # a row may list several columns: `a`, `b`, `c`
        (name, unit.strip()) for names, unit in rows for name in re.findall(r"`([^`]+)`", names)
    ]
    assert documented == [(c.name, c.unit) for c in CONTROLLER_CSV.columns]


@pytest.mark.parametrize("rate", [1e308, 1e300, 1e9, 1e7, float("nan"), float("inf"), 0.0, -1.0])
def test_bad_rates_are_refused_before_any_work(saved: Path, rate: float) -> None:
    with pytest.raises(ResultsError, match=f"{MAX_VALUES:,} values"):
        export_track(saved, SCENARIO, rate, allow_infeasible=True, upsample=True)


def test_a_rate_above_the_plans_needs_upsample(saved: Path) -> None:
    with pytest.raises(ResultsError, match="above the plan's own rate of 1000 Hz"):
        export_track(saved, SCENARIO, 1001.0, allow_infeasible=True)
    track = export_track(saved, SCENARIO, 2000.0, allow_infeasible=True, upsample=True)
    assert track.meta["plan_rate_hz"] == pytest.approx(1000.0)
    assert track.t[1] == pytest.approx(5e-4)


def test_cli_export_never_replaces_without_force(
    saved: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["export", str(saved), "--scenario", "arm-swing", "--rate", "200"]
    capsys.readouterr()
    assert main(argv) == 2  # infeasible
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "--allow-infeasible" in err
    argv.append("--allow-infeasible")
    assert main(argv) == 0
    out = saved / SCENARIO / "controller_200hz.csv"
    assert out.is_file() and out.with_name(out.name + ".json").is_file()
    assert "INFEASIBLE" in capsys.readouterr().err
    stamp = out.stat().st_mtime_ns
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "exists; it is never replaced unless --force" in err and len(err.splitlines()) == 1
    assert out.stat().st_mtime_ns == stamp
    # an export inside the results folder may be replaced (CSV or NPZ); its own files never
    assert main([*argv, "--force"]) == 0
    npz = [*argv, "--format", "npz"]
    assert main(npz) == 0 and main(npz) == 2 and main([*npz, "--force"]) == 0
    assert (saved / SCENARIO / "controller_200hz.npz").is_file()
    for own in ("trajectory.csv", "plan.json", "../config.toml", "../robot/robot.toml"):
        before = (saved / SCENARIO / own).read_bytes()
        assert main([*argv, "--force", "--out", str(saved / SCENARIO / own)]) == 2
        assert "is a file of the results folder" in capsys.readouterr().err
        assert (saved / SCENARIO / own).read_bytes() == before


def test_a_write_error_names_the_users_file(
    saved: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A file-size limit (as on a full disk): one line naming --out, no temporary left."""
    out = tmp_path / "c.csv"
    argv = ["export", str(saved), "--scenario", "arm-swing", "--rate", "1000"]
    soft, hard = resource.getrlimit(resource.RLIMIT_FSIZE)
    capsys.readouterr()
    resource.setrlimit(resource.RLIMIT_FSIZE, (100_000, hard))  # Python ignores SIGXFSZ
    try:
        code = main([*argv, "--allow-infeasible", "--out", str(out)])
    finally:
        resource.setrlimit(resource.RLIMIT_FSIZE, (soft, hard))
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.count("\n") == 1 and f"--out {out}: cannot write it (File too large)" in err
    assert "jumpgen-tmp" not in err and list(tmp_path.iterdir()) == []


def test_single_file_rule(tmp_path: Path, saved: Path) -> None:
    (tmp_path / "d").mkdir()
    (tmp_path / "f").write_text("mine", encoding="utf-8")
    (tmp_path / "l").symlink_to(tmp_path / "f")
    for path, needle in (
        (tmp_path / "d", "is a folder"),
        (tmp_path / "l", "symbolic link"),
        (Path("/dev/null"), "character device"),
        (tmp_path / "f", "never replaced unless --force"),
        (tmp_path / "nope" / "x", "does not exist"),
        (saved / SCENARIO / "sim.csv", "is a file of the results folder"),
    ):
        with pytest.raises(OutputDirError, match=needle):
            check_out_file(path, force=needle != "never replaced unless --force")
    with pytest.raises(OutputDirError, match="which this command reads"):
        check_out_file(tmp_path / "f", force=True, protected=[tmp_path / "l"])
    assert check_out_file(tmp_path / "f", force=True).path == tmp_path / "f"


def test_replay_cli_matches_the_library(
    saved: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`jumpgen replay` on a real export: the status and height of `experiments.replay`, and
    the original run's within 1 cm and 5 ms; its folder holds summary.json and sim.csv."""
    export = tmp_path / "c.npz"
    argv = ["export", str(saved), "--scenario", "arm-swing", "--rate", "250"]
    assert main([*argv, "--format", "npz", "--allow-infeasible", "--out", str(export)]) == 0
    capsys.readouterr()
    out = tmp_path / "replayed"
    assert main(["replay", str(export), "--robot", str(saved / "robot" / "robot.toml"),
                 "--out", str(out)]) == 0  # fmt: skip
    printed = capsys.readouterr().out
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    track = read_track(export)
    robot = load_robot(saved / "robot" / "robot.toml")
    result = replay(robot, track, replay_config(track, load_config(saved / "config.toml")))
    # the default controlled landing from the replayed apex: the paper's uncalibrated Arm
    # Swing leaves the floor again after its touchdown
    assert summary["status"] == result.status.value == "bounced"
    assert summary["metrics"]["jump_height_m"] == pytest.approx(result.metrics.jump_height_m)
    assert f"jump height: {result.metrics.jump_height_m:.4f} m" in printed
    assert "status: bounced" in printed and "INFEASIBLE" in printed
    sim = read_csv(out / "sim.csv")
    assert sim["com_z"].max() == pytest.approx(
        result.metrics.standing_com_z_m + result.metrics.jump_height_m, abs=1e-6
    )
    original = json.loads((saved / "summary.json").read_text(encoding="utf-8"))
    s = original["scenarios"][SCENARIO]
    assert abs(result.metrics.jump_height_m - s["jump_height_m"]) < 0.01
    assert abs(result.metrics.takeoff_time_s - s["takeoff_time_s"]) <= 0.005
    assert summary["tracking"]["joint_rms_error_rad"] < 0.02


def test_replay_finds_the_robot_of_the_results_folder(
    saved: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A CSV export in its results folder replays with no --robot (its robot copy)."""
    argv = ["export", str(saved), "--scenario", "arm-swing", "--rate", "500"]
    assert main([*argv, "--allow-infeasible", "--force"]) == 0
    capsys.readouterr()
    export = saved / SCENARIO / "controller_500hz.csv"
    assert main(["replay", str(export)]) == 0
    printed = capsys.readouterr().out
    height = float(re.search(r"jump height: ([0-9.]+) m", printed)[1])  # type: ignore[index]
    s = json.loads((saved / "summary.json").read_text(encoding="utf-8"))["scenarios"][SCENARIO]
    assert abs(height - s["jump_height_m"]) < 0.01
