"""Fixtures of the whole-body tests: the planned jumps, resolved once per session."""

from __future__ import annotations

import pytest

from jumpgen.config import JumpgenConfig, default_config
from jumpgen.experiments.pipeline import PlannedJump, plan_jump
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot


@pytest.fixture(scope="session")
def cfg() -> JumpgenConfig:
    return default_config()


@pytest.fixture(scope="session")
def jumps(robot: Robot, cfg: JumpgenConfig) -> dict[Scenario, PlannedJump]:
    return {sc: plan_jump(robot, cfg, sc) for sc in Scenario}
