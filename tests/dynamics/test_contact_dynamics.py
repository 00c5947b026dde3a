"""Inverse dynamics of a plan: contact forces within friction, torques against MuJoCo."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jumpgen.dynamics.contact_dynamics import (
    centre_of_pressure_x,
    centre_of_pressure_xs,
    contact_points,
    plan_dynamics,
    realised_wrenches,
    split_wrench,
)
from jumpgen.robot import Robot, pin_to_mj_qpos
from jumpgen.vocabulary import GRAVITY_M_S2

POINTS = np.array([[0.16, 0.1, -0.9], [0.16, -0.1, -0.9], [-0.04, 0.1, -0.9], [-0.04, -0.1, -0.9]])
"""Contact points relative to the COM [m]: toes 16 cm ahead, heels 4 cm behind, 0.9 m below."""
MU = np.full(4, 0.8)


def _wrench(points: np.ndarray, forces: np.ndarray) -> np.ndarray:
    return np.concatenate((forces.sum(axis=0), np.cross(points, forces).sum(axis=0)))


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 10_000))
def test_a_wrench_of_feasible_forces_is_realised(seed: int) -> None:
    rng = np.random.default_rng(seed)
    fz = rng.uniform(10, 400, 4)
    tangential = rng.uniform(-0.5, 0.5, (4, 2)) * MU[:, None] * fz[:, None] / np.sqrt(2)
    forces = np.column_stack((tangential, fz))
    wrench = _wrench(POINTS, forces)
    f, err = split_wrench(wrench, POINTS, MU, np.ones(4, bool))
    assert np.abs(err).max() < 1e-2 * np.abs(wrench).max()
    np.testing.assert_allclose(_wrench(POINTS, f), wrench - err, atol=1e-9)
    assert np.all(f[:, 2] >= -1e-12)
    assert np.all(np.abs(f[:, 0]) + np.abs(f[:, 1]) <= MU * f[:, 2] + 1e-9)


def test_the_floor_cannot_pull() -> None:
    wrench = np.array([0.0, 0.0, -300.0, 0.0, 0.0, 0.0])
    f, err = split_wrench(wrench, POINTS, MU, np.ones(4, bool))
    assert np.allclose(f, 0.0) and np.allclose(err, wrench)


def test_a_centre_of_pressure_behind_the_toes_is_not_met_on_the_toes_alone() -> None:
    # 600 N straight up acting 1 cm behind the toe line: the toes alone cannot make it.
    fz, x_cop = 600.0, POINTS[0, 0] - 0.01
    wrench = np.array([0.0, 0.0, fz, 0.0, -x_cop * fz, 0.0])
    toes = np.array([True, True, False, False])
    _, err = split_wrench(wrench, POINTS, MU, toes)
    assert np.linalg.norm(err) > 1.0  # left to a slide or a tilt: the plan is infeasible
    _, err_flat = split_wrench(wrench, POINTS, MU, np.ones(4, bool))
    assert np.abs(err_flat).max() < 1e-2  # with the heels down it is inside the support


def test_standing_torques_match_mujoco_inverse_dynamics(any_robot: Robot) -> None:
    """Static stance: Σ f_z = m g, and τ = gravity − Σ Jᵀ f as MuJoCo computes it."""
    robot = any_robot
    q = robot.stance_q(0.0, -0.3)
    nv = robot.pin_model.nv
    zeros = np.zeros((1, nv))
    dyn = plan_dynamics(robot, np.zeros(1), q[None], zeros, zeros, np.ones((1, 4), bool))
    f = dyn.contact_forces_world_n[0]
    assert f[:, 2].sum() == pytest.approx(robot.mass_kg * GRAVITY_M_S2, rel=1e-6)
    assert np.abs(dyn.wrench_error).max() < 1e-3 and np.abs(dyn.base_residual).max() < 1e-3
    m = robot.mj_model
    data = mujoco.MjData(m)
    data.qpos[:] = pin_to_mj_qpos(q)
    mujoco.mj_forward(m, data)
    tau = data.qfrc_bias.copy()  # gravity (v = 0)
    for point, force in zip(contact_points(robot), f, strict=True):
        sid = m.site(point.name).id
        lowest = data.site_xpos[sid] - [0.0, 0.0, robot.contact_radius_m]
        jacp = np.zeros((3, m.nv))
        mujoco.mj_jac(m, data, jacp, None, lowest, int(m.site_bodyid[sid]))
        tau -= jacp.T @ force
    np.testing.assert_allclose(dyn.joint_torques_nm[0], tau[6:], atol=1e-6)
    np.testing.assert_allclose(tau[:6], 0.0, atol=1e-3)


def test_batched_wrenches_and_centres_of_pressure_match_the_per_sample_formulas() -> None:
    rng = np.random.default_rng(3)
    forces, rel = rng.normal(0, 100, (50, 4, 3)), rng.normal(0, 0.5, (50, 4, 3))
    batched = realised_wrenches(forces, rel)
    for k in range(50):
        np.testing.assert_array_equal(batched[k], _wrench(rel[k], forces[k]))
    com, wrench = rng.normal(0, 1, (50, 3)), rng.normal(0, 100, (50, 6))
    wrench[::7, 2] = 0.0  # no vertical force: no centre of pressure
    cop = centre_of_pressure_xs(com, wrench)
    for k in range(50):
        np.testing.assert_array_equal(cop[k], centre_of_pressure_x(com[k], wrench[k]))
    assert np.isnan(cop[::7]).all()


def test_plan_forces_give_the_torques_of_pinocchio_per_sample(robot: Robot) -> None:
    """Batched plan_dynamics against RNEA − Σ Jᵀ (f, offset × f) written per sample."""
    rng = np.random.default_rng(5)
    model, n = robot.pin_model, 6
    data = model.createData()
    q = np.array([robot.stance_q(rng.uniform(-1, 1), rng.uniform(-1, 0)) for _ in range(n)])
    v, a = rng.normal(0, 1, (n, model.nv)), rng.normal(0, 3, (n, model.nv))
    loaded = rng.random((n, 4)) < 0.6
    loaded[0], loaded[1] = True, False  # all points, and a sample in flight
    plan_forces = rng.normal(0, 80, (n, 4, 3))
    dyn = plan_dynamics(robot, np.arange(n) * 1e-3, q, v, a, loaded, plan_forces)
    r = robot.contact_radius_m
    for k in range(n):
        tau = pin.rnea(model, data, q[k], v[k], a[k]).copy()
        pin.computeJointJacobians(model, data, q[k])
        pin.updateFramePlacements(model, data)
        for i, point in enumerate(contact_points(robot)):
            if loaded[k, i]:
                J = pin.getFrameJacobian(model, data, point.frame_id, pin.LOCAL_WORLD_ALIGNED)
                f = plan_forces[k, i]
                tau -= J.T @ np.concatenate((f, np.cross((0.0, 0.0, -r), f)))
            else:
                np.testing.assert_array_equal(dyn.contact_forces_world_n[k, i], 0.0)
        np.testing.assert_allclose(dyn.joint_torques_nm[k], tau[6:], rtol=0, atol=1e-9)
        np.testing.assert_allclose(dyn.base_residual[k], tau[:6], rtol=0, atol=1e-9)
        assert np.isnan(dyn.cop_x_m[k]) == (not loaded[k].any())
