"""Shared fixtures: the built-in robot and the second test robot, loaded once per session."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from computed_once import computed_once
from four_point_foot import write_four_point_robot
from jumpgen.cli.main import main
from jumpgen.robot import Robot, load_robot
from unprivileged import shared_folder


@pytest.fixture(scope="session")
def robot() -> Robot:
    """The built-in WATHLETE-class humanoid."""
    return load_robot()


@pytest.fixture(scope="session")
def compact_robot() -> Robot:
    """A second, smaller humanoid with other joint names (tests/data/compact)."""
    return load_robot(Path(__file__).parent / "data" / "compact" / "robot.toml")


@pytest.fixture(scope="session")
def four_point_robot(tmp_path_factory: pytest.TempPathFactory) -> Robot:
    """The built-in robot with four contact points per foot (`four_point_foot`)."""
    return load_robot(write_four_point_robot(tmp_path_factory.mktemp("four-point")))


@pytest.fixture(scope="session", params=["builtin", "compact"])
def any_robot(request: pytest.FixtureRequest, robot: Robot, compact_robot: Robot) -> Robot:
    """Each of the two robots in turn (for checks that must hold for any robot)."""
    return robot if request.param == "builtin" else compact_robot


def _saved_run(tmp_path_factory: pytest.TempPathFactory, scenario: str) -> Path:
    def run(folder: Path) -> dict[str, int]:
        code = main(["run", "--scenario", scenario, "--no-report", "--out", str(folder / "res")])
        assert code == 0
        return {"code": code}

    folder, _ = computed_once(tmp_path_factory, f"saved-run-{scenario}", run)
    return folder / "res"


@pytest.fixture(scope="session")
def no_swing_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real ``jumpgen run --scenario no-swing --no-report`` folder (not calibrated), made
    once per session for every xdist worker (`computed_once`): read it, or copy it to change it."""
    return _saved_run(tmp_path_factory, "no-swing")


@pytest.fixture(scope="session")
def arm_swing_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real ``jumpgen run --scenario arm-swing --no-report`` folder (not calibrated), made
    once per session for every xdist worker (`computed_once`): read it, or copy it to change it."""
    return _saved_run(tmp_path_factory, "arm-swing")


LANDING_RUN_TOML = """\
[wholebody]
method = "dynamic"
[slip]
stroke_amplitude_m = 0.084342
[landing]
planned = true
[sim]
landing = "controlled"
"""
"""The built-in dynamic No Swing at its calibrated stroke, its landing planned and simulated."""


@pytest.fixture(scope="session")
def landing_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real ``jumpgen run --scenario no-swing --no-report`` folder of a jump that lands
    (`LANDING_RUN_TOML`: the plan's landing planned, the simulation's controlled; about 15
    CPU-s), made once per session for every xdist worker: read it, or copy it to change it."""

    def run(folder: Path) -> dict[str, int]:
        config = folder / "land.toml"
        config.write_text(LANDING_RUN_TOML, encoding="utf-8")
        argv = ["run", "--scenario", "no-swing", "--no-report", "--config", str(config)]
        code = main([*argv, "--out", str(folder / "res")])
        assert code == 0
        return {"code": code}

    folder, _ = computed_once(tmp_path_factory, "saved-run-landing", run)
    return folder / "res"


@pytest.fixture
def shared_dir() -> Iterator[Path]:
    """A folder an unprivileged user may enter (see `unprivileged`)."""
    with shared_folder("jumpgen-test-") as folder:
        yield folder


@pytest.fixture(scope="module")
def model_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """A fresh cache of converted makers' models for one test module (``$JUMPGEN_CACHE``)."""
    mp = pytest.MonkeyPatch()
    folder = tmp_path_factory.mktemp("model-cache")
    mp.setenv("JUMPGEN_CACHE", str(folder))
    yield folder
    mp.undo()


@pytest.fixture(scope="session")
def dask_scheduler() -> Iterator[str]:
    """The address of one Dask LocalCluster (2 single-threaded worker processes, loopback),
    shared by every test that sweeps or optimises on a cluster: started once per session."""
    from distributed import LocalCluster

    with LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    ) as cluster:
        yield str(cluster.scheduler_address)


FIRST_FILES = ("tests/docs/test_doc_commands.py",)
"""Files that run first: the documented commands' chains hold the suite's longest tests (the G1
reproduction takes minutes), so under ``-n 2 --dist loadgroup --no-loadscope-reorder`` (the
Makefile's) each worker starts a long chain at once and the other files fill in meanwhile."""


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers",
        "runs_last: reads what other xdist groups compute; scheduled after every other test",
    )


def _file_rank(item: pytest.Item, slow_files: set[str]) -> int:
    path = item.nodeid.split("::", 1)[0]
    if item.get_closest_marker("runs_last"):
        return 3
    if any(path.endswith(f.removeprefix("tests/")) for f in FIRST_FILES):
        return 0
    return 1 if path in slow_files else 2


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Group each file's tests, and order the files longest first.

    Each test without an ``xdist_group`` mark gets its file's: ``--dist loadgroup`` then hands
    out whole files, like ``loadfile`` (module fixtures are set up once), and the documented
    commands' chains, which are marked with their own groups, as units of their own.

    The order: the doc chains, then files with a slow test, then the rest, then the tests that
    read other groups' results (``runs_last``). The sort is stable, so every file's tests stay
    together and in their order; xdist hands the groups out in this order.
    """
    slow_files = {i.nodeid.split("::", 1)[0] for i in items if i.get_closest_marker("slow")}
    for item in items:
        if not item.get_closest_marker("xdist_group"):
            item.add_marker(pytest.mark.xdist_group(item.nodeid.split("::", 1)[0]))
    items.sort(key=lambda item: _file_rank(item, slow_files))
