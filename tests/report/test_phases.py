"""Phase spans from plan.json ``phase_plan`` and the simulated take-off; no-flight runs."""

from __future__ import annotations

import json
from itertools import pairwise
from pathlib import Path

from jumpgen.report import write_report
from jumpgen.report.animation import key_frames
from jumpgen.report.load import load_results
from jumpgen.robot import Robot
from report.synthetic import T_LOWEST, T_TAKEOFF, T_TIPTOE, write_results


def test_phase_spans_of_plan_and_sim(results_dir: Path) -> None:
    s = load_results(results_dir).scenarios["arm_swing"]
    spans = [(p.phase, p.start_s, p.end_s) for p in s.phase_spans]
    assert [p[0] for p in spans] == ["sinking", "push_off", "tiptoe", "flight"]
    assert spans[0][1:] == (0.0, T_LOWEST)
    assert spans[2][1:] == (T_TIPTOE, T_TAKEOFF)
    assert spans[3][2] == s.sim["t"][-1]


def test_preparation_phase_is_shaded_first(results_copy: Path) -> None:
    path = results_copy / "arm_swing" / "plan.json"
    plan = json.loads(path.read_text())
    shift = {**plan["phase_plan"][0], "phase": "shift", "t_end_s": 0.1}
    plan["phase_plan"][0]["t_start_s"] = 0.1
    plan["phase_plan"].insert(0, shift)
    path.write_text(json.dumps(plan))
    s = load_results(results_copy).scenarios["arm_swing"]
    first, second = s.phase_spans[:2]
    assert first.phase == "shift" and first.start_s == 0.0
    assert second.phase == "sinking" and second.start_s == 0.1
    assert s.jump_start_s == 0.1


def test_key_frames_in_order(results_dir: Path) -> None:
    s = load_results(results_dir).scenarios["arm_swing"]
    frames = key_frames(s)
    labels = [f.label for f in frames]
    assert 6 <= len(frames) <= 10
    assert labels[0] == "start" and "take-off" in labels and "apex" in labels
    rows = [f.row for f in frames]
    assert rows == sorted(rows)


def test_report_without_flight(robot: Robot, tmp_path: Path) -> None:
    folder = write_results(robot, tmp_path / "fell", scenarios=("no_swing",))
    summary = json.loads((folder / "summary.json").read_text())
    m = summary["scenarios"]["no_swing"]
    for key in ("jump_height_m", "flight_time_s", "takeoff_time_s", "foot_clearance_m"):
        m[key] = None
    m["status"] = "no_flight"
    m["peak_power_w"]["knee"] = None
    (folder / "summary.json").write_text(json.dumps(summary))
    write_report(folder)
    tables = (folder / "tables.md").read_text()
    assert "| Status | no_flight |" in tables and "| Jump height [m] | – |" in tables
    labels = [f.label for f in key_frames(load_results(folder).scenarios["no_swing"])]
    assert "apex" not in labels


def test_spans_meet_at_the_simulated_take_off(results_copy: Path) -> None:
    # planned flight from 0.49 s, simulated take-off at T_TAKEOFF = 0.5 s: no gap between
    path = results_copy / "arm_swing" / "plan.json"
    plan = json.loads(path.read_text())
    plan["phase_plan"][-2]["t_end_s"] = plan["phase_plan"][-1]["t_start_s"] = T_TAKEOFF - 0.01
    path.write_text(json.dumps(plan))
    spans = load_results(results_copy).scenarios["arm_swing"].phase_spans
    assert [s.phase for s in spans[-2:]] == ["tiptoe", "flight"]
    assert spans[-2].end_s == spans[-1].start_s == T_TAKEOFF
    assert all(a.end_s == b.start_s for a, b in pairwise(spans))
