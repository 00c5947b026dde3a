"""Shared matplotlib helpers: Agg figures without pyplot state, phase shading, saving."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from jumpgen.report.palette import (
    PHASE_COLOURS,
    PHASE_LABELS,
    PHASES,
    scenario_colour,
    scenario_label,
)

DPI = 100
FONT_SIZE = 9


def new_figure(
    nrows: int, ncols: int, width_in: float, height_in: float, sharex: bool = True
) -> tuple[Figure, list[Axes]]:
    """Return a figure (not registered with pyplot) and its axes, flattened row by row."""
    fig = Figure(figsize=(width_in, height_in), dpi=DPI, layout="constrained")
    grid = fig.subplots(nrows, ncols, sharex=sharex, squeeze=False)
    axes = [ax for row in grid for ax in row]
    for ax in axes:
        ax.tick_params(labelsize=FONT_SIZE - 1)
        ax.grid(True, alpha=0.3, linewidth=0.5)
    return fig, axes


def shade_phases(ax: Axes, times: Mapping[str, float]) -> None:
    """Shade the sinking, push-off, tiptoe and flight phases of one scenario.

    Args:
        ax: Axes with time [s] on x.
        times: Phase start times (keys of `PHASES`) and ``end`` [s].
    """
    bounds = [times[p] for p in PHASES] + [times["end"]]
    for phase, lo, hi in zip(PHASES, bounds[:-1], bounds[1:], strict=True):
        if hi > lo:
            ax.axvspan(lo, hi, color=PHASE_COLOURS[phase], alpha=0.6, linewidth=0, zorder=0)


def phase_handles() -> list[Patch]:
    """Legend entries of the phase shading."""
    return [Patch(color=PHASE_COLOURS[p], alpha=0.6, label=PHASE_LABELS[p]) for p in PHASES]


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
        loc="outside lower center",
        ncol=ncol or len(handles),
        fontsize=FONT_SIZE,
        frameon=False,
    )


def save(fig: Figure, path: Path) -> Path:
    """Write a figure as PNG and return the path."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    return path
