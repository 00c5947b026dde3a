"""Jumps: ballistic consistency of the measured flight, power columns, sim.csv round trip."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from jumpgen.config.params import JumpgenConfig
from jumpgen.planning.references import plan_references
from jumpgen.planning.scenarios import Scenario
from jumpgen.results.csvfile import read_csv, write_csv
from jumpgen.results.schema import SIM_CSV
from jumpgen.robot import ROLES, Robot
from jumpgen.sim import SimResult, SimStatus, simulate
from jumpgen.wholebody.body_model import planning_body
from jumpgen.wholebody.resolution import resolve_wholebody

G = 9.81


def check_ballistic(res: SimResult) -> None:
    """Apex rise above the take-off COM equals v²/2g of the measured take-off velocity (5 %)."""
    m = res.metrics
    assert res.status is SimStatus.JUMPED
    assert m.takeoff_velocity_mps > 0.3
    predicted = m.takeoff_velocity_mps**2 / (2 * G)
    assert m.apex_rise_m == pytest.approx(predicted, rel=0.05)
    # Independent check of the flight: no load on any sphere from take-off to the apex.
    tb = res.table
    rows = slice(res.takeoff_index, res.apex_index + 1)
    assert np.all(tb["grf_toe_z"][rows] + tb["grf_heel_z"][rows] <= 1.0)
    assert res.takeoff_index > 0
    assert tb["grf_toe_z"][res.takeoff_index - 1] + tb["grf_heel_z"][res.takeoff_index - 1] > 0


def test_squat_jump_is_ballistic(squat_jump: SimResult) -> None:
    check_ballistic(squat_jump)
    m = squat_jump.metrics
    assert m.foot_clearance_m > 0.0
    assert m.jump_height_m > 0.05
    assert m.flight_time_s == pytest.approx(2 * m.takeoff_velocity_mps / G, rel=0.05)
    # The run stops a little after the apex.
    assert squat_jump.table["t"][-1] - m.apex_time_s < 0.05


def test_peak_powers_from_csv(squat_jump: SimResult, tmp_path: Path) -> None:
    path = write_csv(tmp_path / "sim.csv", SIM_CSV, squat_jump.table)
    tb = read_csv(path, text_columns=SIM_CSV.text_columns)
    assert list(tb) == list(squat_jump.table)
    i = squat_jump.takeoff_index
    pairs = {
        "shoulder": ("l_shoulder_pitch", "r_shoulder_pitch"),
        "elbow": ("l_elbow", "r_elbow"),
        "trunk": ("waist_pitch", "waist_pitch"),
        "hip": ("l_hip_pitch", "r_hip_pitch"),
        "knee": ("l_knee", "r_knee"),
        "ankle": ("l_ankle_pitch", "r_ankle_pitch"),
    }
    for role in ROLES:
        power = np.max([np.abs(tb[f"tau:{j}"] * tb[f"v:{j}"]) for j in pairs[role]], axis=0)
        assert squat_jump.metrics.peak_power_w[role] == pytest.approx(power[:i].max(), rel=1e-6)
        assert squat_jump.metrics.peak_power_flight_w[role] == pytest.approx(
            power[i:].max(), rel=1e-6, abs=1e-9
        )
    assert squat_jump.metrics.peak_power_w["knee"] > 100.0


def test_table_columns(squat_jump: SimResult, robot: Robot) -> None:
    tb = squat_jump.table
    for col in (
        "t",
        "com_x",
        "com_z",
        "base_x",
        "base_y",
        "base_z",
        "base_qw",
        "base_qx",
        "base_qy",
        "base_qz",
        "L_y",
        "grf_toe_z",
        "grf_heel_z",
        "zmp_x",
        "heel_z",
        "toe_z",
        "foot_pitch",
    ):
        assert col in tb
    for j in robot.joint_names:
        assert {f"q:{j}", f"v:{j}", f"tau:{j}"} <= set(tb)
    for s in ("l_toe", "r_toe", "l_heel", "r_heel"):
        assert {f"grf:{s}_x", f"grf:{s}_z"} <= set(tb)
    np.testing.assert_allclose(np.diff(tb["t"]), 1e-3, atol=1e-9)
    assert tb["t"][0] == 0.0
    # Torque limits kept: the servo output never exceeds the actuator force range.
    for j, limit in zip(robot.joint_names, robot.torque_limits_nm, strict=True):
        assert np.abs(tb[f"tau:{j}"]).max() <= limit + 1e-9
    # Flight: ZMP undefined; foot pitch of a flat foot at the start is 0.
    assert np.isnan(tb["zmp_x"][squat_jump.apex_index])
    assert abs(tb["foot_pitch"][0]) < 0.01


@pytest.fixture(scope="module")
def no_swing(robot: Robot, cfg: JumpgenConfig) -> SimResult:
    refs = plan_references(planning_body(robot, cfg), cfg, Scenario.NO_SWING)
    return simulate(robot, resolve_wholebody(robot, refs, cfg), cfg)


def test_no_swing_jump_is_ballistic(no_swing: SimResult) -> None:
    check_ballistic(no_swing)
    assert no_swing.metrics.sink_depth_m > 0.01
