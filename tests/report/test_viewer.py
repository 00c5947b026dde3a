"""``jumpgen view`` in a real browser: Debian's chromium-headless-shell renders WebGL on the CPU.

A viewer on a saved result is screenshot at two timeline positions (standing, and in the
flight); the robot is drawn (its bluish-grey geoms in the canvas), the floor's force arrows
are red while it stands and gone in the flight, the two images differ, and the server
listens on the loopback address only.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from jumpgen.cli.main import main
from jumpgen.errors import ResultsError
from jumpgen.report.viewer import JumpViewer, motions_of

BROWSER = shutil.which("chromium-headless-shell")
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def saved(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("view") / "res"
    assert main(["run", "--scenario", "arm-swing", "--no-report", "--out", str(out)]) == 0
    return out


def _listening_addresses(port: int) -> set[str]:
    """Local IPv4 addresses with a listening TCP socket on `port` (/proc/net/tcp)."""
    out = set()
    for line in Path("/proc/net/tcp").read_text().splitlines()[1:]:
        local, state = line.split()[1], line.split()[3]
        addr, p = local.split(":")
        if int(p, 16) == port and state == "0A":  # TCP_LISTEN
            out.add(".".join(str(int(addr[i : i + 2], 16)) for i in (6, 4, 2, 0)))
    return out


def _screenshot(saved: Path, t: float, path: Path) -> tuple[np.ndarray, set[str]]:
    viewer = JumpViewer(saved, port=0, start_s=t)
    try:
        listening = _listening_addresses(viewer.port)
        assert BROWSER is not None
        subprocess.run(
            [
                BROWSER,
                "--no-sandbox",
                "--use-angle=swiftshader",
                "--enable-unsafe-swiftshader",
                "--window-size=1000,700",
                "--virtual-time-budget=30000",
                f"--screenshot={path}",
                f"http://127.0.0.1:{viewer.port}/",
            ],
            check=True,
            capture_output=True,
            timeout=120,
        )
    finally:
        viewer.stop()
    return np.asarray(Image.open(path).convert("RGB")).astype(int), listening


def _pixels(img: np.ndarray) -> tuple[int, int]:
    """Robot-coloured and force-arrow-red pixels in the middle of the canvas."""
    c = img[100:600, 300:660]
    r, g, b = c[..., 0], c[..., 1], c[..., 2]
    robot = ((b - r) >= 6) & (r < 235)  # the geoms' rgba (0.7, 0.7, 0.75), shaded
    red = (r > 180) & (g < 90) & (b < 90)  # the arrows' (220, 30, 30)
    return int(robot.sum()), int(red.sum())


@pytest.mark.skipif(BROWSER is None, reason="chromium-headless-shell not installed (.ci/run does)")
def test_the_browser_draws_the_jump(saved: Path, tmp_path: Path) -> None:
    motion = motions_of(saved)["arm_swing"]
    assert motion.phase_at(0.3) == "shift" and motion.phase_at(1.95) == "flight"
    standing, where = _screenshot(saved, 0.3, tmp_path / "standing.png")
    flying, _ = _screenshot(saved, 1.95, tmp_path / "flying.png")
    assert where == {"127.0.0.1"}
    robot_0, red_0 = _pixels(standing)
    robot_1, red_1 = _pixels(flying)
    assert robot_0 > 2000 and robot_1 > 2000
    assert red_0 > 50 and red_1 == 0  # the floor pushes while standing, not in the flight
    assert (np.abs(standing - flying).sum(axis=2) > 30).sum() > 5000


def test_bad_folder_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "mine").mkdir()
    assert main(["view", str(tmp_path / "mine"), "--port", "0"]) == 2
    err = capsys.readouterr().err
    assert "not a jumpgen results folder" in err and len(err.splitlines()) == 1


def test_two_folders_two_robots(saved: Path, tmp_path: Path) -> None:
    """The robot menu switches between folders: only the chosen robot's frames are shown."""
    compact = Path(__file__).resolve().parents[1] / "data" / "compact" / "robot.toml"
    other = tmp_path / "compact"
    argv = ["run", "--robot", str(compact), "--scenario", "no-swing", "--no-report"]
    assert main([*argv, "--out", str(other)]) == 0
    viewer = JumpViewer([saved, other], port=0, start_s=0.5)
    try:
        names = [r.name for r in viewer.results]
        assert names[0].startswith("wathlete") and names[1].startswith("compact")
        viewer.show_robot(names[1])
        assert viewer.key == "no_swing" and tuple(viewer.choice.options) == ("no_swing",)
        hidden = [f.visible for fr in viewer.results[0].frames.values() for f in fr.values()]
        shown = [f.visible for f in viewer.results[1].frames["sim"].values()]
        assert not any(hidden) and all(shown)
        with pytest.raises(ResultsError, match="no results 'atlas'"):
            viewer.show_robot("atlas")
    finally:
        viewer.stop()
