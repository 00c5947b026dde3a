"""The figures of a sweep (``jumpgen report DIR`` on a ``jumpgen sweep`` folder).

Drawn from ``sweep.parquet`` and ``sweep.json`` only. Per swept key, every jump metric and
each role's peak power against it (with the paper's Table II), and one figure of three
panels: the jump height of each scenario, the Arm/No and Add/No jump-height ratios (with the
paper's "almost four" and the range arm swing adds in people), and the knee peak power (with
the calibration target). With more than one swept key, each value of the others is a line
style. A run that did not jump, or failed, has no height: its point is left out of the lines.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from jumpgen.errors import ResultsError
from jumpgen.report.palette import ordered_scenarios, scenario_colour, scenario_label
from jumpgen.report.paper_tables import PAPER_HEIGHT_RATIO, PAPER_PEAK_POWER_W
from jumpgen.report.plotting import FONT_SIZE, figure_legend, new_figure, save
from jumpgen.results.sweep_table import SWEEP_JSON, SWEEP_PARQUET, read_sweep_table

HUMAN_ARM_GAIN = (1.1, 1.4)
"""Jump height with arm swing over without it in people: roughly 10-40 % more (Harman et al.
1990, Lees et al. 2004, Feltner et al. 1999)."""
RATIOS = (("arm_swing", "Arm / No Swing", "#1f77b4"), ("add_swing", "Add / No Swing", "#ff7f0e"))
STYLES: tuple[Literal["-", "--", ":", "-."], ...] = ("-", "--", ":", "-.")
MARKERS = ("o", "s", "^", "v", "D", "P", "X", "*")


def group_styles(n: int) -> list[tuple[Literal["-", "--", ":", "-."], str]]:
    """A distinct (line style, marker) per group of points: 4 styles x 8 markers."""
    return [(STYLES[i % len(STYLES)], MARKERS[(i // len(STYLES)) % len(MARKERS)]) for i in range(n)]


@dataclass(frozen=True)
class SweepData:
    """A sweep folder's table and description.

    Attributes:
        folder: The sweep folder.
        rows: The table's rows.
        keys: The swept keys.
        scenarios: Scenario keys, in the paper's order.
        info: ``sweep.json``.
    """

    folder: Path
    rows: list[dict[str, Any]]
    keys: tuple[str, ...]
    scenarios: tuple[str, ...]
    info: Mapping[str, Any]


def is_sweep(folder: Path) -> bool:
    """Whether a folder holds a sweep (its ``sweep.json``)."""
    return (Path(folder) / SWEEP_JSON).is_file()


def load_sweep(folder: Path) -> SweepData:
    """Read a sweep folder.

    Raises:
        ResultsError: ``sweep.json`` or ``sweep.parquet`` is missing or malformed.
    """
    folder = Path(folder)
    try:
        info = json.loads((folder / SWEEP_JSON).read_text(encoding="utf-8"))
        keys = tuple(info["keys"])
        scenarios = tuple(ordered_scenarios(info["scenarios"]))
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise ResultsError(f"{folder / SWEEP_JSON}: not a sweep description ({exc})") from None
    rows = read_sweep_table(folder / SWEEP_PARQUET)
    return SweepData(folder, rows, keys, scenarios, info)


def _height(row: Mapping[str, Any]) -> float:
    h = row.get("jump_height_m")
    return float(h) if row.get("status") == "jumped" and h is not None else math.nan


def points(data: SweepData) -> list[dict[str, Any]]:
    """One entry per point: its swept values, each scenario's row and the height ratios."""
    by_point: dict[int, dict[str, Any]] = {}
    for row in data.rows:
        entry = by_point.setdefault(
            int(row["point"]), {"values": {k: row[k] for k in data.keys}, "rows": {}}
        )
        entry["rows"][row["scenario"]] = row
    for entry in by_point.values():
        base = _height(entry["rows"].get("no_swing", {}))
        entry["ratio"] = {
            key: _height(entry["rows"].get(key, {})) / base if base > 0 else math.nan
            for key, _, _ in RATIOS
        }
    return [by_point[k] for k in sorted(by_point)]


