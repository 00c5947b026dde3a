"""The figures of a sweep (``jumpgen report DIR`` on a ``jumpgen sweep`` folder).

Drawn from ``sweep.parquet`` and ``sweep.json`` only. Per swept key, every jump metric and
each role's peak power against it (with the paper's Table II), and one figure of three
panels: the jump height of each scenario, the Arm/No and Add/No jump-height ratios (with the
paper's "almost four" and the range arm swing adds in people), and the knee peak power (with
the calibration target). With more than one swept key, each value of the others is a line
style. A run that did not jump, or failed, has no height: its point is left out of the lines
(a run whose jump ended in a simulated landing, landed or not, has its height). In a sweep
that simulated landings, the height panel circles in red each run that did not land, and a
black cross marks each run over a landing cap of the study (``landing_caps_met`` false).
The legends name only what is drawn: a ratio only when its scenario and No Swing ran, the
target line only for a calibrated study swept over the target. A swept key of text values
(a choice such as ``tiptoe.momentum_profile``) is drawn at evenly spaced positions, labelled.

``report.html`` shows the study, the figures and the table of rows. Every file is written
under a temporary name and renamed into place, so a failed write leaves the earlier file.
"""

from __future__ import annotations

import html
import json
import math
import os
import tempfile
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from jumpgen.errors import ResultsError
from jumpgen.report.html import STYLE, data_uri
from jumpgen.report.palette import ordered_scenarios, scenario_colour, scenario_label
from jumpgen.report.paper_tables import PAPER_HEIGHT_RATIO, PAPER_PEAK_POWER_W
from jumpgen.report.plotting import DPI, FONT_SIZE, figure_legend, new_figure
from jumpgen.results.schema import jump_measured
from jumpgen.results.sweep_table import (
    CAPS_BROKEN,
    CAPS_MET,
    IDENTITY,
    SWEEP_JSON,
    SWEEP_PARQUET,
    read_sweep_table,
)
from jumpgen.vocabulary import ScenarioKey

HUMAN_ARM_GAIN = (1.1, 1.4)
"""Jump height with arm swing over without it in people: roughly 10-40 % more (Harman et al.
1990, Lees et al. 2004, Feltner et al. 1999)."""
RATIOS = (
    (ScenarioKey.ARM_SWING, "Arm / No Swing", "#1f77b4"),
    (ScenarioKey.ADD_SWING, "Add / No Swing", "#ff7f0e"),
)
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
    _check_rows(folder / SWEEP_PARQUET, rows, keys)
    return SweepData(folder, rows, keys, scenarios, info)


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _check_rows(path: Path, rows: Sequence[Mapping[str, Any]], keys: Sequence[str]) -> None:
    """Every column the figures read is there and of its type: one line naming the cell.

    Raises:
        ResultsError: A column is missing, or a cell of a numeric column is not a number.
    """
    numeric = ["point", *(m for m, _ in METRICS)]
    for i, row in enumerate(rows):
        for name in ("point", "scenario", "status", *keys):
            if name not in row:
                raise ResultsError(f"{path}: no column {name!r} (row {i})")
        if not isinstance(row["point"], int) or isinstance(row["point"], bool):
            raise ResultsError(f"{path}: row {i}: point = {row['point']!r}: a whole number")
        for name in numeric:
            value = row.get(name)
            if value is not None and not _number(value):
                raise ResultsError(
                    f"{path}: row {i}: {name} = {value!r}: allowed: a number (or null)"
                )


LANDED = "landed"
"""The status of a run that landed and stood still (docs/simulation.md)."""
TOUCHDOWN = "landing.touchdown_time_s"
"""The column of a simulated landing's measured touchdown (null: none)."""


def _height(row: Mapping[str, Any]) -> float:
    """The jump height of a run whose jump completed: it jumped, or touched down again."""
    h = row.get("jump_height_m")
    return float(h) if jump_measured(row) and h is not None else math.nan


def landing_simulated(rows: Sequence[Mapping[str, Any]]) -> bool:
    """Whether the sweep simulated landings: some run landed or touched down."""
    return any(r.get("status") == LANDED or r.get(TOUCHDOWN) is not None for r in rows)


def _not_landed(row: Mapping[str, Any]) -> bool:
    return bool(row) and row.get("status") != LANDED


def _over_cap(row: Mapping[str, Any]) -> bool:
    return row.get(CAPS_MET) is False


