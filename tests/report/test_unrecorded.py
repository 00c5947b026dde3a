"""A scenario whose simulation recorded nothing is a result: tabled, named, not drawn."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from jumpgen.report import write_report
from jumpgen.report.load import load_results
from jumpgen.report.palette import scenario_label
from jumpgen.robot import Robot
from report.synthetic import write_results


def _diverged_while_settling(folder: Path, key: str) -> None:
    """Turn one scenario into what a run that diverged while settling writes."""
    summary = json.loads((folder / "summary.json").read_text())
    entry = summary["scenarios"][key]
    entry.update({k: None for k, v in entry.items() if isinstance(v, float)})
    entry["status"] = "diverged"
    entry["status_reason"] = "base speed 1e+03 at t = 0.0000 s while settling"
    (folder / "summary.json").write_text(json.dumps(summary))
    sim = folder / key / "sim.csv"
    with sim.open(newline="") as fh:
        header = next(csv.reader(fh))
    sim.write_text(",".join(header) + "\n")


@pytest.mark.slow
def test_a_diverged_scenario_is_tabled_and_named_the_others_drawn(
    robot: Robot, tmp_path: Path
) -> None:
    folder = write_results(robot, tmp_path / "out", scenarios=("no_swing", "arm_swing"))
    _diverged_while_settling(folder, "arm_swing")
    res = load_results(folder)
    assert list(res.scenarios) == ["no_swing"] and list(res.unrecorded) == ["arm_swing"]
    html = write_report(folder).read_text()
    assert "is not drawn: its simulation recorded nothing (diverged: base speed" in html
    tables = (folder / "tables.md").read_text()
    assert "diverged" in tables
    assert (folder / "frames" / "no_swing_strip.png").is_file()
    assert not (folder / "frames" / "arm_swing_strip.png").exists()


def test_only_unrecorded_scenarios_still_give_a_report(robot: Robot, tmp_path: Path) -> None:
    folder = write_results(robot, tmp_path / "out", scenarios=("no_swing",))
    _diverged_while_settling(folder, "no_swing")
    html = write_report(folder).read_text()
    assert f"{scenario_label('no_swing')} is not drawn" in html
    assert not (folder / "figures").exists()
