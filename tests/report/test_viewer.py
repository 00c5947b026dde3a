"""``jumpgen view`` in a real browser: Debian's chromium-headless-shell renders WebGL on the CPU.

One viewer (three folders: a saved Arm Swing run, a plan alone written by ``jumpgen plan``, and
a run of the compact test robot) and one browser serve the whole module. The browser is driven
over the Chrome DevTools protocol: each picture is taken once the page shows the state asked
for and two pictures in a row agree (the client's animations are over), never after a fixed
time. In the pictures, the robot is drawn (its bluish-grey geoms), framed to its height, the
floor's force arrows are red while it stands and gone in the flight, the plan alone shows its
robot and planned forces, and the panel has no blank gap at its top. The server listens on the
loopback address only, and the browser leaves no process behind, whatever the outcome.
"""

from __future__ import annotations

import base64
import contextlib
import io
import json
import os
import re
import shutil
import signal
import subprocess
import time
from collections.abc import Iterator
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np
import pytest
from PIL import Image
from websockets.sync.client import ClientConnection, connect

from jumpgen.cli.main import main
from jumpgen.errors import ResultsError
from jumpgen.report.viewer import (
    CAMERA_FOV_RAD,
    FRAME_SPAN_PER_HEIGHT,
    JumpViewer,
    ViewerError,
    camera_view,
    motions_of,
)
from processes import session_members

BROWSER = shutil.which("chromium-headless-shell")
WIDTH, HEIGHT = 1000, 700
"""The browser window [px]."""
SCENE_COLUMNS = slice(320, 660)
"""Image columns of the 3D scene left of the GUI panel and right of the notification [px]."""
PANEL_COLUMNS = slice(675, 975)
"""Image columns inside the GUI panel [px]."""
GUARD_S = 90.0
"""A browser step that has not finished by then hangs (a guard, never a speed claim)."""
COMPACT = Path(__file__).resolve().parents[1] / "data" / "compact" / "robot.toml"

pytestmark = pytest.mark.slow
needs_browser = pytest.mark.skipif(
    BROWSER is None, reason="chromium-headless-shell not installed (.ci/run does)"
)


