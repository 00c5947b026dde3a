"""Every configuration field has a lower and an upper bound, and both are enforced.

The bounds keep one plan + simulate run bounded in time: each field alone, and the combined
durations through the run-length rules of `jumpgen.config.io` (planned samples, physics
steps). Every rejection is a `ConfigError` naming the key, in one line.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
import warnings
from typing import Any

import pytest

from jumpgen.config import (
    JumpgenConfig,
    config_from_dict,
    config_to_dict,
    default_config,
    dump_config,
    with_value,
)
from jumpgen.config.fields import ParamInfo, info_of
from jumpgen.config.io import (
    MAX_PHYSICS_STEPS,
    MAX_PLANNED_SAMPLES,
    check_value,
    physics_steps,
    planned_samples,
)
from jumpgen.config.params import SlipParams
from jumpgen.errors import ConfigError, PlanError
from jumpgen.planning.slip import solve_slip


def _all_fields() -> list[tuple[str, dataclasses.Field[Any]]]:
    cfg = default_config()
    return [
        (f"{sec.name}.{f.name}", f)
        for sec in dataclasses.fields(cfg)
        for f in dataclasses.fields(getattr(cfg, sec.name))
    ]


FIELDS = _all_fields()
NUMERIC = [
    (key, f)
    for key, f in FIELDS
    if not isinstance(f.default, bool | str)
    and all(
        isinstance(v, int | float)
        for v in (f.default if isinstance(f.default, tuple) else (f.default,))
    )
]


def _kind(f: dataclasses.Field[Any]) -> type:
    return type(f.default[0]) if isinstance(f.default, tuple) else type(f.default)


def _edges(f: dataclasses.Field[Any]) -> list[tuple[str, float, float]]:
    """(side, the last allowed value, the first rejected value) at both bounds of a field."""
    info: ParamInfo = info_of(f)
    is_int = _kind(f) is int
    out = []
    if info.ge is not None:
        out.append(
            ("lower", info.ge, info.ge - 1 if is_int else math.nextafter(info.ge, -math.inf))
        )
    if info.gt is not None:
        out.append(("lower", info.gt + 1 if is_int else math.nextafter(info.gt, math.inf), info.gt))
    if info.le is not None:
        out.append(("upper", info.le, info.le + 1 if is_int else math.nextafter(info.le, math.inf)))
    if info.lt is not None:
        out.append(
            ("upper", info.lt - 1 if is_int else math.nextafter(info.lt, -math.inf), info.lt)
        )
    return out


def _as_value(f: dataclasses.Field[Any], x: float) -> Any:
    """The field's value with `x` in it: `x` itself, or the default list with one item replaced."""
    if isinstance(f.default, tuple):
        items = list(f.default)
        items[-1] = x
        return items
    return x


EDGES = [
    pytest.param(key, f, side, inside, beyond, id=f"{key}-{side}")
    for key, f in NUMERIC
    for side, inside, beyond in _edges(f)
]


def _assert_one_line_naming(err: ConfigError, key: str) -> None:
    message = str(err)
    assert err.key == key
    assert key in message
    assert "\n" not in message and "\r" not in message


def test_every_numeric_field_has_a_lower_and_an_upper_bound() -> None:
    assert len(NUMERIC) >= 35  # every section has numeric fields; none was skipped silently
    for key, f in NUMERIC:
        sides = [side for side, _, _ in _edges(f)]
        assert sorted(sides) == ["lower", "upper"], key


def test_the_defaults_validate() -> None:
    cfg = default_config()
    assert config_from_dict(config_to_dict(cfg)) == cfg
    for key, f in FIELDS:
        section, _, name = key.partition(".")
        assert check_value(key, config_to_dict(cfg)[section][name]) == f.default


@pytest.mark.parametrize(("key", "f", "side", "inside", "beyond"), EDGES)
def test_each_bound_is_enforced(
    key: str, f: dataclasses.Field[Any], side: str, inside: float, beyond: float
) -> None:
    value = _as_value(f, inside)
    assert check_value(key, value) == (tuple(value) if isinstance(value, list) else value)
    with pytest.raises(ConfigError) as err:
        with_value(default_config(), key, _as_value(f, beyond))
    _assert_one_line_naming(err.value, key)
    assert err.value.allowed == info_of(f).allowed(_kind(f))


