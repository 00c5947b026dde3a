"""Table I and Table II markdown from summaries: all scenarios, one scenario, null measures."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest

from jumpgen.config import default_config
from jumpgen.errors import ResultsError
from jumpgen.report import render_tables, write_tables
from jumpgen.report.paper_tables import table_one, table_two


def _summary(folder: Path) -> dict:
    return json.loads((folder / "summary.json").read_text())


def test_three_scenarios_side_by_side(results_dir: Path) -> None:
    md = render_tables(_summary(results_dir))
    assert "## Table I" in md and "## Table II" in md
    assert "| Measure | No Swing | Add Swing | Arm Swing |" in md
    assert "Jump height [m]" in md and "Heel penetration [mm]" in md
    assert "slip.stroke_amplitude_m" in md
    assert "almost four times" in md
    assert "Add Swing jumps lower than No Swing" in md


def test_table_two_has_paper_values(results_dir: Path) -> None:
    t2 = table_two(_summary(results_dir))
    rows = {r[0]: r for r in t2.rows}
    # columns: joint, (ours, paper) x No/Add/Arm
    assert rows["Shoulder"][2] == "–" and rows["Shoulder"][4] == "500"
    assert rows["Elbow"][6] == "200"
    assert rows["Trunk"][2] == "80" and rows["Trunk"][4] == "420"
    assert [rows[r][2] for r in ("Hip", "Knee", "Ankle")] == ["120", "400", "300"]
    assert all("[W]" in h for h in t2.headers[1:])


def test_ratio_verdict(results_dir: Path) -> None:
    s = _summary(results_dir)
    s["scenarios"]["no_swing"]["jump_height_m"] = 0.05
    s["scenarios"]["arm_swing"]["jump_height_m"] = 0.19
    s["scenarios"]["add_swing"]["jump_height_m"] = 0.04
    notes = " ".join(table_one(s).notes)
    assert "ours 0.190 / 0.050 m = 3.80" in notes and "Reproduced: Arm Swing" in notes
    assert "Reproduced: Add Swing is lower." in notes
    s["scenarios"]["arm_swing"]["jump_height_m"] = 0.04
    assert "Not reproduced: Arm Swing" in " ".join(table_one(s).notes)


def test_one_scenario_only(results_dir: Path) -> None:
    s = _summary(results_dir)
    s["scenarios"] = {"arm_swing": s["scenarios"]["arm_swing"]}
    md = render_tables(s)
    assert "| Measure | Arm Swing |" in md
    assert "not available here" in md
    assert (
        "Arm Swing paper [W]" in md
        and "No Swing" not in md.split("## Table II")[1].split("\n- ")[0]
    )


def test_null_measures(results_dir: Path) -> None:
    s = copy.deepcopy(_summary(results_dir))
    no = s["scenarios"]["no_swing"]
    no.update(status="no_flight", jump_height_m=None, flight_time_s=None, calibration=None)
    no["peak_power_w"]["knee"] = None
    t1 = table_one(s)
    rows = {r[0]: r for r in t1.rows}
    assert rows["Status"][1] == "no_flight"
    assert rows["Jump height [m]"][1] == "–" and rows["Flight time [s]"][1] == "–"
    assert rows["Calibration"][1] == "not calibrated"
    assert rows["Calibration parameter"][1] == "slip.stroke_amplitude_m"
    assert rows["Calibration iterations"][1] == "–"
    assert rows["Take-off pitch rate [rad/s]"][2] == "–"  # null in the fixture
    assert "not available here" in t1.notes[0]
    assert {r[0]: r for r in table_two(s).rows}["Knee"][1] == "–"


def test_no_scenarios_is_an_error() -> None:
    with pytest.raises(ResultsError, match="scenarios"):
        render_tables({"robot": {"name": "x"}})


def test_write_tables(results_copy: Path) -> None:
    path = write_tables(results_copy)
    assert path == results_copy / "tables.md"
    assert path.read_text() == render_tables(_summary(results_copy))


def test_plan_residual_rows(results_dir: Path) -> None:
    """COM error in mm, time at a rate limit, and the violation counts; – where not saved."""
    summary = _summary(results_dir)
    res = summary["scenarios"]["arm_swing"]["residuals"]
    res.update(
        com_max_m=0.0123,
        limits_active_s=0.037,
        joint_speed_violations=[{"joint": "l_knee"}, {"joint": "r_knee"}],
    )
    rows = {r[0]: r[1:] for r in table_one(summary).rows}
    assert rows["Plan: largest COM error [mm]"][2] == "12.3"
    assert rows["Plan: time at a joint-rate limit [s]"] == ["–", "–", "0.037"]
    assert rows["Plan: joints over their velocity limit"] == ["–", "–", "2"]
    assert rows["Plan: joints leaving their range"][2] == "0"


def _calibration_rows(summary: dict) -> dict[str, list[str]]:
    return {r[0]: r[1:] for r in table_one(summary).rows if r[0].startswith("Calibrat")}


def test_calibrated_scenarios_reached_or_not(results_dir: Path) -> None:
    s = _summary(results_dir)
    s["scenarios"]["arm_swing"]["calibration"].update(reached=False, knee_peak_w=350.4)
    rows = _calibration_rows(s)
    assert rows["Calibration"] == [
        "to 400 W, reached",
        "to 400 W, reached",
        "to 400 W, not reached",
    ]
    assert rows["Calibration value"] == ["0.065 m"] * 3  # synthetic.py: value 0.065 [m]
    note = table_one(s).notes[-1]
    assert note.startswith(
        "Each scenario is calibrated (slip.stroke_amplitude_m) to a knee peak power of 400 W"
    )
    assert note.endswith("Not reached within the tolerance: arm_swing (closest 350 W).")
    assert "Not calibrated" not in note


def test_uncalibrated_scenarios_say_so(results_dir: Path) -> None:
    s = _summary(results_dir)
    s["config"]["slip"]["stroke_amplitude_m"] = 0.0612
    for m in s["scenarios"].values():
        m["calibration"] = None
    rows = _calibration_rows(s)
    assert rows["Calibration"] == ["not calibrated"] * 3
    assert rows["Calibration value"] == ["0.0612 m (as configured)"] * 3
    assert rows["Calibration knee peak [W]"] == ["–"] * 3
    note = table_one(s).notes[-1]
    assert note.startswith("Not calibrated: slip.stroke_amplitude_m as configured = 0.0612 m;")
    md = render_tables(s).lower()
    # Every "calibrated" in the tables is a "not calibrated".
    assert md.count("calibrated") == md.count("not calibrated") > 0


def test_some_scenarios_calibrated(results_dir: Path) -> None:
    s = _summary(results_dir)
    s["scenarios"]["no_swing"]["calibration"] = None
    note = table_one(s).notes[-1]
    assert "add_swing, arm_swing: calibrated (slip.stroke_amplitude_m) to a knee peak" in note
    assert "Not calibrated (no_swing): slip.stroke_amplitude_m as configured = 0.05 m;" in note
    assert "Each scenario" not in note


def test_configured_value_not_saved(results_dir: Path) -> None:
    s = _summary(results_dir)
    del s["config"]
    s["scenarios"]["no_swing"]["calibration"] = None
    rows = _calibration_rows(s)
    assert rows["Calibration parameter"][0] == "slip.stroke_amplitude_m"  # the default
    assert rows["Calibration value"][0] == "– (as configured)"


def test_uncalibrated_run_writes_what_was_done(uncalibrated_run: Path) -> None:
    """`jumpgen run` without --calibrate: tables.md says so, with the configured stroke."""
    md = (uncalibrated_run / "tables.md").read_text()
    stroke = default_config().slip.stroke_amplitude_m
    assert "| Calibration | not calibrated |" in md
    assert f"| Calibration value | {stroke:.4g} m (as configured) |" in md
    assert f"Not calibrated: slip.stroke_amplitude_m as configured = {stroke:.4g} m;" in md
    assert md.lower().count("calibrated") == md.lower().count("not calibrated")
