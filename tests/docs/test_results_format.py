"""docs/results-format.md lists every column and key jumpgen writes (with a unit), and no other.

The CSV columns are defined once, in `jumpgen.results.schema`: the doc's tables must list
exactly the schema's columns, in order, with the schema's units. A real results folder is
written (`run_one`, No Swing, not calibrated); its CSV headers must be the schema's columns for
the robot's joints and sites, and its JSON keys, with names replaced by the doc's
placeholders, must equal the keys in the doc's tables.
"""

from __future__ import annotations

import dataclasses
import json
import re
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from jumpgen.config import default_config
from jumpgen.experiments.reproduce import run_one
from jumpgen.experiments.scenario_run import CalibrationRecord
from jumpgen.planning.scenarios import Scenario
from jumpgen.results import CSV_FILES, SIM_CSV, TRAJECTORY_CSV, CsvSchema, read_csv
from jumpgen.results.csvfile import header_items
from jumpgen.robot import Robot
from jumpgen.sim.landing_metrics import LandingMetrics
from jumpgen.wholebody.trajectory import LimitViolation, SpeedViolation

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "results-format.md"
ROW = re.compile(r"^\| `([^`]+)` \| ([^|]*) \|", flags=re.M)


def _section(heading: str) -> str:
    text = DOC.read_text(encoding="utf-8")
    start = text.index(f"\n## {heading}\n")
    end = text.find("\n## ", start + 1)
    return text[start : end if end >= 0 else len(text)]


def _documented_rows(heading: str) -> list[tuple[str, str]]:
    """(name, unit) of every row of the section's table, in order."""
    rows = [(name, unit.strip()) for name, unit in ROW.findall(_section(heading))]
    assert rows, f"docs/results-format.md: no table under '## {heading}'"
    empty = [name for name, unit in rows if not unit]
    assert not empty, f"{heading}: no unit given for {empty}"
    return rows


def _documented(heading: str) -> list[str]:
    """Names in the first column of the section's table, in order."""
    return [name for name, _ in _documented_rows(heading)]


