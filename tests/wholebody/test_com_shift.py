"""The preparatory COM shift keeps the planned ZMP at least 2 cm inside the support."""

from __future__ import annotations

import numpy as np
import pytest

from jumpgen.config import JumpgenConfig
from jumpgen.planning.angular_momentum import zmp_x_from_momentum
from jumpgen.planning.references import plan_references
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.wholebody.body_model import planning_body


@pytest.mark.parametrize("scenario", list(Scenario), ids=lambda s: s.key)
def test_shift_zmp_stays_two_centimetres_inside(any_robot: Robot, scenario: Scenario) -> None:
    cfg = JumpgenConfig()
    body = planning_body(any_robot, cfg)
    refs = plan_references(body, cfg, scenario)
    ts = np.arange(0.0, cfg.tiptoe.com_shift_s, 0.001)
    x, z = refs.com_x.sample(ts), refs.com_z.sample(ts)
    zmp = zmp_x_from_momentum(body.mass_kg, x.pos, z.pos, x.acc, z.acc, refs.L_y.vel(ts))
    assert zmp.max() <= body.toe_x_m - 0.02
    assert zmp.min() >= body.heel_x_m + 0.02