@pytest.mark.parametrize(("key", "f"), NUMERIC, ids=[k for k, _ in NUMERIC])
@pytest.mark.parametrize("bad", [math.inf, -math.inf, math.nan, 10**400, "1", True])
def test_non_finite_huge_or_mistyped_values_are_rejected(
    key: str, f: dataclasses.Field[Any], bad: Any
) -> None:
    with pytest.raises(ConfigError) as err:
        config_from_dict({key.split(".")[0]: {key.split(".")[1]: _as_value(f, bad)}})
    _assert_one_line_naming(err.value, key)


def test_the_reported_hangs_and_tracebacks_are_rejected_at_once() -> None:
    """The values of issue 9: each used to hang for minutes or end in a traceback."""
    for key, value in [
        ("sim.timestep_s", 1e-9),
        ("sim.settle_s", 1e9),
        ("sim.max_flight_s", 1e300),
        ("slip.stiffness_n_per_m", 1e300),
        ("slip.stroke_period_s", 1e-9),
        ("wholebody.rate_hz", 1e9),
        ("calibration.bracket", [0.035, 1e300]),
    ]:
        with pytest.raises(ConfigError) as err:
            with_value(default_config(), key, value)
        _assert_one_line_naming(err.value, key)


def test_integer_field_rejects_a_float() -> None:
    with pytest.raises(ConfigError, match="an integer >= 1 and <= 200") as err:
        with_value(default_config(), "calibration.max_iterations", 30.5)
    _assert_one_line_naming(err.value, "calibration.max_iterations")


def test_a_list_item_out_of_range_names_the_list() -> None:
    with pytest.raises(ConfigError) as err:
        with_value(default_config(), "arm.elbow_keyframes_rad", [0.0, -0.2, -4.0])
    _assert_one_line_naming(err.value, "arm.elbow_keyframes_rad")
    assert err.value.value == [0.0, -0.2, -4.0]
    assert "a list of 3 numbers >= -3.14159 and <= 3.14159 [rad]" in str(err.value)


def test_the_dump_lists_every_key_with_its_range() -> None:
    text = dump_config(default_config())
    assert config_from_dict(tomllib.loads(text)) == default_config()
    lines = text.splitlines()
    for key, f in FIELDS:
        name = key.partition(".")[2]
        i = next(i for i, line in enumerate(lines) if line.startswith(f"{name} = "))
        comment = lines[i - 1]
        assert comment.startswith("# ") and "allowed: " in comment, key
        assert comment.endswith(info_of(f).allowed(_kind(f))), key
    assert "allowed: true or false" in text  # the bool field is not "a number"


def test_the_run_length_estimates_of_the_defaults() -> None:
    cfg = default_config()
    # 1000 Hz over 1.25 s shift + 3 s SLIP limit + 0.5 s flight part + 1 s simulated flight
    assert planned_samples(cfg) == pytest.approx(5750.0)
    # 0.5 s settling on top, at 0.5 ms
    assert physics_steps(cfg) == pytest.approx(12500.0)


def _with(cfg: JumpgenConfig, **values: Any) -> JumpgenConfig:
    for key, value in values.items():
        cfg = with_value(cfg, key.replace("__", "."), value)
    return cfg


def test_a_fine_timestep_with_the_default_durations_is_allowed() -> None:
    cfg = _with(default_config(), sim__timestep_s=1e-5)
    assert physics_steps(cfg) <= MAX_PHYSICS_STEPS


def test_too_many_physics_steps_are_rejected_naming_the_durations() -> None:
    cfg = _with(default_config(), sim__timestep_s=1e-5)
    with pytest.raises(ConfigError) as err:
        with_value(cfg, "sim.settle_s", 1.0)
    _assert_one_line_naming(err.value, "sim.timestep_s")
    for name in ("sim.settle_s", "tiptoe.com_shift_s", "slip.max_duration_s", "sim.max_flight_s"):
        assert name in str(err.value)
    assert str(MAX_PHYSICS_STEPS) in str(err.value)


