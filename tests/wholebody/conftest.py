"""Fixtures of the whole-body tests: the planned jumps (resolved once per session), the static
problem, and a KKT solver whose task rows can be evaluated at any state."""

from __future__ import annotations

import numpy as np
import pytest

from jumpgen.config import JumpgenConfig, default_config
from jumpgen.experiments.pipeline import PlannedJump, plan_jump
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.kkt import KKTSolver, RowDamping
from jumpgen.wholebody.limits import Limit
from jumpgen.wholebody.problem import WholeBodyProblem, build_problem
from jumpgen.wholebody.reference_samples import sample_references
from jumpgen.wholebody.tasks import GROUND_TASKS, TaskSetup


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
def setup(
    problem: WholeBodyProblem, cfg: JumpgenConfig, jumps: dict[Scenario, PlannedJump]
) -> TaskSetup:
    """The tasks' set-up of the Arm Swing jump (every task active)."""
    refs = jumps[Scenario.ARM_SWING].references
    return TaskSetup(problem, cfg, sample_references(refs, cfg.wholebody.rate_hz, False))


def make_solver(
    setup: TaskSetup,
    damping_com: float,
    damping_secondary: float,
    joint_weights: tuple[float, ...] = (1.0,) * 6,
    limits: tuple[Limit, ...] = (),
) -> KKTSolver:
    """A KKT solver of the ground tasks with the given row damping."""
    damping = RowDamping(damping_com, damping_secondary)
    return KKTSolver(setup, damping, joint_weights, GROUND_TASKS, limits)


def task_rows_at(solver: KKTSolver, kin: SagittalKinematics, s: np.ndarray) -> np.ndarray:
    """The stacked task Jacobian (rows × 9) of ``solver`` at the reduced state ``s`` (a copy).

    Every task is then held at weight 1 (the foot rule may have switched the foot row off).
    """
    kin.update(s)
    solver.update(kin, 0)
    for i in range(len(solver.tasks)):
        solver.set_weight(i, 1.0)
    solver.map_jacobian(kin)
    return solver.task_jacobian.copy()


def row_damping(solver: KKTSolver) -> np.ndarray:
    """``λ²`` of every task row (rows held at weight 1)."""
    return np.array([solver.damping.of(t.level) for t in GROUND_TASKS for _ in range(t.dim)])
