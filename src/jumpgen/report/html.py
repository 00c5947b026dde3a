"""The self-contained report page: tables, figures, filmstrips and animations embedded."""

from __future__ import annotations

import base64
import html
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from jumpgen.report.durations import format_duration
from jumpgen.report.methods import method_label, summary_method
from jumpgen.report.palette import scenario_label
from jumpgen.report.paper_tables import MethodRuns, Table
from jumpgen.report.verdict import summary_verdicts
from jumpgen.results import number_or_none

MIME = {".png": "image/png", ".gif": "image/gif", ".mp4": "video/mp4"}
STYLE = """
body { font-family: sans-serif; max-width: 1200px; margin: 1em auto; padding: 0 1em;
       color: #222; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: right; }
th:first-child, td:first-child { text-align: left; }
th { background: #eee; }
figure { margin: 1em 0; }
figure img, figure video { max-width: 100%; border: 1px solid #ddd; }
figure.wide { overflow-x: auto; }
figure.wide img { max-width: none; }
figcaption { font-size: 0.9em; color: #555; }
pre { background: #f6f6f6; padding: 0.6em; overflow-x: auto; font-size: 0.85em; }
.verdict li { margin: 0.3em 0; }
.broken { color: #a00; }
"""


@dataclass(frozen=True)
class Media:
    """An image or video file shown in the report, with its caption.

    Attributes:
        path: The file.
        caption: What it shows.
        wide: Shown at its natural size in a horizontally scrolling box (filmstrips).
        fallback: For a video, the image shown where the browser cannot play it (the GIF).
    """

    path: Path
    caption: str
    wide: bool = False
    fallback: Path | None = None


def data_uri(path: Path) -> str:
    """Return the file as a base64 data URI (PNG, GIF or MP4)."""
    mime = MIME.get(path.suffix.lower(), "application/octet-stream")
    return f"data:{mime};base64,{base64.b64encode(path.read_bytes()).decode('ascii')}"


def _cell(text: str) -> str:
    """A cell's text, escaped; its newlines become line breaks."""
    return "<br>".join(html.escape(line) for line in text.split("\n"))


def table_html(table: Table) -> str:
    """Return one table (same cells as its markdown) with its heading and notes."""
    head = "".join(f"<th>{html.escape(h)}</th>" for h in table.headers)
    body = "".join(
        "<tr>" + "".join(f"<td>{_cell(c)}</td>" for c in row) + "</tr>" for row in table.rows
    )
    notes = "".join(f"<li>{html.escape(n)}</li>" for n in table.notes)
    return (
        f"<h2>{html.escape(table.title)}</h2>\n<table><thead><tr>{head}</tr></thead>"
        f"<tbody>{body}</tbody></table>\n" + (f"<ul>{notes}</ul>\n" if notes else "")
    )


def media_html(item: Media) -> str:
    """Return a <figure> embedding one image or video."""
    src = data_uri(item.path)
    alt = html.escape(item.caption, quote=True)
    if item.path.suffix.lower() == ".mp4":
        # a browser that cannot play the video shows the element's content: the GIF
        inner = (
            "" if item.fallback is None else f'<img src="{data_uri(item.fallback)}" alt="{alt}">'
        )
        body = (
            f"<video controls loop autoplay muted playsinline>"
            f'<source src="{src}" type="video/mp4">{inner}</video>'
        )
    else:
        body = f'<img src="{src}" alt="{alt}">'
    css = ' class="wide"' if item.wide else ""
    return (
        f"<figure{css}>{body}<figcaption>{html.escape(item.caption)} "
        f"({html.escape(item.path.name)})</figcaption></figure>\n"
    )


def _json_block(title: str, data: Any) -> str:
    text = json.dumps(data, indent=2, sort_keys=True, default=str)
    return f"<h2>{html.escape(title)}</h2>\n<pre>{html.escape(text)}</pre>\n"


def _header(summary: Mapping[str, Any]) -> str:
    value = summary.get("robot")
    robot: Mapping[str, Any] = value if isinstance(value, Mapping) else {}
    facts = [
        f"robot {robot.get('name', '?')}",
        f"mass {robot.get('mass_kg', '?')} kg",
        f"{robot.get('dof', '?')} DOF",
        f"knee power target {summary.get('knee_power_target_w', '?')} W",
        f"experiment wall time {format_duration(experiment_time_s(summary))}",
    ]
    return (
        "<h1>jumpgen report</h1>\n<p>Whole-body vertical jumping with arm swing, recoil "
        f"sinking and tiptoe: {html.escape(', '.join(map(str, facts)))}.</p>\n"
    )


