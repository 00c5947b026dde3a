"""A sweep and an optimise candidate with the landing simulated and capped (issue 25).

Two uncalibrated Arm Swing runs of the paper's (kinematic) plan into the controlled landing,
at strokes 0.035 and 0.04 m: both land, the first harder. Measured (2026-12-22): peak ground
force 9.30 and 9.07 body weights (the single-step impact of the touchdown), largest landing
joint power 892 and 1544 W. The study caps the force at 9.2 BW, between the two: the harder
landing is over its cap. The sweep runs on the session's LocalCluster (`dask_scheduler`).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pyarrow.parquet as pq
import pytest

from jumpgen.cli.main import main
from jumpgen.experiments.optimise import INVALID, evaluate, load_problem
from jumpgen.results.sweep_table import SWEEP_JSON, SWEEP_PARQUET, read_sweep_table
from jumpgen.robot import Robot

pytestmark = pytest.mark.slow  # two plans and simulations to standstill, then one more

CAP_BW = 9.2
STUDY = f"""name = "landing-caps"
scenarios = ["arm-swing"]
calibrate = false
config = "land.toml"
[grid]
"slip.stroke_amplitude_m" = [0.035, 0.04]
[caps]
must_land = true
max_landing_force_bw = {CAP_BW}
"""
LAND = '[sim]\nlanding = "controlled"\n'


@pytest.fixture(scope="module")
def sweep(tmp_path_factory: pytest.TempPathFactory, dask_scheduler: str) -> Path:
    folder = tmp_path_factory.mktemp("landing-sweep")
    (folder / "land.toml").write_text(LAND, encoding="utf-8")
    (folder / "s.toml").write_text(STUDY, encoding="utf-8")
    out = folder / "out"
    code = main(["sweep", str(folder / "s.toml"), "--out", str(out), "--scheduler", dask_scheduler])
    assert code == 0
    return out


@pytest.fixture(scope="module")
def rows(sweep: Path) -> list[dict[str, Any]]:
    return read_sweep_table(sweep / SWEEP_PARQUET)


def test_the_table_carries_the_landing_and_the_caps(
    rows: list[dict[str, Any]], sweep: Path
) -> None:
    columns = pq.read_table(sweep / SWEEP_PARQUET).column_names
    head = columns[: columns.index("landing_caps_broken") + 1]
    assert head[-5:] == [
        "slip.stroke_amplitude_m",
        "status",
        "message",
        "landing_caps_met",
        "landing_caps_broken",
    ]
    for name in (
        "landing.peak_force_bw",
        "landing.time_to_standstill_s",
        "landing.peak_power_w.l_knee",
    ):
        assert name in columns
    assert [r["status"] for r in rows] == ["landed", "landed"]
    assert all(r["landing.time_to_standstill_s"] > 0 for r in rows)
    hard, soft = (r["landing.peak_force_bw"] for r in rows)
    assert hard == pytest.approx(9.30, abs=0.01) and soft == pytest.approx(9.07, abs=0.01)
    assert soft < CAP_BW < hard


def test_a_cap_removes_the_run_that_lands_too_hard(rows: list[dict[str, Any]], sweep: Path) -> None:
    assert [r["landing_caps_met"] for r in rows] == [False, True]
    hard = rows[0]["landing.peak_force_bw"]
    assert rows[0]["landing_caps_broken"] == (
        f"max_landing_force_bw: landing force {hard:.3g} BW over its {CAP_BW:g} BW cap"
    )
    assert rows[1]["landing_caps_broken"] == ""
    info = json.loads((sweep / SWEEP_JSON).read_text(encoding="utf-8"))
    assert info["caps"] == {"must_land": True, "max_landing_force_bw": CAP_BW}
    assert info["over_caps"] == 1
    assert main(["report", str(sweep)]) == 0
    page = (sweep / "report.html").read_text(encoding="utf-8")
    assert "over its 9.2 BW cap" in page


def test_optimise_scores_the_same_run_over_its_cap_as_invalid(
    rows: list[dict[str, Any]], sweep: Path, robot: Robot
) -> None:
    """The optimiser's candidate at the sweep's harder point: invalid, the cap named."""
    path = sweep.parent / "p.toml"
    path.write_text(
        f'scenario = "arm-swing"\nconfig = "land.toml"\nplan_checks = []\n'
        f'[parameters]\n"slip.stroke_amplitude_m" = [0.03, 0.05]\n'
        f"[caps]\nmax_landing_force_bw = {CAP_BW}\n",
        encoding="utf-8",
    )
    problem = load_problem(path)
    ev = evaluate(problem, robot, (0.035,))
    hard = rows[0]["landing.peak_force_bw"]
    assert ev.status == "landed" and ev.broken == ("max_landing_force_bw",)
    assert ev.jump_height_m == rows[0]["jump_height_m"]
    assert ev.objective == pytest.approx(INVALID + hard / CAP_BW - 1.0)
    assert f"landing force {hard:.3g} BW over its 9.2 BW cap" in ev.reason
