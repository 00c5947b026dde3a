"""The `jumpgen` command: outputs, one-line errors with exit code 2, atomic output folders."""

from __future__ import annotations

import csv
import json
import logging
import tomllib
from pathlib import Path

import pytest

from jumpgen.cli.main import OnceFilter, main
from jumpgen.config import config_from_dict, default_config
from jumpgen.results import MARKER


def _run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_config_prints_commented_toml_that_loads_back(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(capsys, "config")
    assert code == 0 and "[N/m]" in out and "# " in out
    assert config_from_dict(tomllib.loads(out)) == default_config()


def test_robot_info_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(capsys, "robot", "info", "--json")
    info = json.loads(out)
    assert code == 0 and info["dof"] == 22 and abs(info["mass_kg"] - 60.0) < 1e-9
    assert {"name", "height_m", "mjcf_path"} <= set(info)


@pytest.mark.parametrize(
    ("toml", "needle"),
    [
        ("[slip]\nstiffness_n_per_m = -1\n", "slip.stiffness_n_per_m = -1"),
        ("[slip]\nstiffnes = 1\n", "slip.stiffnes"),
        ("[tiptoe]\nfraction = 1.5\n", "tiptoe.fraction = 1.5"),
        ("[slip]\nstroke_period_s = 'fast'\n", "slip.stroke_period_s = 'fast'"),
        ("[arm]\nshoulder_keyframes_rad = [0.0, 0.6, -9.0]\n", "arm.shoulder_keyframes_rad"),
        ("[slip\n", "valid TOML"),
        ("[wholebody]\nrate_hz = 1\n", "wholebody.rate_hz = 1"),
    ],
)
def test_bad_config_is_one_line_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], toml: str, needle: str
) -> None:
    cfg = tmp_path / "c.toml"
    cfg.write_text(toml, encoding="utf-8")
    out_dir = tmp_path / "out"
    code, _, err = _run(
        capsys, "plan", "--scenario", "no-swing", "--config", str(cfg), "--out", str(out_dir)
    )
    assert code == 2
    assert needle in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not out_dir.exists()


def test_missing_config_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _run(
        capsys,
        "plan",
        "--scenario",
        "no-swing",
        "--config",
        str(tmp_path / "nope.toml"),
        "--out",
        str(tmp_path / "o"),
    )
    assert code == 2 and "nope.toml" in err and len(err.strip().splitlines()) == 1


def test_unknown_scenario_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["plan", "--scenario", "moon-jump", "--out", "x"])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and "moon-jump" in err and len(err.strip().splitlines()) == 1


def test_plan_writes_references_trajectory_and_json(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out_dir = tmp_path / "plan"
    code, _, _ = _run(capsys, "plan", "--scenario", "arm-swing", "--out", str(out_dir))
    assert code == 0
    with (out_dir / "references.csv").open() as fh:
        header = next(csv.reader(fh))
    assert {
        "t",
        "com_x",
        "com_z",
        "com_vx",
        "com_vz",
        "L_y",
        "shoulder_pitch",
        "elbow_pitch",
        "foot_pitch",
        "phase",
    } <= set(header)
    with (out_dir / "trajectory.csv").open() as fh:
        header = next(csv.reader(fh))
    assert header[:8] == [
        "t",
        "base_x",
        "base_y",
        "base_z",
        "base_qw",
        "base_qx",
        "base_qy",
        "base_qz",
    ]
    assert "l_knee" in header and len(header) == 8 + 22 + 22 + 8  # angles, torques, 4 forces
    plan = json.loads((out_dir / "plan.json").read_text())
    assert {"config", "phase_times_s", "takeoff_time_s", "takeoff_velocity_mps"} <= set(plan)
    assert {
        "com_max_m",
        "angular_momentum_max",
        "toe_drift_max_m",
        "arm_max_rad",
        "joint_limit_violations",
    } <= set(plan["residuals"])


def test_failed_plan_leaves_existing_folder_untouched(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out_dir = tmp_path / "keep"
    out_dir.mkdir()
    (out_dir / MARKER).write_text('{"written_by": "jumpgen"}', encoding="utf-8")  # earlier
    (out_dir / "old.txt").write_text("precious", encoding="utf-8")
    cfg = tmp_path / "c.toml"
    cfg.write_text("[slip]\nstroke_amplitude_m = 0.001\n", encoding="utf-8")  # no take-off
    code, _, err = _run(
        capsys, "plan", "--scenario", "no-swing", "--config", str(cfg), "--out", str(out_dir)
    )
    assert code == 2 and "take-off" in err
    assert sorted(p.name for p in out_dir.iterdir()) == [MARKER, "old.txt"]
    assert (out_dir / "old.txt").read_text(encoding="utf-8") == "precious"
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".keep")] == []


