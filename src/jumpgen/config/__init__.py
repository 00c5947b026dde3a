"""Configuration layer: parameters with units and validation, TOML in and out."""

from jumpgen.config.fields import ParamInfo, param
from jumpgen.config.io import (
    config_from_dict,
    config_to_dict,
    config_value,
    dump_config,
    load_config,
    plans_landing,
    with_value,
)
from jumpgen.config.params import (
    ArmParams,
    CalibrationParams,
    DynamicParams,
    FeasibilityParams,
    FootParams,
    JumpgenConfig,
    LandingParams,
    SimParams,
    SlipParams,
    TiptoeParams,
    WholeBodyParams,
    default_config,
)

__all__ = [
    "ArmParams",
    "CalibrationParams",
    "DynamicParams",
    "FeasibilityParams",
    "FootParams",
    "JumpgenConfig",
    "LandingParams",
    "ParamInfo",
    "SimParams",
    "SlipParams",
    "TiptoeParams",
    "WholeBodyParams",
    "config_from_dict",
    "config_to_dict",
    "config_value",
    "default_config",
    "dump_config",
    "load_config",
    "param",
    "plans_landing",
    "with_value",
]
