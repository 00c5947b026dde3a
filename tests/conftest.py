"""Shared fixtures: the built-in robot, loaded once per test session."""

from __future__ import annotations

import pytest

from jumpgen.robot import Robot, load_robot


@pytest.fixture(scope="session")
def robot() -> Robot:
    """The built-in WATHLETE-class humanoid."""
    return load_robot()
