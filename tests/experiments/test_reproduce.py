"""`reproduce`: three calibrated scenarios of each method in two worker processes (fast).

A wide tolerance makes every calibration end at its first evaluation, so the test is about
the layout (docs/results-format.md, "The two-method folder"), the jobs and the progress, not
the search (tests/experiments/test_knee_search.py, test_calibrate_*.py).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from jumpgen.config import default_config, with_value
from jumpgen.experiments.reproduce import METHODS, reproduce
from jumpgen.experiments.scenario_run import CalibrationStep, ProgressEvent
from jumpgen.planning.scenarios import Scenario
from jumpgen.report.load import load_summary
from jumpgen.results import written_by_jumpgen
from jumpgen.robot import Robot


@pytest.mark.slow
def test_reproduce_both_methods_in_two_workers(robot: Robot, tmp_path: Path) -> None:
    x0 = default_config().slip.stroke_amplitude_m
    cfg = with_value(default_config(), "calibration.knee_power_target_w", 1e4)
    cfg = with_value(cfg, "calibration.tolerance", 0.99)  # any knee peak in [100, 19900] W
    cfg = with_value(cfg, "calibration.bracket", [x0, x0 + 0.002])
    messages: list[ProgressEvent] = []
    top = reproduce(robot, cfg, tmp_path, progress=messages.append, workers=2)
    assert top["layout"] == "methods" and list(top["methods"]) == list(METHODS)
    written = json.loads((tmp_path / "summary.json").read_text())
    assert written["layout"] == "methods" and list(written["methods"]) == list(METHODS)
    assert (tmp_path / "config.toml").is_file() and (tmp_path / "robot").is_dir()
    for method in METHODS:
        folder = tmp_path / method
        # each method's folder is a results folder of its own, of that method
        own = load_summary(folder, writable=False)
        assert written_by_jumpgen(folder)
        assert own["method"] == method and own["config"]["wholebody"]["method"] == method
        assert 'method = "' + method + '"' in (folder / "config.toml").read_text()
        assert own["scenarios"].keys() == written["methods"][method]["scenarios"].keys()
        assert [e["jump_height_m"] for e in own["scenarios"].values()] == [
            e["jump_height_m"] for e in written["methods"][method]["scenarios"].values()
        ]
        assert top["methods"][method]["folder"] == method
        for s in Scenario:
            entry = own["scenarios"][s.key]
            assert entry["method"] == method
            cal = entry["calibration"]
            assert cal["parameter"] == "slip.stroke_amplitude_m"
            assert x0 <= cal["value"] <= x0 + 0.002
            assert cal["stop"] == ("reached" if method == "dynamic" else "")
            assert (folder / s.key / "sim.csv").is_file()
            plan = json.loads((folder / s.key / "plan.json").read_text())
            assert plan["config"]["wholebody"]["method"] == method
            # each calibration run is reported from its worker, named by method and scenario
            steps = [
                m
                for m in messages
                if isinstance(m, CalibrationStep) and m.scenario == f"{method} {s.key}"
            ]
            assert [m.iteration for m in steps] == list(range(1, cal["iterations"] + 1))
            assert cal["value"] in {m.value for m in steps}
    # the two methods plan the same scenario differently
    kin = top["methods"]["kinematic"]["scenarios"]["no_swing"]
    dyn = top["methods"]["dynamic"]["scenarios"]["no_swing"]
    assert kin["planned"] != dyn["planned"]


def test_an_unknown_method_is_refused(robot: Robot, tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="kinematic, dynamic"):
        reproduce(robot, default_config(), tmp_path, methods=("torque",))
    assert list(tmp_path.iterdir()) == []
