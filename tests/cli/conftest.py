"""Fixtures of the bad-input cases (`badinput`): one saved run, a fresh sandbox per case."""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest
from badinput import COMPACT

from unprivileged import shared_folder


@pytest.fixture(scope="session")
def saved_run(no_swing_run: Path) -> Path:
    """A real `jumpgen run --scenario no-swing --no-report` results folder, made once (copied
    into each sandbox, never changed)."""
    return no_swing_run


@pytest.fixture(scope="session")
def sandbox_model_cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Converted makers' models, outside the sandbox (whose every file is compared)."""
    return tmp_path_factory.mktemp("model-cache")


@pytest.fixture
def sandbox(
    saved_run: Path, sandbox_model_cache: Path, monkeypatch: pytest.MonkeyPatch
) -> Iterator[Path]:
    """A folder every user may enter: a user's folder, a robot, saved results, a link."""
    monkeypatch.setenv("JUMPGEN_CACHE", str(sandbox_model_cache))
    with shared_folder("jumpgen-bad-input-") as s:
        yield _fill(s, saved_run, monkeypatch)


def _fill(s: Path, saved_run: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    (s / "u").mkdir()
    (s / "u" / "thesis.txt").write_text("years of work", encoding="utf-8")
    shutil.copytree(COMPACT, s / "my")
    shutil.copytree(saved_run, s / "res")
    (s / "link").symlink_to("u")
    home = s / "home"
    home.mkdir()
    monkeypatch.setenv("HOME", str(home))
    monkeypatch.chdir(s)
    return s