def _series(
    entries: Sequence[Mapping[str, Any]], key: str, others: Sequence[str]
) -> dict[tuple[Any, ...], list[Mapping[str, Any]]]:
    """Points grouped by the values of the other keys, each group sorted by `key`."""
    out: dict[tuple[Any, ...], list[Mapping[str, Any]]] = {}
    for e in entries:
        out.setdefault(tuple(e["values"][o] for o in others), []).append(e)
    return {g: sorted(es, key=lambda e: e["values"][key]) for g, es in out.items()}


def _group_label(others: Sequence[str], group: tuple[Any, ...]) -> str:
    return ", ".join(f"{o.split('.')[-1]} = {v:g}" for o, v in zip(others, group, strict=True))


def _heights_panel(ax: Axes, data: SweepData, groups: Mapping[Any, Any], key: str) -> None:
    for (style, mk), es in zip(group_styles(len(groups)), groups.values(), strict=True):
        for sc in data.scenarios:
            xs = [e["values"][key] for e in es]
            ys = [_height(e["rows"].get(sc, {})) for e in es]
            ax.plot(xs, ys, style, marker=mk, ms=3, color=scenario_colour(sc), linewidth=1.3)
    ax.set_ylabel("jump height [m]", fontsize=FONT_SIZE)
    ax.set_title("Jump height", fontsize=FONT_SIZE + 1)


def _ratio_panel(ax: Axes, groups: Mapping[Any, Any], key: str, scenarios: Sequence[str]) -> None:
    ax.axhspan(*HUMAN_ARM_GAIN, color="#2ca02c", alpha=0.15, linewidth=0)
    ax.axhline(PAPER_HEIGHT_RATIO, color="k", linestyle="--", linewidth=1.0)
    ax.axhline(1.0, color="0.6", linewidth=0.8)
    ax.text(
        0.02,
        PAPER_HEIGHT_RATIO,
        ' paper: "almost four"',
        transform=ax.get_yaxis_transform(),
        va="bottom",
        fontsize=FONT_SIZE - 1,
    )
    ax.text(
        0.02,
        HUMAN_ARM_GAIN[1],
        " people: +10-40 %",
        transform=ax.get_yaxis_transform(),
        va="bottom",
        fontsize=FONT_SIZE - 1,
        color="#2ca02c",
    )
    for (style, mk), es in zip(group_styles(len(groups)), groups.values(), strict=True):
        for sc, _, colour in RATIOS:
            if sc not in scenarios:
                continue
            xs = [e["values"][key] for e in es]
            ys = [e["ratio"][sc] for e in es]
            ax.plot(xs, ys, style, marker=mk, ms=3, color=colour, linewidth=1.3)
    ax.set_ylabel("height / No Swing height [-]", fontsize=FONT_SIZE)
    ax.set_title("Arm swing gain", fontsize=FONT_SIZE + 1)
    ax.set_ylim(bottom=0.0)


def _knee_panel(ax: Axes, data: SweepData, groups: Mapping[Any, Any], key: str) -> None:
    for (style, mk), es in zip(group_styles(len(groups)), groups.values(), strict=True):
        xs = [e["values"][key] for e in es]
        for sc in data.scenarios:
            ys = [e["rows"].get(sc, {}).get("peak_power_w.knee") for e in es]
            ys = [math.nan if y is None else y for y in ys]
            ax.plot(xs, ys, style, marker=mk, ms=3, color=scenario_colour(sc), linewidth=1.3)
        if key == "calibration.knee_power_target_w" and data.info.get("calibrate"):
            ax.plot(xs, xs, color="k", linestyle=":", linewidth=1.0)
    ax.set_ylabel("knee peak [W]", fontsize=FONT_SIZE)
    ax.set_title("Knee peak power (dotted: the target)", fontsize=FONT_SIZE + 1)


