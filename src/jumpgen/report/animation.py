"""Filmstrips (paper Fig. 8) and animated GIFs of each scenario, drawn from sim.csv."""

from __future__ import annotations

import logging
import shutil
import subprocess
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
from PIL import Image, ImageDraw, ImageFont

from jumpgen.report.frames import (
    CameraView,
    contact_forces,
    render_pose,
    side_view,
)
from jumpgen.report.kinematics import qpos_rows
from jumpgen.report.load import Results, ScenarioData
from jumpgen.report.palette import phase_label, scenario_label
from jumpgen.robot import foot_model
from jumpgen.vocabulary import Phase

logger = logging.getLogger(__name__)

GIF_FPS = 20
GIF_FRAMES = 60
GIF_COLOURS = 128
STRIP_CROP_PX = 300
LABEL_PX = 16


@dataclass(frozen=True)
class KeyFrame:
    """A filmstrip frame: what happens and the sim.csv row."""

    label: str
    row: int


def _row_at(t: np.ndarray, time_s: float) -> int:
    return int(np.argmin(np.abs(t - time_s)))


def key_frames(s: ScenarioData) -> list[KeyFrame]:
    """Return 6-10 instants of a scenario: start, lowest, tiptoe, take-off, apex, between.

    The run's end closes the strip, except after a simulated landing: its own strip shows
    it (`landing_key_frames`).
    """
    t, com_z = s.sim["t"], s.sim["com_z"]
    pt = s.phase_times
    t0 = max(s.jump_start_s, float(t[0]))
    t_flight = pt.get(Phase.FLIGHT, pt["end"])
    t_tiptoe = pt.get(Phase.TIPTOE, t_flight)
    ground = t < t_flight
    lowest = float(t[ground][np.argmin(com_z[ground])]) if ground.any() else t0
    events = [
        ("start", float(t[0])),
        ("sinking start", t0),
        (phase_label(Phase.SINKING), 0.5 * (t0 + lowest)),
        ("lowest", lowest),
        (phase_label(Phase.TIPTOE), t_tiptoe),
        ("push", 0.5 * (t_tiptoe + t_flight)),
        ("take-off", t_flight),
    ]
    apex = s.apex_index()
    if apex is not None:
        events += [("rising", 0.5 * (t_flight + float(t[apex]))), ("apex", float(t[apex]))]
    if s.landing is None:
        events.append(("end", float(t[-1])))
    return _unique_frames(t, events)


def _unique_frames(t: np.ndarray, events: Sequence[tuple[str, float]]) -> list[KeyFrame]:
    """The rows of the events' times, each row once (the first event's label)."""
    frames: list[KeyFrame] = []
    for label, time in events:
        row = _row_at(t, time)
        if all(f.row != row for f in frames):
            frames.append(KeyFrame(label, row))
    return frames


def landing_key_frames(s: ScenarioData) -> list[KeyFrame]:
    """The instants of a simulated landing (none without one).

    The touchdown, the lowest COM after it, then where the robot stands still and the
    run's end (landed), or the run's end with its status (fell, bounced, unsettled).
    """
    events = s.landing
    if events is None:
        return []
    t, com_z = s.sim["t"], s.sim["com_z"]
    after = t >= events.touchdown_s
    lowest = float(t[after][np.argmin(com_z[after])]) if after.any() else events.touchdown_s
    marks = [("touchdown", events.touchdown_s), ("lowest", lowest)]
    if events.still_s is not None:
        marks += [("standing still", events.still_s), (events.status, events.end_s)]
    else:
        marks.append((events.status, events.end_s))
    return _unique_frames(t, marks)


def _font(size: int) -> ImageFont.FreeTypeFont | ImageFont.ImageFont:
    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1
        return ImageFont.load_default()


def stamp(image: np.ndarray, lines: Sequence[str]) -> Image.Image:
    """Return the frame as a PIL image with text lines in the top-left corner."""
    img = Image.fromarray(image)
    draw = ImageDraw.Draw(img)
    font = _font(LABEL_PX)
    for i, line in enumerate(lines):
        xy = (6, 4 + i * (LABEL_PX + 3))
        draw.text(xy, line, fill=(255, 255, 255), font=font, stroke_width=2, stroke_fill=(0, 0, 0))
    return img


