"""Each limit's rows ``G ṡ ≤ h`` (`Constraint`) against the box on the role rates it stands for."""

from __future__ import annotations

import numpy as np
import pytest

from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.layout import BASE, JOINT_PART, N_ROLES, N_STATE
from jumpgen.wholebody.limits import Constraint, JointRangeLimit, JointVelocityLimit, Limit
from jumpgen.wholebody.problem import WholeBodyProblem


def _kinematics_at(p: WholeBodyProblem, s: np.ndarray) -> SagittalKinematics:
    kin = SagittalKinematics(p.model, p.smap, p.toe_frame_id)
    kin.update(s)
    return kin


def _check_against_box(
    limit: Limit, kin: SagittalKinematics, lo: np.ndarray, hi: np.ndarray
) -> None:
    """``G x ≤ h`` ⇔ ``lo ≤ x[JOINT_PART] ≤ hi``: exactly at every bound, and at random rates."""
    c = limit.compute_qp_inequalities(kin)
    assert c.G.shape == (2 * N_ROLES, N_STATE) and c.h.shape == (2 * N_ROLES,)
    assert not c.G[:, BASE].any()  # the base rates are free
    rng = np.random.default_rng(0)
    for j in range(N_ROLES):
        for bound, other in ((hi, lo), (lo, hi)):
            x = rng.normal(0.0, 1.0, N_STATE)
            x[JOINT_PART] = 0.5 * (lo + hi)
            x[JOINT_PART.start + j] = bound[j]
            slack = c.h - c.G @ x
            assert slack.min() == 0.0  # the row of that bound holds with equality
            assert np.count_nonzero(slack == 0.0) == 1
            x[JOINT_PART.start + j] = bound[j] + np.sign(bound[j] - other[j]) * 1e-9
            assert (c.G @ x - c.h).max() > 0.0  # beyond it: violated
    for _ in range(200):
        x = rng.normal(0.0, 1.0, N_STATE)
        x[JOINT_PART] = lo + (hi - lo) * rng.uniform(-0.2, 1.2, N_ROLES)
        in_box = bool(np.all(x[JOINT_PART] <= hi) and np.all(x[JOINT_PART] >= lo))
        assert bool(np.all(c.G @ x <= c.h)) == in_box
        assert limit.is_satisfied(kin, x.tolist()) == in_box  # the fast check agrees


def test_velocity_limit_rows_are_its_box(problem: WholeBodyProblem) -> None:
    vmax = np.array([15.0, 14.0, 13.0, 12.0, 11.0, 10.0])
    kin = _kinematics_at(problem, problem.s0)
    _check_against_box(JointVelocityLimit(vmax), kin, -vmax, vmax)


@pytest.mark.parametrize("seed", range(3))
def test_range_limit_rows_are_its_velocity_damper(problem: WholeBodyProblem, seed: int) -> None:
    """``(lower − θ)/τ ≤ θ̇ ≤ (upper − θ)/τ`` at a state inside the ranges."""
    tau, ranges = 0.02, problem.role_range_rad
    s = problem.s0.copy()
    rng = np.random.default_rng(seed)
    s[JOINT_PART] = ranges[:, 0] + (ranges[:, 1] - ranges[:, 0]) * rng.uniform(0.1, 0.9, N_ROLES)
    kin = _kinematics_at(problem, s)
    lo, hi = (ranges[:, 0] - s[JOINT_PART]) / tau, (ranges[:, 1] - s[JOINT_PART]) / tau
    _check_against_box(JointRangeLimit(ranges, tau), kin, lo, hi)


def test_stacked_constraints_keep_every_row_in_order() -> None:
    a = Constraint.rate_bounds([3], np.array([-1.0]), np.array([2.0]))
    b = Constraint(np.ones((1, N_STATE)), np.array([5.0]))
    c = Constraint.stack([a, b])
    np.testing.assert_array_equal(c.G, np.vstack((a.G, b.G)))
    np.testing.assert_array_equal(c.h, [2.0, 1.0, 5.0])
    assert Constraint.stack([a]) is a
