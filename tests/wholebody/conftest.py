"""Fixtures of the whole-body tests: the planned jumps (resolved once per session), the static
problem, and a KKT solver of the ground tasks whose rows can be evaluated at any state."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pytest

from jumpgen.config import JumpgenConfig, default_config
from jumpgen.experiments.pipeline import PlannedJump, plan_jump
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.wholebody.ground_phase import TargetFeed, ground_tasks
from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.kkt import KKTSolver, RowDamping
from jumpgen.wholebody.limits import Limit
from jumpgen.wholebody.problem import WholeBodyProblem, build_problem
from jumpgen.wholebody.reference_samples import ReferenceSamples, sample_references


@pytest.fixture(scope="session")
def cfg() -> JumpgenConfig:
    return default_config()


@pytest.fixture(scope="session")
def jumps(robot: Robot, cfg: JumpgenConfig) -> dict[Scenario, PlannedJump]:
    return {sc: plan_jump(robot, cfg, sc) for sc in Scenario}


@pytest.fixture(scope="session")
def problem(robot: Robot, cfg: JumpgenConfig) -> WholeBodyProblem:
    return build_problem(robot, cfg)


@pytest.fixture(scope="session")
def samples(cfg: JumpgenConfig, jumps: dict[Scenario, PlannedJump]) -> ReferenceSamples:
    """The reference samples of the Arm Swing jump (every task active)."""
    refs = jumps[Scenario.ARM_SWING].references
    return sample_references(refs, cfg.wholebody.rate_hz, False)


class Rig(NamedTuple):
    """A KKT solver of the ground tasks and the feed of their targets (the stepper's own).

    Attributes:
        solver: The solver.
        feed: Sets every task's target at a sample (`TargetFeed.set_targets`).
    """

    solver: KKTSolver
    feed: TargetFeed


def make_solver(
    problem: WholeBodyProblem,
    cfg: JumpgenConfig,
    samples: ReferenceSamples,
    damping_com: float,
    damping_secondary: float,
    joint_weights: tuple[float, ...] = (1.0,) * 6,
    limits: tuple[Limit, ...] = (),
) -> Rig:
    """The ground step's tasks (`ground_tasks`) in a KKT solver with the given row damping,
    their targets set at sample 0."""
    tasks = ground_tasks(problem, cfg, float(samples.t[-1]))
    damping = RowDamping(damping_com, damping_secondary)
    solver = KKTSolver(tasks.in_row_order, problem.model.nv, damping, joint_weights, limits)
    feed = TargetFeed(tasks, samples)
    feed.set_targets(0)
    return Rig(solver, feed)


def task_rows_at(solver: KKTSolver, kin: SagittalKinematics, s: np.ndarray) -> np.ndarray:
    """The stacked task Jacobian (rows × 9) of ``solver`` at the reduced state ``s`` (a copy).

    Every task is then held at weight 1 (the foot rule may have switched the foot row off).
    """
    kin.update(s)
    solver.update(kin)
    for i in range(len(solver.tasks)):
        solver.set_weight(i, 1.0)
    solver.update(kin)  # the rows of a task switched back on, mapped to ṡ
    return solver.task_jacobian.copy()


def row_damping(solver: KKTSolver) -> np.ndarray:
    """``λ²`` of every task row (rows held at weight 1): its level's, over the task's cost."""
    return np.array(
        [solver.damping.of(t.level) / t.cost for t in solver.tasks for _ in range(t.dim)]
    )
