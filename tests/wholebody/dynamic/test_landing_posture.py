"""The planned landing's ramped posture and base pitch tasks (``landing.stance_posture_weight``,
``landing.stance_base_weight``): off through the absorption, the stance at the end.

The ramp is checked on its own; one G1 No Swing plan at its calibrated stroke with both tasks
on (about 7 CPU-s) ends upright in the stance over its feet, at rest, feasible by its own
checks (without them the same plan ends with the base pitched 0.239 rad and the hips 0.27 rad
off the stance).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pinocchio as pin
import pytest

from jumpgen.config import LandingParams
from jumpgen.experiments.pipeline import plan_jump
from jumpgen.planning.landing import LandingTarget, Touchdown, plan_landing
from jumpgen.planning.scenarios import parse_scenario
from jumpgen.robot import Robot
from jumpgen.robot.freejoint import quat_xyzw_to_matrix
from jumpgen.robot.model import BASE_NQ
from jumpgen.vocabulary import ScenarioKey
from jumpgen.wholebody.dynamic.landing import posture_ramp
from jumpgen.wholebody.dynamic.setup import build_setup

from .conftest import g1_dynamic_config

#: The G1's dynamic No Swing stroke calibrated with the landing on (/work/baseline27) [m].
NO_SWING_STROKE_M = 0.064135


def _pitch(q: np.ndarray) -> float:
    R = quat_xyzw_to_matrix(q[3:7])
    return math.atan2(R[0, 2], R[2, 2])


def test_the_ramp_is_off_on_the_absorption_and_full_after_its_time() -> None:
    params = LandingParams(stance_ramp_s=0.3)
    ref = plan_landing(
        Touchdown(t_s=1.0, com_m=(0.0, 0.8), com_vel_m_s=(0.0, -2.0)),
        LandingTarget(com_x_m=0.0, com_z_m=0.8),
        params,
        60.0,
    )
    low = ref.t_lowest_s
    assert low > 1.0
    assert posture_ramp(ref, 0.3, 1.0) == 0.0
    assert posture_ramp(ref, 0.3, low) == 0.0
    assert posture_ramp(ref, 0.3, low + 0.15) == pytest.approx(0.5)  # the quintic's middle
    assert posture_ramp(ref, 0.3, low + 0.3) == pytest.approx(1.0)
    assert posture_ramp(ref, 0.3, ref.t_end_s) == 1.0
    shares = [posture_ramp(ref, 0.3, low + t) for t in np.linspace(0.0, 0.3, 31)]
    assert np.all(np.diff(shares) > 0.0)


@pytest.mark.slow
def test_the_g1_no_swing_landing_ends_upright_in_the_stance(g1: Robot) -> None:
    cfg = g1_dynamic_config(NO_SWING_STROKE_M)
    land = dataclasses.replace(
        cfg.landing, planned=True, stance_posture_weight=1.0, stance_base_weight=1000.0
    )
    cfg = dataclasses.replace(cfg, landing=land)
    planned = plan_jump(g1, cfg, parse_scenario(ScenarioKey.NO_SWING))
    traj, summary = planned.trajectory, planned.trajectory.landing
    assert summary is not None, traj.landing_failure
    assert planned.feasibility.feasible, planned.feasibility.violations
    q0 = build_setup(g1, cfg, g1.contact_friction).q0  # the stance the landing ends in
    q, v = traj.q[-1], traj.v[-1]
    assert abs(_pitch(q) - _pitch(q0)) < 0.02
    assert np.max(np.abs(q[BASE_NQ:] - q0[BASE_NQ:])) < 0.02
    assert np.max(np.abs(v)) < 0.01
    model, data = g1.pin_model, g1.pin_model.createData()
    com = np.array(pin.centerOfMass(model, data, q))
    com0 = np.array(pin.centerOfMass(model, data, q0))
    assert com[2] == pytest.approx(com0[2], abs=2e-3)
    assert abs(summary.end_com_offset_m) < 5e-3
    assert max(summary.torque_ratio_max.values()) <= 0.9 + 1e-9
