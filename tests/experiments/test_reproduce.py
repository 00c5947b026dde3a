"""`reproduce`: three calibrated scenarios in two worker processes (wide tolerance, fast)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from jumpgen.config import default_config, with_value
from jumpgen.experiments.reproduce import reproduce
from jumpgen.experiments.scenario_run import CalibrationStep, ProgressEvent
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot


@pytest.mark.slow
def test_reproduce_in_two_workers(robot: Robot, tmp_path: Path) -> None:
    x0 = default_config().slip.stroke_amplitude_m
    cfg = with_value(default_config(), "calibration.knee_power_target_w", 1e4)
    cfg = with_value(cfg, "calibration.tolerance", 0.99)  # any knee peak in [100, 19900] W
    cfg = with_value(cfg, "calibration.bracket", [x0, x0 + 0.002])
    messages: list[ProgressEvent] = []
    summary = reproduce(robot, cfg, tmp_path, progress=messages.append, workers=2)
    assert list(summary["scenarios"]) == [s.key for s in Scenario]
    assert json.loads((tmp_path / "summary.json").read_text())["scenarios"].keys() == {
        s.key for s in Scenario
    }
    for s in Scenario:
        cal = summary["scenarios"][s.key]["calibration"]
        assert cal["parameter"] == "slip.stroke_amplitude_m"
        assert x0 <= cal["value"] <= x0 + 0.002
        assert (tmp_path / s.key / "sim.csv").is_file()
        assert any(str(m).startswith(f"{s.key}: ") for m in messages)
        # every calibration run is reported from its worker process, numbered in order
        steps = [m for m in messages if isinstance(m, CalibrationStep) and m.scenario == s.key]
        assert [m.iteration for m in steps] == list(range(1, cal["iterations"] + 1))
        assert cal["value"] in {m.value for m in steps}
    assert (tmp_path / "config.toml").is_file()
