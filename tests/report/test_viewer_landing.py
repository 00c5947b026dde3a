"""``jumpgen view`` of a run that lands: the motions to the end, the plan's ghost through its
planned landing, the phases as simulated and the landing's status with its time on the
timeline (the viewer's state, read from the server side like ``test_viewer``'s GUI checks)."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from jumpgen.report.load import load_results
from jumpgen.report.viewer import JumpViewer, motions_of

pytestmark = pytest.mark.slow
KEY = "no_swing"


@pytest.fixture(scope="module")
def viewer(landing_run: Path) -> Iterator[JumpViewer]:
    shown = JumpViewer(landing_run, port=0, start_s=0.3)
    try:
        yield shown
    finally:
        shown.stop()


def test_the_motions_run_through_the_landing(landing_run: Path) -> None:
    m = motions_of(landing_run)[KEY]
    s = load_results(landing_run).scenarios[KEY]
    assert m.t_sim is not None and m.t_sim[-1] == s.sim["t"][-1]  # the run's end, standing
    assert m.t_plan[-1] == s.trajectory["t"][-1] and m.duration_s == max(m.t_sim[-1], m.t_plan[-1])
    # the plan's COM path goes on past its references, down through the planned landing and
    # up to the stance: it ends near its start's height, over the feet
    n_refs = len(s.references["t"])
    assert len(m.plan_com_m) == n_refs + int((s.trajectory["t"] > s.references["t"][-1]).sum())
    landing = m.plan_com_m[n_refs:]
    assert landing[:, 2].min() < m.plan_com_m[0, 2] - 0.05
    assert abs(landing[-1, 2] - s.sim["com_z"][0]) < 0.01
    names = [name for _, name in m.phases]
    assert names[-4:] == ["flight", "landing", "recovery", "standing"]
    summary = json.loads((landing_run / "summary.json").read_text(encoding="utf-8"))
    touchdown = summary["scenarios"][KEY]["landing"]["touchdown_time_s"]
    assert dict((name, t) for t, name in m.phases)["landing"] == touchdown
    assert [what for _, what in m.events] == ["touchdown", "standing still", "landed"]
    assert any(line.startswith("landing: touchdown") for line in m.numbers)


def test_the_timeline_names_the_landing_status_with_its_time(viewer: JumpViewer) -> None:
    m = viewer.motions[KEY]
    touchdown, still, end = (t for t, _ in m.events)
    viewer.slider.value = 1.0  # type: ignore[misc]
    assert viewer.phase_text.content == "t = 1.000 s, phase: **shift**"
    viewer.slider.value = round(touchdown + 0.05, 3)  # type: ignore[misc]
    assert "phase: **landing**" in viewer.phase_text.content
    assert f"touchdown at {touchdown:.3f} s" in viewer.phase_text.content
    viewer.slider.value = m.duration_s  # type: ignore[misc]
    text = viewer.phase_text.content
    assert "phase: **standing**" in text and f"landed at {end:.3f} s" in text
    assert still < end and np.isfinite(still)
