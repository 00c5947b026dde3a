"""The sweep report from a sweep folder's files: legends name only what is drawn, the page
holds the figures and every row, files are replaced whole, and bad tables are one line.

The folders are written here with the sweep's own table writer (the rows are made up: the
figures' content is checked against them, not against a run; tests/experiments/test_sweep.py
reports a real sweep).
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pytest
from matplotlib.figure import Figure

from jumpgen.errors import ResultsError
from jumpgen.report.sweep_figures import (
    _replace_atomically,
    load_sweep,
    metrics_figure,
    sweep_figure,
    write_sweep_report,
)
from jumpgen.results.sweep_table import (
    SWEEP_JSON,
    SWEEP_PARQUET,
    read_sweep_table,
    write_sweep_table,
)

HEIGHT = {"no_swing": 0.10, "add_swing": 0.12, "arm_swing": 0.30}


def _folder(
    tmp: Path,
    scenarios: Sequence[str],
    key: str = "slip.stiffness_n_per_m",
    values: Sequence[Any] = (4000.0, 8000.0),
    calibrate: bool = False,
    edit: dict[str, Any] | None = None,
) -> Path:
    rows = []
    for point, value in enumerate(values):
        for sc in scenarios:
            rows.append(
                {
                    "point": point,
                    "run_id": f"{point}{sc}",
                    "shared_with": None,
                    "robot": "r",
                    "scenario": sc,
                    "calibrate": calibrate,
                    key: value,
                    "status": "jumped",
                    "message": "",
                    "jump_height_m": HEIGHT[sc] * (1 + point),
                    "peak_power_w.knee": 300.0 + 100 * point,
                    **(edit or {}),
                }
            )
    folder = tmp / "sweep"
    folder.mkdir()
    write_sweep_table(folder / SWEEP_PARQUET, rows, [key])
    info = {"study": "t", "keys": [key], "scenarios": list(scenarios), "calibrate": calibrate}
    (folder / SWEEP_JSON).write_text(json.dumps({**info, "points": len(values)}))
    return folder


def _legend(fig: Figure) -> list[str]:
    return [t.get_text() for t in fig.legends[0].get_texts()]


def test_legend_lists_only_the_ratios_that_ran(tmp_path: Path) -> None:
    data = load_sweep(_folder(tmp_path, ["no_swing", "arm_swing"]))
    fig = sweep_figure(data, "slip.stiffness_n_per_m")
    assert _legend(fig) == ["No Swing", "Arm Swing", "Arm / No Swing"]
    lines = fig.axes[1].get_lines()
    ratio_lines = [ln.get_ydata() for ln in lines if list(ln.get_xdata()) == [4000.0, 8000.0]]
    assert [list(y) for y in ratio_lines] == [[0.3 / 0.1, 0.6 / 0.2]]
    assert fig.axes[2].get_title() == "Knee peak power"  # not calibrated: no target line


def test_all_three_and_a_calibrated_target(tmp_path: Path) -> None:
    data = load_sweep(
        _folder(
            tmp_path,
            ["no_swing", "add_swing", "arm_swing"],
            key="calibration.knee_power_target_w",
            values=(300.0, 400.0),
            calibrate=True,
        )
    )
    fig = sweep_figure(data, "calibration.knee_power_target_w")
    assert _legend(fig)[-2:] == ["Arm / No Swing", "Add / No Swing"]
    assert "target" in fig.axes[2].get_title()
    assert any(list(ln.get_xdata()) == list(ln.get_ydata()) for ln in fig.axes[2].get_lines())


def test_no_no_swing_no_ratio(tmp_path: Path) -> None:
    data = load_sweep(_folder(tmp_path, ["arm_swing"]))
    fig = sweep_figure(data, "slip.stiffness_n_per_m")
    assert _legend(fig) == ["Arm Swing"]
    assert any("no ratio" in t.get_text() for t in fig.axes[1].texts)


def test_text_valued_key_is_drawn_at_labelled_positions(tmp_path: Path) -> None:
    key = "tiptoe.momentum_profile"
    data = load_sweep(_folder(tmp_path, ["no_swing"], key=key, values=("zmp_ramp", "quintic")))
    fig = metrics_figure(data, key)
    assert [t.get_text() for t in fig.axes[8].get_xticklabels()] == ["quintic", "zmp_ramp"]
    assert "paper, Table II" in _legend(fig)


def test_report_html_holds_figures_and_rows(tmp_path: Path) -> None:
    folder = _folder(tmp_path, ["no_swing", "arm_swing"])
    paths = write_sweep_report(folder)
    page = (folder / "report.html").read_text(encoding="utf-8")
    assert paths[-1] == folder / "report.html"
    assert page.count('<img src="data:image/png;base64,') == 2
    assert len(re.findall(r"<tr><td>", page)) == 4  # every row
    assert "<td>0.6</td>" in page  # point 1's Arm Swing height
    assert not [p for p in folder.rglob(".*") if p.name != ".jumpgen-results"]  # no temp left


def test_a_failed_write_keeps_the_earlier_file(tmp_path: Path) -> None:
    path = tmp_path / "report.html"
    path.write_text("earlier", encoding="utf-8")

    def half(tmp: Path) -> None:
        tmp.write_text("half a pa", encoding="utf-8")
        raise OSError("disk full")

    with pytest.raises(OSError):
        _replace_atomically(path, half)
    assert path.read_text(encoding="utf-8") == "earlier" and list(tmp_path.iterdir()) == [path]


def test_text_in_a_numeric_column_is_one_line(tmp_path: Path) -> None:
    folder = _folder(tmp_path, ["no_swing"], edit={"jump_height_m": "oops"})
    with pytest.raises(ResultsError, match=r"jump_height_m = 'oops': allowed: a number") as err:
        write_sweep_report(folder)
    assert "\n" not in str(err.value) and not (folder / "figures").exists()


def _marks(fig: Figure) -> list[tuple[str, list[float], list[float]]]:
    """The height panel's marks: (marker, x, y) of each line drawn without a line style."""
    return [
        (str(ln.get_marker()), list(ln.get_xdata()), list(ln.get_ydata()))
        for ln in fig.axes[0].get_lines()
        if ln.get_linestyle() == "None"
    ]


def test_runs_that_did_not_land_or_broke_a_cap_are_marked(tmp_path: Path) -> None:
    """With landings simulated, each run not landed is circled, each over a cap crossed."""
    landed = {
        "status": "landed",
        "landing.touchdown_time_s": 2.1,
        "landing_caps_met": True,
        "jump_complete": True,
    }
    folder = _folder(tmp_path, ["arm_swing"], edit=landed)
    rows = read_sweep_table(folder / SWEEP_PARQUET)
    rows[1].update(status="fell", landing_caps_met=False, landing_caps_broken="must_land: ...")
    write_sweep_table(folder / SWEEP_PARQUET, rows, ["slip.stiffness_n_per_m"])
    fig = sweep_figure(load_sweep(folder), "slip.stiffness_n_per_m")
    assert _marks(fig) == [("o", [8000.0], [0.6]), ("x", [8000.0], [0.6])]  # fell after a jump
    assert _legend(fig) == ["Arm Swing", "not landed", "over a landing cap"]
    page = (write_sweep_report(folder)[-1]).read_text(encoding="utf-8")
    assert "landing_caps_broken" in page and "must_land: ..." in page


def test_without_landings_nothing_is_marked(tmp_path: Path) -> None:
    fig = sweep_figure(load_sweep(_folder(tmp_path, ["arm_swing"])), "slip.stiffness_n_per_m")
    assert _marks(fig) == []
    assert _legend(fig) == ["Arm Swing"]
