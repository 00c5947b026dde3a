"""``jumpgen optimise``: the objective is the simulated jump within the caps, the search runs
on a Dask cluster, and the best point is written as a results folder that says what it found."""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest

from jumpgen.cli.main import main
from jumpgen.errors import StudyError
from jumpgen.experiments.optimise import (
    INVALID,
    SearchProgress,
    evaluate,
    evaluation_budget,
    load_problem,
)
from jumpgen.experiments.scenario_run import run_scenario
from jumpgen.results.sweep_table import read_sweep_table
from jumpgen.robot import Robot
from jumpgen.vocabulary import ViolationKind

PROBLEM = """name = "small"
scenario = "arm-swing"
plan_checks = ["torque"]
[parameters]
"arm.top_time_s" = [0.45, 0.75]
"slip.stroke_amplitude_m" = [0.04, 0.07]
[caps.peak_power_w]
knee = 400.0
[optimiser]
maxiter = 1
popsize = 2
seed = 3
"""


def _problem(tmp_path: Path, text: str = PROBLEM) -> Path:
    path = tmp_path / "problem.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_valid_candidate_scores_minus_its_jump(tmp_path: Path, robot: Robot) -> None:
    problem = load_problem(_problem(tmp_path))
    x = (0.55, 0.04)
    direct = run_scenario(robot, problem.config_at(x), problem.scenario)
    ev = evaluate(problem, robot, x)
    assert direct.sim.metrics.peak_power_w["knee"] <= 400.0  # this candidate is within the cap
    assert ev.objective == -direct.sim.metrics.jump_height_m and ev.reason == ""


def test_a_broken_cap_is_worse_than_any_jump(tmp_path: Path, robot: Robot) -> None:
    text = PROBLEM.replace("knee = 400.0", "knee = 50.0")
    problem = load_problem(_problem(tmp_path, text))
    ev = evaluate(problem, robot, (0.55, 0.04))
    knee = ev.peak_power_w["knee"]
    assert ev.objective == pytest.approx(INVALID + knee / 50.0 - 1.0, abs=1e-12)
    assert "knee" in ev.reason and "over its 50 W cap" in ev.reason


def test_plan_checks_are_violation_kinds_all_by_default(tmp_path: Path) -> None:
    assert load_problem(_problem(tmp_path)).plan_checks == (ViolationKind.TORQUE,)
    every = load_problem(_problem(tmp_path, PROBLEM.replace('plan_checks = ["torque"]\n', "")))
    assert every.plan_checks == tuple(ViolationKind)


@pytest.mark.parametrize(
    ("edit", "needle"),
    [
        (('"arm.top_time_s" = [0.45, 0.75]', '"arm.top_time_s" = [0.75, 0.45]'), "lower < upper"),
        (('"arm.top_time_s"', '"arm.top_tme_s"'), "arm.top_tme_s"),
        (("knee = 400.0", "toe = 400.0"), "caps.peak_power_w.toe: not a role"),
        (('plan_checks = ["torque"]', 'plan_checks = ["torques"]'), "plan_checks"),
        (('plan_checks = ["torque"]', 'plan_checks = "torque"'), "plan_checks"),
        (('plan_checks = ["torque"]', "plan_checks = [1]"), "plan_checks"),
        (("maxiter = 1", "maxiter = -1"), "optimiser.maxiter"),
    ],
)
def test_bad_problems_are_one_line(tmp_path: Path, edit: tuple[str, str], needle: str) -> None:
    with pytest.raises(StudyError) as err:
        load_problem(_problem(tmp_path, PROBLEM.replace(*edit)))
    assert needle in str(err.value) and "\n" not in str(err.value)


