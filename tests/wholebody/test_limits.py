"""Joint velocity and range limits: the bounded step against an independent QP solve, the
speed check on synthetic data, and the resolved plans at an amplitude that needs the bounds."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.optimize import minimize

from jumpgen.config import JumpgenConfig, with_value
from jumpgen.experiments.pipeline import plan_jump
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.wholebody.kkt import KKTSolver
from jumpgen.wholebody.limits import find_speed_violations
from jumpgen.wholebody.problem import build_problem


def _qp_reference(kkt: KKTSolver, M: np.ndarray, b: np.ndarray, lo, hi) -> np.ndarray:
    """The bounded minimum-norm problem solved by SLSQP on the full 9-vector."""
    A = np.vstack((M, np.eye(9)[3], np.eye(9)[4], kkt.foot_row))
    D = np.array([0, 0, 0] + [kkt.damping_com] * 2 + [kkt.damping_secondary] * 3)
    soft = D > 0

    W = np.asarray(kkt.joint_weights)

    def cost(x: np.ndarray) -> float:
        r = A[soft] @ x - b[soft]
        return 0.5 * float(x[3:] @ (W * x[3:])) + 0.5 * float(np.sum(r**2 / D[soft]))

    hard = {"type": "eq", "fun": lambda x: A[~soft] @ x - b[~soft], "jac": lambda x: A[~soft]}
    bounds = [(None, None)] * 3 + list(zip(lo, hi, strict=True))
    x0 = np.concatenate((np.zeros(3), np.clip(np.zeros(6), lo, hi)))
    res = minimize(
        cost,
        x0,
        method="SLSQP",
        bounds=bounds,
        constraints=[hard],
        options={"ftol": 1e-14, "maxiter": 500},
    )
    assert res.success, res.message
    return np.asarray(res.x)


@pytest.mark.parametrize("seed", range(4))
def test_bounded_step_equals_qp_solution(robot: Robot, cfg: JumpgenConfig, seed: int) -> None:
    """Bounds met, toe and L_y rows exact, and the QP optimum (SLSQP) reproduced."""
    p = build_problem(robot, cfg)
    rng = np.random.default_rng(seed)
    M = p.evaluator.evaluate(p.s0 + rng.normal(0.0, 0.1, 9)).M
    b = rng.normal(0.0, 1.0, 8)
    kkt = KKTSolver(damping_com=1e-2, damping_secondary=1e-1)
    free = kkt.solve(M, b)[3:]
    lo, hi = np.full(6, -1e3), np.full(6, 1e3)
    for j in np.argsort(-np.abs(free))[:2]:  # bound the two fastest roles at half their rate
        if free[j] > 0:
            hi[j] = 0.5 * free[j]
        else:
            lo[j] = 0.5 * free[j]
    sol = kkt.solve_bounded(M, b, lo, hi)
    assert len(sol.active) >= 1
    assert np.all(sol.rates[3:] <= hi + 1e-9) and np.all(sol.rates[3:] >= lo - 1e-9)
    np.testing.assert_allclose(M[:3] @ sol.rates, b[:3], atol=1e-9)
    ref = _qp_reference(kkt, M, b, lo, hi)
    np.testing.assert_allclose(sol.rates, ref, atol=1e-4)


def test_unbounded_case_is_the_plain_solve(robot: Robot, cfg: JumpgenConfig) -> None:
    p = build_problem(robot, cfg)
    M = p.evaluator.evaluate(p.s0).M
    b = np.array([0.0, 0.0, 0.5, 0.1, -0.2, 0.3, 0.0, 0.0])
    sol = p.solver.solve_bounded(M, b, np.full(6, -1e3), np.full(6, 1e3))
    assert sol.active == ()
    np.testing.assert_array_equal(sol.rates, p.solver.solve(M, b))


def test_speed_violations_on_synthetic_rates() -> None:
    t = np.linspace(0.0, 1.0, 101)
    v = np.zeros((101, 3))
    v[:, 1] = 20.0 * np.sin(np.pi * t)  # over 15 from t = asin(0.75)/π on
    v[:, 2] = -14.0
    out = find_speed_violations(t, v, ("a", "b", "c"), (0, 1, 2), np.array([15.0, 15.0, 15.0]))
    assert [w.joint for w in out] == ["b"]
    assert out[0].time_s == pytest.approx(np.arcsin(0.75) / np.pi, abs=0.01)
    assert out[0].rate_rad_s == pytest.approx(20.0) and out[0].limit_rad_s == 15.0


@pytest.mark.parametrize("mode", ["enforce", "report"])
def test_large_stroke_plan_within_limits_only_when_enforced(
    robot: Robot, cfg: JumpgenConfig, mode: str
) -> None:
    """At a 7 cm stroke the knee reaches straight before take-off: the unbounded plan
    exceeds the 15 rad/s limits; the enforced one holds the rates at the bounds."""
    c = with_value(with_value(cfg, "slip.stroke_amplitude_m", 0.07), "wholebody.joint_limits", mode)
    res = plan_jump(robot, c, Scenario.NO_SWING).trajectory.residuals
    if mode == "enforce":
        assert res.feasible and res.limits_active_s > 0
        assert res.toe_drift_max_m < 1e-4  # the hard rows still hold
    else:
        assert not res.feasible and res.limits_active_s == 0
        assert any(w.joint.endswith("knee") for w in res.joint_speed_violations)


def test_default_plan_needs_no_bounds(robot: Robot, cfg: JumpgenConfig) -> None:
    res = plan_jump(robot, cfg, Scenario.NO_SWING).trajectory.residuals
    assert res.limits_active_s == 0 and res.feasible
    assert dataclasses.asdict(res)["joint_speed_violations"] == ()


@pytest.mark.parametrize("scenario", [Scenario.NO_SWING, Scenario.ARM_SWING])
def test_bounded_rates_stay_smooth(robot: Robot, cfg: JumpgenConfig, scenario: Scenario) -> None:
    """While bounds are active the rates change by < 2.5 rad/s per 1 ms step.

    Without the damping floor of the bounded problem the active set alternated between
    vertices (±15 rad/s from one step to the next), and a joint reaching its range stopped
    within a step; the velocity damper (`wholebody.limit_approach_s`) slows it down first.
    """
    c = with_value(cfg, "slip.stroke_amplitude_m", 0.08)
    tr = plan_jump(robot, c, scenario).trajectory
    n = int(np.searchsorted(tr.t, tr.takeoff_time_s - 1e-9))
    assert np.count_nonzero(tr.extras["bounded_roles"][:n]) > 10
    jumps = np.abs(np.diff(tr.state_rate[:n, 3:], axis=0))
    assert jumps.max() < 2.5, jumps.max()


@pytest.mark.parametrize("bounded", [False, True])
def test_joint_weights_give_the_weighted_minimum(
    robot: Robot, cfg: JumpgenConfig, bounded: bool
) -> None:
    """``wholebody.joint_weights``: the step minimises θ̇ᵀ W θ̇ (SLSQP on the same QP), and a
    heavier trunk moves less than with the plain minimum norm."""
    p = build_problem(robot, cfg)
    M = p.evaluator.evaluate(p.s0 + np.random.default_rng(7).normal(0.0, 0.1, 9)).M
    b = np.array([0.0, 0.0, 2.0, 0.3, -0.4, 0.5, -0.2, 0.1])
    weights = (1.0, 1.0, 20.0, 2.0, 1.0, 0.5)
    kkt = KKTSolver(damping_com=1e-2, damping_secondary=1e-1, joint_weights=weights)
    plain = KKTSolver(damping_com=1e-2, damping_secondary=1e-1).solve(M, b)
    lo, hi = np.full(6, -1e3), np.full(6, 1e3)
    if bounded:
        j = int(np.argmax(np.abs(kkt.solve(M, b)[3:])))
        hi[j], lo[j] = (0.5, -1e3) if kkt.solve(M, b)[3 + j] > 0 else (1e3, -0.5)
    sol = kkt.solve_bounded(M, b, lo, hi)
    np.testing.assert_allclose(sol.rates, _qp_reference(kkt, M, b, lo, hi), atol=1e-4)
    if not bounded:
        assert abs(sol.rates[5]) < abs(plain[5])  # the trunk (role 2) moves less
