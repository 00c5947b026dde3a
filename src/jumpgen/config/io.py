"""Load, validate, dump and modify configurations (TOML on disk, frozen dataclasses in memory)."""

from __future__ import annotations

import dataclasses
import math
import re
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from jumpgen.config.fields import ParamInfo, info_of
from jumpgen.config.params import RENAMED_KEYS, JumpgenConfig
from jumpgen.config.tomlfile import not_a_file
from jumpgen.errors import ConfigError

MAX_PLANNED_SAMPLES = 200_000
"""Upper limit of `planned_samples`: about 7 s of whole-body resolution on two cores."""
MAX_PHYSICS_STEPS = 650_000
"""Upper limit of `physics_steps` (600 000 steps took about 10 s of MuJoCo stepping on two
cores, 15 s with the recording of `MAX_PLANNED_SAMPLES` rows); with the SLIP integration (at
most about 10 s at the bounds of `slip`) one plan + simulate run stays well under a minute.
It admits the finest timestep, 1e-5 s, with every duration at its default."""


def _kind_of(f: dataclasses.Field[Any]) -> type:
    """The type of a field's value, of its items for a tuple field."""
    default = f.default
    return type(default[0]) if isinstance(default, tuple) else type(default)


def allowed_of(f: dataclasses.Field[Any]) -> str:
    """Return what a configuration field accepts, in words (with its bounds and unit)."""
    return info_of(f).allowed(_kind_of(f))


def _check_scalar(key: str, value: Any, info: ParamInfo, kind: type) -> Any:
    if kind is str:
        if not isinstance(value, str) or (info.choices is not None and value not in info.choices):
            raise ConfigError(key, value, info.allowed(kind))
        return value
    if kind is bool:
        if not isinstance(value, bool):
            raise ConfigError(key, value, info.allowed(kind))
        return value
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(key, value, info.allowed(kind))
    if kind is int and not isinstance(value, int):
        raise ConfigError(key, value, info.allowed(kind))
    # ints compare exactly with the float bounds, so a huge int never reaches float() unbounded
    if (isinstance(value, float) and not math.isfinite(value)) or not info.contains(value):
        raise ConfigError(key, value, info.allowed(kind))
    return kind(value)


def _check_value(key: str, value: Any, f: dataclasses.Field[Any]) -> Any:
    info, kind = info_of(f), _kind_of(f)
    if isinstance(f.default, tuple):
        if not isinstance(value, list | tuple) or len(value) != len(f.default):
            raise ConfigError(key, value, info.allowed(kind))
        for v in value:
            try:
                _check_scalar(key, v, info, kind)
            except ConfigError:  # name the whole list, say what the list must be
                raise ConfigError(key, value, info.allowed(kind)) from None
        return tuple(kind(v) for v in value)
    return _check_scalar(key, value, info, kind)


def _renamed(key: str, value: Any) -> None:
    """Refuse an old key (`RENAMED_KEYS`) in one line naming the new one.

    Raises:
        ConfigError: `key` was renamed.
    """
    if key in RENAMED_KEYS:
        new, why = RENAMED_KEYS[key]
        raise ConfigError(key, value, f"renamed {new} ({why}); use {new}")


def _field_of(key: str) -> dataclasses.Field[Any] | None:
    """The dataclass field of a dotted key such as ``"slip.stiffness_n_per_m"``, if any."""
    section, _, name = key.partition(".")
    if section not in {sec.name for sec in dataclasses.fields(JumpgenConfig)}:
        return None
    obj: Any = getattr(JumpgenConfig(), section)
    return next((f for f in dataclasses.fields(obj) if f.name == name), None)


def check_value(key: str, value: Any) -> Any:
    """Validate one value on its own: its type, length and bounds (no cross-field rules).

    Args:
        key: Dotted key, e.g. ``"sim.timestep_s"``.
        value: The value, as parsed from TOML (a list for a tuple field).

    Returns:
        The value as the configuration holds it (a tuple for a list, a float for an int).

    Raises:
        ConfigError: The key is unknown or the value is not allowed for it.
    """
    _renamed(key, value)
    f = _field_of(key)
    if f is None:
        raise ConfigError(key, value, "a known dotted key such as slip.stroke_amplitude_m")
    return _check_value(key, value, f)


