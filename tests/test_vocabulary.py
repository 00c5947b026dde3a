"""The one vocabulary: its words are the strings the files have always held, and behave as them."""

from __future__ import annotations

import json
import tomllib

import pytest

from jumpgen.robot import BUILTIN_SPEC
from jumpgen.vocabulary import (
    GRAVITY_M_S2,
    ROLES,
    SCENARIO_KEYS,
    VIOLATION_UNITS,
    Role,
    ViolationKind,
    violation_kind,
    violation_unit,
)


def test_roles_are_the_spec_files_roles_in_their_order() -> None:
    """The built-in robot's ``[roles]`` table, read as plain TOML, lists them in state order."""
    table = tomllib.loads(BUILTIN_SPEC.read_text(encoding="utf-8"))["roles"]
    assert list(table) == list(ROLES)
    assert [type(r) for r in ROLES] == [Role] * 6


def test_the_written_strings_are_todays() -> None:
    assert SCENARIO_KEYS == ("no_swing", "add_swing", "arm_swing")
    assert tuple(ViolationKind) == (
        "pull",
        "cop",
        "friction",
        "torque",
        "flight_power",
        "clearance",
        "range",
        "velocity",
        "tilt",
    )
    assert GRAVITY_M_S2 == 9.81


def test_members_are_written_exactly_as_their_strings() -> None:
    data = {Role.HIP: [ViolationKind.FLIGHT_POWER, SCENARIO_KEYS[2]]}
    assert json.dumps(data) == '{"hip": ["flight_power", "arm_swing"]}'
    assert f"{Role.KNEE}/{ViolationKind.COP}" == "knee/cop"
    assert str(Role.ANKLE) == "ankle" and type(str(Role.ANKLE)) is str
    assert {"hip": 1}[Role.HIP] == 1 and {Role.HIP: 1}["hip"] == 1


def test_every_kind_has_its_unit() -> None:
    """The units docs/results-format.md gives ``dynamics.violations[].limit``."""
    assert set(VIOLATION_UNITS) == set(ViolationKind)
    assert {k: k.unit for k in ViolationKind} == {
        "pull": "N",
        "cop": "m",
        "friction": "N",
        "torque": "N·m",
        "flight_power": "W",
        "clearance": "m",
        "range": "rad",
        "velocity": "rad/s",
        "tilt": "rad",
    }


@pytest.mark.parametrize(
    ("text", "kind", "unit"),
    [("torque", ViolationKind.TORQUE, "N·m"), ("Torque", None, ""), ("landing", None, "")],
)
def test_a_kind_read_from_a_file(text: str, kind: ViolationKind | None, unit: str) -> None:
    """A kind from a saved file finds its member; one this version lacks has none, no unit."""
    assert violation_kind(text) is kind
    assert violation_unit(text) == unit
