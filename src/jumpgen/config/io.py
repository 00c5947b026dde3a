"""Load, validate, dump and modify configurations (TOML on disk, frozen dataclasses in memory)."""

from __future__ import annotations

import dataclasses
import math
import tomllib
from pathlib import Path
from typing import Any

from jumpgen.config.fields import ParamInfo, info_of
from jumpgen.config.params import JumpgenConfig
from jumpgen.errors import ConfigError


def _check_scalar(key: str, value: Any, info: ParamInfo, kind: type) -> Any:
    if kind is str:
        if not isinstance(value, str):
            raise ConfigError(key, value, "a string" if info.choices is None else info.allowed())
        if info.choices is not None and value not in info.choices:
            raise ConfigError(key, value, info.allowed())
        return value
    if kind is bool:
        if not isinstance(value, bool):
            raise ConfigError(key, value, "true or false")
        return value
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(key, value, info.allowed())
    if kind is int and not isinstance(value, int):
        raise ConfigError(key, value, "an integer, " + info.allowed())
    if not math.isfinite(value) or not info.contains(value):
        raise ConfigError(key, value, info.allowed())
    return kind(value)


def _check_value(key: str, value: Any, f: dataclasses.Field[Any]) -> Any:
    info = info_of(f)
    default = f.default
    if isinstance(default, tuple):
        if not isinstance(value, list | tuple) or len(value) != len(default):
            raise ConfigError(key, value, info.allowed())
        return tuple(_check_scalar(key, v, info, type(default[0])) for v in value)
    return _check_scalar(key, value, info, type(default))


def _build_section(name: str, cls: type, table: Any) -> Any:
    if not isinstance(table, dict):
        raise ConfigError(name, table, "a table of parameters")
    fields = {f.name: f for f in dataclasses.fields(cls)}
    for key in table:
        if key not in fields:
            raise ConfigError(
                f"{name}.{key}", table[key], "an unknown key; known keys: " + ", ".join(fields)
            )
    values = {k: _check_value(f"{name}.{k}", v, fields[k]) for k, v in table.items()}
    return cls(**values)


def _check_cross_fields(cfg: JumpgenConfig) -> None:
    if not cfg.arm.low_time_s < cfg.arm.top_time_s:
        raise ConfigError(
            "arm.top_time_s",
            cfg.arm.top_time_s,
            f"must be later than arm.low_time_s = {cfg.arm.low_time_s:g} [s]",
        )
    wb = cfg.wholebody
    for name in ("com_gain_1_s", "toe_gain_1_s", "arm_gain_1_s", "foot_gain_1_s"):
        gain = getattr(wb, name)
        if gain > wb.rate_hz:  # explicit Euler feedback is stable only for gain * dt < 2
            raise ConfigError(
                f"wholebody.{name}",
                gain,
                f"at most wholebody.rate_hz = {wb.rate_hz:g} [1/s] (gain × dt ≤ 1)",
            )
    lo, hi = cfg.calibration.bracket
    if not lo < hi:
        raise ConfigError(
            "calibration.bracket",
            list(cfg.calibration.bracket),
            "two numbers [low, high] with low < high",
        )


def config_from_dict(data: dict[str, Any]) -> JumpgenConfig:
    """Build a validated configuration from a nested dict (missing keys take defaults).

    Args:
        data: Mapping of section name to a mapping of key to value, as parsed from TOML.

    Returns:
        The validated configuration.

    Raises:
        ConfigError: On an unknown section or key, a wrong type or an out-of-range value.
    """
    sections = {f.name: f for f in dataclasses.fields(JumpgenConfig)}
    built = {}
    for name, table in data.items():
        if name not in sections:
            raise ConfigError(
                name,
                "[section]" if isinstance(table, dict) else table,
                "an unknown section; known sections: " + ", ".join(sections),
            )
        built[name] = _build_section(name, sections[name].default.__class__, table)
    cfg = JumpgenConfig(**built)
    _check_cross_fields(cfg)
    return cfg


def load_config(path: str | Path | None) -> JumpgenConfig:
    """Load and validate a TOML configuration file; ``None`` gives the defaults.

    Raises:
        ConfigError: The file is missing, is not valid TOML, or holds an invalid entry.
    """
    if path is None:
        return JumpgenConfig()
    p = Path(path)
    if not p.is_file():
        raise ConfigError("--config", str(p), "an existing TOML file")
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ConfigError("--config", str(p), f"valid TOML ({exc})") from None
    return config_from_dict(data)


def config_to_dict(cfg: JumpgenConfig) -> dict[str, dict[str, Any]]:
    """Return the configuration as a nested dict of plain values (tuples become lists)."""
    out: dict[str, dict[str, Any]] = {}
    for sec in dataclasses.fields(cfg):
        obj = getattr(cfg, sec.name)
        out[sec.name] = {
            f.name: list(v) if isinstance(v := getattr(obj, f.name), tuple) else v
            for f in dataclasses.fields(obj)
        }
    return out


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def dump_config(cfg: JumpgenConfig) -> str:
    """Render the configuration as commented TOML (unit and meaning above every key)."""
    lines = [
        "# jumpgen configuration. Copy, edit, and pass it with --config FILE.",
        "# Pitch angles: right-handed about +y (robot's left): knee flexion > 0,",
        "# hip/shoulder/elbow flexion and ankle dorsiflexion < 0.",
        "",
    ]
    for sec in dataclasses.fields(cfg):
        obj = getattr(cfg, sec.name)
        doc = (type(obj).__doc__ or "").strip().splitlines()[0]
        lines += [f"[{sec.name}]", f"# {doc}"]
        for f in dataclasses.fields(obj):
            info = info_of(f)
            lines.append(f"# {info.help}; [{info.unit}]; allowed: {info.allowed()}")
            lines.append(f"{f.name} = {_toml_value(getattr(obj, f.name))}")
        lines.append("")
    return "\n".join(lines)


def with_value(cfg: JumpgenConfig, key: str, value: Any) -> JumpgenConfig:
    """Return a copy of the configuration with one dotted key replaced, validated.

    Args:
        cfg: The configuration to start from.
        key: Dotted key, e.g. ``"slip.stroke_amplitude_m"``.
        value: The new value.

    Raises:
        ConfigError: The key is unknown or the value is not allowed.
    """
    data = config_to_dict(cfg)
    section, _, name = key.partition(".")
    if section not in data or name not in data[section]:
        raise ConfigError(key, value, "a known dotted key such as slip.stroke_amplitude_m")
    data[section][name] = value
    return config_from_dict(data)
