"""Study files: the grid of points they mean, and one-line errors for what they get wrong."""

from __future__ import annotations

from pathlib import Path

import pytest

from jumpgen.errors import StudyError
from jumpgen.experiments.study import BUILTIN, load_study, run_id
from jumpgen.planning.scenarios import Scenario


def _study(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "study.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_grid_is_the_product_last_key_fastest(tmp_path: Path) -> None:
    study = load_study(
        _study(
            tmp_path,
            'scenarios = ["arm-swing"]\ncalibrate = false\n[grid]\n'
            '"slip.stroke_amplitude_m" = [0.05, 0.06]\n'
            '"slip.stiffness_n_per_m" = { start = 4000.0, stop = 8000.0, num = 3 }\n',
        )
    )
    assert study.name == "study" and study.scenarios == (Scenario.ARM_SWING,)
    assert study.keys == ("slip.stroke_amplitude_m", "slip.stiffness_n_per_m")
    assert [dict(p.values) for p in study.points] == [
        {"slip.stroke_amplitude_m": a, "slip.stiffness_n_per_m": k}
        for a in (0.05, 0.06)
        for k in (4000.0, 6000.0, 8000.0)
    ]
    assert study.points[4].config["slip"]["stiffness_n_per_m"] == 6000.0
    assert study.points[4].config["slip"]["stroke_amplitude_m"] == 0.06
    assert study.points[4].config["tiptoe"]["fraction"] == 0.3  # the defaults elsewhere
    assert {p.robot for p in study.points} == {BUILTIN} and study.n_runs == 6


def test_dotted_tables_and_the_default_scenarios(tmp_path: Path) -> None:
    study = load_study(_study(tmp_path, "[grid.calibration]\nknee_power_target_w = [300, 500]\n"))
    assert study.keys == ("calibration.knee_power_target_w",) and study.calibrate
    assert study.scenarios == tuple(Scenario) and study.n_runs == 6


def test_run_ids_name_the_work(tmp_path: Path) -> None:
    """Same point and scenario: same id, whatever the file; another value: another id."""
    a = load_study(_study(tmp_path, '[grid]\n"slip.stroke_amplitude_m" = [0.05, 0.06]\n'))
    (tmp_path / "b").mkdir()
    b = load_study(
        _study(tmp_path / "b", 'name = "b"\n[grid]\n"slip.stroke_amplitude_m" = [0.06]\n')
    )
    arm = Scenario.ARM_SWING
    assert run_id(a, a.points[1], arm) == run_id(b, b.points[0], arm)
    assert run_id(a, a.points[0], arm) != run_id(a, a.points[1], arm)
    assert run_id(a, a.points[0], arm) != run_id(a, a.points[0], Scenario.NO_SWING)


GRID = '[grid]\n"slip.stiffness_n_per_m" = [5000.0]\n'


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ('[grid]\n"slip.stiffnes_n_per_m" = [1.0]\n', "slip.stiffnes_n_per_m"),
        ('[grid]\n"slip.stiffness_n_per_m" = [-5.0]\n', "slip.stiffness_n_per_m = -5.0"),
        ('[grid]\n"slip.stiffness_n_per_m" = []\n', "give at least one value"),
        ('[grid]\n"slip.stiffness_n_per_m" = { start = 1.0, stop = 2.0 }\n', "num"),
        ('scenarios = ["moon-jump"]\n' + GRID, "moon-jump"),
        ('robots = ["nowhere/robot.toml"]\n', "robots entry 'nowhere/robot.toml'"),
        ('config = "missing.toml"\n' + GRID, "missing.toml"),
        ("", "no [grid]: give at least one key to sweep"),
        ('[grid]\n"slip.stiffness_n_per_m" = { start = 1.0, stop = 2.0, num = 10001 }\n', "10000"),
        (GRID + "[grid.slip]\nstiffness_n_per_m = [1.0]\n", "is given twice"),
        ("calibrate = 1\n", "calibrate true or false"),
        ("[grids]\n", "unknown keys ['grids']"),
        ("grid = [", "not valid TOML"),
    ],
)
def test_bad_studies_are_one_line(tmp_path: Path, text: str, needle: str) -> None:
    with pytest.raises(StudyError) as err:
        load_study(_study(tmp_path, text))
    assert needle in str(err.value) and "\n" not in str(err.value)
