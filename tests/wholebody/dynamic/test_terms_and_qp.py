"""The dynamic step's building blocks: its Pinocchio terms and its QP."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from jumpgen.robot import Robot
from jumpgen.wholebody.dynamic.constraints import Equality
from jumpgen.wholebody.dynamic.qp import CostRows, StepQP, cost_matrices, solve_step
from jumpgen.wholebody.dynamic.terms import DynamicModel
from jumpgen.wholebody.limits.limit import Constraint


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


def _random_step(rng: np.random.Generator) -> tuple[list[CostRows], Equality, list[Constraint]]:
    """A step's shape: 40 unknowns, 18 equalities (one dependent, as a foot's toe and heel along
    its line), two tasks and a weak posture, three tiers (all met at one point)."""
    n = 40
    A = rng.normal(size=(18, n))
    A[17] = A[3] + 2.0 * A[5]
    x_feasible = rng.normal(size=n)
    eq = Equality(A, A @ x_feasible)
    rows = [
        CostRows(rng.normal(size=(d, n)), rng.normal(size=d), c) for d, c in ((12, 3.0), (9, 0.1))
    ]
    rows.append(CostRows(np.eye(n), np.zeros(n), 1e-3))  # a weak posture on every unknown
    tiers = []
    for m in (10, 20, 20):
        G = rng.normal(size=(m, n))
        tiers.append(Constraint(G, G @ x_feasible + rng.uniform(0.0, 0.5, m)))
    return rows, eq, tiers


def _assert_optimal(
    rows: list[CostRows], eq: Equality, rows_ineq: Constraint, reg: np.ndarray, x: np.ndarray
) -> None:
    """KKT conditions at ``x``, found independently of the solver: feasible, and the gradient
    a combination of the equality rows and the active rows with multipliers ≥ 0."""
    n = len(reg)
    H, g = cost_matrices(rows, n, reg)
    # the cost's gradient from its definition, not from (H, g)
    grad = sum(2.0 * r.cost * r.J.T @ (r.J @ x - r.r) for r in rows) + 2.0 * reg * x
    np.testing.assert_allclose(H @ x + g, grad, atol=1e-9)
    np.testing.assert_allclose(eq.A @ x, eq.b, atol=1e-9)
    slack = rows_ineq.G @ x - rows_ineq.h
    assert np.all(slack <= 1e-9)
    active = slack >= -1e-8
    C = np.vstack((eq.A, rows_ineq.G[active]))
    lam = np.linalg.lstsq(C.T, -grad, rcond=None)[0]
    np.testing.assert_allclose(C.T @ lam, -grad, atol=1e-7)
    assert np.all(lam[len(eq.b) :] >= -1e-7)


def test_step_qp_is_optimal_with_dependent_equalities() -> None:
    rng = np.random.default_rng(0)
    reg = np.full(40, 1e-8)
    qp = StepQP()
    for _ in range(3):  # one workspace, several steps of the same shape
        rows, eq, tiers = _random_step(rng)
        sol = qp.solve(rows, eq, tiers, reg)
        assert sol.tiers_kept == 3
        assert sol.equality_residual < 1e-9
        assert np.count_nonzero(
            Constraint.stack(tiers).G @ sol.x >= Constraint.stack(tiers).h - 1e-8
        )
        _assert_optimal(rows, eq, Constraint.stack(tiers), reg, sol.x)
        np.testing.assert_array_equal(solve_step(rows, eq, tiers, reg).x, sol.x)


def test_a_contradicting_tier_turns_soft() -> None:
    rng = np.random.default_rng(1)
    rows, eq, tiers = _random_step(rng)
    reg = np.full(40, 1e-8)
    sol = solve_step(rows, eq, tiers, reg)
    row = tiers[0].G[0]
    # the last tier asks row · x ≥ 1 + the first tier's bound on it: only a slack can give it
    last = Constraint(np.vstack((tiers[2].G, -row)), np.append(tiers[2].h, -tiers[0].h[0] - 1.0))
    soft = solve_step(rows, eq, [tiers[0], tiers[1], last], reg)
    assert soft.tiers_kept == 2
    np.testing.assert_allclose(eq.A @ soft.x, eq.b, atol=1e-9)
    hard = Constraint.stack(tiers[:2])
    assert np.all(hard.G @ soft.x <= hard.h + 1e-9)
    assert not np.allclose(soft.x, sol.x)
