"""The one-solve KKT form equals the paper's prioritised resolution (Eqs. 6, 8, 9, 10)."""

from __future__ import annotations

import numpy as np
import pytest

from jumpgen.config import JumpgenConfig
from jumpgen.robot import Robot
from jumpgen.wholebody.kkt import KKTSolver
from jumpgen.wholebody.problem import build_problem
from jumpgen.wholebody.solver import solve_rates


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("foot_active", [True, False])
def test_kkt_equals_prioritised_solution(
    robot: Robot, cfg: JumpgenConfig, seed: int, foot_active: bool
) -> None:
    p = build_problem(robot, cfg)
    rng = np.random.default_rng(seed)
    s = p.s0 + rng.normal(0.0, 0.1, 9)
    M = p.evaluator.evaluate(s).M
    b = rng.normal(0.0, 0.5, 8)
    kkt = KKTSolver(damping_com=0.0, damping_secondary=0.0)
    kkt.set_foot_active(foot_active)
    sd = kkt.solve(M, b)
    rows = [np.eye(9)[3], np.eye(9)[4]] + ([kkt.foot_row] if foot_active else [])
    S2 = np.array(rows)
    ref = solve_rates(M[:, :3], M[:, 3:], b[:5], S2, b[5 : 5 + len(rows)], sigma_eps=0.0)
    np.testing.assert_allclose(M @ sd, b[:5], atol=1e-9)  # every primary row met
    np.testing.assert_allclose(S2 @ sd, b[5 : 5 + len(rows)], atol=1e-9)  # and the secondary
    np.testing.assert_allclose(sd[3:], ref.theta_dot, atol=1e-8)
    np.testing.assert_allclose(sd[:3], ref.base_rates, atol=1e-8)


def test_minimum_joint_rate_norm(robot: Robot, cfg: JumpgenConfig) -> None:
    """Moving along the remaining null space only increases ‖θ̇‖ (the minimum-norm choice)."""
    p = build_problem(robot, cfg)
    M = p.evaluator.evaluate(p.s0).M
    b = np.array([0.0, 0.0, 0.5, 0.1, -0.2, 0.3, 0.0, 0.0])
    kkt = KKTSolver(0.0, 0.0)
    sd = kkt.solve(M, b)
    A = np.vstack((M, np.eye(9)[3], np.eye(9)[4], kkt.foot_row))
    null = np.linalg.svd(A)[2][A.shape[0] :]
    assert null.shape[0] == 1
    for step in (-1e-2, 1e-2):
        other = sd + step * null[0]
        np.testing.assert_allclose(A @ other, A @ sd, atol=1e-9)
        assert np.linalg.norm(other[3:]) > np.linalg.norm(sd[3:])
