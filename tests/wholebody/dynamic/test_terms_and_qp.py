"""The dynamic step's building blocks: its Pinocchio terms and the equalities' null space."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from jumpgen.robot import Robot
from jumpgen.wholebody.dynamic.constraints import Equality
from jumpgen.wholebody.dynamic.qp import null_space
from jumpgen.wholebody.dynamic.terms import DynamicModel


def test_terms_match_pinocchio_at_a_random_state(robot: Robot) -> None:
    model = robot.pin_model
    rng = np.random.default_rng(1)
    q = pin.randomConfiguration(model, -0.3 * np.ones(model.nq), 0.3 * np.ones(model.nq))
    q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(0.1, 0.2, 0.3)).coeffs()
    v, a = rng.normal(size=model.nv), rng.normal(size=model.nv)
    terms = DynamicModel(robot).evaluate(q, v, (0, 2))
    data = model.createData()
    M = pin.crba(model, data, q)
    np.testing.assert_allclose(terms.M, np.triu(M) + np.triu(M, 1).T, atol=1e-12)
    np.testing.assert_allclose(terms.com_jacobian, pin.jacobianCenterOfMass(model, data, q))
    pin.centerOfMass(model, data, q, v, a)
    # the COM acceleration at a = J_G a + drift; the L_y rate = A_Ly a + drift
    np.testing.assert_allclose(terms.com_jacobian @ a + terms.com_drift, data.acom[0], atol=1e-9)
    dh = pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a)
    assert abs(terms.momentum_row @ a + terms.momentum_drift - dh.angular[1]) < 1e-9
    # a closed point's classical acceleration at a
    pin.forwardKinematics(model, data, q, v, a)
    pin.updateFramePlacements(model, data)
    frame = robot.point_frame_ids[2]
    acc = pin.getFrameClassicalAcceleration(model, data, frame, pin.LOCAL_WORLD_ALIGNED).linear
    np.testing.assert_allclose(
        terms.contact_jacobian[3:6] @ a + terms.contact_drift[3:6], acc, atol=1e-9
    )
    # the torques of x = [a, f] by RNEA minus the forces at the spheres' lowest points
    f = rng.normal(size=6)
    x = np.concatenate((a, f))
    gen = pin.rnea(model, data, q, v, a) - terms.force_jacobian.T @ f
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
