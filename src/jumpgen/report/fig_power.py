"""Joint power curves per role (peaks marked) and the per-scenario bar chart."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from jumpgen.report.load import Results, ScenarioData
from jumpgen.report.palette import ROLE_LABELS, scenario_colour, scenario_label
from jumpgen.report.paper_tables import PAPER_PEAK_POWER_W
from jumpgen.report.plotting import (
    FONT_SIZE,
    figure_legend,
    lacking_role_panel,
    landing_handles,
    mark_landing,
    new_figure,
    scenario_handles,
)
from jumpgen.results import number_or_none
from jumpgen.results.schema import joint_columns
from jumpgen.vocabulary import Role, ScenarioKey


def role_power(res: Results, s: ScenarioData, role: str) -> np.ndarray:
    """Return |τ q̇| of a role, the larger of its two sides, per sim.csv row [W]."""
    pair = res.spec.roles[role]
    sides = [_power(s.sim, j) for j in (pair.left, pair.right)]
    return np.asarray(np.maximum(*sides))


def _power(sim: Mapping[str, np.ndarray], joint: str) -> np.ndarray:
    """|τ q̇| of one joint per sim.csv row [W]."""
    _, v_col, tau_col = joint_columns(joint)
    return np.asarray(np.abs(sim[tau_col] * sim[v_col]))


def _value(metrics: Mapping[str, Any], key: str, role: str) -> float | None:
    table = metrics.get(key)
    return number_or_none(table.get(role) if isinstance(table, Mapping) else None)


def _mark_peak(ax: Axes, s: ScenarioData, power: np.ndarray, peak: float | None) -> None:
    """Dot at the ground-phase maximum of the curve, drawn at the summary's peak value."""
    if peak is None:
        return
    t = s.sim["t"]
    ground = t < (s.takeoff_s if s.takeoff_s is not None else np.inf)
    i = int(np.argmax(np.where(ground, power, -np.inf)))
    ax.plot([t[i]], [peak], "o", color=scenario_colour(s.key), markersize=5)


def _peak_box(ax: Axes, res: Results, role: str) -> None:
    """List the summary's peaks of a role in the top-left corner, one line per scenario."""
    for k, (key, s) in enumerate(res.scenarios.items()):
        peak = _value(s.metrics, "peak_power_w", role)
        text = f"{scenario_label(key)}: " + ("–" if peak is None else f"{peak:.0f} W")
        ax.text(
            0.03,
            0.95 - 0.09 * k,
            text,
            transform=ax.transAxes,
            fontsize=FONT_SIZE - 1,
            color=scenario_colour(key),
            va="top",
            bbox={"facecolor": "white", "alpha": 0.7, "linewidth": 0, "pad": 1},
        )


def _active_window(res: Results) -> tuple[float, float]:
    """Time span from shortly before the earliest jump start (the sinking) to the latest end [s]."""
    starts = [s.jump_start_s for s in res.scenarios.values()]
    ends = [s.phase_times["end"] for s in res.scenarios.values()]
    return max(min(starts) - 0.1, 0.0), max(ends)


def power_figure(res: Results) -> Figure:
    """|τ q̇| per pitch role for every scenario, with the summary's ground-phase peaks."""
    fig, axes = new_figure(2, 3, 10.0, 5.4, legend_rows=1)
    for ax, (role, label) in zip(axes, ROLE_LABELS.items(), strict=True):
        if role not in res.spec.roles:
            lacking_role_panel(ax, label)
            continue
        for key, s in res.scenarios.items():
            power = role_power(res, s, role)
            ax.plot(s.sim["t"], power, color=scenario_colour(key), linewidth=1.2)
            _mark_peak(ax, s, power, _value(s.metrics, "peak_power_w", role))
            if s.takeoff_s is not None:
                ax.axvline(s.takeoff_s, color=scenario_colour(key), linestyle=":", linewidth=1.0)
            mark_landing(ax, s)
        _peak_box(ax, res, role)
        ax.set_title(label, fontsize=FONT_SIZE + 1)
        ax.set_ylabel("|τ·q̇| [W]", fontsize=FONT_SIZE)
        ax.margins(y=0.3)
        ax.set_ylim(bottom=0.0)
    axes[0].set_xlim(*_active_window(res))
    for ax in axes[3:]:
        ax.set_xlabel("time [s]", fontsize=FONT_SIZE)
    fig.suptitle(
        "Joint power, larger side (dots: ground-phase peak; dotted: take-off)",
        fontsize=FONT_SIZE + 3,
    )
    handles = scenario_handles(list(res.scenarios), planned=False) + landing_handles(res)
    figure_legend(fig, handles)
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
    fig, axes = new_figure(1, 2, 8.0, 3.4, sharex=False, legend_rows=0)
    heights = [number_or_none(s.metrics.get("jump_height_m")) for s in res.scenarios.values()]
    knee = [_value(s.metrics, "peak_power_w", "knee") for s in res.scenarios.values()]
    _bars(axes[0], keys, heights, "m", 3)
    axes[0].set_ylabel("jump height [m]", fontsize=FONT_SIZE)
    axes[0].set_title("Jump height (apex COM − standing COM)", fontsize=FONT_SIZE + 1)
    _bars(axes[1], keys, knee, "W", 0)
    paper_knee = PAPER_PEAK_POWER_W[Role.KNEE][ScenarioKey.ARM_SWING] or 0.0
    axes[1].axhline(
        paper_knee, color="black", linestyle="--", linewidth=1.0, label=f"paper {paper_knee:.0f} W"
    )
    target = number_or_none(res.summary.get("knee_power_target_w"))
    if target is not None and target != paper_knee:
        axes[1].axhline(
            target, color="#d62728", linestyle=":", linewidth=1.2, label=f"target {target:.0f} W"
        )
    axes[1].legend(fontsize=FONT_SIZE - 1, loc="lower right")
    axes[1].set_ylabel("peak knee power [W]", fontsize=FONT_SIZE)
    axes[1].set_title("Peak knee power (ground phase)", fontsize=FONT_SIZE + 1)
    for ax in axes:
        ax.margins(y=0.15)
    return fig