def test_too_many_planned_samples_are_rejected() -> None:
    cfg = _with(default_config(), wholebody__rate_hz=20000.0)
    assert planned_samples(cfg) <= MAX_PLANNED_SAMPLES
    with pytest.raises(ConfigError) as err:
        with_value(cfg, "tiptoe.com_shift_s", 10.0)
    _assert_one_line_naming(err.value, "wholebody.rate_hz")
    assert "tiptoe.com_shift_s" in str(err.value) and str(MAX_PLANNED_SAMPLES) in str(err.value)


def test_every_single_field_at_its_bound_keeps_the_run_length_rules() -> None:
    """One field at an end of its range, the others at their defaults, is never rejected for
    the run length: the rules bite only on combinations."""
    base = config_to_dict(default_config())
    for key, f in NUMERIC:
        section, _, name = key.partition(".")
        for _, inside, _ in _edges(f):
            data = {s: dict(t) for s, t in base.items()}
            data[section][name] = _as_value(f, inside)
            try:
                config_from_dict(data)
            except ConfigError as exc:  # only the other cross-field rules (order, gains) may bite
                assert "samples" not in exc.allowed and "steps" not in exc.allowed, key


def test_cross_field_rules_name_their_keys() -> None:
    with pytest.raises(ConfigError) as err:
        with_value(default_config(), "wholebody.com_gain_1_s", 5000.0)
    _assert_one_line_naming(err.value, "wholebody.com_gain_1_s")
    with pytest.raises(ConfigError) as err:
        with_value(default_config(), "arm.low_time_s", 0.65)
    _assert_one_line_naming(err.value, "arm.top_time_s")
    with pytest.raises(ConfigError) as err:
        with_value(default_config(), "calibration.bracket", [0.09, 0.035])
    _assert_one_line_naming(err.value, "calibration.bracket")


@pytest.mark.parametrize("stiffness", [1e5, 1e6])
def test_a_stiff_spring_fails_with_a_line_naming_the_stiffness(stiffness: float) -> None:
    """Within the bounds a very stiff leg spring unloads at once under the default stroke:
    a clean PlanError that names the stiffness, not only the stroke (no numpy warning)."""
    params = SlipParams(stiffness_n_per_m=stiffness)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(PlanError) as err:
            solve_slip(60.0, 0.93, params)
    message = str(err.value)
    assert f"slip.stiffness_n_per_m = {stiffness:g} N/m" in message
    assert "soften the spring" in message and "\n" not in message


def test_with_value_sets_one_element_of_a_list() -> None:
    """``key[i]``: the element i of a list-valued key (optimise and sweep vary those too)."""
    from jumpgen.config import default_config, with_value
    from jumpgen.errors import ConfigError

    base = default_config()
    cfg = with_value(base, "wholebody.joint_weights[2]", 5.0)
    assert cfg.wholebody.joint_weights == (1.0, 1.0, 5.0, 1.0, 1.0, 1.0)
    cfg = with_value(base, "arm.shoulder_keyframes_rad[0]", -0.1)
    assert cfg.arm.shoulder_keyframes_rad == (-0.1, *base.arm.shoulder_keyframes_rad[1:])
    for key, needle in [
        ("wholebody.joint_weights[6]", "length 6"),
        ("slip.stiffness_n_per_m[0]", "not a list"),
        ("wholebody.joint_weights[2]x", "known dotted key"),
    ]:
        with pytest.raises(ConfigError, match=needle):
            with_value(base, key, 1.0)
    with pytest.raises(ConfigError, match="joint_weights"):
        with_value(base, "wholebody.joint_weights[1]", -1.0)  # the element is validated too


def test_config_value_reads_what_with_value_sets() -> None:
    from jumpgen.config import config_value, default_config, with_value

    cfg = with_value(default_config(), "wholebody.joint_weights[2]", 4.0)
    assert config_value(cfg, "wholebody.joint_weights[2]") == 4.0
    assert config_value(cfg, "wholebody.joint_weights") == [1.0, 1.0, 4.0, 1.0, 1.0, 1.0]
    assert config_value(cfg, "slip.stiffness_n_per_m") == cfg.slip.stiffness_n_per_m