def _crop_centre(img: Image.Image, width: int) -> Image.Image:
    left = max(0, (img.width - width) // 2)
    return img.crop((left, 0, min(img.width, left + width), img.height))


@dataclass(frozen=True)
class ScenarioFrames:
    """Renders poses of one scenario with a fixed camera.

    Attributes:
        s: The scenario.
        qpos: (n, nq) qpos of every sim.csv row.
        view: The camera.
        sites: Contact-sphere sites (GRF arrows).
        radius_m: Contact sphere radius [m].
    """

    s: ScenarioData
    qpos: np.ndarray
    view: CameraView
    sites: tuple[str, ...]
    radius_m: float

    def render(self, renderer: mujoco.Renderer, data: mujoco.MjData, row: int) -> np.ndarray:
        """Render one sim.csv row with its GRF arrows."""
        forces = contact_forces(self.s.sim, row, self.sites)
        return render_pose(renderer, data, self.qpos[row], self.view, forces, self.radius_m)

    def time(self, row: int) -> float:
        """Motion time of a row [s]."""
        return float(self.s.sim["t"][row])


def scenario_frames(res: Results, model: mujoco.MjModel, key: str) -> ScenarioFrames:
    """Prepare the rendering of one scenario."""
    s = res.scenarios[key]
    sites = tuple(n for pair in res.spec.sites.values() for n in (pair.left, pair.right))
    return ScenarioFrames(
        s,
        qpos_rows(model, s.sim),
        side_view(s.sim["base_x"]),
        sites,
        foot_model(res.spec, model).radius_m,
    )


def filmstrip(sf: ScenarioFrames, renderer: mujoco.Renderer, path: Path) -> Path:
    """Write the filmstrip PNG of a scenario: the key frames side by side, labelled."""
    return _strip(sf, renderer, key_frames(sf.s), path, scenario_label(sf.s.key))


def landing_filmstrip(sf: ScenarioFrames, renderer: mujoco.Renderer, path: Path) -> Path | None:
    """Write the filmstrip PNG of a scenario's simulated landing (None without one).

    `landing_key_frames` (3-4 renders), with the same renderer and camera as the jump's.
    """
    frames = landing_key_frames(sf.s)
    if not frames:
        return None
    return _strip(sf, renderer, frames, path, f"{scenario_label(sf.s.key)}: landing")


def _strip(
    sf: ScenarioFrames,
    renderer: mujoco.Renderer,
    frames: Sequence[KeyFrame],
    path: Path,
    title: str,
) -> Path:
    """Write key frames side by side, labelled (the first with `title`)."""
    data = mujoco.MjData(renderer.model)
    tiles = []
    for i, kf in enumerate(frames):
        lines = [kf.label, f"t = {sf.time(kf.row):.3f} s"]
        if i == 0:
            lines.insert(0, title)
        tile = _crop_centre(Image.fromarray(sf.render(renderer, data, kf.row)), STRIP_CROP_PX)
        tiles.append(stamp(np.asarray(tile), lines))
    strip = Image.new("RGB", (sum(t.width for t in tiles), tiles[0].height), "white")
    x = 0
    for tile in tiles:
        strip.paste(tile, (x, 0))
        x += tile.width
    strip.save(path)
    return path


def gif_rows(sf: ScenarioFrames, n_frames: int = GIF_FRAMES) -> np.ndarray:
    """Return the sim.csv rows of the animation frames, evenly spaced in time."""
    t = sf.s.sim["t"]
    times = np.linspace(float(t[0]), float(t[-1]), min(n_frames, len(t)))
    return np.array([_row_at(t, x) for x in times])


def animation_frames(sf: ScenarioFrames, renderer: mujoco.Renderer) -> list[Image.Image]:
    """Render the stamped frames of the animation (slow motion factor stamped).

    `GIF_FRAMES` frames over the whole recording (with a simulated landing to its end: a
    landing run of 4 s plays 1.3x faster than real time, where a jump alone of 2.4 s plays
    1.2x slower).
    """
    data = mujoco.MjData(renderer.model)
    rows = gif_rows(sf)
    duration = float(sf.s.sim["t"][-1] - sf.s.sim["t"][0])
    slow = len(rows) / GIF_FPS / duration if duration > 0 else 1.0
    pace = f"{slow:.1f}x slower" if slow >= 1.0 else f"{1.0 / slow:.1f}x faster"
    label = f"{scenario_label(sf.s.key)}  ({pace})"
    return [stamp(sf.render(renderer, data, r), [label, f"t = {sf.time(r):.3f} s"]) for r in rows]


def shared_palette(frames: Sequence[Image.Image], samples: int = 4) -> Image.Image:
    """Return one palette image for all frames, from a few frames side by side."""
    picks = [frames[i] for i in np.linspace(0, len(frames) - 1, samples).astype(int)]
    w, h = picks[0].size
    sheet = Image.new("RGB", (w * len(picks), h))
    for k, img in enumerate(picks):
        sheet.paste(img, (k * w, 0))
    return sheet.quantize(colors=GIF_COLOURS, method=Image.Quantize.FASTOCTREE)


def write_gif(frames: Sequence[Image.Image], path: Path, fps: int = GIF_FPS) -> Path:
    """Write frames as a looping animated GIF (one shared palette, no dithering: fast)."""
    palette = shared_palette(frames)
    indexed = [f.quantize(palette=palette, dither=Image.Dither.NONE) for f in frames]
    indexed[0].save(
        path,
        save_all=True,
        append_images=indexed[1:],
        duration=round(1000 / fps),
        loop=0,
        optimize=False,
    )
    return path


def ffmpeg_executable() -> str | None:
    """The ffmpeg to run: the PATH's, else imageio-ffmpeg's bundled binary, else None."""
    found = shutil.which("ffmpeg")
    if found is not None:
        return found
    try:
        import imageio_ffmpeg
    except ImportError:
        return None
    try:
        return str(imageio_ffmpeg.get_ffmpeg_exe())
    except RuntimeError:
        return None


def write_mp4(frames: Sequence[Image.Image], path: Path, fps: int = GIF_FPS) -> Path | None:
    """Write frames as an H.264 MP4; None when no ffmpeg can be found (then the GIF only).

    The ``ffmpeg`` on the PATH, else the one the ``imageio-ffmpeg`` wheel ships.
    """
    ffmpeg = ffmpeg_executable()
    if ffmpeg is None:
        logger.warning("no ffmpeg found (pip install imageio-ffmpeg): %s not written", path.name)
        return None
    w, h = frames[0].size
    cmd = [
        ffmpeg,
        "-y",
        "-loglevel",
        "error",
        "-f",
        "rawvideo",
        "-pix_fmt",
        "rgb24",
        "-s",
        f"{w}x{h}",
        "-r",
        str(fps),
        "-i",
        "-",
        "-pix_fmt",
        "yuv420p",
        "-vf",
        "pad=ceil(iw/2)*2:ceil(ih/2)*2",
        str(path),
    ]
    raw = b"".join(f.convert("RGB").tobytes() for f in frames)
    done = subprocess.run(cmd, input=raw, check=False, capture_output=True)
    if done.returncode != 0:
        logger.warning("ffmpeg failed on %s: %s", path.name, done.stderr.decode()[-200:])
        return None
    return path
