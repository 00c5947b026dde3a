"""The [landing] section: its values checked like every parameter, its length in the run bound."""

from __future__ import annotations

import pytest

from jumpgen.config import config_from_dict, default_config, with_value
from jumpgen.config.io import LANDING_ABSORPTION_BOUND_S, landing_s, planned_samples
from jumpgen.errors import ConfigError


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("leg_stiffness_n_per_m", 0.0),
        ("leg_stiffness_n_per_m", 1e9),
        ("damping_ratio", 0.0),
        ("recovery_s", 0.0),
        ("standing_s", -1.0),
        ("planned", "yes"),
    ],
)
def test_a_bad_landing_value_is_refused_with_its_key(key: str, value: object) -> None:
    with pytest.raises(ConfigError) as err:
        config_from_dict({"landing": {key: value}})
    assert f"landing.{key}" in str(err.value)
    assert "\n" not in str(err.value)


def test_a_planned_landing_lengthens_the_run_estimate_of_the_dynamic_method_only() -> None:
    planned = default_config()
    assert planned.landing.planned  # by default
    assert landing_s(planned) == 0.0  # the paper's method plans no landing
    cfg = with_value(planned, "landing.planned", False)
    assert landing_s(cfg) == 0.0
    dynamic = with_value(planned, "wholebody.method", "dynamic")
    extra = LANDING_ABSORPTION_BOUND_S + cfg.landing.recovery_s + cfg.landing.standing_s
    assert landing_s(dynamic) == extra
    assert planned_samples(dynamic) - planned_samples(cfg) == pytest.approx(
        cfg.wholebody.rate_hz * extra
    )
