"""The Jacobians the resolution relies on, against finite differences (pin.integrate)."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin

from jumpgen.config import JumpgenConfig
from jumpgen.robot import Robot, pin_to_mj_qpos, pin_to_mj_qvel
from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.layout import BASE_PITCH, N_STATE
from jumpgen.wholebody.problem import WholeBodyProblem
from jumpgen.wholebody.reference_samples import ReferenceSamples
from jumpgen.wholebody.tasks import N_ROWS, TASK_ROWS
from jumpgen.wholebody.trajectory_assembly import com_jacobian_sigma_min

from .conftest import make_solver, task_rows_at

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


def _kinematics(p: WholeBodyProblem) -> SagittalKinematics:
    return SagittalKinematics(p.model, p.smap, p.toe_frame_id)


def _toe_and_com_xz(kin: SagittalKinematics, s: np.ndarray) -> np.ndarray:
    kin.update(s)
    return np.r_[kin.toe_world[[0, 2]], kin.com_world[[0, 2]]]


def test_reduced_rows_match_finite_differences_of_the_reduced_state(
    problem: WholeBodyProblem, cfg: JumpgenConfig, samples: ReferenceSamples
) -> None:
    """Symmetric map: the toe and COM task rows equal d/ds of the full model's positions."""
    kin, solver = _kinematics(problem), make_solver(problem, cfg, samples, 1e-6, 1e-5).solver
    rows = np.r_[np.arange(N_ROWS)[TASK_ROWS["toe"]], np.arange(N_ROWS)[TASK_ROWS["com"]]]
    rng = np.random.default_rng(4)
    for _ in range(3):
        s = problem.s0 + rng.normal(0.0, 0.2, N_STATE)
        J = task_rows_at(solver, kin, s)
        cols = []
        for i in range(N_STATE):
            ds = np.zeros(N_STATE)
            ds[i] = EPS
            hi, lo = _toe_and_com_xz(kin, s + ds), _toe_and_com_xz(kin, s - ds)
            cols.append((hi - lo) / (2 * EPS))
        np.testing.assert_allclose(J[rows], np.array(cols).T, atol=1e-7)


def test_reduced_momentum_row_equals_full_model_momentum(
    robot: Robot, problem: WholeBodyProblem, cfg: JumpgenConfig, samples: ReferenceSamples
) -> None:
    """L_y row times ṡ equals Pinocchio's centroidal momentum of the mapped full velocity,
    and the foot-pitch row the toe frame's angular rate (Eq. 10)."""
    kin, solver = _kinematics(problem), make_solver(problem, cfg, samples, 1e-6, 1e-5).solver
    model, data = robot.pin_model, robot.pin_model.createData()
    rng = np.random.default_rng(5)
    s, sd = problem.s0 + rng.normal(0.0, 0.2, N_STATE), rng.normal(0.0, 1.0, N_STATE)
    J = task_rows_at(solver, kin, s)  # `kin` is now at s: its q and T are the step's own
    q = kin.q.copy()
    v = kin.velocity_map @ sd
    h = pin.computeCentroidalMomentum(model, data, q, v)
    assert abs(J[TASK_ROWS["angular_momentum"]][0] @ sd - h.angular[1]) < 1e-10
    foot = model.getFrameId(robot.spec.sites["toe"].left)
    Jf = pin.computeFrameJacobian(model, data, q, foot, pin.LOCAL_WORLD_ALIGNED)
    assert abs(Jf[4] @ v - J[TASK_ROWS["foot_pitch"]][0] @ sd) < 1e-10


def test_batched_maps_equal_the_per_step_maps(problem: WholeBodyProblem) -> None:
    """`q_full_many` / `v_full_many` give the step's configuration and velocity map exactly."""
    p, kin = problem, _kinematics(problem)
    rng = np.random.default_rng(11)
    states = p.s0 + rng.normal(0.0, 0.3, (20, N_STATE))
    rates = rng.normal(0.0, 1.0, (20, N_STATE))
    q = p.smap.q_full_many(states)
    v = p.smap.v_full_many(states, rates)
    for k in range(20):
        kin.update(states[k])
        np.testing.assert_allclose(q[k], kin.q, atol=1e-15)
        np.testing.assert_allclose(kin.velocity_map, p.smap.velocity_map(states[k, BASE_PITCH]))
        np.testing.assert_allclose(v[k], kin.velocity_map @ rates[k], atol=1e-14)


def test_sigma_min_closed_form_equals_svd() -> None:
    """The closed-form smallest singular value of J_G (Eq. 8) equals numpy's SVD."""
    rng = np.random.default_rng(3)
    rows = rng.normal(size=(50, 5, 9))
    rows[:, :3, :3] += 3 * np.eye(3)  # invertible base block, as on the ground
    rows[:, 3:, :3] = 0.0  # COM rows without base columns: J_G is their joint block
    expected = np.linalg.svd(rows[:, 3:, 3:], compute_uv=False)[:, -1]
    np.testing.assert_allclose(com_jacobian_sigma_min(rows), expected, rtol=1e-9)
