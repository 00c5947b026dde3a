"""The braking acceleration on flat feet: the closed-chain inverse inertia, and the G1's sinking.

`closed_chain_inverse_inertia` is checked against Pinocchio's constrained forward dynamics
(`pin.forwardDynamics`, a damped KKT solve with the same contact points' linear rows, where
jumpgen projects with a pseudo-inverse of their dependent rows).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from jumpgen.experiments.pipeline import plan_jump
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot, load_robot
from jumpgen.robot.model import BASE_NV
from jumpgen.wholebody.dynamic.setup import closed_chain_inverse_inertia
from jumpgen.wholebody.dynamic.stepper import TIERS_GROUND

from .conftest import g1_dynamic_config

KKT_DAMPING = 1e-12
"""Pinocchio's KKT damping: the points' rows are dependent (a rigid foot, four points)."""


@pytest.fixture(scope="module")
def builtin() -> Robot:
    return load_robot(None)


def _constrained_response(robot: Robot, q: np.ndarray) -> np.ndarray:
    """Per joint, q̈_j per unit torque at joint j with every contact point held (Pinocchio's KKT)."""
    model, data = robot.pin_model, robot.pin_model.createData()
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    J = np.vstack(
        [
            pin.getFrameJacobian(model, data, f, pin.LOCAL_WORLD_ALIGNED)[:3]
            for f in robot.point_frame_ids
        ]
    )
    v, tau0, drift = np.zeros(model.nv), np.zeros(model.nv), np.zeros(len(J))
    base = pin.forwardDynamics(model, data, q, v, tau0, J, drift, KKT_DAMPING).copy()
    out = np.empty(robot.dof)
    for j in range(robot.dof):
        tau = tau0.copy()
        tau[BASE_NV + j] = 1.0
        ddq = pin.forwardDynamics(model, data, q, v, tau, J, drift, KKT_DAMPING)
        out[j] = ddq[BASE_NV + j] - base[BASE_NV + j]
    return out


@pytest.mark.parametrize("which", ["builtin", "g1"])
def test_the_closed_chain_inverse_inertia_is_pinocchios_constrained_dynamics(
    which: str, request: pytest.FixtureRequest
) -> None:
    robot: Robot = request.getfixturevalue(which)
    q = robot.stance_q(0.0, 0.0)
    every_point = tuple(range(len(robot.point_frame_ids)))
    ours = closed_chain_inverse_inertia(robot, q, every_point)
    np.testing.assert_allclose(ours, _constrained_response(robot, q), rtol=1e-6, atol=1e-9)
    # with no point closed it is the free body's M⁻¹ diagonal
    M = pin.crba(robot.pin_model, robot.pin_model.createData(), q)
    M = np.triu(M) + np.triu(M, 1).T
    np.testing.assert_allclose(
        closed_chain_inverse_inertia(robot, q, ()), np.diag(np.linalg.inv(M))[BASE_NV:], rtol=1e-9
    )
    # a flat foot's ankle turns the body: far less acceleration per N·m than its foot alone
    ankle = robot.joint_index(robot.role_joint_names["ankle"][0])
    assert ours[ankle] < 0.05 / M[BASE_NV + ankle, BASE_NV + ankle]


@pytest.mark.slow
def test_the_g1_no_swing_sinking_keeps_the_ankles_in_range(g1: Robot) -> None:
    """At a 65.8 mm stroke the G1's ankles reach their dorsiflexion end in the sinking.

    With the foot's own braking acceleration (6300 rad/s² for the ankle) the braking rows
    woke up 4 ms before the end, the torque could not brake 1.2 rad/s in time, and the
    ankles left their range by 0.6 mrad (the calibration's "infeasible window").
    """
    plan = plan_jump(g1, g1_dynamic_config(0.0658), Scenario.NO_SWING)
    assert plan.trajectory.residuals.joint_limit_violations == ()
    tiers = np.asarray(plan.trajectory.extras["constraint_tiers_kept"])
    ground = plan.trajectory.t <= plan.trajectory.takeoff_time_s
    # every ground step kept every tier: contacts, torque, braking and the trunk's tilt
    assert int(tiers[ground].min()) == TIERS_GROUND + 1
    ankle = g1.joint_index("left_ankle_pitch_joint")
    lo = g1.joint_ranges_rad[ankle, 0]
    assert float(np.min(plan.trajectory.q[:, 7 + ankle])) - lo < 0.02  # it does go near the end
