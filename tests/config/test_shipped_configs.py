"""The configuration files shipped in configs/ load and say what their comments say."""

from pathlib import Path

import pytest

from jumpgen.config import JumpgenConfig
from jumpgen.config.io import load_config

CONFIGS = sorted((Path(__file__).parents[2] / "configs").glob("*.toml"))


def test_there_are_shipped_configs() -> None:
    assert CONFIGS


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.name)
def test_shipped_config_loads_and_differs_from_the_defaults(path: Path) -> None:
    cfg = load_config(path)
    assert cfg != JumpgenConfig()


def test_zmp_ramp_variant_settings() -> None:
    cfg = load_config(Path(__file__).parents[2] / "configs" / "zmp_ramp.toml")
    assert cfg.tiptoe.momentum_profile == "zmp_ramp"
    assert cfg.wholebody.joint_weights[2] == 30.0  # trunk, the third role
    assert cfg.wholebody.flight_jerk_limit_rad_s3 == 60000.0
    assert cfg.foot.ankle_release_band_rad == 0.2
    assert cfg.slip == JumpgenConfig().slip  # the calibration sets the stroke
