"""The G1's Arm Swing landing, planned with the tiptoe's L_y to zero (configs/g1.toml)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

from jumpgen.experiments.pipeline import plan_jump
from jumpgen.planning.scenarios import parse_scenario
from jumpgen.robot import Robot
from jumpgen.vocabulary import ScenarioKey

from .conftest import g1_dynamic_config

#: The dynamic Arm Swing's calibrated stroke on the G1 (`jumpgen reproduce`, main 33f2374) [m].
ARM_SWING_STROKE_M = 0.054383


@pytest.mark.slow
def test_the_g1_arm_swing_takes_off_without_the_turn_and_its_landing_is_planned(
    g1: Robot,
) -> None:
    cfg = g1_dynamic_config(ARM_SWING_STROKE_M)
    assert cfg.landing.takeoff_momentum_weight == 100.0 and cfg.landing.feet_weight == 1e4
    cfg = dataclasses.replace(cfg, landing=dataclasses.replace(cfg.landing, planned=True))
    planned = plan_jump(g1, cfg, parse_scenario(ScenarioKey.ARM_SWING))
    traj, land = planned.trajectory, planned.trajectory.landing
    # without the two settings this landing fails at 3.603 s and the plan ends in flight
    assert land is not None, traj.landing_failure
    assert planned.feasibility.feasible, planned.feasibility.violations
    # the take-off's L_y from Pinocchio on the plan (with Eq. 3's reference: +1.66 kg·m²/s)
    k = int(np.searchsorted(traj.t, traj.takeoff_time_s)) + 1
    data = g1.pin_model.createData()
    pin.computeCentroidalMomentum(g1.pin_model, data, traj.q[k], traj.v[k])
    assert abs(data.hg.angular[1]) < 0.5
    assert abs(land.touchdown_momentum) < 0.5
    # it ends standing over its feet, at rest
    assert abs(land.end_com_offset_m) < 0.02
    assert land.end_com_speed_mps < 0.01