def points(data: SweepData) -> list[dict[str, Any]]:
    """One entry per point: its swept values, each scenario's row and the height ratios."""
    by_point: dict[int, dict[str, Any]] = {}
    for row in data.rows:
        entry = by_point.setdefault(
            int(row["point"]), {"values": {k: row[k] for k in data.keys}, "rows": {}}
        )
        entry["rows"][row["scenario"]] = row
    for entry in by_point.values():
        base = _height(entry["rows"].get(ScenarioKey.NO_SWING, {}))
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

    def order(e: Mapping[str, Any]) -> Any:
        v = e["values"][key]
        return (0, v, "") if _number(v) else (1, 0.0, json.dumps(v, sort_keys=True))

    return {g: sorted(es, key=order) for g, es in out.items()}


def _shown(value: Any) -> str:
    return f"{value:g}" if _number(value) else str(value)


def _group_label(others: Sequence[str], group: tuple[Any, ...]) -> str:
    return ", ".join(
        f"{o.split('.')[-1]} = {_shown(v)}" for o, v in zip(others, group, strict=True)
    )


def _positions(entries: Sequence[Mapping[str, Any]], key: str) -> dict[Any, float] | None:
    """The x positions of a text-valued key's values (None: its values are numbers)."""
    values = [e["values"][key] for e in entries]
    if all(_number(v) for v in values):
        return None
    labels = sorted({json.dumps(v) if not isinstance(v, str) else v for v in values})
    return {label: float(i) for i, label in enumerate(labels)}


def _x(entry: Mapping[str, Any], key: str, positions: Mapping[Any, float] | None) -> Any:
    value = entry["values"][key]
    if positions is None:
        return value
    return positions[value if isinstance(value, str) else json.dumps(value)]


def _x_axis(ax: Axes, key: str, positions: Mapping[Any, float] | None) -> None:
    ax.set_xlabel(key, fontsize=FONT_SIZE)
    if positions is not None:
        ax.set_xticks(list(positions.values()), list(positions), fontsize=FONT_SIZE - 1)


def drawn_ratios(scenarios: Sequence[str]) -> list[tuple[str, str, str]]:
    """The height ratios a sweep can draw: the scenario and No Swing both ran."""
    return [r for r in RATIOS if r[0] in scenarios and ScenarioKey.NO_SWING in scenarios]


def target_drawn(data: SweepData, key: str) -> bool:
    """Whether the knee panel draws the target: a calibrated study swept over it."""
    return key == "calibration.knee_power_target_w" and bool(data.info.get("calibrate"))


Positions = Mapping[Any, float] | None


def _heights_panel(
    ax: Axes, data: SweepData, groups: Mapping[Any, Any], key: str, pos: Positions
) -> None:
    marks = landing_simulated(data.rows)
    for (style, mk), es in zip(group_styles(len(groups)), groups.values(), strict=True):
        for sc in data.scenarios:
            xs = [_x(e, key, pos) for e in es]
            rows = [e["rows"].get(sc, {}) for e in es]
            ys = [_height(r) for r in rows]
            ax.plot(xs, ys, style, marker=mk, ms=3, color=scenario_colour(sc), linewidth=1.3)
            if marks:
                _mark(ax, xs, ys, [_not_landed(r) for r in rows], "o", "#d62728")
            _mark(ax, xs, ys, [_over_cap(r) for r in rows], "x", "k")
    ax.set_ylabel("jump height [m]", fontsize=FONT_SIZE)
    ax.set_title("Jump height", fontsize=FONT_SIZE + 1)


def _mark(
    ax: Axes,
    xs: Sequence[Any],
    ys: Sequence[float],
    which: Sequence[bool],
    marker: str,
    colour: str,
) -> None:
    """Mark the points ``which`` (a hollow marker or a cross; a run without a height at 0)."""
    picked = [(x, 0.0 if math.isnan(y) else y) for x, y, w in zip(xs, ys, which, strict=True) if w]
    if picked:
        px, py = zip(*picked, strict=True)
        face = "none" if marker == "o" else colour
        ax.plot(px, py, linestyle="none", marker=marker, ms=7, mfc=face, mec=colour, mew=1.3)


def marked(data: SweepData) -> list[str]:
    """The marks the height panel draws: ``not landed`` and ``over a cap``, each when present."""
    out = []
    if landing_simulated(data.rows) and any(_not_landed(r) for r in data.rows):
        out.append("not landed")
    if any(_over_cap(r) for r in data.rows):
        out.append("over a cap")
    return out