def _build_section(name: str, cls: type, table: Any) -> Any:
    if not isinstance(table, dict):
        raise ConfigError(name, table, "a table of parameters")
    fields = {f.name: f for f in dataclasses.fields(cls)}
    for key in table:
        _renamed(f"{name}.{key}", table[key])
        if key not in fields:
            raise ConfigError(
                f"{name}.{key}", table[key], "an unknown key; known keys: " + ", ".join(fields)
            )
    values = {k: _check_value(f"{name}.{k}", v, fields[k]) for k, v in table.items()}
    return cls(**values)


LANDING_ABSORPTION_BOUND_S = 1.0
"""An upper estimate of a planned landing's absorption, touchdown to the lowest COM [s]."""


def plans_landing(cfg: JumpgenConfig) -> bool:
    """Whether the plan is asked for a landing: ``landing.planned`` with the dynamic method."""
    return cfg.landing.planned and cfg.wholebody.method == "dynamic"


def landing_s(cfg: JumpgenConfig) -> float:
    """The planned landing's length at most [s]: absorption, recovery, standing (0 without).

    Only the dynamic method plans it (`plans_landing`).
    """
    if not plans_landing(cfg):
        return 0.0
    return LANDING_ABSORPTION_BOUND_S + cfg.landing.recovery_s + cfg.landing.standing_s


def planned_samples(cfg: JumpgenConfig) -> float:
    """Return an upper estimate of the joint-trajectory samples of one run.

    The planned motion lasts at most ``tiptoe.com_shift_s + slip.max_duration_s +
    wholebody.flight_duration_s`` (take-off comes within ``slip.max_duration_s``) plus a
    planned landing (`landing_s`), and the simulation records at most ``sim.max_flight_s``
    more at the same rate.
    """
    return cfg.wholebody.rate_hz * (
        cfg.tiptoe.com_shift_s
        + cfg.slip.max_duration_s
        + cfg.wholebody.flight_duration_s
        + landing_s(cfg)
        + cfg.sim.max_flight_s
    )


def physics_steps(cfg: JumpgenConfig) -> float:
    """Return an upper estimate of the MuJoCo steps of one simulation.

    Simulated time is at most the settling, the planned motion and the longest flight.
    """
    simulated_s = (
        cfg.sim.settle_s
        + cfg.tiptoe.com_shift_s
        + cfg.slip.max_duration_s
        + cfg.wholebody.flight_duration_s
        + landing_s(cfg)
        + cfg.sim.max_flight_s
    )
    return simulated_s / cfg.sim.timestep_s