@pytest.mark.slow
def test_search_on_a_cluster_and_its_results_folder(
    tmp_path: Path, dask_scheduler: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """One `jumpgen optimise` on a real scheduler: its history, progress and best point."""
    # a box where the Arm Swing meets the knee cap and the torque check (its four corners and
    # centre were checked one by one): the search has a best point to write
    text = PROBLEM.replace("[0.45, 0.75]", "[0.55, 0.62]").replace("[0.04, 0.07]", "[0.036, 0.04]")
    path = _problem(tmp_path, text)
    problem = load_problem(path)
    events: list[SearchProgress] = []

    @contextmanager
    def recording(label: str, budget: int) -> Iterator[Callable[[Any], None]]:
        yield lambda e: events.append(e) if isinstance(e, SearchProgress) else None

    monkeypatch.setattr("jumpgen.cli.progress.search_display", recording)
    out = tmp_path / "out"
    argv = ["optimise", str(path), "--out", str(out), "--no-report"]
    assert main([*argv, "--scheduler", dask_scheduler]) == 0
    h = read_sweep_table(out / "optimise_history.parquet")
    objective, generation = [r["objective"] for r in h], [r["generation"] for r in h]
    # (maxiter + 1) generations of max(5, popsize x parameters) members (scipy's floor of 5)
    budget = evaluation_budget(problem.optimiser, len(problem.keys))
    assert len(objective) == (1 + 1) * max(5, 2 * 2) == budget
    # one progress event per generation, counting what the history holds at that point
    assert [e.generation for e in events] == sorted(set(generation))
    for e in events:
        done = [f for f, g in zip(objective, generation, strict=True) if g <= e.generation]
        assert e.evaluations == len(done) and e.budget == budget
        assert e.valid == sum(f < 0 for f in done)
    info = json.loads((out / "optimise.json").read_text(encoding="utf-8"))
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    best = info["best"]
    assert info["found"] and best["valid"] and best["reason"] == ""
    # the best, evaluated again, is the best of the history; its results folder, run a third
    # time, jumps the same
    assert -best["jump_height_m"] == min(objective)
    assert best["jump_height_m"] == summary["scenarios"]["arm_swing"]["jump_height_m"]
    assert set(best["values"]) == set(problem.keys)
    assert info["evaluations"] == len(objective) == 10
    assert "jump_height_m" in info["baseline"] and (out / "figures/optimise_history.png").is_file()


NOTHING_VALID = """name = "none"
scenario = "no-swing"
config = "loose.toml"
plan_checks = ["torque"]
[parameters]
"slip.stroke_amplitude_m" = [0.05, 0.07]
[optimiser]
maxiter = 0
popsize = 1
seed = 1
"""


@pytest.mark.slow
def test_a_search_with_no_valid_point_says_so_and_writes_no_results(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Every No Swing plan breaks the waist torque limit: nothing is valid, and nothing is
    presented as the best point."""
    path = _problem(tmp_path, NOTHING_VALID)
    # the hand-set baseline calibrated in one run (any knee peak within 50 % of the target)
    (tmp_path / "loose.toml").write_text("[calibration]\ntolerance = 0.5\n", encoding="utf-8")
    out = tmp_path / "out"
    assert main(["optimise", str(path), "--out", str(out), "--workers", "1"]) == 0
    err = " ".join(capsys.readouterr().err.split())
    info = json.loads((out / "optimise.json").read_text(encoding="utf-8"))
    rows = read_sweep_table(out / "optimise_history.parquet")
    n = len(rows)
    assert n == info["evaluations"] == 5  # scipy's floor of 5 members, one generation
    assert all(r["objective"] >= INVALID for r in rows)
    assert info["found"] is False and info["best"] is None and info["valid_evaluations"] == 0
    assert info["broken_most"]["plan torque check"] == n
    # the history says what each broke; no landing cap was set, so none was broken
    assert all("plan torque check" in r["broken"].split(", ") for r in rows)
    assert all(r["landing_caps_met"] for r in rows)
    assert info["caps_landing"] == {}
    assert f"no evaluation met the caps and checks: 0 valid of {n} evaluations" in err
    assert f"plan torque check ({n} of {n})" in err and "best:" not in err
    assert (out / "figures" / "optimise_history.png").is_file()
    assert not (out / "summary.json").exists() and not (out / "no_swing").exists()
    assert main(["report", str(out)]) == 0  # the search alone is redrawn
