"""A two-method folder (`jumpgen reproduce`): tables, report page and headlines name the method.

The folder is built from two copies of the synthetic results folder (one marked ``dynamic``,
its No Swing plan given a torque violation) under a top summary.json written by the library's
`methods_summary_dict`, laid out as `reproduce` writes it.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from jumpgen.cli.progress import print_summary, summary_rows
from jumpgen.errors import ResultsError
from jumpgen.experiments.reproduce import methods_summary_dict
from jumpgen.report import write_tables
from jumpgen.report.html import methods_report_html
from jumpgen.report.load import load_summary
from jumpgen.report.methods import METHOD_LABELS, expand_methods
from jumpgen.report.paper_tables import methods_table
from jumpgen.report.verdict import read_plans
from jumpgen.report.write import method_runs
from jumpgen.results import MARKER, SUMMARY_JSON, write_json
from jumpgen.robot import Robot

VIOLATION = {
    "kind": "torque",
    "where": "waist_pitch",
    "t_start_s": 1.7,
    "t_end_s": 1.8,
    "worst": 306.0,
    "limit": 150.0,
    "worst_time_s": 1.75,
}


def _as_method(folder: Path, method: str) -> dict:
    summary = json.loads((folder / SUMMARY_JSON).read_text())
    summary["method"] = method
    summary["config"]["wholebody"] = {"method": method}
    for entry in summary["scenarios"].values():
        entry["method"] = method
        entry["status"] = "jumped"
    write_json(folder / SUMMARY_JSON, summary)
    return summary


@pytest.fixture(scope="module")
def two_methods(results_dir: Path, robot: Robot, tmp_path_factory: pytest.TempPathFactory) -> Path:
    top = tmp_path_factory.mktemp("methods") / "out"
    top.mkdir()
    shutil.copy(results_dir / MARKER, top / MARKER)
    summaries = {}
    for method in ("kinematic", "dynamic"):
        sub = Path(shutil.copytree(results_dir, top / method))
        summaries[method] = _as_method(sub, method)
    plan = top / "dynamic" / "no_swing" / "plan.json"
    data = json.loads(plan.read_text())
    data["dynamics"] = {"feasible": False, "torque_ratio_max": 2.04, "violations": [VIOLATION]}
    write_json(plan, data)
    from jumpgen.config import default_config

    write_json(top / SUMMARY_JSON, methods_summary_dict(robot, default_config(), summaries, 2.0))
    return top


def test_the_top_tables_put_the_methods_side_by_side(two_methods: Path, tmp_path: Path) -> None:
    md = write_tables(two_methods, tmp_path).read_text()
    assert "## The methods side by side" in md
    for label in METHOD_LABELS.values():
        assert f"## Table I: jump height and motion figures (simulated), {label}" in md
        assert f"## Table II: maximum instantaneous output of each joint, {label}" in md
    # each method's own folder gets its tables, titled with its method
    assert METHOD_LABELS["dynamic"] in (tmp_path / "dynamic" / "tables.md").read_text()
    assert METHOD_LABELS["kinematic"] in (tmp_path / "kinematic" / "tables.md").read_text()


def test_an_infeasible_plan_never_stands_as_jumped(two_methods: Path) -> None:
    table = methods_table(
        method_runs(two_methods, json.loads((two_methods / SUMMARY_JSON).read_text()))
    )
    rows = {r[0]: r[1:] for r in table.rows}
    col = table.headers[1:].index("No Swing, dynamic")
    assert rows["Method"][col] == METHOD_LABELS["dynamic"]
    assert rows["Status"][col] == "jumped, but plan infeasible (1 violation)"
    assert rows["Plan (its own checks)"][col] == "infeasible (1 violation)"
    assert "waist_pitch" in rows["Broken limits"][col]
    kin = table.headers[1:].index("No Swing, paper's (kinematic)")
    assert rows["Method"][kin] == METHOD_LABELS["kinematic"]


def test_the_report_page_names_each_method(two_methods: Path) -> None:
    top = json.loads((two_methods / SUMMARY_JSON).read_text())
    runs = method_runs(two_methods, top)
    page = methods_report_html(top, runs, [methods_table(runs)], {"dynamic": "dynamic/report.html"})
    assert "What happened: paper&#x27;s method (kinematic, Eqs. 4–10)" in page
    assert "What happened: dynamic resolution (this project&#x27;s extension)" in page
    assert 'href="dynamic/report.html"' in page


def test_the_closing_table_names_each_method(
    two_methods: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    print_summary(json.loads((two_methods / SUMMARY_JSON).read_text()), two_methods, timing=False)
    err = " ".join(capsys.readouterr().err.split())
    for method, label in METHOD_LABELS.items():
        assert f"{two_methods / method}: {label}" in err
    top = json.loads((two_methods / SUMMARY_JSON).read_text())
    rows = summary_rows(
        top["methods"]["dynamic"], read_plans(two_methods / "dynamic", ["no_swing"])
    )
    assert rows[0][:2] == ("no_swing", "jumped, but plan infeasible (1 violation)")


def test_one_method_is_needed_where_a_folder_of_one_is(two_methods: Path) -> None:
    with pytest.raises(ResultsError, match="one results folder per method"):
        load_summary(two_methods, writable=False)
    assert expand_methods([two_methods]) == [two_methods / "kinematic", two_methods / "dynamic"]