def sweep_figure(data: SweepData, key: str) -> Figure:
    """Height, arm-swing gain and knee peak against one swept key."""
    others = [k for k in data.keys if k != key]
    entries = points(data)
    groups = _series(entries, key, others)
    n_groups = len(groups) if others else 0
    rows = 2 + (n_groups + 3) // 4
    fig, axes = new_figure(1, 3, 12.0, 4.0 + 0.25 * rows, legend_rows=rows)
    _heights_panel(axes[0], data, groups, key)
    _ratio_panel(axes[1], groups, key, data.scenarios)
    _knee_panel(axes[2], data, groups, key)
    for ax in axes:
        ax.set_xlabel(key, fontsize=FONT_SIZE)
    handles: list[Any] = [
        Line2D([], [], color=scenario_colour(s), label=scenario_label(s)) for s in data.scenarios
    ]
    handles += [Line2D([], [], color=c, label=lbl) for _, lbl, c in RATIOS]
    if others:
        handles += [
            Line2D([], [], color="0.3", linestyle=st, marker=mk, label=_group_label(others, g))
            for (st, mk), g in zip(group_styles(len(groups)), groups, strict=True)
        ]
    fig.suptitle(f"Sweep {data.info.get('study', '')}: against {key}", fontsize=FONT_SIZE + 3)
    figure_legend(fig, handles, ncol=math.ceil(len(handles) / rows))
    return fig


METRICS: tuple[tuple[str, str], ...] = (
    ("jump_height_m", "jump height [m]"),
    ("apex_rise_m", "apex rise [m]"),
    ("flight_time_s", "flight time [s]"),
    ("takeoff_velocity_mps", "take-off velocity [m/s]"),
    ("sink_depth_m", "sink depth [m]"),
    ("tiptoe_fraction", "tiptoe fraction [-]"),
    *((f"peak_power_w.{r}", f"{r} peak [W]") for r in PAPER_PEAK_POWER_W),
)
"""The metrics of the per-metric figure: the jump's figures and the peak power per role."""


def metrics_figure(data: SweepData, key: str) -> Figure:
    """Every jump metric and each role's peak power against one swept key, per scenario.

    The paper's Table II peaks are wide pale lines in the scenario's colour.
    """
    others = [k for k in data.keys if k != key]
    groups = _series(points(data), key, others)
    n_groups = len(groups) if others else 0
    rows = 1 + (n_groups + 3) // 4
    fig, axes = new_figure(3, 4, 14.0, 8.2 + 0.25 * rows, legend_rows=rows)
    for ax, (metric, label) in zip(axes, METRICS, strict=True):
        for (style, mk), es in zip(group_styles(len(groups)), groups.values(), strict=True):
            xs = [e["values"][key] for e in es]
            for sc in data.scenarios:
                ys = [e["rows"].get(sc, {}).get(metric) for e in es]
                ys = [math.nan if y is None else y for y in ys]
                ax.plot(xs, ys, style, marker=mk, ms=2.5, color=scenario_colour(sc), lw=1.1)
        if metric.startswith("peak_power_w."):
            for sc in data.scenarios:
                paper = PAPER_PEAK_POWER_W[metric.split(".")[1]].get(sc)
                if paper is not None:
                    ax.axhline(paper, color=scenario_colour(sc), linewidth=3.0, alpha=0.3)
        ax.set_title(label, fontsize=FONT_SIZE)
    for ax in axes[8:]:
        ax.set_xlabel(key, fontsize=FONT_SIZE)
    handles: list[Any] = [
        Line2D([], [], color=scenario_colour(s), label=scenario_label(s)) for s in data.scenarios
    ]
    handles.append(Line2D([], [], color="0.3", linewidth=3.0, alpha=0.3, label="paper, Table II"))
    handles += [
        Line2D([], [], color="0.3", linestyle=st, marker=mk, label=_group_label(others, g))
        for (st, mk), g in zip(group_styles(len(groups)), groups, strict=True)
        if others
    ]
    fig.suptitle(
        f"Sweep {data.info.get('study', '')}: every metric against {key}", fontsize=FONT_SIZE + 3
    )
    figure_legend(fig, handles, ncol=math.ceil(len(handles) / rows))
    return fig


def write_sweep_report(folder: Path) -> list[Path]:
    """Draw ``figures/sweep_<key>.png`` and ``sweep_metrics_<key>.png`` per swept key.

    Raises:
        ResultsError: The folder is not a readable sweep.
    """
    data = load_sweep(folder)
    out = Path(folder) / "figures"
    out.mkdir(exist_ok=True)
    paths = []
    for key in data.keys:
        name = key.replace(".", "_").replace("[", "_").replace("]", "")
        paths.append(save(sweep_figure(data, key), out / f"sweep_{name}.png"))
        paths.append(save(metrics_figure(data, key), out / f"sweep_metrics_{name}.png"))
    return paths
