"""Write tables.md, figures, frames and report.html of a results folder."""

from __future__ import annotations

import logging
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import mujoco

from jumpgen.errors import ResultsError, RobotSpecError
from jumpgen.report.animation import (
    animation_frames,
    filmstrip,
    landing_filmstrip,
    scenario_frames,
    write_gif,
    write_mp4,
)
from jumpgen.report.figures import write_figures
from jumpgen.report.frames import open_renderer
from jumpgen.report.html import Media, methods_report_html, report_html
from jumpgen.report.load import Results, load_methods_summary, load_results, load_summary
from jumpgen.report.methods import method_folders
from jumpgen.report.palette import scenario_label
from jumpgen.report.paper_tables import (
    MethodRuns,
    methods_report_tables,
    render_methods_tables,
    render_tables,
    report_tables,
    scenario_metrics,
)
from jumpgen.report.verdict import read_plans
from jumpgen.robot import robot_from_spec

logger = logging.getLogger(__name__)

Progress = Callable[[str], None]
FRAME_WIDTH_PX = 300
FRAME_HEIGHT_PX = 360
"""Portrait frames: the standing robot fills the height; fewer pixels render faster."""


def method_runs(folder: Path, top: Mapping[str, Any]) -> MethodRuns:
    """Method -> (its folder's summary.json, its plans) of a two-method folder.

    Raises:
        ResultsError: A method's folder is missing or malformed.
    """
    runs = {}
    for method, sub in method_folders(folder, top).items():
        summary = load_summary(sub, writable=False)
        runs[method] = (summary, read_plans(sub, list(scenario_metrics(summary))))
    return runs


def _into(into: Path | None, method_dir: Path) -> Path | None:
    if into is None:
        return None
    out = Path(into) / method_dir.name
    out.mkdir(parents=True, exist_ok=True)
    return out


def write_tables(folder: Path, into: Path | None = None) -> Path:
    """Read ``folder/summary.json`` and write ``tables.md`` (into `into`, default `folder`).

    A two-method folder: each method's folder gets its own tables.md, the top one the
    methods side by side (`render_methods_tables`) and then each method's tables.

    Raises:
        ResultsError: The folder or summary.json is missing or malformed.
    """
    folder = Path(folder)
    path = Path(into or folder) / "tables.md"
    top = load_methods_summary(folder)
    if top is not None:
        for sub in method_folders(folder, top).values():
            write_tables(sub, _into(into, sub))
        robot = str(_mapping(top.get("robot")).get("name", "robot"))
        path.write_text(render_methods_tables(robot, method_runs(folder, top)), "utf-8")
        logger.info("wrote %s", path)
        return path
    summary = load_summary(folder)
    plans = read_plans(folder, list(scenario_metrics(summary)))
    path.write_text(render_tables(summary, plans), encoding="utf-8")
    logger.info("wrote %s", path)
    return path


def _model(res: Results) -> mujoco.MjModel:
    try:
        return robot_from_spec(res.spec).mj_model
    except RobotSpecError as exc:
        raise ResultsError(f"results folder {res.folder}: robot model: {exc}") from None


def _notify(progress: Progress | None, message: str) -> None:
    logger.info(message)
    if progress is not None:
        progress(message)


def write_frames(
    res: Results, model: mujoco.MjModel, out_dir: Path, progress: Progress | None = None
) -> list[Media]:
    """Write each scenario's filmstrip PNG, animated GIF and MP4 (the GIF its fallback).

    Returns:
        The written files with captions, in report order.
    """
    out_dir.mkdir(parents=True, exist_ok=True)
    media = []
    with open_renderer(model, FRAME_WIDTH_PX, FRAME_HEIGHT_PX) as renderer:
        for key in res.scenarios:
            _notify(progress, f"frames {key}")
            sf = scenario_frames(res, model, key)
            label = scenario_label(key)
            strip = filmstrip(sf, renderer, out_dir / f"{key}_strip.png")
            media.append(Media(strip, f"{label}: frame by frame (paper Fig. 8).", wide=True))
            landing = landing_filmstrip(sf, renderer, out_dir / f"{key}_landing_strip.png")
            if landing is not None:
                caption = f"{label}: the simulated landing (touchdown, lowest point, standing)."
                media.append(Media(landing, caption, wide=True))
            frames = animation_frames(sf, renderer)
            gif = write_gif(frames, out_dir / f"{key}.gif")
            mp4 = write_mp4(frames, out_dir / f"{key}.mp4")
            if mp4 is None:
                media.append(Media(gif, f"{label}: animation."))
            else:
                media.append(Media(mp4, f"{label}: animation.", fallback=gif))
    return media


def write_report(folder: Path, progress: Progress | None = None, into: Path | None = None) -> Path:
    """Draw the whole report of a results folder from its saved files only.

    Writes ``tables.md``, ``figures/*.png``, ``frames/*`` and ``report.html``.

    Args:
        folder: Folder written by ``jumpgen reproduce`` or ``jumpgen run``.
        progress: Called with a short message at each step (e.g. the CLI's status line).
        into: Where the files are written (default `folder`; ``jumpgen report`` writes into
            a stage that then replaces them, `jumpgen.results.staged_files`).

    Returns:
        The path of ``report.html``.

    Raises:
        ResultsError: A file is missing or malformed (the message names it).
    """
    folder = Path(folder)
    top = load_methods_summary(folder)
    if top is not None:
        return _write_methods_report(folder, top, progress, into)
    _notify(progress, f"reading {folder}")
    res = load_results(folder)
    out = Path(into or folder)
    write_tables(folder, out)
    model = _model(res)
    figures: list[Media] = []
    frames: list[Media] = []
    if res.scenarios:
        figures = [
            Media(f.path, f.caption) for f in write_figures(res, model, out / "figures", progress)
        ]
        frames = write_frames(res, model, out / "frames", progress)
    notes = [
        f"{scenario_label(key)} is not drawn: its simulation recorded nothing ({why})."
        for key, why in res.unrecorded.items()
    ]
    _notify(progress, "writing report.html")
    path = out / "report.html"
    plans = read_plans(folder, list(scenario_metrics(res.summary)))
    page = report_html(
        res.summary, report_tables(res.summary, plans), figures, frames, notes, plans
    )
    path.write_text(page, encoding="utf-8")
    logger.info("wrote %s", path)
    return path


def _mapping(x: Any) -> Mapping[str, Any]:
    return x if isinstance(x, Mapping) else {}


def _write_methods_report(
    folder: Path, top: Mapping[str, Any], progress: Progress | None, into: Path | None
) -> Path:
    """Each method's report in its folder; the top report.html and tables.md side by side."""
    subs = method_folders(folder, top)
    for sub in subs.values():
        write_report(sub, progress, _into(into, sub))
    out = Path(into or folder)
    write_tables(folder, into)
    runs = method_runs(folder, top)
    _notify(progress, "writing report.html")
    links = {method: f"{sub.name}/report.html" for method, sub in subs.items()}
    tables = methods_report_tables(runs)
    path = out / "report.html"
    path.write_text(methods_report_html(top, runs, tables, links), encoding="utf-8")
    logger.info("wrote %s", path)
    return path
