"""The built-in robot's dynamic No Swing plan lands: feasible by its own checks, at rest.

One plan (module scope) at the calibrated dynamic No Swing stroke (0.084342 m), the landing
planned (``landing.planned = true``): its phase plan ends landing → recovery → standing
with every contact point closed, the plan's own feasibility checks (pull, centre of pressure,
friction, torque over the landing, flight power and clearance between take-off and
touchdown) find nothing, and at the end the COM is at rest over the centre of the feet at the
stance height with no angular momentum, the feet where they touched down.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

from jumpgen.config import JumpgenConfig
from jumpgen.experiments.pipeline import PlannedJump, plan_jump
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.vocabulary import GRAVITY_M_S2, Phase

pytestmark = pytest.mark.slow

STROKE_M = 0.08434156477916167


@pytest.fixture(scope="module")
def landed(robot: Robot) -> PlannedJump:
    base = JumpgenConfig()
    cfg = dataclasses.replace(
        base,
        wholebody=dataclasses.replace(base.wholebody, method="dynamic"),
        slip=dataclasses.replace(base.slip, stroke_amplitude_m=STROKE_M),
        landing=dataclasses.replace(base.landing, planned=True),
    )
    return plan_jump(robot, cfg, Scenario.NO_SWING)


def test_the_plan_ends_standing_after_its_landing(landed: PlannedJump) -> None:
    plan = landed.trajectory.phase_plan
    assert plan.phases[-4:] == (Phase.FLIGHT, Phase.LANDING, Phase.RECOVERY, Phase.STANDING)
    for seg in plan.segments[-3:]:
        assert seg.contacts == frozenset({"toe", "heel"})
    summary = landed.trajectory.landing
    assert summary is not None
    assert plan.touchdown_s == summary.touchdown_s
    # the resolved touchdown within a few steps of the ballistic one of the phase plan
    assert abs(summary.touchdown_s - summary.touchdown_planned_s) < 0.01
    assert plan.t_end == pytest.approx(summary.end_s, abs=1e-3)


def test_the_landing_is_feasible_by_the_plans_own_checks(landed: PlannedJump) -> None:
    assert landed.feasibility.feasible, landed.feasibility.violations
    assert landed.trajectory.residuals.feasible
    summary = landed.trajectory.landing
    assert summary is not None
    assert max(summary.torque_ratio_max.values()) <= 0.9 + 1e-9  # dynamic.torque_share


def test_the_com_comes_to_rest_over_the_feet(landed: PlannedJump, robot: Robot) -> None:
    traj = landed.trajectory
    q, v = traj.q[-1], traj.v[-1]
    model, data = robot.pin_model, robot.pin_model.createData()
    pin.centerOfMass(model, data, q, v)
    pin.framesForwardKinematics(model, data, q)
    com, vcom = np.array(data.com[0]), np.array(data.vcom[0])
    points = np.array([data.oMf[f].translation for f in robot.point_frame_ids])
    # the stance's COM offset from the centre of its contact points
    q0 = traj.q[0]
    pin.centerOfMass(model, data, q0)
    pin.framesForwardKinematics(model, data, q0)
    com0 = np.array(data.com[0])
    points0 = np.array([data.oMf[f].translation for f in robot.point_frame_ids])
    offset = com0[0] - points0[:, 0].mean()
    assert com[0] - points[:, 0].mean() == pytest.approx(offset, abs=1e-3)
    assert com[2] == pytest.approx(com0[2], abs=2e-3)
    assert np.linalg.norm(vcom) < 1e-3
    assert abs(traj.landing.end_momentum) < 1e-3  # type: ignore[union-attr]
    # the feet on the floor, flat
    np.testing.assert_allclose(points[:, 2], points0[:, 2], atol=2e-3)
    # the floor carries the weight at the end
    fz = traj.extras["contact_forces_world_n"][-1, :, 2].sum()
    assert fz == pytest.approx(robot.mass_kg * GRAVITY_M_S2, rel=1e-3)


def test_the_landing_force_is_the_references_within_the_impact(landed: PlannedJump) -> None:
    """The COM follows the spring-damper to within its recorded error; the peak ground
    force of the references is a few body weights (the feet's impact adds its spike)."""
    summary = landed.trajectory.landing
    assert summary is not None
    bw = summary.body_weight_n
    assert 2.0 < summary.reference_peak_force_n / bw < 6.0
    assert summary.peak_force_n >= summary.reference_peak_force_n
    traj = landed.trajectory
    on = traj.t >= summary.touchdown_s
    err = np.hypot(traj.extras["com_error_x_m"][on], traj.extras["com_error_z_m"][on])
    assert float(np.max(err)) == pytest.approx(summary.com_error_max_m)
    assert summary.com_error_max_m < 0.02