def _ratio_panel(
    ax: Axes, groups: Mapping[Any, Any], key: str, scenarios: Sequence[str], pos: Positions
) -> None:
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
    ratios = drawn_ratios(scenarios)
    if not ratios:
        ax.text(
            0.5,
            0.5,
            "no ratio: the study ran no No Swing\nor no scenario with arm swing",
            transform=ax.transAxes,
            ha="center",
            va="center",
            fontsize=FONT_SIZE,
            color="0.4",
        )
    for (style, mk), es in zip(group_styles(len(groups)), groups.values(), strict=True):
        for sc, _, colour in ratios:
            xs = [_x(e, key, pos) for e in es]
            ys = [e["ratio"][sc] for e in es]
            ax.plot(xs, ys, style, marker=mk, ms=3, color=colour, linewidth=1.3)
    ax.set_ylabel("height / No Swing height [-]", fontsize=FONT_SIZE)
    ax.set_title("Arm swing gain", fontsize=FONT_SIZE + 1)
    ax.set_ylim(bottom=0.0)


def _knee_panel(
    ax: Axes, data: SweepData, groups: Mapping[Any, Any], key: str, pos: Positions
) -> None:
    for (style, mk), es in zip(group_styles(len(groups)), groups.values(), strict=True):
        xs = [_x(e, key, pos) for e in es]
        for sc in data.scenarios:
            ys = [e["rows"].get(sc, {}).get("peak_power_w.knee") for e in es]
            ys = [math.nan if y is None else y for y in ys]
            ax.plot(xs, ys, style, marker=mk, ms=3, color=scenario_colour(sc), linewidth=1.3)
        if target_drawn(data, key):
            ax.plot(xs, xs, color="k", linestyle=":", linewidth=1.0)
    ax.set_ylabel("knee peak [W]", fontsize=FONT_SIZE)
    title = "Knee peak power" + (" (dotted black: the target)" if target_drawn(data, key) else "")
    ax.set_title(title, fontsize=FONT_SIZE + 1)


def sweep_figure(data: SweepData, key: str) -> Figure:
    """Height, arm-swing gain and knee peak against one swept key."""
    others = [k for k in data.keys if k != key]
    entries = points(data)
    groups = _series(entries, key, others)
    pos = _positions(entries, key)
    n_groups = len(groups) if others else 0
    rows = 2 + (n_groups + 3) // 4
    fig, axes = new_figure(1, 3, 12.0, 4.0 + 0.25 * rows, legend_rows=rows)
    _heights_panel(axes[0], data, groups, key, pos)
    _ratio_panel(axes[1], groups, key, data.scenarios, pos)
    _knee_panel(axes[2], data, groups, key, pos)
    for ax in axes:
        _x_axis(ax, key, pos)
    handles: list[Any] = [
        Line2D([], [], color=scenario_colour(s), label=scenario_label(s)) for s in data.scenarios
    ]
    handles += [Line2D([], [], color=c, label=lbl) for _, lbl, c in drawn_ratios(data.scenarios)]
    marks = marked(data)
    if "not landed" in marks:
        handles.append(
            Line2D(
                [], [], ls="none", marker="o", ms=7, mfc="none", mec="#d62728", label="not landed"
            )
        )
    if "over a cap" in marks:
        handles.append(
            Line2D([], [], ls="none", marker="x", ms=7, mec="k", label="over a landing cap")
        )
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
    entries = points(data)
    groups = _series(entries, key, others)
    pos = _positions(entries, key)
    n_groups = len(groups) if others else 0
    rows = 1 + (n_groups + 3) // 4
    fig, axes = new_figure(3, 4, 14.0, 8.2 + 0.25 * rows, legend_rows=rows)
    paper_drawn = False
    for ax, (metric, label) in zip(axes, METRICS, strict=True):
        for (style, mk), es in zip(group_styles(len(groups)), groups.values(), strict=True):
            xs = [_x(e, key, pos) for e in es]
            for sc in data.scenarios:
                ys = [e["rows"].get(sc, {}).get(metric) for e in es]
                ys = [math.nan if y is None else y for y in ys]
                ax.plot(xs, ys, style, marker=mk, ms=2.5, color=scenario_colour(sc), lw=1.1)
        if metric.startswith("peak_power_w."):
            for sc in data.scenarios:
                paper = PAPER_PEAK_POWER_W[metric.split(".")[1]].get(sc)
                if paper is not None:
                    ax.axhline(paper, color=scenario_colour(sc), linewidth=3.0, alpha=0.3)
                    paper_drawn = True
        ax.set_title(label, fontsize=FONT_SIZE)
    for ax in axes:
        _x_axis(ax, key, pos)
    for ax in axes[:8]:
        ax.set_xlabel("")
    handles: list[Any] = [
        Line2D([], [], color=scenario_colour(s), label=scenario_label(s)) for s in data.scenarios
    ]
    if paper_drawn:
        handles.append(
            Line2D([], [], color="0.3", linewidth=3.0, alpha=0.3, label="paper, Table II")
        )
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