def experiment_time_s(summary: Mapping[str, Any]) -> float | None:
    """The library's wall time of the experiment [s], None when not saved.

    ``experiment_wall_time_s`` (older folders: ``wall_time_s``).
    """
    for key in ("experiment_wall_time_s", "wall_time_s"):
        value = number_or_none(summary.get(key))
        if value is not None:
            return value
    return None


def _landing_reason(metrics: Any) -> str:
    """A simulated landing's status reason with its times, `` (touchdown at …)``; else empty."""
    if not isinstance(metrics, Mapping) or not isinstance(metrics.get("landing"), Mapping):
        return ""
    reason = metrics.get("status_reason")
    return f" ({html.escape(str(reason))})" if reason else ""


def verdict_html(
    summary: Mapping[str, Any],
    plans: Mapping[str, Mapping[str, Any]] | None = None,
    title: str = "",
) -> str:
    """The report's first section: each scenario's status with every limit it broke.

    Args:
        summary: ``summary.json`` of one method's folder.
        plans: Scenario key -> its ``plan.json``.
        title: The section's heading (default: ``What happened``, with the method).
    """
    title = title or f"What happened ({method_label(summary_method(summary))})"
    items = []
    scenarios = summary.get("scenarios")
    for key, v in summary_verdicts(summary, plans).items():
        limits = "".join(f'<li class="broken">{html.escape(t)}</li>' for t in v.limits)
        items.append(
            f"<li><b>{html.escape(scenario_label(key))}</b>: {html.escape(v.headline)}"
            + _landing_reason(scenarios.get(key) if isinstance(scenarios, Mapping) else None)
            + (f"<ul>{limits}</ul>" if limits else "")
            + "</li>"
        )
    head = f"<h2>{html.escape(title)}</h2>\n"
    return head + '<ul class="verdict">' + "".join(items) + "</ul>\n"


def report_html(
    summary: Mapping[str, Any],
    tables: Sequence[Table],
    figures: Sequence[Media],
    frames: Sequence[Media],
    notes: Sequence[str] = (),
    plans: Mapping[str, Mapping[str, Any]] | None = None,
) -> str:
    """Return the whole report page.

    Args:
        summary: ``summary.json`` (configuration and versions are shown).
        tables: Table I and Table II.
        figures: The plots, in order.
        frames: Filmstrips, animations and videos, in order.
        notes: Sentences shown above the figures (e.g. scenarios that could not be drawn).
        plans: Scenario key -> its ``plan.json`` (the verdict reads the plan's dynamics).
    """
    parts = [
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">',
        f"<title>jumpgen report</title><style>{STYLE}</style></head><body>\n",
        _header(summary),
        verdict_html(summary, plans),
        *(table_html(t) for t in tables),
        "<h2>Figures</h2>\n",
        *(f'<p class="note">{html.escape(n)}</p>\n' for n in notes),
        *(media_html(f) for f in figures),
        "<h2>Frames and animations (paper Fig. 8)</h2>\n",
        "<p>Red arrows: ground reaction force at each contact sphere (1 m per 500 N, "
        "clipped at 0.8 m).</p>\n",
        *(media_html(f) for f in frames),
        _json_block("Configuration", summary.get("config", {})),
        _json_block("Software versions", summary.get("versions", {})),
        "</body></html>\n",
    ]
    return "".join(parts)


def methods_report_html(
    top: Mapping[str, Any],
    runs: MethodRuns,
    tables: Sequence[Table],
    links: Mapping[str, str],
) -> str:
    """The report page of a two-method folder: each method's verdicts, the tables, links.

    Args:
        top: The top ``summary.json`` (``methods``).
        runs: Method -> (its summary, its plans).
        tables: The side-by-side table, then each method's Tables I and II.
        links: Method -> the relative path of its own report (figures and frames).
    """
    reports = "".join(
        f'<li><a href="{html.escape(href)}">{html.escape(method_label(m))}</a></li>'
        for m, href in links.items()
    )
    parts = [
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">',
        f"<title>jumpgen report</title><style>{STYLE}</style></head><body>\n",
        _header(top),
        *(
            verdict_html(summary, plans, f"What happened: {method_label(m)}")
            for m, (summary, plans) in runs.items()
        ),
        *(table_html(t) for t in tables),
        f"<h2>Figures and frames of each method</h2>\n<ul>{reports}</ul>\n",
        _json_block("Configuration", top.get("config", {})),
        _json_block("Software versions", top.get("versions", {})),
        "</body></html>\n",
    ]
    return "".join(parts)
