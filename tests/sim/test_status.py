"""Status rules: falls and divergence are reported, never raised, never called a jump."""

from __future__ import annotations

import dataclasses
import json

import mujoco
import numpy as np
import pytest

from jumpgen.config.params import JumpgenConfig
from jumpgen.errors import SimulationError
from jumpgen.robot import Robot
from jumpgen.sim import Push, SimResult, SimStatus, simulate
from jumpgen.sim import run as run_module
from jumpgen.sim.setup import build_sim_model
from jumpgen.sim.stability import unstable
from sim.conftest import CROUCH, EXTENDED
from sim.trajectories import squat_jump_trajectory, standing_trajectory, trajectory_from_joints


def test_push_makes_it_fall(robot: Robot, cfg: JumpgenConfig) -> None:
    res = simulate(
        robot,
        standing_trajectory(robot, 2.0),
        cfg,
        push=Push(start_s=0.1, duration_s=0.2, force_n=(600.0, 0.0, 0.0)),
    )
    assert res.status is SimStatus.FELL
    assert not res.jumped
    assert res.metrics.status == "fell"


def test_small_push_is_survived(robot: Robot, cfg: JumpgenConfig) -> None:
    res = simulate(
        robot,
        standing_trajectory(robot, 1.0),
        cfg,
        push=Push(start_s=0.1, duration_s=0.1, force_n=(50.0, 0.0, 0.0)),
    )
    assert res.status is SimStatus.NO_FLIGHT


def test_bowing_far_forward_falls(robot: Robot, cfg: JumpgenConfig) -> None:
    std = standing_trajectory(robot, 1.5)
    t = std.t
    joints = std.q[:, 7:].copy()
    s = np.clip(t / 0.4, 0.0, 1.0)[:, None]
    target = joints[0].copy()
    target[robot.joint_index("waist_pitch")] = 1.2
    for j in ("l_hip_pitch", "r_hip_pitch"):
        target[robot.joint_index(j)] = -1.6
    joints = joints[0] + s * (target - joints[0])
    res = simulate(robot, trajectory_from_joints(robot, std.q[0], t, joints), cfg)
    assert res.status is SimStatus.FELL


def test_unstable_servo_reported_as_diverged(robot: Robot, cfg: JumpgenConfig) -> None:
    sim = dataclasses.replace(
        cfg.sim, timestep_s=0.005, kp_nm_per_rad=1e6, kv_nms_per_rad=0.0, diverge_speed=30.0
    )
    res = simulate(robot, standing_trajectory(robot, 0.5), dataclasses.replace(cfg, sim=sim))
    assert res.status is SimStatus.DIVERGED
    json.dumps(res.metrics.to_dict(), allow_nan=False)


@pytest.mark.parametrize("block", [1, 50])
def test_a_divergence_in_the_motion_drops_its_sample(
    robot: Robot, cfg: JumpgenConfig, block: int, monkeypatch
) -> None:
    monkeypatch.setattr(run_module, "BLOCK_SAMPLES", block)
    sim = dataclasses.replace(
        cfg.sim,
        timestep_s=0.005,
        kp_nm_per_rad=1e6,
        kv_nms_per_rad=0.0,
        diverge_speed=30.0,
        settle_s=0.0,
    )
    res = simulate(robot, standing_trajectory(robot, 0.5), dataclasses.replace(cfg, sim=sim))
    assert res.status is SimStatus.DIVERGED and "while settling" not in res.reason
    t_bad = float(res.reason.rsplit("t = ", 1)[1].split()[0])
    assert len(res.table["t"]) > 0 and res.table["t"][-1] < t_bad  # the bad sample is not kept
    speeds = [np.abs(res.table[c]) for c in res.table if c.startswith("v:")]
    assert np.max(speeds) <= 30.0


def test_badqacc_warning_counts_as_divergence(robot: Robot, cfg: JumpgenConfig) -> None:
    sm = build_sim_model(robot, cfg.sim)
    data = mujoco.MjData(sm.model)
    assert unstable(data, 100.0) is None
    data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number = 1
    assert "BADQACC" in str(unstable(data, 100.0))


def test_nan_trajectory_is_rejected(robot: Robot, cfg: JumpgenConfig) -> None:
    std = standing_trajectory(robot, 0.3)
    q = std.q.copy()
    q[100:, 10] = np.nan
    with pytest.raises(SimulationError):
        simulate(robot, dataclasses.replace(std, q=q), cfg)


def test_metrics_json_ready(standing: SimResult) -> None:
    d = standing.metrics.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["status"] == "no_flight" and d["jump_height_m"] is None


def test_model_keeps_force_limits(robot: Robot, cfg: JumpgenConfig) -> None:
    sm = build_sim_model(robot, cfg.sim)
    np.testing.assert_array_equal(sm.model.actuator_forcerange, robot.mj_model.actuator_forcerange)
    assert sm.model.opt.timestep == cfg.sim.timestep_s
    assert robot.mj_model.actuator_biasprm[0, 2] == 0.0  # the robot's own model is untouched


@pytest.mark.parametrize("block", [1, 13])
def test_the_result_does_not_depend_on_the_block_of_the_status_rules(
    robot: Robot, cfg: JumpgenConfig, squat_jump: SimResult, block: int, monkeypatch
) -> None:
    """The rules see blocks of samples (`BLOCK_SAMPLES`); the run stops at the same sample."""
    monkeypatch.setattr(run_module, "BLOCK_SAMPLES", block)
    res = simulate(robot, squat_jump_trajectory(robot, CROUCH, EXTENDED), cfg)
    assert (res.status, res.reason) == (squat_jump.status, squat_jump.reason)
    assert (res.takeoff_index, res.apex_index) == (squat_jump.takeoff_index, squat_jump.apex_index)
    assert res.table.keys() == squat_jump.table.keys()
    for name, column in squat_jump.table.items():
        np.testing.assert_array_equal(res.table[name], column, err_msg=name)
