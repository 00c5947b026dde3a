"""Fixtures: a synthetic results folder from the real robot, and its report drawn once."""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

import pytest

from jumpgen.report import write_report
from jumpgen.robot import Robot
from report.synthetic import write_results


@dataclass(frozen=True)
class DrawnReport:
    """A results folder with its report written, and the progress messages it gave."""

    folder: Path
    html: Path
    progress: list[str]


@pytest.fixture(scope="session")
def results_dir(robot: Robot, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A pristine results folder of the three scenarios (do not modify; copy it)."""
    return write_results(robot, tmp_path_factory.mktemp("results") / "out")


@pytest.fixture()
def results_copy(results_dir: Path, tmp_path: Path) -> Path:
    """A private copy of the results folder."""
    return Path(shutil.copytree(results_dir, tmp_path / "out"))


@pytest.fixture(scope="session")
def uncalibrated_run(no_swing_run: Path) -> Path:
    """A real `jumpgen run --scenario no-swing --no-report` (not calibrated), once per session
    (read only)."""
    return no_swing_run


@pytest.fixture(scope="session")
def drawn(results_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> DrawnReport:
    """The report of a copy of the results folder, drawn once per session."""
    folder = Path(shutil.copytree(results_dir, tmp_path_factory.mktemp("drawn") / "out"))
    (folder / "tables.md").write_text("stale tables, to be rewritten")
    messages: list[str] = []
    html = write_report(folder, progress=messages.append)
    return DrawnReport(folder, html, messages)