def _check_run_length(cfg: JumpgenConfig) -> None:
    """Reject combinations whose run would take minutes (each field alone is in range)."""
    durations = "tiptoe.com_shift_s + slip.max_duration_s + wholebody.flight_duration_s"
    samples = planned_samples(cfg)
    if samples > MAX_PLANNED_SAMPLES:
        raise ConfigError(
            "wholebody.rate_hz",
            cfg.wholebody.rate_hz,
            f"rate_hz × ({durations} + sim.max_flight_s) = {samples:.4g} samples, at most "
            f"{MAX_PLANNED_SAMPLES} (one run under about a minute); lower the rate or "
            "shorten those durations",
        )
    steps = physics_steps(cfg)
    if steps > MAX_PHYSICS_STEPS:
        raise ConfigError(
            "sim.timestep_s",
            cfg.sim.timestep_s,
            f"(sim.settle_s + {durations} + sim.max_flight_s) / timestep_s = {steps:.4g} "
            f"physics steps, at most {MAX_PHYSICS_STEPS} (one run under about a minute); "
            "lengthen the timestep or shorten those durations",
        )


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
    if cfg.tiptoe.momentum_anchor != "tiptoe_start" and cfg.tiptoe.momentum_profile != "quintic":
        raise ConfigError(
            "tiptoe.momentum_anchor",
            cfg.tiptoe.momentum_anchor,
            "'tiptoe_start' unless tiptoe.momentum_profile = 'quintic' (the ZMP ramp starts "
            "from rest and only the quintic can be anchored at take-off)",
        )
    lo, hi = cfg.calibration.bracket
    if not lo < hi:
        raise ConfigError(
            "calibration.bracket",
            list(cfg.calibration.bracket),
            "two numbers [low, high] with low < high",
        )
    _check_run_length(cfg)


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
        ConfigError: The file is missing, unreadable (permissions, a folder, any OS error),
            is not valid TOML, or holds an invalid entry.
    """
    if path is None:
        return JumpgenConfig()
    p = Path(path)
    try:  # stat() too raises on a path under an unreadable folder
        problem = not_a_file(p, "a TOML file")
        if problem is not None:
            raise ConfigError("--config", str(p), problem)
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError("--config", str(p), f"a UTF-8 text file ({exc.reason})") from None
    except OSError as exc:
        why = exc.strerror or type(exc).__name__
        raise ConfigError("--config", str(p), f"a readable TOML file ({why})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError("--config", str(p), f"valid TOML ({_one_line(str(exc))})") from None
    return config_from_dict(data)


def _one_line(text: str) -> str:
    return "; ".join(line.strip() for line in text.splitlines() if line.strip())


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
            lines.append(f"# {info.help}; [{info.unit}]; allowed: {allowed_of(f)}")
            lines.append(f"{f.name} = {_toml_value(getattr(obj, f.name))}")
        lines.append("")
    return "\n".join(lines)


def _parse_key(
    data: Mapping[str, Mapping[str, Any]], key: str, value: Any
) -> tuple[str, str, re.Match[str] | None]:
    """Section, name and (for ``name[i]``) the index match of a dotted key."""
    _renamed(key, value)
    section, _, name = key.partition(".")
    indexed = re.fullmatch(r"(\w+)\[(\d+)\]", name)
    if indexed is not None:
        name = indexed.group(1)
    if section not in data or name not in data[section]:
        raise ConfigError(key, value, "a known dotted key such as slip.stroke_amplitude_m")
    return section, name, indexed


def config_value(cfg: JumpgenConfig, key: str) -> Any:
    """The value of a dotted key (or of one element, ``name[i]``), as `with_value` sets it.

    Raises:
        ConfigError: The key is unknown or the index outside the list.
    """
    data = config_to_dict(cfg)
    section, name, indexed = _parse_key(data, key, None)
    values = data[section][name]
    if indexed is None:
        return values
    index = int(indexed.group(2))
    if not isinstance(values, list) or index >= len(values):
        raise ConfigError(key, None, f"an index into {section}.{name}")
    return values[index]


def with_value(cfg: JumpgenConfig, key: str, value: Any) -> JumpgenConfig:
    """Return a copy of the configuration with one dotted key replaced, validated.

    Args:
        cfg: The configuration to start from.
        key: Dotted key, e.g. ``"slip.stroke_amplitude_m"``, or one element of a list-valued
            key, e.g. ``"wholebody.joint_weights[2]"`` (0-based).
        value: The new value.

    Raises:
        ConfigError: The key is unknown, the index outside the list, or the value not allowed.
    """
    data = config_to_dict(cfg)
    section, name, indexed = _parse_key(data, key, value)
    if indexed is None:
        data[section][name] = value
        return config_from_dict(data)
    values, index = data[section][name], int(indexed.group(2))
    if not isinstance(values, list) or index >= len(values):
        size = len(values) if isinstance(values, list) else "not a list"
        raise ConfigError(key, value, f"an index into {section}.{name} (length {size})")
    data[section][name] = [*values[:index], value, *values[index + 1 :]]
    return config_from_dict(data)
