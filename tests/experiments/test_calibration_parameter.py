"""The typed calibration parameter: the same configuration as `with_value`, one value checked."""

from __future__ import annotations

import dataclasses

import pytest

from jumpgen.config import CalibrationParams, default_config, with_value
from jumpgen.config.fields import info_of
from jumpgen.errors import ConfigError
from jumpgen.experiments.calibration_parameter import PARAMETERS, STROKE_AMPLITUDE, parameter_of


def test_every_configurable_choice_has_a_parameter_object() -> None:
    field = next(f for f in dataclasses.fields(CalibrationParams) if f.name == "parameter")
    assert set(PARAMETERS) == set(info_of(field).choices or ())
    assert parameter_of(default_config()) is STROKE_AMPLITUDE


@pytest.mark.parametrize("value", [0.035, 0.0625, 0.09, 0.5])
def test_apply_equals_with_value(value: float) -> None:
    cfg = default_config()
    assert STROKE_AMPLITUDE.apply(cfg, value) == with_value(cfg, STROKE_AMPLITUDE.key, value)
    assert STROKE_AMPLITUDE.value_in(STROKE_AMPLITUDE.apply(cfg, value)) == value


def test_apply_keeps_every_other_value() -> None:
    cfg = with_value(default_config(), "sim.settle_s", 0.3)
    out = STROKE_AMPLITUDE.apply(cfg, 0.07)
    assert out.sim == cfg.sim and out.calibration == cfg.calibration
    assert dataclasses.replace(out.slip, stroke_amplitude_m=cfg.slip.stroke_amplitude_m) == cfg.slip


@pytest.mark.parametrize("value", [0.0, -0.01, 5.0, float("nan"), True])
def test_apply_rejects_a_value_the_configuration_rejects(value: float) -> None:
    with pytest.raises(ConfigError, match=r"slip\.stroke_amplitude_m"):
        STROKE_AMPLITUDE.apply(default_config(), value)
    with pytest.raises(ConfigError):
        with_value(default_config(), STROKE_AMPLITUDE.key, value)


def test_unit_comes_from_the_field_declaration() -> None:
    assert STROKE_AMPLITUDE.unit == "m"
