"""The preparatory COM shift keeps the planned ZMP at least 2 cm inside the support."""

from __future__ import annotations

import numpy as np
import pytest

from jumpgen.config import JumpgenConfig
from jumpgen.experiments.pipeline import PlannedJump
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


@pytest.mark.parametrize("scenario", list(Scenario), ids=lambda s: s.key)
def test_resolved_shift_centre_of_pressure_stays_two_centimetres_inside(
    jumps: dict[Scenario, PlannedJump], scenario: Scenario
) -> None:
    """The same margin for the resolved whole-body motion, by a second computation: the
    centre of pressure its inverse dynamics asks for (Pinocchio's centroidal momentum rate of
    the planned q, v, a), against the toe and heel contact points themselves."""
    jump = jumps[scenario]
    dyn, phase = jump.dynamics, jump.trajectory.phase[: len(jump.dynamics.t)]
    shift = phase == "shift"
    assert shift.sum() > 1000 and dyn.loaded[shift].all()  # 1.25 s on flat feet
    x = dyn.contact_points_world_m[shift][:, :, 0]
    cop = dyn.cop_x_m[shift]
    assert np.all(cop <= x.max(axis=1) - 0.02)
    assert np.all(cop >= x.min(axis=1) + 0.02)
