"""The one CSV writer and reader, the schema check and the one NaN rule."""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from jumpgen.results import (
    REFERENCES_CSV,
    SIM_CSV,
    TRAJECTORY_CSV,
    json_ready,
    number_or_none,
    read_csv,
    write_csv,
    write_json,
)
from jumpgen.results.csvfile import header_items
from jumpgen.results.values import format_number, format_numbers

JOINTS = ("l_knee", "r_knee")
SITES = ("l_toe", "l_heel")
POINTS = ("toe", "heel")


def _columns(names: list[str], n: int = 3) -> dict[str, np.ndarray]:
    return {name: np.linspace(0.0, 1.0, n) + k for k, name in enumerate(names)}


def test_round_trip_keeps_nan_and_text(tmp_path: Path) -> None:
    cols: dict[str, Any] = dict(_columns(REFERENCES_CSV.header()[:-1]))
    cols["com_x"] = np.array([0.1, math.nan, 1.0 / 3.0])
    cols["phase"] = ["sinking", "push_off", "flight"]
    path = write_csv(tmp_path / "references.csv", REFERENCES_CSV, cols)
    assert path.read_text(encoding="utf-8").splitlines()[2].split(",")[1] == "nan"
    back = read_csv(path)
    assert list(back) == REFERENCES_CSV.header()
    assert np.isnan(back["com_x"][1]) and back["com_x"][2] == float(f"{1 / 3:.10g}")
    assert list(back["phase"]) == ["sinking", "push_off", "flight"]


def test_significant_digits_come_from_the_schema(tmp_path: Path) -> None:
    names = SIM_CSV.header(JOINTS, SITES, POINTS)
    cols = _columns(names, 1)
    cols["t"] = np.array([1.0 / 3.0])
    write_csv(tmp_path / "sim.csv", SIM_CSV, cols)
    cell = (tmp_path / "sim.csv").read_text(encoding="utf-8").splitlines()[1].split(",")[0]
    assert cell == f"{1 / 3:.9g}" and SIM_CSV.digits == 9


def test_header_items_recovers_joints_and_sites() -> None:
    assert header_items(SIM_CSV, SIM_CSV.header(JOINTS, SITES, POINTS)) == (
        list(JOINTS),
        list(SITES),
    )
    assert header_items(TRAJECTORY_CSV, TRAJECTORY_CSV.header(JOINTS)) == (list(JOINTS), [])


@pytest.mark.parametrize(
    "change",
    [
        lambda h: h[1:],  # a column missing
        lambda h: [h[1], h[0], *h[2:]],  # out of order
        lambda h: [*h, "extra"],  # an undocumented column
        lambda h: [c for c in h if c != "pos:l_heel_z"],  # a site's column missing
    ],
)
def test_writer_refuses_columns_that_are_not_the_schemas(
    tmp_path: Path, change: Callable[[list[str]], list[str]]
) -> None:
    names = change(SIM_CSV.header(JOINTS, SITES, POINTS))
    with pytest.raises(ValueError, match=r"sim\.csv: column"):
        write_csv(tmp_path / "sim.csv", SIM_CSV, _columns(names))
    assert not (tmp_path / "sim.csv").exists()


def test_json_writes_every_undefined_number_as_null(tmp_path: Path) -> None:
    data = {"a": math.nan, "b": [1.0, math.inf, -math.inf], "c": {"d": np.float64("nan")}}
    assert json_ready(data) == {"a": None, "b": [1.0, None, None], "c": {"d": None}}
    text = write_json(tmp_path / "x.json", data).read_text(encoding="utf-8")
    assert json.loads(text) == json_ready(data) and "NaN" not in text


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        (1, 1.0),
        (0.0, 0.0),
        (None, None),
        (math.nan, None),
        (math.inf, None),
        (True, None),
        ("1", None),
    ],
)
def test_number_or_none(value: object, expected: float | None) -> None:
    assert number_or_none(value) == expected


@pytest.mark.parametrize(
    "column",
    [
        np.array([0.1, -0.0, 1.0 / 3.0, math.nan, math.inf, -math.inf, 5e-324, 1e300, -123.456]),
        np.array([3, -7, 0]),
        np.array([True, False]),
        np.float32([0.1, 2.5]),
    ],
    ids=["float64", "int", "bool", "float32"],
)
def test_a_column_formats_as_its_cells_one_by_one(column: np.ndarray) -> None:
    """The column formatter writes each value as the cell rule does (the float fast path too)."""
    for digits in (9, 10):
        assert format_numbers(column, digits) == [format_number(x, digits) for x in column]
