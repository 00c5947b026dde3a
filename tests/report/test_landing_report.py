"""The report of a run that lands: phases to the end, landing marked, its own filmstrip.

One real run (`landing_run`: the built-in dynamic No Swing, landing planned and simulated,
status landed), its report drawn once from its saved files; a copy whose summary says it
fell shows the fall instead of the standstill.
"""

from __future__ import annotations

import json
import shutil
from itertools import pairwise
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from jumpgen.report import write_report
from jumpgen.report.animation import gif_rows, key_frames, landing_key_frames, scenario_frames
from jumpgen.report.fig_motion import com_figure, planned_landing_com
from jumpgen.report.load import load_results
from jumpgen.report.plotting import landing_handles
from jumpgen.report.write import FRAME_WIDTH_PX
from jumpgen.robot import Robot

pytestmark = pytest.mark.slow
KEY = "no_swing"


@pytest.fixture(scope="module")
def drawn(landing_run: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A copy of the landing run with its report written (about 20 s)."""
    folder = Path(shutil.copytree(landing_run, tmp_path_factory.mktemp("land") / "res"))
    write_report(folder)
    return folder


def _landing(folder: Path) -> dict[str, float]:
    summary = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
    return summary["scenarios"][KEY]["landing"]


def test_the_phases_run_through_the_simulated_landing(drawn: Path) -> None:
    s = load_results(drawn).scenarios[KEY]
    spans = s.phase_spans
    names = [p.phase for p in spans]
    assert names[-4:] == ["flight", "landing", "recovery", "standing"]
    touchdown = _landing(drawn)["touchdown_time_s"]
    flight, landing = spans[-4], spans[-3]
    assert flight.end_s == landing.start_s == touchdown
    assert spans[-1].end_s == s.sim["t"][-1]
    assert all(a.end_s == pytest.approx(b.start_s) for a, b in pairwise(spans))
    # the planned landing's durations, retimed to the measured touchdown
    plan = {p["phase"]: p for p in s.plan["phase_plan"]}
    assert landing.end_s - landing.start_s == pytest.approx(
        plan["landing"]["t_end_s"] - plan["landing"]["t_start_s"], abs=1e-9
    )
    events = s.landing
    assert events is not None and events.status == "landed"
    assert events.still_s == pytest.approx(touchdown + _landing(drawn)["time_to_standstill_s"])


def test_the_landing_has_its_own_filmstrip(drawn: Path) -> None:
    s = load_results(drawn).scenarios[KEY]
    frames = landing_key_frames(s)
    assert [f.label for f in frames] == ["touchdown", "lowest", "standing still", "landed"]
    rows = [f.row for f in frames]
    assert rows == sorted(rows) and rows[-1] == len(s.sim["t"]) - 1
    after = s.sim["t"] >= s.landing.touchdown_s  # type: ignore[union-attr]
    assert s.sim["com_z"][rows[1]] == s.sim["com_z"][after].min()
    # the jump's strip ends at the apex; the landing's is beside it (4 frames)
    assert [f.label for f in key_frames(s)][-1] == "apex"
    strip = Image.open(drawn / "frames" / f"{KEY}_landing_strip.png")
    assert strip.width == 4 * FRAME_WIDTH_PX
    html = (drawn / "report.html").read_text(encoding="utf-8")
    jump, landing = html.index(f"{KEY}_strip.png"), html.index(f"{KEY}_landing_strip.png")
    assert jump < landing < html.index(f"{KEY}.mp4")
    assert "Landing (simulated to standstill" in html  # the landing metrics' table
    reason = json.loads((drawn / "summary.json").read_text(encoding="utf-8"))["scenarios"][KEY][
        "status_reason"
    ]
    assert reason.startswith("touchdown at t = ") and f"landed ({reason})" in html


def test_the_animation_runs_to_the_end_of_the_landing(drawn: Path, robot: Robot) -> None:
    res = load_results(drawn)
    sf = scenario_frames(res, robot.mj_model, KEY)
    rows = gif_rows(sf)
    assert rows[0] == 0 and rows[-1] == len(res.scenarios[KEY].sim["t"]) - 1
    assert (drawn / "frames" / f"{KEY}.gif").is_file()


def test_the_figures_mark_touchdown_and_standstill(drawn: Path, robot: Robot) -> None:
    res = load_results(drawn)
    s = res.scenarios[KEY]
    fig = com_figure(res, robot.mj_model)
    height = fig.axes[0]
    verticals = {
        round(float(line.get_xdata()[0]), 6)
        for line in height.get_lines()
        if len(set(line.get_xdata())) == 1
    }
    assert round(s.landing.touchdown_s, 6) in verticals  # type: ignore[union-attr]
    assert round(s.landing.still_s, 6) in verticals  # type: ignore[union-attr]
    # the time axis runs to the end of the landing; the planned COM runs through it
    assert height.get_xlim()[1] >= s.sim["t"][-1]
    dashed = [ln for ln in height.get_lines() if ln.get_linestyle() == "--"]
    assert max(float(np.max(ln.get_xdata())) for ln in dashed) == pytest.approx(
        s.trajectory["t"][-1]
    )
    labels = [h.get_label() for h in landing_handles(res)]
    assert labels == ["touchdown", "standing still"]


def test_a_fall_is_marked_where_the_run_stopped(drawn: Path, tmp_path: Path) -> None:
    """The same run, its summary made to say it fell: no standstill, the stop at its end."""
    folder = Path(shutil.copytree(drawn, tmp_path / "fell"))
    path = folder / "summary.json"
    summary = json.loads(path.read_text(encoding="utf-8"))
    summary["scenarios"][KEY]["status"] = "fell"
    summary["scenarios"][KEY]["landing"]["time_to_standstill_s"] = None
    path.write_text(json.dumps(summary), encoding="utf-8")
    res = load_results(folder)
    s = res.scenarios[KEY]
    assert s.landing is not None and s.landing.still_s is None
    assert [f.label for f in landing_key_frames(s)] == ["touchdown", "lowest", "fell"]
    assert [h.get_label() for h in landing_handles(res)] == ["touchdown", "fell"]


def test_no_landing_no_landing_strip(results_dir: Path, robot: Robot) -> None:
    """A run without a simulated landing keeps its strip's end, has no landing strip, and its
    planned COM ends with its references."""
    s = load_results(results_dir).scenarios["arm_swing"]
    assert s.landing is None and landing_key_frames(s) == []
    assert key_frames(s)[-1].label == "end"
    assert all(len(a) == 0 for a in planned_landing_com(robot.mj_model, s))
