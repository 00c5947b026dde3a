"""Tasks in pink's shape: built with level, cost and gain, fed a target, they command the
reference rate plus the gain times the error against it (at a state off the reference)."""

from __future__ import annotations

import numpy as np
import pytest

from jumpgen.config import JumpgenConfig
from jumpgen.wholebody.ground_phase import TargetFeed, ground_tasks
from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.layout import ARM, N_STATE
from jumpgen.wholebody.problem import WholeBodyProblem
from jumpgen.wholebody.reference_samples import ReferenceSamples
from jumpgen.wholebody.tasks import (
    AngularMomentumTask,
    ArmTask,
    ComTask,
    Level,
    Task,
    TaskBlock,
    ToeTask,
)


def _attached(task: Task, nv: int) -> TaskBlock:
    block = TaskBlock(np.zeros((task.dim, nv)), np.zeros(task.dim))
    task.attach(block)
    return block


@pytest.fixture(scope="module")
def kin(problem: WholeBodyProblem) -> SagittalKinematics:
    k = SagittalKinematics(problem.model, problem.smap, problem.toe_frame_id)
    k.update(problem.s0 + np.random.default_rng(2).normal(0.0, 0.05, N_STATE))
    return k


def test_com_task_commands_the_velocity_plus_feedback(
    problem: WholeBodyProblem, kin: SagittalKinematics
) -> None:
    task = ComTask(gain_1_s=7.0, cost=2.0)
    assert (task.level, task.cost, task.gain_1_s) == (Level.COM, 2.0, 7.0)
    block = _attached(task, problem.model.nv)
    com = kin.com_world[[0, 2]]
    target, velocity = com + np.array([0.01, -0.02]), np.array([0.3, -0.1])
    task.set_target(target.tolist(), velocity.tolist())
    err = task.compute_error(kin)
    np.testing.assert_allclose(err.error, com - target, atol=1e-15)
    np.testing.assert_allclose(block.rate_target, velocity + 7.0 * (target - com), atol=1e-14)
    task.compute_jacobian(kin)
    np.testing.assert_array_equal(block.jacobian, kin.com_jacobian[[0, 2]])


def test_toe_task_holds_its_target(problem: WholeBodyProblem, kin: SagittalKinematics) -> None:
    task = ToeTask(gain_1_s=50.0)
    block = _attached(task, problem.model.nv)
    task.set_target(problem.toe0_world)
    toe = kin.toe_world[[0, 2]]
    err = task.compute_error(kin)
    np.testing.assert_allclose(err.error, toe - problem.toe0_world, atol=1e-15)
    np.testing.assert_allclose(block.rate_target, 50.0 * (problem.toe0_world - toe), atol=1e-13)


def test_arm_task_and_momentum_task_targets(
    problem: WholeBodyProblem, kin: SagittalKinematics
) -> None:
    arm = ArmTask((6, 7), gain_1_s=4.0, level=Level.HARD)
    assert arm.level is Level.HARD  # the priority is the caller's
    block = _attached(arm, problem.model.nv)
    arm.set_target([0.1, -0.4], [1.0, 2.0])
    err = arm.compute_error(kin)
    theta = kin.state[ARM]
    np.testing.assert_allclose(err.error, theta - [0.1, -0.4], atol=1e-15)
    np.testing.assert_allclose(block.rate_target, [1.0, 2.0] + 4.0 * ([0.1, -0.4] - theta))
    momentum = AngularMomentumTask()
    m_block = _attached(momentum, problem.model.nv)
    momentum.set_target(-3.5)
    assert momentum.compute_error(kin).error.size == 0 and m_block.rate_target[0] == -3.5


def test_feed_gives_each_task_its_reference_sample(
    problem: WholeBodyProblem,
    cfg: JumpgenConfig,
    samples: ReferenceSamples,
    kin: SagittalKinematics,
) -> None:
    """`TargetFeed.set_targets(k)`: the COM and arm targets are the samples at ``k``."""
    tasks = ground_tasks(problem, cfg, float(samples.t[-1]))
    for task in tasks.in_row_order:
        _attached(task, problem.model.nv)
    k = len(samples.t) // 2
    TargetFeed(tasks, samples).set_targets(k)
    com_err = tasks.com.compute_error(kin).error
    np.testing.assert_allclose(com_err, kin.com_world[[0, 2]] - samples.com[k], atol=1e-15)
    arm_err = tasks.arm.compute_error(kin).error
    np.testing.assert_allclose(arm_err, kin.state[ARM] - samples.arm[k], atol=1e-15)