def test_error_names_the_output_folder_not_the_temporary_one(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    from jumpgen.cli import experiment_commands
    from jumpgen.errors import ResultsError

    def fail(tmp: Path, report: bool, progress: object) -> None:
        raise ResultsError(f"results folder {tmp}: no_swing/sim.csv is broken")

    monkeypatch.setattr(experiment_commands, "finish", fail)
    out_dir = tmp_path / "named"
    code, _, err = _run(capsys, "run", "--scenario", "no-swing", "--out", str(out_dir))
    assert code == 2 and f"results folder {out_dir}: no_swing" in err and "jumpgen-tmp" not in err


def test_feedback_gain_above_the_rate_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cfg = tmp_path / "c.toml"
    cfg.write_text("[wholebody]\nrate_hz = 100.0\n", encoding="utf-8")  # toe gain 600 > 100
    code, _, err = _run(
        capsys, "plan", "--scenario", "no-swing", "--config", str(cfg), "--out", str(tmp_path / "o")
    )
    assert code == 2 and "wholebody.com_gain_1_s" in err and "rate_hz" in err


def test_once_filter_passes_each_distinct_message_once() -> None:
    f = OnceFilter()

    def rec(msg: str, level: int = logging.WARNING) -> logging.LogRecord:
        return logging.LogRecord("jumpgen.x", level, __file__, 1, msg, None, None)

    assert [f.filter(rec("a")), f.filter(rec("a")), f.filter(rec("b"))] == [True, False, True]
    assert f.filter(rec("a", logging.ERROR))  # another level is another message


STUDY = '[grid]\n"slip.stiffness_n_per_m" = [5000.0, 6000.0]\n'


def test_sweep_dry_run_counts_the_runs_and_writes_nothing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "s.toml").write_text(STUDY, encoding="utf-8")
    before = sorted(tmp_path.rglob("*"))
    code, _, err = _run(capsys, "sweep", "s.toml", "--out", "o", "--workers", "1", "--dry-run")
    assert code == 0, err
    assert "2 points x 3 scenarios = 6 runs" in " ".join(err.split())
    assert sorted(tmp_path.rglob("*")) == before


def test_sweep_dry_run_still_refuses_a_bad_study(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "s.toml").write_text(STUDY.replace("5000.0", "-5.0"), encoding="utf-8")
    code, _, err = _run(capsys, "sweep", "s.toml", "--out", "o", "--dry-run")
    assert code == 2 and "slip.stiffness_n_per_m" in err and len(err.strip().splitlines()) == 1


def test_optimise_dry_run_counts_the_evaluations_and_writes_nothing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    root = Path(__file__).resolve().parents[2]
    monkeypatch.chdir(tmp_path)
    before = sorted(tmp_path.rglob("*"))
    problem = str(root / "studies" / "optimise_arm_swing.toml")
    code, _, err = _run(capsys, "optimise", problem, "--out", "o", "--dry-run")
    assert code == 0, err
    text = " ".join(err.split())
    assert "3 parameters, at most" in text and "dry run" in text
    assert sorted(tmp_path.rglob("*")) == before