@pytest.fixture(scope="module")
def folder(robot: Robot, tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("format") / "out"
    out.mkdir()
    run_one(robot, default_config(), Scenario.NO_SWING, out, calibrated=False)
    return out


def _sites(robot: Robot) -> set[str]:
    return {getattr(pair, side) for pair in robot.spec.sites.values() for side in ("left", "right")}


def _header(path: Path) -> list[str]:
    return path.read_text(encoding="utf-8").splitlines()[0].split(",")


@pytest.mark.parametrize("schema", CSV_FILES, ids=lambda s: s.file_name)
def test_the_doc_lists_the_schema_columns_in_order(schema: CsvSchema) -> None:
    documented = _documented_rows(schema.file_name)
    assert documented == [(c.name, c.unit) for c in schema.columns]


@pytest.mark.parametrize("schema", CSV_FILES, ids=lambda s: s.file_name)
def test_written_csv_files_follow_the_schema(robot: Robot, folder: Path, schema: CsvSchema) -> None:
    header = _header(folder / "no_swing" / schema.file_name)
    joints, sites = header_items(schema, header)  # ValueError when not the schema's
    if any(c.placeholder == "<joint>" for c in schema.columns):
        assert set(joints) == set(robot.joint_names)
    if any(c.placeholder == "<site>" for c in schema.columns):
        assert set(sites) == _sites(robot)
    points = robot.foot.names
    if any(c.placeholder == "<point>" for c in schema.columns):
        assert {f"grf_{p}_z" for p in points} <= set(header)
    assert header == schema.header(joints, sites, points)


def test_placeholders_cover_every_joint_and_site(robot: Robot, folder: Path) -> None:
    header = _header(folder / "no_swing" / SIM_CSV.file_name)
    for joint in robot.joint_names:
        assert {f"q:{joint}", f"v:{joint}", f"tau:{joint}"} <= set(header)
    for site in _sites(robot):
        assert {f"grf:{site}_x", f"grf:{site}_z", f"pos:{site}_x", f"pos:{site}_z"} <= set(header)
    trajectory = _header(folder / "no_swing" / TRAJECTORY_CSV.file_name)
    assert trajectory == TRAJECTORY_CSV.header(robot.joint_names, _sites_in_order(robot))


def _sites_in_order(robot: Robot) -> list[str]:
    return [sphere.site for sphere in robot.foot.points]


def _keys(data: Mapping[str, Any], prefix: str = "") -> Iterator[str]:
    """Dotted keys of nested JSON; a list of tables adds ``key[].sub``; `config` is a leaf."""
    for key, value in data.items():
        path = prefix + key
        if isinstance(value, Mapping) and value and path != "config":
            yield from _keys(value, path + ".")
            continue
        yield path
        if isinstance(value, list) and value and isinstance(value[0], Mapping):
            yield from _keys(value[0], path + "[].")


def _normalise(key: str) -> str:
    key = re.sub(r"^scenarios\.[^.]+\.", "scenarios.<scenario>.", key)
    key = re.sub(r"\.(peak_power(?:_flight)?_w)\.[^.]+$", r".\1.<role>", key)
    key = re.sub(
        r"^(scenarios\.<scenario>\.landing\.(?:peak_power_w|peak_torque_nm|torque_share))\.[^.]+$",
        r"\1.<joint>",
        key,
    )
    key = re.sub(r"^versions\.[^.]+$", "versions.<package>", key)
    return re.sub(r"^(scenarios\.<scenario>\.(?:residuals|dynamics))\..+$", r"\1.*", key)


def _violations() -> dict[str, Any]:
    """Residual lists holding one entry each (the real run has none)."""
    return {
        "joint_limit_violations": [LimitViolation("l_knee", 1.2, 2.7, (0.0, 2.6)).to_dict()],
        "joint_speed_violations": [SpeedViolation("l_knee", 1.3, 21.0, 20.0).to_dict()],
    }


def _landing() -> dict[str, Any]:
    """A landing's summary entry (every key; the values do not matter here)."""
    joints = {"l_knee": 1.0}
    names = [f.name for f in dataclasses.fields(LandingMetrics)]
    values: dict[str, Any] = {n: 0.0 for n in names}
    values.update(peak_power_w=joints, peak_torque_nm=joints, torque_share=joints)
    return LandingMetrics(**values).to_dict()


def test_every_summary_key_is_documented(folder: Path) -> None:
    summary = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
    entry = summary["scenarios"]["no_swing"]
    assert entry["calibration"] is None  # not calibrated: documented as null
    written = {_normalise(k) for k in _keys(summary)}
    # The entry of a calibrated scenario.
    calibrated = {
        "scenarios": {"x": {"calibration": CalibrationRecord("p", 0.06, 3, 401.0).to_dict()}}
    }
    written |= {_normalise(k) for k in _keys(calibrated)}
    # The entry of a simulated landing (the default: this run's; every key documented, also
    # those a run without a touchdown would leave out)
    assert entry["landing"] is not None and entry["jump_complete"] is True
    written |= {_normalise(k) for k in _keys({"scenarios": {"x": {"landing": _landing()}}})}
    written.add("scenarios.<scenario>.calibration")
    written.add("scenarios.<scenario>.landing")  # documented as a whole too (null: none)
    assert written == set(_documented("summary.json"))
    # The residuals of summary.json are those of plan.json (documented there).
    plan = json.loads((folder / "no_swing" / "plan.json").read_text(encoding="utf-8"))
    assert entry["residuals"] == plan["residuals"]
    assert entry["dynamics"] == plan["dynamics"]


def test_every_plan_key_is_documented(folder: Path) -> None:
    plan = json.loads((folder / "no_swing" / "plan.json").read_text(encoding="utf-8"))
    assert plan["residuals"]["joint_limit_violations"] == []
    written = set(_keys(plan))
    written |= set(_keys({"residuals": _violations()}))
    assert written == set(_documented("plan.json"))


def test_zmp_is_nan_exactly_when_the_feet_carry_no_load(folder: Path) -> None:
    """The doc's claim about zmp_x, checked on the written sim.csv."""
    assert "NaN whenever the feet carry no load" in _section("sim.csv")
    sim = read_csv(folder / "no_swing" / SIM_CSV.file_name)
    threshold_n = default_config().sim.contact_force_threshold_n
    load_n = sim["grf_toe_z"] + sim["grf_heel_z"]
    clear = np.abs(load_n - threshold_n) > 1e-6  # rows not at the rounding edge
    unloaded = load_n <= threshold_n
    np.testing.assert_array_equal(np.isnan(sim["zmp_x"])[clear], unloaded[clear])
    assert unloaded.any() and (~unloaded).any()  # a flight and a stance were both recorded


def test_every_landing_key_is_documented() -> None:
    """plan.json ``landing`` of a dynamic plan with its landing: `LandingSummary.to_dict`."""
    from jumpgen.wholebody.trajectory import LandingSummary

    nan = float("nan")
    summary = LandingSummary(*([0.0] * 2), (0.0, 0.0), *([0.0] * 19), {"l_knee": 0.5})
    summary = dataclasses.replace(summary, com_gave_way_from_s=nan)
    written = {k.replace(".l_knee", ".<joint>") for k in _keys({"landing": summary.to_dict()})}
    assert written == set(_documented("plan.json landing"))
