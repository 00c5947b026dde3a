"""Joint power curves per role (peaks marked) and the per-scenario bar chart."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from jumpgen.report.load import Results, ScenarioData
from jumpgen.report.palette import ROLE_LABELS, scenario_colour, scenario_label
from jumpgen.report.plotting import FONT_SIZE, figure_legend, new_figure, scenario_handles
from jumpgen.report.tables import PAPER_PEAK_POWER_W


def role_power(res: Results, s: ScenarioData, role: str) -> np.ndarray:
    """Return |τ q̇| of a role, the larger of its two sides, per sim.csv row [W]."""
    pair = res.spec.roles[role]
    sides = [np.abs(s.sim[f"tau:{j}"] * s.sim[f"v:{j}"]) for j in (pair.left, pair.right)]
    return np.asarray(np.maximum(*sides))


def finite_or_none(x: Any) -> float | None:
    """Return ``x`` as a float if it is a finite number, else None."""
    if isinstance(x, bool) or not isinstance(x, int | float) or not math.isfinite(x):
        return None
    return float(x)


def _value(metrics: Mapping[str, Any], key: str, role: str) -> float | None:
    table = metrics.get(key)
    return finite_or_none(table.get(role) if isinstance(table, Mapping) else None)


def _mark_peak(ax: Axes, s: ScenarioData, power: np.ndarray, peak: float | None) -> None:
    if peak is None:
        return
    t = s.sim["t"]
    ground = t < (s.takeoff_s if s.takeoff_s is not None else np.inf)
    i = int(np.argmax(np.where(ground, power, -np.inf)))
    colour = scenario_colour(s.key)
    ax.plot([t[i]], [peak], "o", color=colour, markersize=5)
    ax.annotate(
        f"{peak:.0f} W",
        (t[i], peak),
        textcoords="offset points",
        xytext=(4, 3),
        fontsize=FONT_SIZE - 1,
        color=colour,
    )


def power_figure(res: Results) -> Figure:
    """|τ q̇| per pitch role for every scenario, with the summary's ground-phase peaks."""
    keys = list(res.scenarios)
    fig, axes = new_figure(2, 3, 10.0, 5.6)
    for ax, (role, label) in zip(axes, ROLE_LABELS.items(), strict=True):
        for key in keys:
            s = res.scenarios[key]
            power = role_power(res, s, role)
            ax.plot(s.sim["t"], power, color=scenario_colour(key), linewidth=1.2)
            _mark_peak(ax, s, power, _value(s.metrics, "peak_power_w", role))
            if s.takeoff_s is not None:
                ax.axvline(s.takeoff_s, color=scenario_colour(key), linestyle=":", linewidth=1.0)
        ax.set_title(label, fontsize=FONT_SIZE + 1)
        ax.set_ylabel("|τ·q̇| [W]", fontsize=FONT_SIZE)
    for ax in axes[3:]:
        ax.set_xlabel("time [s]", fontsize=FONT_SIZE)
    fig.suptitle(
        "Joint power, larger side (dots: ground-phase peak; dotted: take-off)",
        fontsize=FONT_SIZE + 3,
    )
    figure_legend(fig, scenario_handles(keys, planned=False))
    return fig


def _bars(ax: Axes, keys: list[str], values: list[float | None], unit: str, digits: int) -> None:
    xs = np.arange(len(keys))
    heights = [v if v is not None else 0.0 for v in values]
    ax.bar(xs, heights, color=[scenario_colour(k) for k in keys])
    for x, v in zip(xs, values, strict=True):
        ax.annotate(
            "n/a" if v is None else f"{v:.{digits}f} {unit}",
            (x, v or 0.0),
            ha="center",
            va="bottom",
            fontsize=FONT_SIZE,
        )
    ax.set_xticks(xs, [scenario_label(k) for k in keys], fontsize=FONT_SIZE)


def bars_figure(res: Results) -> Figure:
    """Jump height and peak knee power per scenario (knee: paper's 400 W marked)."""
    keys = list(res.scenarios)
    fig, axes = new_figure(1, 2, 8.0, 3.6, sharex=False)
    heights = [finite_or_none(s.metrics.get("jump_height_m")) for s in res.scenarios.values()]
    knee = [_value(s.metrics, "peak_power_w", "knee") for s in res.scenarios.values()]
    _bars(axes[0], keys, heights, "m", 3)
    axes[0].set_ylabel("jump height [m]", fontsize=FONT_SIZE)
    axes[0].set_title("Jump height (apex COM − standing COM)", fontsize=FONT_SIZE + 1)
    _bars(axes[1], keys, knee, "W", 0)
    paper_knee = PAPER_PEAK_POWER_W["knee"]["arm_swing"] or 0.0
    axes[1].axhline(
        paper_knee, color="black", linestyle="--", linewidth=1.0, label=f"paper {paper_knee:.0f} W"
    )
    axes[1].legend(fontsize=FONT_SIZE - 1, loc="lower right")
    axes[1].set_ylabel("peak knee power [W]", fontsize=FONT_SIZE)
    axes[1].set_title("Peak knee power (ground phase)", fontsize=FONT_SIZE + 1)
    for ax in axes:
        ax.margins(y=0.15)
    return fig