def _replace_atomically(path: Path, write: Callable[[Path], object]) -> Path:
    """Write `path` through a temporary file beside it, renamed into place when whole."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(prefix=f".{path.stem}-", suffix=path.suffix, dir=path.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        write(tmp)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _save(fig: Figure, path: Path) -> Path:
    return _replace_atomically(path, lambda tmp: fig.savefig(tmp, dpi=DPI, format="png"))


TABLE_METRICS = (
    "jump_height_m",
    "apex_rise_m",
    "flight_time_s",
    "takeoff_velocity_mps",
    *(f"peak_power_w.{r}" for r in PAPER_PEAK_POWER_W),
    "calibration.value",
    "landing.peak_force_bw",
    "landing.time_to_standstill_s",
    CAPS_MET,
    CAPS_BROKEN,
)
"""The metrics shown in the HTML table of rows, those the rows have (every column is in
sweep.parquet)."""


def _cell(value: Any) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def rows_table_html(data: SweepData) -> str:
    """The table of rows: identity, swept values, status and the main metrics."""
    present = {c for r in data.rows for c in r}
    columns = [
        "point",
        "scenario",
        *data.keys,
        "status",
        "shared_with",
        *(m for m in TABLE_METRICS if m in present),
        "message",
    ]
    head = "".join(f"<th>{html.escape(c)}</th>" for c in columns)
    body = "".join(
        "<tr>" + "".join(f"<td>{html.escape(_cell(r.get(c)))}</td>" for c in columns) + "</tr>"
        for r in data.rows
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>\n"


def sweep_html(data: SweepData, figures: Sequence[Path]) -> str:
    """The sweep's report page: what ran, the figures (embedded) and the table of rows."""
    info = data.info
    facts = [
        f"{info.get('points', '?')} points x {len(data.scenarios)} scenarios = "
        f"{info.get('runs', len(data.rows))} runs",
        f"{info.get('ran', '?')} computed, {info.get('shared', 0)} shared with an identical run, "
        f"{info.get('reused', '?')} reused, {info.get('failed', '?')} failed",
        "calibrated" if info.get("calibrate") else "not calibrated",
        f"swept: {', '.join(data.keys) or 'nothing'}",
    ]
    wall = info.get("wall_time_s")
    if _number(wall):
        facts.append(f"wall time {wall:.1f} s")
    title = f"jumpgen sweep {info.get('study', data.folder.name)}"
    identity = ", ".join(c for c in IDENTITY if c != "calibrate")
    parts = [
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(title)}</title><style>{STYLE}</style></head><body>\n",
        f"<h1>{html.escape(title)}</h1>\n<p>{html.escape('; '.join(facts))}.</p>\n",
        "<h2>Figures</h2>\n",
        *(
            f'<figure><img src="{data_uri(p)}" alt="{html.escape(p.stem, quote=True)}">'
            f"<figcaption>{html.escape(p.name)}</figcaption></figure>\n"
            for p in figures
        ),
        "<h2>Rows</h2>\n",
        f"<p>One row per point and scenario ({html.escape(identity)} and every metric are "
        f"in {SWEEP_PARQUET}); shared_with names the computed run a row shares.</p>\n",
        rows_table_html(data),
        "</body></html>\n",
    ]
    return "".join(parts)


REPORT_HTML = "report.html"


def write_sweep_report(folder: Path) -> list[Path]:
    """Draw the figures per swept key and ``report.html``, each file replaced whole.

    The figures are ``figures/sweep_<key>.png`` and ``figures/sweep_metrics_<key>.png``.

    Raises:
        ResultsError: The folder is not a readable sweep (nothing is written then).
    """
    data = load_sweep(folder)
    out = Path(folder) / "figures"
    paths = []
    for key in data.keys:
        name = key.replace(".", "_").replace("[", "_").replace("]", "")
        paths.append(_save(sweep_figure(data, key), out / f"sweep_{name}.png"))
        paths.append(_save(metrics_figure(data, key), out / f"sweep_metrics_{name}.png"))
    page = sweep_html(data, paths)
    report = _replace_atomically(
        Path(folder) / REPORT_HTML, lambda tmp: tmp.write_text(page, encoding="utf-8")
    )
    return [*paths, report]
