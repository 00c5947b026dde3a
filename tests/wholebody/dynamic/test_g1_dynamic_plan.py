"""The Unitree G1's dynamic Arm Swing plan passes its own checks and keeps every joint's range.

configs/g1.toml with ``wholebody.method = "dynamic"`` (as /work/wt/g1dyn.toml): on main before
issue 24's item 3 this plan failed ``clearance`` (the toes 21 mm below their take-off height
in flight) and its ankle pitch reached 0.581 rad against its 0.524 rad limit on the tiptoe.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

from jumpgen.experiments.pipeline import PlannedJump, plan_jump
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.vocabulary import Phase

from .conftest import g1_dynamic_config

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def g1_plan(g1: Robot) -> PlannedJump:
    """The jump's plan ending in flight (``landing.planned = false``): with a landing planned
    (the default; test_g1_landing.py) the flight brings the feet down flat toward it, below
    their take-off height, and the clearance check takes the stance height as its floor."""
    cfg = g1_dynamic_config()
    cfg = dataclasses.replace(cfg, landing=dataclasses.replace(cfg.landing, planned=False))
    return plan_jump(g1, cfg, Scenario.ARM_SWING)


def test_the_g1_arm_swing_plan_is_feasible_by_its_own_checks(g1_plan: PlannedJump) -> None:
    assert g1_plan.feasibility.feasible, g1_plan.feasibility.to_dict()["violations"]
    assert g1_plan.trajectory.residuals.joint_limit_violations == ()


@pytest.fixture(scope="module")
def g1_rigid_plan(g1: Robot) -> PlannedJump:
    """The rigid-contact plan: its ankle is driven to its range on the tiptoe (the soft one's
    push ends at the tiptoe start, before the ankle gets there)."""
    cfg = g1_dynamic_config()
    cfg = dataclasses.replace(cfg, dynamic=dataclasses.replace(cfg.dynamic, contact_model="rigid"))
    return plan_jump(g1, cfg, Scenario.ARM_SWING)


@pytest.mark.parametrize("which", ["g1_plan", "g1_rigid_plan"])
def test_the_g1_plan_keeps_every_joint_in_its_range(
    g1: Robot, which: str, request: pytest.FixtureRequest
) -> None:
    plan: PlannedJump = request.getfixturevalue(which)
    q = plan.trajectory.q[:, 7:]
    lo, hi = g1.joint_ranges_rad[:, 0], g1.joint_ranges_rad[:, 1]
    assert float(np.max(q - hi)) <= 1e-9 and float(np.max(lo - q)) <= 1e-9
    if which == "g1_rigid_plan":
        ankle = g1.joint_index("left_ankle_pitch_joint")
        assert float(np.max(q[:, ankle])) > hi[ankle] - 0.05  # the ankle really goes near its end


def test_the_g1_toes_stay_up_while_the_com_is_above_its_take_off_height(
    g1: Robot, g1_plan: PlannedJump
) -> None:
    """Pinocchio's toe heights in flight against the last loaded sample's, as the check has it."""
    traj = g1_plan.trajectory
    model, data = g1.pin_model, g1.pin_model.createData()
    flight = np.flatnonzero(np.asarray(traj.phase) == Phase.FLIGHT)
    k_to = int(flight[0]) - 1

    def state(k: int) -> tuple[np.ndarray, float]:
        pin.framesForwardKinematics(model, data, traj.q[k])
        z = np.array([data.oMf[f].translation[2] for f in g1.point_frame_ids])
        return z, float(pin.centerOfMass(model, data, traj.q[k])[2])

    z0, com0 = state(k_to)
    airborne = [k for k in flight if state(int(k))[1] > com0]
    assert len(airborne) > 50  # a real flight above the take-off height
    low = min(float(np.min(state(int(k))[0] - z0)) for k in airborne)
    assert low > -1e-4, low