class Browser:
    """A headless chromium in a session of its own, driven over the DevTools protocol.

    Its page draws a frame only when asked (``--enable-begin-frame-control``): swiftshader
    takes seconds per frame, and frames the page asks for by itself would queue up. A
    picture is the frame drawn once the page's text holds what was asked for and it stopped
    changing (the camera's smoothing is over). `/usr/bin/chromium-headless-shell` is a shell
    script that starts the browser without ``exec``, so killing the script alone would
    orphan the browser: on leaving the ``with`` block, whatever the outcome, every process of
    the session is killed and waited for, and the exit fails if one remains.
    """

    def __init__(self, profile: Path) -> None:
        self.profile = profile
        self.proc: subprocess.Popen[bytes] | None = None
        self.ws: ClientConnection | None = None
        self.session = ""
        self.leftover: list[int] = []
        self._id = 0

    def __enter__(self) -> Browser:
        assert BROWSER is not None
        log = self.profile / "stderr.log"
        with log.open("wb") as err:
            self.proc = subprocess.Popen(
                [
                    BROWSER,
                    "--no-sandbox",
                    "--use-angle=swiftshader",
                    "--enable-unsafe-swiftshader",
                    "--enable-begin-frame-control",
                    "--run-all-compositor-stages-before-draw",
                    "--hide-scrollbars",
                    f"--user-data-dir={self.profile / 'profile'}",
                    "--remote-debugging-port=0",
                ],
                stdin=subprocess.DEVNULL,
                stdout=subprocess.DEVNULL,
                stderr=err,
                start_new_session=True,
            )
        try:
            self.ws = connect(self._browser_socket(log), max_size=None, open_timeout=GUARD_S)
            target = self.call(
                "Target.createTarget",
                url="about:blank",
                width=WIDTH,
                height=HEIGHT,
                enableBeginFrameControl=True,
            )
            attached = self.call("Target.attachToTarget", targetId=target["targetId"], flatten=True)
            self.session = str(attached["sessionId"])
        except BaseException:
            self.close()
            raise
        return self

    def _browser_socket(self, log: Path) -> str:
        deadline = time.monotonic() + GUARD_S
        while time.monotonic() < deadline:
            found = re.search(r"DevTools listening on (ws://\S+)", log.read_text("utf-8"))
            if found:
                return found.group(1)
            assert self.proc is not None and self.proc.poll() is None, log.read_text("utf-8")
            time.sleep(0.1)
        raise AssertionError(f"the browser gave no DevTools address in {GUARD_S:.0f} s")

    def call(self, method: str, **params: Any) -> dict[str, Any]:
        """One DevTools command (to the page once attached); its result (events skipped)."""
        assert self.ws is not None
        self._id += 1
        message: dict[str, Any] = {"id": self._id, "method": method, "params": params}
        if self.session:
            message["sessionId"] = self.session
        self.ws.send(json.dumps(message))
        while True:
            reply = json.loads(self.ws.recv(timeout=GUARD_S))
            if reply.get("id") == self._id:
                assert "error" not in reply, reply
                return dict(reply["result"])

    def evaluate(self, expression: str) -> Any:
        """The value of a JavaScript expression in the page."""
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        return result["result"].get("value")

    def open(self, url: str) -> None:
        self.call("Page.navigate", url=url)

    def picture(self, shows: str) -> np.ndarray:
        """The page as an RGB image once its text holds `shows` and it stopped changing."""
        deadline = time.monotonic() + GUARD_S
        while not self.evaluate(f"document.body.innerText.includes({json.dumps(shows)})"):
            assert time.monotonic() < deadline, f"the page never showed {shows!r}"
            self.call("HeadlessExperimental.beginFrame", noDisplayUpdates=True)
            time.sleep(0.1)
        last = None
        while True:
            frame = self.call("HeadlessExperimental.beginFrame", screenshot={"format": "png"})
            if "screenshotData" in frame:
                png = base64.b64decode(frame["screenshotData"])
                img = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)
                if last is not None and np.array_equal(img, last):
                    return img
                last = img
            assert time.monotonic() < deadline, f"the page showing {shows!r} never settled"

    def close(self) -> None:
        """Kill every process of the browser's session and wait for them."""
        if self.ws is not None:
            self.ws.close()
        if self.proc is None:
            return
        sid = self.proc.pid
        for _ in range(50):
            members = session_members(sid)
            if not members:
                break
            for pid in members:
                with contextlib.suppress(ProcessLookupError):
                    os.kill(pid, signal.SIGKILL)
            with contextlib.suppress(subprocess.TimeoutExpired):
                self.proc.wait(timeout=0.1)
        self.proc.wait()
        self.leftover = session_members(sid)

    def __exit__(
        self,
        kind: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
        assert not self.leftover, f"browser processes left behind: {self.leftover}"


@pytest.fixture(scope="module")
def saved(arm_swing_run: Path) -> Path:
    """A real `jumpgen run --scenario arm-swing --no-report` (the viewer only reads it)."""
    return arm_swing_run


@pytest.fixture(scope="module")
def planned(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A folder written by `jumpgen plan` (references, trajectory, plan.json; no simulation)."""
    out = tmp_path_factory.mktemp("view") / "plan"
    assert main(["plan", "--scenario", "arm-swing", "--out", str(out)]) == 0
    assert not (out / "summary.json").exists()
    return out


@pytest.fixture(scope="module")
def compact(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("view") / "compact"
    argv = ["run", "--robot", str(COMPACT), "--scenario", "no-swing", "--no-report"]
    assert main([*argv, "--out", str(out)]) == 0
    return out


@pytest.fixture(scope="module")
def viewer(saved: Path, planned: Path, compact: Path) -> Iterator[JumpViewer]:
    shown = JumpViewer([saved, planned, compact], port=0, start_s=0.3)
    try:
        yield shown
    finally:
        shown.stop()


@pytest.fixture(scope="module")
def browser(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Browser]:
    with Browser(tmp_path_factory.mktemp("browser")) as b:
        yield b


@pytest.fixture(scope="module")
def pictures(viewer: JumpViewer, browser: Browser) -> dict[str, np.ndarray]:
    """The page at each state the tests look at (the GUI driven from the server)."""
    names = [r.name for r in viewer.results]
    viewer.robot_choice.value = names[0]  # type: ignore[misc]
    viewer.slider.value = 0.3  # type: ignore[misc]
    browser.open(viewer.url + "/")
    out = {"standing": browser.picture("t = 0.300 s")}
    viewer.slider.value = 1.95  # type: ignore[misc]
    out["flying"] = browser.picture("t = 1.950 s")
    viewer.slider.value = 0.3  # type: ignore[misc]
    viewer.robot_choice.value = names[1]  # type: ignore[misc]
    out["plan"] = browser.picture("plan only: no simulation")
    viewer.robot_choice.value = names[2]  # type: ignore[misc]
    out["compact"] = browser.picture(f"{names[2]}: No Swing")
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


def _robot_mask(img: np.ndarray) -> np.ndarray:
    """The robot-coloured pixels of the scene, left of the GUI panel."""
    c = img[:, SCENE_COLUMNS]
    r, b = c[..., 0], c[..., 2]
    return ((b - r) >= 6) & (r < 235)  # the geoms' rgba (0.7, 0.7, 0.75), shaded


def _pixels(img: np.ndarray) -> tuple[int, int]:
    """Robot-coloured and force-arrow-red pixels of the scene."""
    c = img[:, SCENE_COLUMNS]
    r, g, b = c[..., 0], c[..., 1], c[..., 2]
    red = (r > 180) & (g < 90) & (b < 90)  # the arrows' (220, 30, 30)
    return int(_robot_mask(img).sum()), int(red.sum())


def _robot_rows(img: np.ndarray) -> tuple[int, int]:
    """The first and last image rows holding robot pixels (its bounding box) [px]."""
    rows = np.flatnonzero(_robot_mask(img).sum(axis=1) >= 3)
    return int(rows[0]), int(rows[-1])


def _panel_gap(img: np.ndarray) -> int:
    """Blank rows between the GUI panel's title bar and its first content [px].

    The title bar ends at the panel's first grey rule (a row of light grey across the panel);
    the content starts at the first row below it with dark (text) pixels.
    """
    panel = img[:, PANEL_COLUMNS].min(axis=2)
    rule = [y for y in range(HEIGHT // 3) if np.mean((panel[y] > 200) & (panel[y] < 250)) > 0.9]
    assert rule, "no title bar rule found in the panel"
    below = np.flatnonzero((panel[rule[0] + 1 :] < 120).any(axis=1))
    return int(below[0])


@needs_browser
def test_the_browser_draws_the_jump(
    viewer: JumpViewer, pictures: dict[str, np.ndarray], saved: Path
) -> None:
    motion = motions_of(saved)["arm_swing"]
    assert motion.phase_at(0.3) == "shift" and motion.phase_at(1.95) == "flight"
    assert _listening_addresses(viewer.port) == {"127.0.0.1"}
    standing, flying = pictures["standing"], pictures["flying"]
    robot_0, red_0 = _pixels(standing)
    robot_1, red_1 = _pixels(flying)
    assert robot_0 > 2000 and robot_1 > 2000
    assert red_0 > 50 and red_1 == 0  # the floor pushes while standing, not in the flight
    assert (np.abs(standing - flying).sum(axis=2) > 30).sum() > 5000
    top_0, _ = _robot_rows(standing)
    top_1, _ = _robot_rows(flying)
    assert top_1 < top_0 - 20  # the robot is higher in the flight


@needs_browser
@pytest.mark.parametrize("state", ["standing", "flying", "compact"])
def test_the_camera_frames_the_robot(pictures: dict[str, np.ndarray], state: str) -> None:
    """The robot's bounding box spans a good part of the picture's height, inside it.

    The camera is placed from the robot's standing height so that its height fills
    1 / FRAME_SPAN_PER_HEIGHT of the view (the head is beige, not counted); the compact robot
    is framed again when the robot menu switches to it.
    """
    top, bottom = _robot_rows(pictures[state])
    assert 0.4 * HEIGHT < bottom - top < 0.8 * HEIGHT
    assert top > 0 and bottom < HEIGHT - 1  # all of it in the picture


def test_the_camera_distance_follows_the_height() -> None:
    """Twice as tall a robot: the camera twice as far and its aim twice as high."""
    (p1, a1), (p2, a2) = camera_view(1.0), camera_view(2.0)
    assert np.allclose(p2 - a2, 2 * (p1 - a1)) and np.isclose(a2[2], 2 * a1[2])
    horizontal = float(np.linalg.norm((p1 - a1)[:2]))
    assert np.isclose(2 * horizontal * np.tan(CAMERA_FOV_RAD / 2), FRAME_SPAN_PER_HEIGHT)


@needs_browser
def test_a_plan_alone_shows_the_planned_robot(
    viewer: JumpViewer, pictures: dict[str, np.ndarray], planned: Path
) -> None:
    """A folder written by `jumpgen plan`: the plan's robot (solid), its forces and phases."""
    robot, red = _pixels(pictures["plan"])
    assert robot > 2000 and red > 50  # the planned floor forces, standing at 0.3 s
    motion = motions_of(planned)["arm_swing"]
    assert not motion.simulated and motion.t_sim is None
    assert motion.phase_at(0.3) == "shift" and motion.phase_at(1.95) == "flight"
    assert motion.duration_s == pytest.approx(float(motion.t_plan[-1]))
    assert motion.numbers[0].startswith("plan only: no simulation in this folder")
    plan = json.loads((planned / "plan.json").read_text())
    assert f"{plan['planned_jump_height_m']:.3f} m" in motion.numbers[1]
    # the planned forces are trajectory.csv's: the vertical ones carry the robot's weight
    weight = 9.81 * viewer.results[1].model.body_subtreemass[1]
    assert motion.plan_grf_n[0, :, 1].sum() == pytest.approx(weight, rel=0.02)


@needs_browser
def test_no_blank_gap_at_the_top_of_the_panel(pictures: dict[str, np.ndarray]) -> None:
    """Three folders (the robot menu): the panel's content starts right below its title bar."""
    for state in ("standing", "plan", "compact"):
        assert _panel_gap(pictures[state]) < 30, state


@needs_browser
def test_the_browser_is_gone_whatever_the_outcome(tmp_path: Path) -> None:
    """A failure inside the browser's block (as a timeout would be) still ends its processes."""
    browser = Browser(tmp_path)
    with pytest.raises(TimeoutError), browser:
        assert browser.proc is not None
        sid = browser.proc.pid
        assert len(session_members(sid)) > 1  # the script and the browser's own processes
        raise TimeoutError("a step of the test timed out")
    assert browser.leftover == [] and session_members(sid) == []


def test_bad_folder_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "mine").mkdir()
    assert main(["view", str(tmp_path / "mine"), "--port", "0"]) == 2
    err = capsys.readouterr().err
    assert "not a jumpgen results folder" in err and len(err.splitlines()) == 1


def test_two_folders_two_robots(viewer: JumpViewer) -> None:
    """The robot menu switches between folders: only the chosen robot's frames are shown."""
    names = [r.name for r in viewer.results]
    assert names[0].startswith("wathlete") and names[1].endswith("plan only)")
    assert names[2].startswith("compact")
    viewer.robot_choice.value = names[2]  # type: ignore[misc]
    assert viewer.key == "no_swing" and tuple(viewer.choice.options) == ("no_swing",)
    hidden = [
        f.visible for r in viewer.results[:2] for fr in r.frames.values() for f in fr.values()
    ]
    shown = [f.visible for f in viewer.results[2].frames["sim"].values()]
    assert not any(hidden) and all(shown)
    assert set(viewer.results[1].frames) == {"plan"}  # a plan alone: no simulated robot
    with pytest.raises(ResultsError, match="no results 'atlas'"):
        viewer.show_robot("atlas")


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        ({"start_s": -5.0}, "allowed 0 to 2.361 s"),
        ({"start_s": float("nan")}, "allowed 0 to"),
        ({"port": 70000}, "allowed 0 (any free one) to 65535"),
        ({"host": ""}, "empty"),
        ({"scenario": "no_swing"}, "it holds arm-swing"),
    ],
)
def test_settings_are_checked_before_the_server_starts(
    planned: Path, kwargs: dict[str, Any], needle: str
) -> None:
    with pytest.raises(ViewerError, match=re.escape(needle)):
        JumpViewer(planned, **{"port": 0, **kwargs})
