"""Fixtures of the simulation tests: one run per motion, shared by the tests."""

from __future__ import annotations

import pytest

from jumpgen.config import with_value
from jumpgen.config.params import JumpgenConfig, default_config
from jumpgen.robot import Robot
from jumpgen.sim import SimResult, simulate
from sim.trajectories import squat_jump_trajectory, standing_trajectory

CROUCH = {"trunk": 0.35, "hip": -0.7, "knee": 1.2, "ankle": -0.5}
EXTENDED = {"trunk": 0.15, "hip": -0.05, "knee": 0.1, "ankle": -0.05}


@pytest.fixture(scope="session")
def cfg() -> JumpgenConfig:
    """The default configuration with the jump-only verification (``sim.landing = "none"``).

    These tests are about the jump and the status rules up to its apex; the hand-made squat
    jump cannot land: with the default controlled landing it touches down at 0.746 s and
    falls 34 ms later (trunk tilt 1.0 rad). The landing's own tests (test_landing*.py) turn
    it on.
    """
    return with_value(default_config(), "sim.landing", "none")


@pytest.fixture(scope="session")
def standing(robot: Robot, cfg: JumpgenConfig) -> SimResult:
    """The stance held for 1 s."""
    return simulate(robot, standing_trajectory(robot, 1.0), cfg)


@pytest.fixture(scope="session")
def squat_jump(robot: Robot, cfg: JumpgenConfig) -> SimResult:
    """A hand-made squat jump (crouch, fast leg extension, extension held in flight)."""
    return simulate(robot, squat_jump_trajectory(robot, CROUCH, EXTENDED), cfg)
