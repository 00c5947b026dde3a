"""The whole report of a synthetic results folder: files, images, HTML, frames, tables."""

from __future__ import annotations

import base64
import io
import json
from html.parser import HTMLParser
from pathlib import Path

import imageio_ffmpeg
import mujoco
import numpy as np
import pytest
from PIL import Image

from jumpgen.report import render_tables, write_report
from jumpgen.report.animation import scenario_frames
from jumpgen.report.frames import open_renderer, render_pose
from jumpgen.report.load import load_results
from jumpgen.robot import Robot
from report.conftest import DrawnReport
from report.synthetic import write_results

EXPECTED_FIGURES = {
    "joints_no_swing",
    "joints_add_swing",
    "joints_arm_swing",
    "joints_arm_swing_vs_no_swing",
    "joints_arm_swing_vs_add_swing",
    "com",
    "angular_momentum",
    "foot_pitch",
    "grf_zmp",
    "power",
    "summary_bars",
}


class _Images(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.srcs: list[str | None] = []
        self.videos: list[str | None] = []
        self.tables = 0

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if tag == "img":
            self.srcs.append(dict(attrs).get("src"))
        if tag == "source":
            self.videos.append(dict(attrs).get("src"))
        if tag == "table":
            self.tables += 1


def _open_image(data: bytes) -> Image.Image:
    img = Image.open(io.BytesIO(data))
    img.load()
    return img


@pytest.mark.slow  # draws the whole report once (the `drawn` fixture, ~10 s)
def test_files_exist_and_are_images(drawn: DrawnReport) -> None:
    figures = {p.stem for p in (drawn.folder / "figures").glob("*.png")}
    assert figures == EXPECTED_FIGURES
    images = [*(drawn.folder / "figures").iterdir(), *(drawn.folder / "frames").glob("*.[pg]*")]
    for path in images:
        img = _open_image(path.read_bytes())
        assert img.width > 100 and img.height > 100, path
    for key in ("no_swing", "add_swing", "arm_swing"):
        gif = Image.open(drawn.folder / "frames" / f"{key}.gif")
        assert gif.n_frames >= 30
        assert (drawn.folder / "frames" / f"{key}_strip.png").is_file()
        # the MP4 beside it (imageio-ffmpeg's ffmpeg reads it back): the GIF's frames, in order
        n_frames, _ = imageio_ffmpeg.count_frames_and_secs(drawn.folder / "frames" / f"{key}.mp4")
        assert n_frames == gif.n_frames


@pytest.mark.slow
def test_html_embeds_every_image(drawn: DrawnReport) -> None:
    page = drawn.html.read_text()
    parser = _Images()
    parser.feed(page)
    n_files = len(list((drawn.folder / "figures").iterdir()))
    n_files += len([p for p in (drawn.folder / "frames").iterdir() if p.suffix != ".mp4"])
    assert len(parser.srcs) == n_files
    assert parser.tables == 2
    assert len(parser.videos) == 3  # each scenario's MP4, its GIF inside as the fallback
    assert all(v and v.startswith("data:video/mp4;base64,") for v in parser.videos)
    for src in parser.srcs:
        assert src and src.startswith("data:image/")
        _open_image(base64.b64decode(src.split(",", 1)[1]))
    assert "Software versions" in page and "stiffness_n_per_m" in page


@pytest.mark.slow
def test_tables_match_render_tables(drawn: DrawnReport) -> None:
    summary = json.loads((drawn.folder / "summary.json").read_text())
    assert (drawn.folder / "tables.md").read_text() == render_tables(summary)


@pytest.mark.slow
def test_progress_names_every_step_in_order(drawn: DrawnReport) -> None:
    msgs = drawn.progress
    assert msgs[0] == f"reading {drawn.folder}" and msgs[-1] == "writing report.html"
    figures = [m.removeprefix("figure ") for m in msgs if m.startswith("figure ")]
    assert set(figures) == EXPECTED_FIGURES
    frames = [m for m in msgs if m.startswith("frames ")]
    assert frames == ["frames no_swing", "frames add_swing", "frames arm_swing"]
    assert msgs.index(frames[0]) > max(msgs.index(f"figure {f}") for f in figures)


def _top_row(img: np.ndarray, background: np.ndarray) -> int:
    mask = np.abs(img.astype(int) - background.astype(int)).max(axis=2) > 30
    rows = np.flatnonzero(mask.any(axis=1))
    assert rows.size > 0, "frame is blank"
    return int(rows[0])


def test_apex_frame_higher_than_standing(results_dir: Path) -> None:
    res = load_results(results_dir)
    model = mujoco.MjModel.from_xml_path(str(res.spec.mjcf_path))
    sf = scenario_frames(res, model, "arm_swing")
    apex = sf.s.apex_index()
    assert apex is not None
    data = mujoco.MjData(model)
    with open_renderer(model, 480, 360) as renderer:
        stand = sf.render(renderer, data, 0)
        top = sf.render(renderer, data, apex)
        hidden = sf.qpos[0].copy()
        hidden[2] = -20.0
        empty = render_pose(renderer, data, hidden, sf.view)
    robot_pixels = (np.abs(stand.astype(int) - empty.astype(int)).max(axis=2) > 30).sum()
    assert robot_pixels > 2000
    assert _top_row(top, empty) < _top_row(stand, empty) - 5


def test_single_scenario_folder(robot: Robot, tmp_path: Path) -> None:
    folder = write_results(robot, tmp_path / "run", scenarios=("arm_swing",))
    html = write_report(folder)
    assert html.is_file()
    assert {p.stem for p in (folder / "figures").glob("*.png")} == {
        "joints_arm_swing",
        "com",
        "angular_momentum",
        "foot_pitch",
        "grf_zmp",
        "power",
        "summary_bars",
    }
    assert "| Measure | Arm Swing |" in (folder / "tables.md").read_text()
