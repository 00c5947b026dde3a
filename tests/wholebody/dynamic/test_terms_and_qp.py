"""The dynamic step's building blocks: its Pinocchio terms and the equalities' null space."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from jumpgen.robot import Robot
from jumpgen.wholebody.dynamic.constraints import Equality
from jumpgen.wholebody.dynamic.qp import null_space
from jumpgen.wholebody.dynamic.terms import DynamicModel


def _random_state(model: pin.Model, rng: np.random.Generator) -> tuple[np.ndarray, ...]:
    q = pin.randomConfiguration(model, -0.3 * np.ones(model.nq), 0.3 * np.ones(model.nq))
    q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(*rng.uniform(-0.3, 0.3, 3))).coeffs()
    return q, rng.normal(size=model.nv), rng.normal(size=model.nv)


def test_terms_match_pinocchio_separate_algorithms(robot: Robot) -> None:
    """The one-pass terms (computeAllTerms) against crba, rnea, the Jacobians and the centroidal
    dynamics, each called on its own fresh data, at seeded random states (one evaluator)."""
    model = robot.pin_model
    rng = np.random.default_rng(1)
    evaluator = DynamicModel(robot)
    for closed in ((0, 2), (0, 1, 2, 3), (1,), ()):
        q, v, a = _random_state(model, rng)
        terms = evaluator.evaluate(q, v, closed)
        data = model.createData()
        M = pin.crba(model, data, q)
        np.testing.assert_allclose(terms.M, np.triu(M) + np.triu(M, 1).T, atol=1e-10)
        h = pin.rnea(model, model.createData(), q, v, np.zeros(model.nv))
        np.testing.assert_allclose(terms.h, h, atol=1e-10)
        data = model.createData()
        np.testing.assert_allclose(terms.com, pin.centerOfMass(model, data, q, v), atol=1e-12)
        np.testing.assert_allclose(terms.com_velocity, data.vcom[0], atol=1e-12)
        np.testing.assert_allclose(
            terms.com_jacobian, pin.jacobianCenterOfMass(model, model.createData(), q), atol=1e-10
        )
        data = model.createData()
        pin.centerOfMass(model, data, q, v, a)
        # the COM acceleration at a = J_G a + drift; the L_y rate = A_Ly a + drift
        acom = terms.com_jacobian @ a + terms.com_drift
        np.testing.assert_allclose(acom, data.acom[0], atol=1e-9)
        data = model.createData()
        A_G = pin.computeCentroidalMap(model, data, q)
        np.testing.assert_allclose(terms.momentum_row, A_G[4], atol=1e-10)
        hg = pin.computeCentroidalMomentum(model, data, q, v)
        assert abs(terms.L_y - hg.angular[1]) < 1e-10
        dh = pin.computeCentroidalMomentumTimeVariation(model, model.createData(), q, v, a)
        assert abs(terms.momentum_row @ a + terms.momentum_drift - dh.angular[1]) < 1e-9
        # each closed point: its Jacobian, position and classical acceleration at a; any frame
        data = model.createData()
        pin.forwardKinematics(model, data, q, v, a)
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        for i, point in enumerate(closed):
            frame = robot.point_frame_ids[point]
            rows = slice(3 * i, 3 * i + 3)
            J = pin.getFrameJacobian(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
            np.testing.assert_allclose(terms.contact_jacobian[rows], J[:3], atol=1e-10)
            np.testing.assert_allclose(terms.contact_position[i], data.oMf[frame].translation)
            acc = pin.getFrameClassicalAcceleration(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
            np.testing.assert_allclose(
                terms.contact_jacobian[rows] @ a + terms.contact_drift[rows], acc.linear, atol=1e-9
            )
        frame = robot.pivot_frame_ids[0]
        J = pin.getFrameJacobian(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(terms.frame_jacobian(frame), J, atol=1e-10)
        np.testing.assert_allclose(terms.frame_velocity(frame), J @ v, atol=1e-10)
        acc = pin.getFrameClassicalAcceleration(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(J @ a + terms.frame_drift(frame), acc.vector, atol=1e-9)
        np.testing.assert_allclose(terms.frame_rotation(frame), data.oMf[frame].rotation)
        # the torques of x = [a, f] by RNEA minus the forces at the spheres' lowest points
        f = rng.normal(size=3 * len(closed))
        x = np.concatenate((a, f))
        gen = pin.rnea(model, model.createData(), q, v, a) - terms.force_jacobian.T @ f
        np.testing.assert_allclose(terms.torques(x), gen[6:], atol=1e-9)


def test_drifts_do_not_depend_on_the_previous_step(robot: Robot) -> None:
    """One evaluator steps through many states: each state's drifts are its own.

    Pinocchio 4.1's computeCentroidalMapTimeVariation reads data.vcom[0] without setting it, so
    an evaluator that reused it gave the L_y drift ``m (v_G × v_G,previous)_y`` too much.
    """
    model = robot.pin_model
    rng = np.random.default_rng(3)
    evaluator = DynamicModel(robot)
    for _ in range(3):
        q = pin.randomConfiguration(model, -0.3 * np.ones(model.nq), 0.3 * np.ones(model.nq))
        v = rng.normal(size=model.nv)  # a whole-body velocity: the COM moves
        terms = evaluator.evaluate(q, v, (0, 1))
        data = model.createData()
        dh = pin.computeCentroidalMomentumTimeVariation(model, data, q, v, np.zeros(model.nv))
        assert abs(terms.momentum_drift - dh.angular[1]) < 1e-9
        np.testing.assert_allclose(terms.com_drift, dh.linear / data.mass[0], atol=1e-9)


def test_null_space_of_dependent_equalities() -> None:
    rng = np.random.default_rng(0)
    A = rng.normal(size=(18, 40))
    A[17] = A[3] + 2.0 * A[5]  # a dependent row, as a foot's toe and heel along its line
    b = A @ rng.normal(size=40)
    x0, Z = null_space(Equality(A, b), 40)
    assert Z.shape == (40, 23)
    np.testing.assert_allclose(A @ x0, b, atol=1e-10)
    np.testing.assert_allclose(A @ Z, 0.0, atol=1e-10)
    np.testing.assert_allclose(Z.T @ Z, np.eye(23), atol=1e-12)
    np.testing.assert_allclose(Z.T @ x0, 0.0, atol=1e-10)  # the minimum-norm solution
