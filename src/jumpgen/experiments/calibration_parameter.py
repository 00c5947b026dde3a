"""The motion parameters a calibration may adjust, as typed objects (``calibration.parameter``).

The configuration names the parameter by its dotted key (``slip.stroke_amplitude_m``, the only
choice today); `parameter_of` turns that name into an object that reads the value from a
configuration and returns a copy with a new value, validating only that one value. That is
enough: the adjusted parameter takes part in no rule between fields (docs/method.md), so the
rest of the configuration, already validated, stays valid.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Protocol

from jumpgen.config import JumpgenConfig
from jumpgen.config.fields import info_of
from jumpgen.config.io import check_value
from jumpgen.errors import ConfigError


class CalibrationParameter(Protocol):
    """A configuration value the calibration adjusts."""

    @property
    def key(self) -> str:
        """Dotted configuration key, e.g. ``slip.stroke_amplitude_m``."""
        ...

    @property
    def unit(self) -> str:
        """Unit of the value, as the configuration declares it, e.g. ``m``."""
        ...

    def value_in(self, cfg: JumpgenConfig) -> float:
        """The value `cfg` holds."""
        ...

    def apply(self, cfg: JumpgenConfig, value: float) -> JumpgenConfig:
        """A copy of `cfg` holding `value` (validated: `ConfigError` when not allowed)."""
        ...


@dataclass(frozen=True)
class StrokeAmplitude:
    """The SLIP stroke amplitude ``slip.stroke_amplitude_m`` [m] (the paper's adjustment)."""

    key: str = "slip.stroke_amplitude_m"

    @property
    def unit(self) -> str:
        """``m``, from the field's declaration."""
        field = next(
            f for f in dataclasses.fields(JumpgenConfig().slip) if f.name == "stroke_amplitude_m"
        )
        return info_of(field).unit

    def value_in(self, cfg: JumpgenConfig) -> float:
        """``cfg.slip.stroke_amplitude_m`` [m]."""
        return cfg.slip.stroke_amplitude_m

    def apply(self, cfg: JumpgenConfig, value: float) -> JumpgenConfig:
        """A copy of `cfg` with the stroke amplitude `value` [m].

        Raises:
            ConfigError: `value` is not an allowed stroke amplitude (type or bounds).
        """
        amplitude_m = float(check_value(self.key, value))
        return dataclasses.replace(
            cfg, slip=dataclasses.replace(cfg.slip, stroke_amplitude_m=amplitude_m)
        )


STROKE_AMPLITUDE = StrokeAmplitude()

PARAMETERS: dict[str, CalibrationParameter] = {STROKE_AMPLITUDE.key: STROKE_AMPLITUDE}
"""Every parameter a calibration may adjust, by its dotted key (the choices of
``calibration.parameter``)."""


def parameter_of(cfg: JumpgenConfig) -> CalibrationParameter:
    """The parameter ``cfg.calibration.parameter`` names.

    Raises:
        ConfigError: The name is not a calibration parameter (cannot happen with a validated
            configuration, whose choices are the keys of `PARAMETERS`).
    """
    name = cfg.calibration.parameter
    if name not in PARAMETERS:
        raise ConfigError("calibration.parameter", name, "one of " + ", ".join(PARAMETERS))
    return PARAMETERS[name]
