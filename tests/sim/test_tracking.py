"""Tracking figures: the simulated table against the plan, on synthetic data with known answers."""

from __future__ import annotations

import numpy as np
import pytest

from jumpgen.sim.tracking import PlannedMotion, tracking

T = np.arange(0, 1.0005, 0.001)


def _plan() -> PlannedMotion:
    joints = np.column_stack((np.sin(T), np.cos(T)))
    com = np.column_stack((0.01 * T, 0.9 + 0.1 * T**2))
    return PlannedMotion(T, joints, ("a", "b"), com, 0.8, 1.5, 0.6, ("toe", "heel"), ("heel",))


def _table(plan: PlannedMotion) -> dict[str, np.ndarray]:
    heel = np.where(T < 0.62, 300.0, 0.0)
    toe = np.where(T < 0.81, 300.0, 0.0)
    return {
        "t": T.copy(),
        "com_x": plan.com_world[:, 0].copy(),
        "com_z": plan.com_world[:, 1].copy(),
        "com_vz": np.full(T.size, 1.2),
        "q:a": plan.joints_rad[:, 0].copy(),
        "q:b": plan.joints_rad[:, 1].copy(),
        "tau:a": 50 * np.sin(7 * T),
        "tau:b": 20 * np.ones(T.size),
        "grf_toe_z": toe,
        "grf_heel_z": heel,
    }


def test_a_perfect_execution() -> None:
    plan = _plan()
    tr = tracking(
        _table(plan),
        plan,
        takeoff_index=810,
        torque_limits_nm={"a": 100.0, "b": 25.0},
        threshold_n=1.0,
    )
    assert tr.com_error_max_m == 0.0 and tr.joint_rms_error_rad == 0.0
    assert tr.takeoff_time_error_s == pytest.approx(0.010)
    assert tr.takeoff_velocity_error == pytest.approx((1.2 - 1.5) / 1.5)
    assert tr.heel_off_s == pytest.approx(0.62) and tr.heel_off_planned_s == 0.6
    assert tr.airborne_before_takeoff_s == 0.0 and tr.airborne_longest_s == 0.0
    assert tr.torque_ratio_joint == "b" and tr.torque_ratio_max == pytest.approx(0.8)


def test_errors_and_an_airborne_interval_are_measured() -> None:
    plan = _plan()
    table = _table(plan)
    table["com_z"] += 0.004  # 4 mm high throughout
    table["q:a"] += 0.01  # one of two joints 0.01 rad off: RMS 0.01 / sqrt(2)
    table["grf_toe_z"][300:305] = 0.0  # 5 ms airborne in the sinking: no sphere loaded
    table["grf_heel_z"][300:305] = 0.0
    table["grf_toe_z"][400:402] = 0.0
    table["grf_heel_z"][400:402] = 0.0
    tr = tracking(table, plan, 810, {"a": 100.0}, threshold_n=1.0)
    assert tr.com_error_max_m == pytest.approx(0.004, abs=1e-12)
    assert tr.joint_rms_error_rad == pytest.approx(0.01 / np.sqrt(2), rel=1e-9)
    assert tr.airborne_before_takeoff_s == pytest.approx(0.007)
    assert tr.airborne_longest_s == pytest.approx(0.005)
    assert tr.heel_off_s == pytest.approx(0.300)


def test_no_takeoff_and_an_empty_table() -> None:
    plan = _plan()
    tr = tracking(_table(plan), plan, None, {}, 1.0)
    assert np.isnan(tr.takeoff_time_error_s) and np.isnan(tr.takeoff_velocity_error)
    empty = tracking({"t": np.array([])}, plan, None, {}, 1.0)
    assert np.isnan(empty.com_error_max_m) and empty.heel_off_planned_s == 0.6


def test_saturation_counts_the_ground_samples_at_a_force_range() -> None:
    plan = _plan()
    table = _table(plan)
    table["tau:b"][100:110] = 25.0  # at its range on 10 ground samples
    table["tau:b"][900:950] = -25.0  # in flight: not counted
    tr = tracking(table, plan, 810, {"a": 100.0, "b": 25.0}, threshold_n=1.0)
    assert tr.saturation_share == pytest.approx(10 / 810)
    assert tr.saturation_joint == "b"
    quiet = tracking(_table(plan), plan, 810, {"a": 100.0, "b": 25.0}, threshold_n=1.0)
    assert quiet.saturation_share == 0.0 and quiet.saturation_joint == ""


def test_same_time_velocity_follows_the_plan_and_its_ballistic_flight() -> None:
    plan = _plan()  # COM z = 0.9 + 0.1 t² (vz = 0.2 t); take-off 0.8 s at 1.5 m/s
    table = _table(plan)
    early = tracking(table, plan, 700, {}, threshold_n=1.0)  # at 0.7 s the plan has 0.14 m/s
    assert early.takeoff_velocity_error_same_time == pytest.approx((1.2 - 0.14) / 1.5, rel=1e-6)
    late = tracking(table, plan, 850, {}, threshold_n=1.0)  # 50 ms of flight: 1.5 - 9.81 * 0.05
    assert late.takeoff_velocity_error_same_time == pytest.approx(
        (1.2 - (1.5 - 9.81 * 0.05)) / 1.5, rel=1e-9
    )
    assert late.takeoff_velocity_error == pytest.approx((1.2 - 1.5) / 1.5)
