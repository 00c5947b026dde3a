"""A phase added through the phase plan alone (the issue's "done when"): a stand before the jump.

The stand is one `Pause` segment inserted where the motion is at rest (after the COM shift,
before the sinking). The whole pipeline runs on it: planning (the references hold still,
everything after is delayed), the whole-body resolution (a ground segment, the ground
resolver), the simulation (the jump starts after the stand), the saved files and the report.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from matplotlib.colors import to_rgb

from jumpgen.config import default_config, with_value
from jumpgen.experiments.reproduce import write_summary
from jumpgen.experiments.scenario_run import (
    ScenarioRun,
    run_scenario,
    scenario_summary,
    write_scenario,
)
from jumpgen.planning.phase_plan import Pause
from jumpgen.planning.scenarios import Scenario
from jumpgen.report import write_report
from jumpgen.report.fig_motion import com_figure
from jumpgen.report.load import load_results
from jumpgen.report.palette import FALLBACK_PHASE_COLOUR, phase_colour
from jumpgen.report.plotting import all_spans, phase_handles
from jumpgen.results import MARKER, REFERENCES_CSV, read_csv
from jumpgen.results.controller_export import export_track
from jumpgen.robot import Robot
from jumpgen.vocabulary import Phase

PAUSE_S = 0.2
FIGURES = {"com.png", "angular_momentum.png", "grf_zmp.png", "joints_no_swing.png", "power.png"}
"""Figures of the report that draw the stretch of the stand."""
SCENARIO = Scenario.NO_SWING


@dataclass(frozen=True)
class Runs:
    plain: ScenarioRun
    paused: ScenarioRun
    t_jump: float
    folder: Path


@pytest.fixture(scope="module")
def runs(robot: Robot, tmp_path_factory: pytest.TempPathFactory) -> Runs:
    # the stand before the jump is tested, not the landing: the jump-only verification
    cfg = with_value(default_config(), "sim.landing", "none")
    plain = run_scenario(robot, cfg, SCENARIO)
    t_jump = plain.planned.references.phase_plan.t_jump
    paused = run_scenario(robot, cfg, SCENARIO, (Pause(Phase.STAND, t_jump, PAUSE_S),))
    folder = tmp_path_factory.mktemp("stand")
    (folder / MARKER).write_text('{"written_by": "jumpgen", "files": []}\n')
    write_scenario(folder, paused)
    write_summary(folder, robot, cfg, {SCENARIO.key: scenario_summary(paused)}, 0.0)
    write_report(folder)
    return Runs(plain, paused, t_jump, folder)


@pytest.mark.slow
def test_the_stand_is_in_plan_json_and_the_phase_columns(runs: Runs) -> None:
    sub = runs.folder / SCENARIO.key
    plan = json.loads((sub / "plan.json").read_text())
    phases = [s["phase"] for s in plan["phase_plan"]]
    assert phases == ["shift", "stand", "sinking", "push_off", "tiptoe", "flight"]
    stand = plan["phase_plan"][1]
    assert (stand["t_start_s"], stand["t_end_s"]) == (runs.t_jump, runs.t_jump + PAUSE_S)
    assert stand["contacts"] == ["heel", "toe"] and stand["kind"] == "ground"
    assert plan["phase_plan"][2]["t_start_s"] == runs.t_jump + PAUSE_S
    refs = read_csv(sub / REFERENCES_CSV.file_name, text_columns=REFERENCES_CSV.text_columns)
    t = refs["t"][refs["phase"].astype(str) == "stand"]
    # every sample of [t_jump, t_jump + pause) at the plan's 1 kHz, and only those
    assert len(t) == round(PAUSE_S * 1000)
    assert t[0] == pytest.approx(runs.t_jump) and t[-1] < runs.t_jump + PAUSE_S
    # the controller export reads its phases from the plan too (at 500 Hz)
    track = export_track(runs.folder, SCENARIO.key, 500.0, allow_infeasible=True)
    t = track.t[track.phase == "stand"]
    assert len(t) == round(PAUSE_S * 500) and t[0] == pytest.approx(runs.t_jump)


@pytest.mark.slow
def test_the_planned_motion_holds_still_then_jumps_as_without_the_stand(runs: Runs) -> None:
    a, b = runs.plain.planned.trajectory, runs.paused.planned.trajectory
    k, n = round(runs.t_jump * 1000), round(PAUSE_S * 1000)
    stand = np.flatnonzero(b.phase == Phase.STAND)
    assert stand[0] == k and len(stand) == n
    assert np.ptp(b.q[stand], axis=0).max() < 1e-6  # [m, rad]: still
    assert np.array_equal(b.q[:k], a.q[:k])  # the shift is unchanged
    rest = len(a.t) - k
    assert np.abs(b.q[k + n : k + n + rest] - a.q[k : k + rest]).max() < 1e-6  # delayed jump
    assert b.takeoff_time_s == pytest.approx(a.takeoff_time_s + PAUSE_S)
    # the resolved phases are those of the plan at every sample
    assert list(b.phase_plan.phases_at(b.t)) == list(b.phase)


@pytest.mark.slow
def test_the_simulation_stands_then_jumps_from_the_end_of_the_stand(runs: Runs) -> None:
    a, b = runs.plain.sim, runs.paused.sim
    assert a.status == b.status == "jumped"
    table = b.table
    stand = (table["t"] >= runs.t_jump) & (table["t"] < runs.t_jump + PAUSE_S)
    assert np.ptp(table["com_z"][stand]) < 1e-3  # [m]: the robot stands on the floor
    assert b.metrics.takeoff_time_s == pytest.approx(a.metrics.takeoff_time_s + PAUSE_S, abs=5e-3)
    assert b.metrics.jump_height_m == pytest.approx(a.metrics.jump_height_m, abs=5e-3)
    # the tiptoe share counts from the jump's start: the stand is preparation, not the jump
    # (counted from the stand's start, the share would drop by about a quarter)
    assert b.metrics.tiptoe_fraction == pytest.approx(a.metrics.tiptoe_fraction, abs=0.01)


@pytest.mark.slow
def test_the_report_shades_and_lists_the_stand(runs: Runs, robot: Robot) -> None:
    res = load_results(runs.folder)
    s = res.scenarios[SCENARIO.key]
    spans = {span.phase: span for span in s.phase_spans}
    assert (spans["stand"].start_s, spans["stand"].end_s) == (runs.t_jump, runs.t_jump + PAUSE_S)
    assert s.jump_start_s == runs.t_jump + PAUSE_S
    labels = [h.get_label() for h in phase_handles(all_spans(res))]
    assert labels == ["COM shift", "stand", "sinking", "push-off", "tiptoe", "flight"]
    assert phase_colour("stand") != FALLBACK_PHASE_COLOUR
    assert (runs.folder / "report.html").is_file()
    assert {p.name for p in (runs.folder / "figures").glob("*.png")} >= FIGURES
    # the COM figure shades the stand's span in the stand's colour
    ax = com_figure(res, robot.mj_model).axes[0]
    shaded = [
        p.get_x()
        for p in ax.patches
        if np.allclose(p.get_facecolor()[:3], to_rgb(phase_colour("stand")))
    ]
    assert shaded == [pytest.approx(runs.t_jump)]
