"""A missing or malformed results folder raises ResultsError naming what is wrong."""

from __future__ import annotations

from pathlib import Path

import pytest

from jumpgen.errors import ResultsError
from jumpgen.report import write_report, write_tables


def test_missing_folder(tmp_path: Path) -> None:
    with pytest.raises(ResultsError, match="not found"):
        write_report(tmp_path / "nope")


def test_missing_summary(results_copy: Path) -> None:
    (results_copy / "summary.json").unlink()
    with pytest.raises(ResultsError, match=r"missing summary\.json \(written by jumpgen"):
        write_tables(results_copy)


def test_malformed_summary(results_copy: Path) -> None:
    (results_copy / "summary.json").write_text("{not json")
    with pytest.raises(ResultsError, match=r"summary\.json is not valid JSON"):
        write_report(results_copy)


def test_summary_without_scenarios(results_copy: Path) -> None:
    (results_copy / "summary.json").write_text('{"robot": {}}')
    with pytest.raises(ResultsError, match=r"summary\.json.*scenarios"):
        write_report(results_copy)


def test_missing_sim_csv(results_copy: Path) -> None:
    (results_copy / "no_swing" / "sim.csv").unlink()
    with pytest.raises(ResultsError) as info:
        write_report(results_copy)
    msg = str(info.value)
    assert f"results folder {results_copy}: missing no_swing/sim.csv" in msg
    assert "jumpgen reproduce or jumpgen run" in msg


def test_missing_plan(results_copy: Path) -> None:
    (results_copy / "arm_swing" / "plan.json").unlink()
    with pytest.raises(ResultsError, match=r"missing arm_swing/plan\.json"):
        write_report(results_copy)


def test_sim_csv_lacking_columns(results_copy: Path) -> None:
    path = results_copy / "add_swing" / "sim.csv"
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    keep = [i for i, h in enumerate(header) if h != "zmp_x"]
    path.write_text("\n".join(",".join(line.split(",")[i] for i in keep) for line in lines) + "\n")
    with pytest.raises(ResultsError, match=r"add_swing/sim\.csv lacks columns \['zmp_x'\]"):
        write_report(results_copy)
