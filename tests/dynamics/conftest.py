"""Fixtures of the dynamics tests: a planned jump, resolved once per session."""

from __future__ import annotations

import pytest

from jumpgen.config import default_config
from jumpgen.experiments.pipeline import PlannedJump, plan_jump
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot


@pytest.fixture(scope="session")
def no_swing(robot: Robot) -> PlannedJump:
    """The No Swing jump of the built-in robot, planned with the default configuration."""
    return plan_jump(robot, default_config(), Scenario.NO_SWING)
