"""The Jacobians the resolution relies on, against finite differences (pin.integrate)."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin

from jumpgen.config import JumpgenConfig
from jumpgen.robot import Robot, pin_to_mj_qpos, pin_to_mj_qvel
from jumpgen.wholebody.finish import com_jacobian_sigma_min
from jumpgen.wholebody.problem import build_problem

EPS = 1e-6


def _random_q(robot: Robot, rng: np.random.Generator) -> np.ndarray:
    model = robot.pin_model
    q = robot.stance_q(0.0, -0.3)
    v = rng.normal(0.0, 0.3, model.nv)
    return pin.integrate(model, q, v)


def _fd(model: pin.Model, q: np.ndarray, f) -> np.ndarray:  # type: ignore[no-untyped-def]
    cols = []
    for i in range(model.nv):
        dv = np.zeros(model.nv)
        dv[i] = EPS
        cols.append((f(pin.integrate(model, q, dv)) - f(pin.integrate(model, q, -dv))) / (2 * EPS))
    return np.array(cols).T


def test_com_jacobian_matches_finite_differences(robot: Robot) -> None:
    model, data = robot.pin_model, robot.pin_model.createData()
    rng = np.random.default_rng(1)
    for _ in range(3):
        q = _random_q(robot, rng)
        J = pin.jacobianCenterOfMass(model, data, q, False)
        J_fd = _fd(model, q, lambda x: pin.centerOfMass(model, model.createData(), x).copy())
        np.testing.assert_allclose(J, J_fd, atol=1e-7)


def test_toe_jacobian_matches_finite_differences(robot: Robot) -> None:
    model, data = robot.pin_model, robot.pin_model.createData()
    fid = model.getFrameId(robot.spec.sites["toe"].left)

    def toe(x: np.ndarray) -> np.ndarray:
        d = model.createData()
        pin.framesForwardKinematics(model, d, x)
        return d.oMf[fid].translation.copy()

    rng = np.random.default_rng(2)
    for _ in range(3):
        q = _random_q(robot, rng)
        J = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
        np.testing.assert_allclose(J, _fd(model, q, toe), atol=1e-7)


def test_centroidal_map_against_mujoco_and_com_jacobian(robot: Robot) -> None:
    """Angular rows: MuJoCo's subtree angular momentum; linear rows: m times the COM Jacobian."""
    model, data = robot.pin_model, robot.pin_model.createData()
    mj, md = robot.mj_model, mujoco.MjData(robot.mj_model)
    mass = pin.computeTotalMass(model)
    rng = np.random.default_rng(3)
    for _ in range(3):
        q, v = _random_q(robot, rng), rng.normal(0.0, 1.0, model.nv)
        Ag = pin.computeCentroidalMap(model, data, q)
        Jc = pin.jacobianCenterOfMass(model, data, q, False)
        np.testing.assert_allclose(Ag[:3], mass * Jc, atol=1e-9)
        md.qpos[:], md.qvel[:] = pin_to_mj_qpos(q), pin_to_mj_qvel(q, v)
        mujoco.mj_forward(mj, md)
        mujoco.mj_subtreeVel(mj, md)
        np.testing.assert_allclose(Ag[3:] @ v, md.subtree_angmom[1], atol=1e-9)


def test_reduced_rows_match_finite_differences_of_the_reduced_state(
    robot: Robot, cfg: JumpgenConfig
) -> None:
    """Symmetric map: the reduced rows equal d/ds of toe and COM positions of the full model."""
    p = build_problem(robot, cfg)
    rng = np.random.default_rng(4)
    for _ in range(3):
        s = p.s0 + rng.normal(0.0, 0.2, 9)
        M = p.evaluator.evaluate(s).M
        cols = []
        for i in range(9):
            ds = np.zeros(9)
            ds[i] = EPS
            hi, lo = p.evaluator.evaluate(s + ds), p.evaluator.evaluate(s - ds)
            cols.append(np.r_[hi.toe_world - lo.toe_world, hi.com_world - lo.com_world] / (2 * EPS))
        np.testing.assert_allclose(M[[0, 1, 3, 4]], np.array(cols).T, atol=1e-7)


def test_reduced_momentum_row_equals_full_model_momentum(robot: Robot, cfg: JumpgenConfig) -> None:
    """L_y row times ṡ equals Pinocchio's centroidal momentum of the mapped full velocity."""
    p = build_problem(robot, cfg)
    model, data = robot.pin_model, robot.pin_model.createData()
    rng = np.random.default_rng(5)
    s, sd = p.s0 + rng.normal(0.0, 0.2, 9), rng.normal(0.0, 1.0, 9)
    M = p.evaluator.evaluate(s).M
    q = p.evaluator.q_full(s)
    v = p.evaluator.velocity_map(s[2]) @ sd
    h = pin.computeCentroidalMomentum(model, data, q, v)
    assert abs(M[2] @ sd - h.angular[1]) < 1e-10
    foot = model.getFrameId(robot.spec.sites["toe"].left)
    J = pin.computeFrameJacobian(model, data, q, foot, pin.LOCAL_WORLD_ALIGNED)
    assert abs(J[4] @ v - p.solver.foot_row @ sd) < 1e-10  # Eq. 10: foot pitch rate row


def test_batched_maps_equal_the_per_step_maps(robot: Robot, cfg: JumpgenConfig) -> None:
    """`q_full_many` / `v_full_many` give the per-step `q_full` / `velocity_map` rows exactly."""
    p = build_problem(robot, cfg)
    rng = np.random.default_rng(11)
    states = p.s0 + rng.normal(0.0, 0.3, (20, 9))
    rates = rng.normal(0.0, 1.0, (20, 9))
    q = p.smap.q_full_many(states)
    v = p.smap.v_full_many(states, rates)
    for k in range(20):
        np.testing.assert_allclose(q[k], p.evaluator.q_full(states[k]), atol=1e-15)
        np.testing.assert_allclose(
            v[k], p.evaluator.velocity_map(states[k, 2]) @ rates[k], atol=1e-14
        )


def test_sigma_min_closed_form_equals_svd() -> None:
    """The closed-form smallest singular value of J_G (Eq. 8) equals numpy's SVD."""
    rng = np.random.default_rng(3)
    rows = rng.normal(size=(50, 5, 9))
    rows[:, :3, :3] += 3 * np.eye(3)  # invertible base block, as on the ground
    rows[:, 3:, :3] = 0.0  # COM rows without base columns: J_G is their joint block
    expected = np.linalg.svd(rows[:, 3:, 3:], compute_uv=False)[:, -1]
    np.testing.assert_allclose(com_jacobian_sigma_min(rows), expected, rtol=1e-9)
