"""The Unitree G1 and its dynamic-method configuration, shared by the G1 tests of this folder."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from jumpgen.config import JumpgenConfig, load_config
from jumpgen.robot import Robot, load_robot

ROOT = Path(__file__).parents[3]


def g1_dynamic_config(stroke_m: float | None = None) -> JumpgenConfig:
    """configs/g1.toml with ``wholebody.method = "dynamic"`` (and the SLIP stroke [m] if given)."""
    cfg = load_config(ROOT / "configs" / "g1.toml")
    cfg = dataclasses.replace(cfg, wholebody=dataclasses.replace(cfg.wholebody, method="dynamic"))
    if stroke_m is not None:
        cfg = dataclasses.replace(
            cfg, slip=dataclasses.replace(cfg.slip, stroke_amplitude_m=stroke_m)
        )
    return cfg


@pytest.fixture(scope="session")
def g1() -> Robot:
    """The G1 of robots/g1, loaded once per worker."""
    return load_robot(ROOT / "robots" / "g1" / "robot.toml")
