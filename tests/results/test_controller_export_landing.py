"""The controller export of a plan with a landing: the whole motion, stance to stance.

One shared run (`landing_run`: the built-in dynamic No Swing with its landing planned and
simulated, which lands) is exported at the plan's rate; its landing rows are the plan's
samples, its phases run in the plan's order, the rebuilt landing references are the plan's,
and a replay of the export lands. A plan without a landing (the kinematic `arm_swing_run`)
says so.
"""

from __future__ import annotations

import dataclasses
import json
import shutil
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from jumpgen.cli.main import main
from jumpgen.config import load_config
from jumpgen.experiments.replay import (
    export_landing,
    has_landing,
    replay_config,
    replay_motion,
)
from jumpgen.results import read_csv
from jumpgen.results.controller_export import (
    LANDING_PHASES,
    ControllerTrack,
    damping_sampled,
    export_track,
    read_track,
)
from jumpgen.robot import Robot, load_robot
from jumpgen.sim.run import servo_damping_sampled
from jumpgen.vocabulary import Phase

pytestmark = pytest.mark.slow
SCENARIO = "no_swing"
JUMP_PHASES = (Phase.SHIFT, Phase.SINKING, Phase.PUSH_OFF, Phase.TIPTOE, Phase.FLIGHT)


@pytest.fixture(scope="module")
def landed(landing_run: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """This module's copy of the landing run (its tests export into it)."""
    return Path(shutil.copytree(landing_run, tmp_path_factory.mktemp("land") / "res"))


@pytest.fixture(scope="module")
def track(landed: Path) -> ControllerTrack:
    """The export at 1 kHz, the plan's own rate."""
    return export_track(landed, SCENARIO, 1000.0)


def _plan(folder: Path) -> dict[str, np.ndarray]:
    return read_csv(folder / SCENARIO / "trajectory.csv")


def test_the_run_is_a_landing(landed: Path) -> None:
    summary = json.loads((landed / "summary.json").read_text(encoding="utf-8"))
    assert summary["scenarios"][SCENARIO]["status"] == "landed"


def test_the_landing_rows_are_the_plans_samples(landed: Path, track: ControllerTrack) -> None:
    """Every exported row from the touchdown to the end is the saved plan's sample."""
    plan = _plan(landed)
    on = np.isin(track.phase, LANDING_PHASES)
    assert on.sum() > 1000 and len(track.t) == len(plan["t"])  # ~1.7 s of landing at 1 kHz
    t_plan = np.asarray(plan["t"]) - plan["t"][0]
    assert np.abs(track.t[on] - t_plan[on]).max() < 1e-12
    joints = track.joint_names
    for values, cols in (
        (track.q_rad, list(joints)),
        (track.tau_nm, [f"tau:{j}" for j in joints]),
        (track.base_pos_m, [f"base_{c}" for c in "xyz"]),
    ):
        saved = np.column_stack([plan[c] for c in cols])[on]
        assert np.abs(values[on] - saved).max() < 1e-12, cols[0]
    # the orientation: the saved quaternion (10 digits in the CSV) made unit
    quat = np.column_stack([plan[f"base_q{c}"] for c in "wxyz"])[on]
    quat /= np.linalg.norm(quat, axis=1, keepdims=True)
    assert np.abs(track.base_quat_wxyz[on] - quat).max() < 1e-12
    for k, site in enumerate(track.contact_points):
        for i, c in ((0, "x"), (2, "z")):
            saved = np.asarray(plan[f"grf:{site}_{c}"])[on]
            assert np.abs(track.contact_force_n[on, k, i] - saved).max() < 1e-12
    # the robot ends standing on every point, its COM at rest
    assert track.contact[-1].all() and np.abs(track.com_vel_mps[-1]).max() < 1e-3


def test_the_phases_and_the_touchdown_are_marked_in_order(
    landed: Path, track: ControllerTrack
) -> None:
    """The phase column runs through the jump's phases and then the landing's, each once."""
    order = [str(track.phase[0])]
    for p in track.phase[1:]:
        if p != order[-1]:
            order.append(str(p))
    assert order == [*JUMP_PHASES, *LANDING_PHASES]
    meta = track.meta
    assert [p["phase"] for p in meta["phases"]] == order
    landing = meta["landing"]
    assert landing["planned"] is True and [p["phase"] for p in landing["phases"]] == list(
        LANDING_PHASES
    )
    first = int(np.argmax(track.phase == "landing"))
    assert track.t[first] == pytest.approx(landing["touchdown_s"], abs=1e-9)
    assert meta["touchdown_time_s"] == landing["touchdown_s"]
    plan = json.loads((landed / SCENARIO / "plan.json").read_text(encoding="utf-8"))["landing"]
    assert landing["recovered_s"] - landing["touchdown_s"] == pytest.approx(
        plan["recovered_s"] - plan["touchdown_s"], abs=1e-12
    )
    assert landing["end_s"] == pytest.approx(track.t[-1], abs=1e-12)
    # the landing's gains from the touchdown, the jump's before; the damping's rule
    servo = meta["servo"]
    assert servo["by_phase"]["landing"]["kp_nm_per_rad"] == 1000.0
    assert servo["by_phase"]["flight"]["kp_nm_per_rad"] == 10000.0
    assert servo["servo_damping"]["applied"] == "sampled"
    assert servo["servo_damping"]["until_s"] == pytest.approx(
        next(p["t_start_s"] for p in meta["phases"] if p["phase"] == "flight")
    )


def test_the_com_after_the_takeoff_is_the_plans_and_falls_at_g(track: ControllerTrack) -> None:
    """After the take-off com is the exported pose's own: in flight a parabola at -g."""
    flight = track.phase == "flight"
    t, z = track.t[flight], track.com_m[flight, 1]
    g = track.meta["gravity_mps2"]
    assert np.polyfit(t, z, 2)[0] == pytest.approx(-g / 2, rel=1e-3)
    assert np.gradient(z, t)[5:-5] == pytest.approx(track.com_vel_mps[flight, 1][5:-5], abs=1e-4)
    # L_y is conserved in flight (up to the plan's own flight tasks' numerics)
    ly = track.angular_momentum_y[flight]
    assert np.ptp(ly) < 0.05 * max(1.0, float(np.abs(ly).max()))


def test_the_plans_own_com_and_momentum_are_pinocchios(
    track: ControllerTrack, robot: Robot
) -> None:
    """After the take-off the exported COM, its velocity and L_y (MuJoCo's subtree values)
    are Pinocchio's centroidal quantities of the exported state, sampled over the landing."""
    motion = replay_motion(robot, track)
    data = robot.pin_model.createData()
    rows = np.flatnonzero(np.isin(track.phase, [Phase.FLIGHT, *LANDING_PHASES]))[::97]
    assert rows.size > 20
    for k in rows:
        pin.computeCentroidalMomentum(robot.pin_model, data, motion.q[k], motion.v[k])
        com = pin.centerOfMass(robot.pin_model, data, motion.q[k], motion.v[k])
        assert np.abs(track.com_m[k] - com[[0, 2]]).max() < 1e-9
        assert np.abs(track.com_vel_mps[k] - data.vcom[0][[0, 2]]).max() < 1e-9
        assert abs(track.angular_momentum_y[k] - data.hg.angular[1]) < 1e-8


def test_the_rebuilt_landing_is_the_plans(landed: Path, track: ControllerTrack) -> None:
    """The references rebuilt from the export's touchdown state are plan.json's: the lowest
    point and the recovery to 4e-10 s, the peak force to 1.5e-8 measured (the CSV's 10
    digits); with the spline's velocity, which smooths the touchdown's step, 0.25 ms and 1 %."""
    robot = load_robot(landed / "robot" / "robot.toml")
    cfg = replay_config(track, load_config(landed / "config.toml"))
    ref = export_landing(robot, track, cfg)
    plan = json.loads((landed / SCENARIO / "plan.json").read_text(encoding="utf-8"))["landing"]
    assert ref.t_touchdown_s == pytest.approx(plan["touchdown_s"], abs=1e-9)
    assert ref.t_lowest_s == pytest.approx(plan["lowest_s"], abs=1e-8)
    assert ref.t_recovered_s == pytest.approx(plan["recovered_s"], abs=1e-8)
    assert ref.peak_force_n() == pytest.approx(plan["reference_peak_force_n"], rel=1e-6)


def test_a_replay_of_the_export_lands(
    landed: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`jumpgen replay` of the NPZ export simulates the landing to a standstill."""
    export = tmp_path / "c.npz"
    argv = ["export", str(landed), "--scenario", "no-swing", "--rate", "1000"]
    assert main([*argv, "--format", "npz", "--out", str(export)]) == 0
    assert "landing planned: touchdown" in capsys.readouterr().err
    out = tmp_path / "replayed"
    spec = str(landed / "robot" / "robot.toml")
    assert main(["replay", str(export), "--robot", spec, "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["status"] == "landed", summary["reason"]
    assert "status: landed" in printed and "landing: touchdown" in printed
    original = json.loads((landed / "summary.json").read_text(encoding="utf-8"))
    run = original["scenarios"][SCENARIO]["landing"]
    got = summary["landing"]
    assert abs(got["touchdown_time_s"] - run["touchdown_time_s"]) < 0.005
    assert abs(got["time_to_standstill_s"] - run["time_to_standstill_s"]) < 0.05
    assert abs(got["com_drift_m"]) < 0.01
    assert summary["export_landing"]["planned"] is True


def test_a_plan_without_a_landing_says_so(
    arm_swing_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The kinematic plan ends in flight: the metadata and the command say so; a failed
    landing plan (plan.json ``landing.failure``) is named."""
    folder = Path(shutil.copytree(arm_swing_run, tmp_path / "res"))
    track = export_track(folder, "arm_swing", 500.0, allow_infeasible=True)
    assert track.meta["landing"]["planned"] is False and not has_landing(track)
    assert "the plan ends in flight" in track.meta["landing"]["note"]
    assert track.meta["touchdown_time_s"] is None
    assert not set(LANDING_PHASES) & set(track.phase)
    out = tmp_path / "c.csv"
    argv = ["export", str(folder), "--scenario", "arm-swing", "--rate", "500"]
    assert main([*argv, "--allow-infeasible", "--out", str(out)]) == 0
    assert "arm_swing: no landing: the plan ends in flight" in capsys.readouterr().err
    assert read_track(out).meta["landing"] == track.meta["landing"]
    path = folder / "arm_swing" / "plan.json"
    plan = json.loads(path.read_text(encoding="utf-8"))
    plan["landing"] = {"failure": "infeasible at 2.100 s"}
    path.write_text(json.dumps(plan), encoding="utf-8")
    failed = export_track(folder, "arm_swing", 500.0, allow_infeasible=True).meta["landing"]
    assert failed["planned"] is False and failed["failure"] == "infeasible at 2.100 s"
    assert "landing plan failed" in failed["note"] and "infeasible at 2.100 s" in failed["note"]


@pytest.mark.parametrize("method", ["kinematic", "dynamic"])
@pytest.mark.parametrize("contact", ["soft", "rigid"])
@pytest.mark.parametrize("mode", ["auto", "implicit", "sampled"])
def test_the_exported_damping_rule_is_the_simulations(
    landed: Path, method: str, contact: str, mode: str
) -> None:
    cfg = load_config(landed / "config.toml")
    cfg = dataclasses.replace(
        cfg,
        wholebody=dataclasses.replace(cfg.wholebody, method=method),
        dynamic=dataclasses.replace(cfg.dynamic, contact_model=contact),
        sim=dataclasses.replace(cfg.sim, servo_damping=mode),
    )
    assert damping_sampled(cfg) is servo_damping_sampled(cfg)


def test_the_replay_takes_the_exports_landing_settings(track: ControllerTrack) -> None:
    """Without the results folder's config the replay still lands as verified: the damping
    applied, the landing's gains and settings come from the export."""
    cfg = replay_config(track, load_config(None))
    assert cfg.sim.landing == "controlled" and cfg.sim.servo_damping == "sampled"
    assert cfg.sim.landing_kp_nm_per_rad == 1000.0 and cfg.sim.landing_kv_nms_per_rad == 10.0
    assert dataclasses.asdict(cfg.landing) == track.meta["landing"]["params"]
    assert cfg.landing.planned is True
