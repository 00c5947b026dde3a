"""Shared matplotlib helpers: Agg figures without pyplot state, phase shading, saving."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from jumpgen.report.load import PhaseSpan, Results, ScenarioData
from jumpgen.report.palette import (
    phase_colour,
    phase_label,
    scenario_colour,
    scenario_label,
)

DPI = 100
FONT_SIZE = 9
MARGIN_LEFT_IN, MARGIN_RIGHT_IN = 0.75, 0.15
MARGIN_TOP_IN = 0.6
AXIS_LABEL_IN, LEGEND_ROW_IN = 0.6, 0.27
HSPACE_IN = 0.45
LEGEND_COLUMNS = 6


def _hspace(height_in: float, nrows: int, bottom_in: float) -> float:
    """Gap between rows as a fraction of the axes height, for a gap of `HSPACE_IN`."""
    avail = height_in - MARGIN_TOP_IN - bottom_in
    axes_in = max((avail - (nrows - 1) * HSPACE_IN) / nrows, 0.1)
    return HSPACE_IN / axes_in


def new_figure(
    nrows: int,
    ncols: int,
    width_in: float,
    height_in: float,
    sharex: bool = True,
    legend_rows: int = 2,
) -> tuple[Figure, list[Axes]]:
    """Return a figure (not registered with pyplot) and its axes, flattened row by row.

    Margins are fixed in inches (the title on top, x labels and a two-row legend at the
    bottom); a layout engine would double the drawing time.

    Args:
        nrows: Rows of axes.
        ncols: Columns of axes.
        width_in: Figure width [in].
        height_in: Figure height [in].
        sharex: Share the x axis between all axes.
        legend_rows: Rows of the figure legend below the axes (room is kept for them).
    """
    fig = Figure(figsize=(width_in, height_in), dpi=DPI)
    bottom_in = AXIS_LABEL_IN + LEGEND_ROW_IN * legend_rows
    margins = {
        "left": MARGIN_LEFT_IN / width_in,
        "right": 1.0 - MARGIN_RIGHT_IN / width_in,
        "top": 1.0 - MARGIN_TOP_IN / height_in,
        "bottom": bottom_in / height_in,
        "hspace": _hspace(height_in, nrows, bottom_in),
        "wspace": 0.3,
    }
    grid = fig.subplots(nrows, ncols, sharex=sharex, squeeze=False, gridspec_kw=margins)
    axes = [ax for row in grid for ax in row]
    for ax in axes:
        ax.tick_params(labelsize=FONT_SIZE - 1)
        ax.grid(True, alpha=0.3, linewidth=0.5)
    return fig, axes


def shade_phases(ax: Axes, spans: Sequence[PhaseSpan]) -> None:
    """Shade the phases (e.g. sinking, push-off, tiptoe, flight) of one scenario.

    Args:
        ax: Axes with time [s] on x.
        spans: The phases of the scenario.
    """
    for span in spans:
        ax.axvspan(
            span.start_s,
            span.end_s,
            color=phase_colour(span.phase),
            alpha=0.6,
            linewidth=0,
            zorder=0,
        )


def all_spans(res: Results) -> list[PhaseSpan]:
    """Return the phase spans of every scenario of the results."""
    return [span for s in res.scenarios.values() for span in s.phase_spans]


def phase_handles(spans: Iterable[PhaseSpan] = ()) -> list[Patch]:
    """Legend entries of the phase shading: every phase of ``spans``, earliest first."""
    first: dict[str, float] = {}
    for s in spans:
        first[s.phase] = min(first.get(s.phase, s.start_s), s.start_s)
    return [
        Patch(color=phase_colour(p), alpha=0.6, label=phase_label(p))
        for p in sorted(first, key=first.__getitem__)
    ]


TOUCHDOWN_LINE: dict[str, Any] = {"linestyle": (0, (6, 2)), "linewidth": 1.0}
"""The measured touchdown's vertical line (in the scenario's colour)."""
STILL_LINE: dict[str, Any] = {"linestyle": "-", "linewidth": 2.0, "alpha": 0.5}
"""Where the standstill of a landed run starts."""
STOP_LINE: dict[str, Any] = {"color": "#d62728", "linestyle": (0, (1, 1)), "linewidth": 1.6}
"""Where a run that did not land stopped (fell, bounced, unsettled: its status's time)."""


def mark_landing(ax: Axes, s: ScenarioData) -> None:
    """Mark a scenario's simulated landing: the touchdown, the standstill or the stop.

    Nothing without a simulated landing (`ScenarioData.landing`).
    """
    events = s.landing
    if events is None:
        return
    colour = scenario_colour(s.key)
    ax.axvline(events.touchdown_s, color=colour, **TOUCHDOWN_LINE)
    if events.still_s is not None:
        ax.axvline(events.still_s, color=colour, **STILL_LINE)
    else:
        ax.axvline(events.end_s, **STOP_LINE)


def landing_handles(res: Results) -> list[Line2D]:
    """Legend entries of `mark_landing`'s lines that the results draw (none without)."""
    events = [s.landing for s in res.scenarios.values() if s.landing is not None]
    if not events:
        return []
    handles = [Line2D([], [], color="black", label="touchdown", **TOUCHDOWN_LINE)]
    if any(e.still_s is not None for e in events):
        handles.append(Line2D([], [], color="black", label="standing still", **STILL_LINE))
    stops = sorted({e.status for e in events if e.still_s is None})
    if stops:
        handles.append(Line2D([], [], label=" / ".join(stops), **STOP_LINE))
    return handles


def scenario_handles(keys: list[str], planned: bool = True) -> list[Line2D]:
    """Legend entries: one colour per scenario, plus the planned-dashed / simulated-solid key."""
    handles = [Line2D([], [], color=scenario_colour(k), label=scenario_label(k)) for k in keys]
    if planned:
        handles += [
            Line2D([], [], color="black", label="simulated"),
            Line2D([], [], color="black", linestyle="--", label="planned"),
        ]
    return handles


def figure_legend(fig: Figure, handles: list, ncol: int | None = None) -> None:
    """Put one legend for the whole figure below the axes."""
    fig.legend(
        handles=handles,
        loc="lower center",
        bbox_to_anchor=(0.5, 0.0),
        ncol=ncol or min(len(handles), LEGEND_COLUMNS),
        fontsize=FONT_SIZE,
        frameon=False,
    )


def lacking_role_panel(ax: Axes, label: str) -> None:
    """The panel of a pitch role the robot lacks: says so instead of drawing a zero line."""
    ax.text(
        0.5,
        0.5,
        f"this robot has no {label.lower()} pitch joint",
        transform=ax.transAxes,
        ha="center",
        va="center",
        fontsize=FONT_SIZE,
    )
    ax.set_title(label, fontsize=FONT_SIZE + 1)
    ax.set_xticks([])
    ax.set_yticks([])


def save(fig: Figure, path: Path) -> Path:
    """Write a figure as PNG and return the path."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    return path
