"""The G1's heels stay on the floor until the tiptoe start, so its push does not end there.

With MuJoCo's soft contact law a closed heel may drift above the floor before the phase plan
raises it; it then carries no force while the centre of pressure is still held a margin
inside the heel-toe support, which only zero force meets: on main the G1's Arm Swing at the
stroke 0.059165 m took off at the tiptoe start (1.675 s, 615 N still on the floor), 115 ms
before the plan at 0.059186 m (1.790 s), its simulated knee peak 128 W against 285 W (the
"jump" of its calibration). The stepper now holds such a point down until it opens.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from jumpgen.experiments.pipeline import PlannedJump, plan_jump
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.wholebody.trajectory import PLAN_FORCES_KEY

from .conftest import g1_dynamic_config

pytestmark = pytest.mark.slow
STROKE_M = 0.059165
"""The stroke at which main's G1 Arm Swing plan took off at the tiptoe start [m]."""


@pytest.fixture(scope="module")
def plan(g1: Robot) -> PlannedJump:
    return plan_jump(g1, g1_dynamic_config(STROKE_M), Scenario.ARM_SWING)


def test_the_push_goes_on_past_the_tiptoe_start(plan: PlannedJump) -> None:
    tr = plan.trajectory
    t_tiptoe = plan.references.phase_plan.t_tiptoe
    assert tr.takeoff_time_s > t_tiptoe + 0.05
    forces = np.asarray(tr.extras[PLAN_FORCES_KEY])[:, :, 2].sum(axis=1)
    on_tiptoe = (tr.t > t_tiptoe + 0.005) & (tr.t <= tr.takeoff_time_s - 0.05)
    assert forces[on_tiptoe].min() > 100.0  # the toes push on the tiptoe


def test_the_heels_touch_the_floor_until_the_tiptoe_start(g1: Robot, plan: PlannedJump) -> None:
    """The heel spheres' lowest points from Pinocchio's kinematics of the planned q."""
    tr = plan.trajectory
    names = [g1.pin_model.frames[f].name for f in g1.point_frame_ids]
    heels = [f for f, n in zip(g1.point_frame_ids, names, strict=True) if "heel" in n]
    assert len(heels) == 2
    data = g1.pin_model.createData()
    flat = np.flatnonzero((tr.t >= 1.0) & (tr.t < plan.references.phase_plan.t_tiptoe - 1e-9))
    lowest = np.empty((len(flat), len(heels)))
    for row, k in enumerate(flat):
        pin.framesForwardKinematics(g1.pin_model, data, tr.q[k])
        lowest[row] = [data.oMf[f].translation[2] - g1.contact_radius_m for f in heels]
    assert lowest.max() <= 1e-6
