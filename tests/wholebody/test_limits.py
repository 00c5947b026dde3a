"""Joint velocity and range limits: the bounded step against an independent QP solve, the
speed check on synthetic data, and the resolved plans at an amplitude that needs the bounds."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from qpsolvers import solve_qp

from jumpgen.config import JumpgenConfig, with_value
from jumpgen.experiments.pipeline import plan_jump
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.kkt import BOUNDED_MIN_DAMPING, KKTSolver, StepSolution
from jumpgen.wholebody.layout import (
    BASE,
    BASE_PITCH,
    HIP,
    JOINT_PART,
    KNEE,
    N_ROLES,
    N_STATE,
    TRUNK,
)
from jumpgen.wholebody.limits import Constraint, JointRangeLimit, JointVelocityLimit
from jumpgen.wholebody.problem import WholeBodyProblem
from jumpgen.wholebody.reference_samples import ReferenceSamples
from jumpgen.wholebody.tasks import HARD_ROWS, N_ROWS
from jumpgen.wholebody.violations import find_speed_violations

from .conftest import make_solver, row_damping, task_rows_at


def _kinematics(p: WholeBodyProblem) -> SagittalKinematics:
    return SagittalKinematics(p.model, p.smap, p.toe_frame_id)


def _box(lo: np.ndarray, hi: np.ndarray) -> Constraint:
    """``lo ≤ θ̇ ≤ hi`` as rows of ṡ (the limits' own form)."""
    return Constraint.rate_bounds(range(JOINT_PART.start, JOINT_PART.stop), lo, hi)


def _solve_within(kkt: KKTSolver, lo: np.ndarray, hi: np.ndarray) -> StepSolution:
    """The rows and targets written into ``kkt``, solved with the role rates in [lo, hi]:
    unconstrained when the free rates are inside, else the constrained QP."""
    x = kkt.solve()
    r = x[JOINT_PART]
    if np.all(r <= hi) and np.all(r >= lo):
        return StepSolution(x)
    return kkt.solve_constrained(_box(lo, hi))


def _qp_reference(
    kkt: KKTSolver, A: np.ndarray, b: np.ndarray, lo, hi, G=None, h=None
) -> np.ndarray:  # type: ignore[no-untyped-def]
    """The bounded minimum-norm problem on the full 9-vector, solved by quadprog (via qpsolvers).

    cost 0.5 x_R' W x_R + 0.5 sum_soft (A x - b)^2 / D, with the hard rows as equalities (not
    eliminated, as the solver does), the role rates in [lo, hi] and ``G x ≤ h`` if given: a
    convex QP in the standard form 0.5 x' P x + q' x, with another solver (Goldfarb-Idnani)
    than the step's DAQP.
    """
    D = row_damping(kkt)
    soft = D > 0
    D[soft] = np.maximum(D[soft], BOUNDED_MIN_DAMPING)  # the constrained step's floor
    assert not soft[HARD_ROWS].any() and soft[HARD_ROWS.stop :].all()
    W = np.asarray(kkt.joint_weights)
    As, bs = A[soft], b[soft]
    P = As.T @ (As / D[soft][:, None])
    roles = np.arange(A.shape[1])[JOINT_PART]
    P[roles, roles] += W
    q = -As.T @ (bs / D[soft])
    lb = np.concatenate((np.full(3, -1e9), lo))
    ub = np.concatenate((np.full(3, 1e9), hi))
    x = solve_qp(P, q, G=G, h=h, A=A[~soft], b=b[~soft], lb=lb, ub=ub, solver="quadprog")
    assert x is not None, "quadprog found no solution"
    return np.asarray(x)


def _loaded(kkt: KKTSolver, kin: SagittalKinematics, s: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Write the task rows at ``s`` and the targets ``b`` into ``kkt``; return the rows."""
    A = task_rows_at(kkt, kin, s)
    kkt.rate_target[:] = b
    return A


@pytest.mark.parametrize("seed", range(4))
def test_bounded_step_equals_qp_solution(
    problem: WholeBodyProblem, cfg: JumpgenConfig, samples: ReferenceSamples, seed: int
) -> None:
    """Bounds met, toe and L_y rows exact, and the QP optimum (quadprog) reproduced."""
    rng = np.random.default_rng(seed)
    kkt = make_solver(problem, cfg, samples, 1e-2, 1e-1).solver
    s = problem.s0 + rng.normal(0.0, 0.1, N_STATE)
    A = _loaded(kkt, _kinematics(problem), s, rng.normal(0.0, 1.0, N_ROWS))
    b = kkt.rate_target.copy()
    free = kkt.solve()[JOINT_PART]
    lo, hi = np.full(N_ROLES, -1e3), np.full(N_ROLES, 1e3)
    for j in np.argsort(-np.abs(free))[:2]:  # bound the two fastest roles at half their rate
        if free[j] > 0:
            hi[j] = 0.5 * free[j]
        else:
            lo[j] = 0.5 * free[j]
    sol = _solve_within(kkt, lo, hi)
    assert sol.bounded and len(sol.active) >= 1
    assert np.all(sol.rates[JOINT_PART] <= hi + 1e-9) and np.all(sol.rates[JOINT_PART] >= lo - 1e-9)
    np.testing.assert_allclose(A[HARD_ROWS] @ sol.rates, b[HARD_ROWS], atol=1e-9)
    ref = _qp_reference(kkt, A, b, lo, hi)
    np.testing.assert_allclose(sol.rates, ref, atol=1e-9)


@pytest.mark.parametrize("seed", range(3))
def test_general_rows_equal_qp_solution(
    problem: WholeBodyProblem, cfg: JumpgenConfig, samples: ReferenceSamples, seed: int
) -> None:
    """Rows that are no box: a coupled row (hip + knee rate) and one on a base rate (the base
    pitch rate, eliminated through the hard rows), both binding; the QP optimum (quadprog on
    the 9-vector, hard rows as equalities) reproduced and the rows met."""
    rng = np.random.default_rng(10 + seed)
    kkt = make_solver(problem, cfg, samples, 1e-2, 1e-1).solver
    s = problem.s0 + rng.normal(0.0, 0.1, N_STATE)
    A = _loaded(kkt, _kinematics(problem), s, rng.normal(0.0, 1.0, N_ROWS))
    b = kkt.rate_target.copy()
    free = kkt.solve().copy()
    G = np.zeros((2, N_STATE))
    G[0, [HIP, KNEE]] = np.sign(free[HIP] + free[KNEE])  # |hip + knee| shrinks to half
    G[1, BASE_PITCH] = np.sign(free[BASE_PITCH])  # |pitch rate| shrinks to half
    h = 0.5 * np.abs(G @ free)
    sol = kkt.solve_constrained(Constraint(G, h))
    assert sol.bounded
    assert np.all(G @ sol.rates <= h + 1e-12)
    np.testing.assert_allclose(A[HARD_ROWS] @ sol.rates, b[HARD_ROWS], atol=1e-9)
    wide = np.full(N_ROLES, 1e6)
    ref = _qp_reference(kkt, A, b, -wide, wide, G, h)
    np.testing.assert_allclose(sol.rates, ref, atol=1e-9)
    assert set(sol.active) & {
        HIP - JOINT_PART.start,
        KNEE - JOINT_PART.start,
    }  # the coupled row holds


def test_step_within_wide_limits_is_the_plain_solve(
    problem: WholeBodyProblem, cfg: JumpgenConfig, samples: ReferenceSamples
) -> None:
    """`KKTSolver.step` with limits that are not reached: the unbounded solution, as is."""
    wide = np.column_stack((np.full(N_ROLES, -1e3), np.full(N_ROLES, 1e3)))
    limits = (JointVelocityLimit(np.full(N_ROLES, 1e3)), JointRangeLimit(wide, 0.02))
    kkt = make_solver(problem, cfg, samples, 1e-6, 1e-5, limits=limits)
    plain = make_solver(problem, cfg, samples, 1e-6, 1e-5)
    kin = _kinematics(problem)
    kin.update(problem.s0)
    kkt.feed.set_targets(10)
    plain.feed.set_targets(10)
    sol = kkt.solver.step(kin)
    assert not sol.bounded and sol.active == ()
    np.testing.assert_array_equal(sol.rates, plain.solver.step(kin).rates)


def test_step_beyond_a_velocity_limit_is_bounded(
    problem: WholeBodyProblem, cfg: JumpgenConfig, samples: ReferenceSamples
) -> None:
    """A velocity limit below the unbounded rates: `KKTSolver.step` holds the roles there,
    the hard rows exact, and the step is the QP oracle's optimum."""
    kin = _kinematics(problem)
    kin.update(problem.s0)
    k = len(samples.t) - 1  # take-off: the fastest rates
    free_rig = make_solver(problem, cfg, samples, 1e-6, 1e-5)
    free_rig.feed.set_targets(k)
    free = free_rig.solver.step(kin).rates[JOINT_PART]
    vmax = 0.5 * np.abs(free) + 1e-3
    rig = make_solver(problem, cfg, samples, 1e-6, 1e-5, limits=(JointVelocityLimit(vmax),))
    rig.feed.set_targets(k)
    sol = rig.solver.step(kin)
    assert sol.bounded and sol.active
    assert np.all(np.abs(sol.rates[JOINT_PART]) <= vmax + 1e-12)
    A, b = rig.solver.task_jacobian.copy(), rig.solver.rate_target.copy()
    np.testing.assert_allclose(A[HARD_ROWS] @ sol.rates, b[HARD_ROWS], atol=1e-9)
    at_bound = np.flatnonzero(np.abs(np.abs(sol.rates[JOINT_PART]) - vmax) < 1e-9)
    assert sol.active == tuple(at_bound.tolist())
    ref = _qp_reference(rig.solver, A, b, -vmax, vmax)
    np.testing.assert_allclose(sol.rates, ref, atol=1e-9)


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
    c = with_value(c, "wholebody.takeoff_rule", "slip")  # to the spring's unloading
    res = plan_jump(robot, c, Scenario.NO_SWING).trajectory.residuals
    if mode == "enforce":
        assert res.feasible and res.limits_active_s > 0
        assert res.toe_drift_max_m < 1e-4  # the hard rows still hold
        assert res.damping_max == max(cfg.wholebody.damping, 1e-4)  # the bounded steps' floor
    else:
        assert not res.feasible and res.limits_active_s == 0
        assert res.damping_max == cfg.wholebody.damping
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
    c = with_value(c, "wholebody.takeoff_rule", "slip")  # the push's end, where bounds act
    tr = plan_jump(robot, c, scenario).trajectory
    n = int(np.searchsorted(tr.t, tr.takeoff_time_s - 1e-9))
    assert np.count_nonzero(tr.extras["bounded_roles"][:n]) > 10
    jumps = np.abs(np.diff(tr.state_rate[:n, JOINT_PART], axis=0))
    assert jumps.max() < 2.5, jumps.max()


@pytest.mark.parametrize("bounded", [False, True])
def test_joint_weights_give_the_weighted_minimum(
    problem: WholeBodyProblem, cfg: JumpgenConfig, samples: ReferenceSamples, bounded: bool
) -> None:
    """``wholebody.joint_weights``: the step minimises θ̇ᵀ W θ̇ (SLSQP on the same QP), and a
    heavier trunk moves less than with the plain minimum norm."""
    kin = _kinematics(problem)
    s = problem.s0 + np.random.default_rng(7).normal(0.0, 0.1, N_STATE)
    b = np.array([0.0, 0.0, 2.0, 0.3, -0.4, 0.5, -0.2, 0.1])
    weights = (1.0, 1.0, 20.0, 2.0, 1.0, 0.5)
    kkt = make_solver(problem, cfg, samples, 1e-2, 1e-1, joint_weights=weights).solver
    plain_kkt = make_solver(problem, cfg, samples, 1e-2, 1e-1).solver
    _loaded(plain_kkt, kin, s, b)
    plain = plain_kkt.solve()
    A = _loaded(kkt, kin, s, b)
    lo, hi = np.full(N_ROLES, -1e3), np.full(N_ROLES, 1e3)
    if bounded:
        free = kkt.solve()[JOINT_PART]
        j = int(np.argmax(np.abs(free)))
        hi[j], lo[j] = (0.5, -1e3) if free[j] > 0 else (1e3, -0.5)
    sol = _solve_within(kkt, lo, hi)
    assert sol.bounded == bounded
    np.testing.assert_allclose(sol.rates, _qp_reference(kkt, A, b, lo, hi), atol=1e-9)
    if not bounded:
        assert abs(sol.rates[TRUNK]) < abs(plain[TRUNK])  # the trunk moves less
    assert sol.rates[BASE].shape == (3,)
