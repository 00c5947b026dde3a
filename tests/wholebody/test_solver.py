"""The one-solve KKT form equals the paper's prioritised resolution (Eqs. 6, 8, 9, 10)."""

from __future__ import annotations

import numpy as np
import pytest

from jumpgen.errors import WholeBodyError
from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.kkt import KKTSolver, RowDamping
from jumpgen.wholebody.layout import BASE, JOINT_PART, N_STATE
from jumpgen.wholebody.problem import WholeBodyProblem
from jumpgen.wholebody.tasks import (
    GROUND_TASKS,
    HARD_ROWS,
    N_ROWS,
    TASK_ROWS,
    ArmTask,
    ComTask,
    FootPitchTask,
    TaskSetup,
    ToeTask,
)

from .conftest import make_solver, task_rows_at
from .prioritised_oracle import solve_rates

PRIMARY = slice(HARD_ROWS.start, TASK_ROWS["com"].stop)
SECONDARY = slice(TASK_ROWS["arm"].start, N_ROWS)
FOOT = GROUND_TASKS.index(FootPitchTask)


def _kinematics(p: WholeBodyProblem) -> SagittalKinematics:
    return SagittalKinematics(p.model, p.smap, p.toe_frame_id)


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("foot_active", [True, False])
def test_kkt_equals_prioritised_solution(
    problem: WholeBodyProblem, setup: TaskSetup, seed: int, foot_active: bool
) -> None:
    kkt, kin = make_solver(setup, 0.0, 0.0), _kinematics(problem)
    rng = np.random.default_rng(seed)
    J = task_rows_at(kkt, kin, problem.s0 + rng.normal(0.0, 0.1, N_STATE))
    kkt.set_weight(FOOT, 1.0 if foot_active else 0.0)
    kkt.map_jacobian(kin)
    b = rng.normal(0.0, 0.5, N_ROWS)
    kkt.rate_target[:] = b
    sd = kkt.solve()
    n_sec = N_ROWS - SECONDARY.start - (0 if foot_active else 1)
    S2, b2 = J[SECONDARY][:n_sec], b[SECONDARY][:n_sec]
    P = J[PRIMARY]
    ref = solve_rates(P[:, BASE], P[:, JOINT_PART], b[PRIMARY], S2, b2, sigma_eps=0.0)
    np.testing.assert_allclose(P @ sd, b[PRIMARY], atol=1e-9)  # every primary row met
    np.testing.assert_allclose(S2 @ sd, b2, atol=1e-9)  # and the secondary
    np.testing.assert_allclose(sd[JOINT_PART], ref.theta_dot, atol=1e-8)
    np.testing.assert_allclose(sd[BASE], ref.base_rates, atol=1e-8)


def test_minimum_joint_rate_norm(problem: WholeBodyProblem, setup: TaskSetup) -> None:
    """Moving along the remaining null space only increases ‖θ̇‖ (the minimum-norm choice)."""
    kkt = make_solver(setup, 0.0, 0.0)
    A = task_rows_at(kkt, _kinematics(problem), problem.s0)
    kkt.rate_target[:] = [0.0, 0.0, 0.5, 0.1, -0.2, 0.3, 0.0, 0.0]
    sd = kkt.solve()
    null = np.linalg.svd(A)[2][A.shape[0] :]
    assert null.shape[0] == 1
    for step in (-1e-2, 1e-2):
        other = sd + step * null[0]
        np.testing.assert_allclose(A @ other, A @ sd, atol=1e-9)
        assert np.linalg.norm(other[JOINT_PART]) > np.linalg.norm(sd[JOINT_PART])


def test_task_rows_follow_the_task_list() -> None:
    """The row names come from `GROUND_TASKS`: hard rows first, then COM, then secondary."""
    expected = {
        "toe": slice(0, 2),
        "angular_momentum": slice(2, 3),
        "com": slice(3, 5),
        "arm": slice(5, 7),
        "foot_pitch": slice(7, 8),
    }
    rows, hard, n_rows = TASK_ROWS, HARD_ROWS, N_ROWS
    assert rows == expected
    assert hard == slice(0, 3)
    assert n_rows == sum(r.stop - r.start for r in expected.values())


def test_tasks_out_of_level_order_are_refused(setup: TaskSetup) -> None:
    with pytest.raises(WholeBodyError, match="highest level"):
        KKTSolver(setup, RowDamping(0.0, 0.0), task_types=(ComTask, ToeTask, ArmTask))
    with pytest.raises(WholeBodyError, match="base coordinates"):
        KKTSolver(setup, RowDamping(0.0, 0.0), task_types=(ToeTask, ComTask, ArmTask))


def test_secondary_damping_is_derived_from_the_com_damping() -> None:
    d = RowDamping.from_com(1e-6)
    assert d.secondary > d.com
    assert d.secondary == pytest.approx(1e-5 + 1e-9)
    assert RowDamping.from_com(0.0).secondary > 0.0  # the floor keeps the rows damped
