"""The history figure of ``jumpgen optimise``: every candidate's jump and the best so far."""

from __future__ import annotations

import json
import math
from pathlib import Path

from jumpgen.errors import ResultsError
from jumpgen.report.plotting import FONT_SIZE, new_figure, save
from jumpgen.results.sweep_table import (
    CAPS_MET,
    HISTORY_PARQUET,
    OPTIMISE_JSON,
    read_sweep_table,
)


def is_optimisation(folder: Path) -> bool:
    """Whether a results folder was written by ``jumpgen optimise``."""
    return (Path(folder) / OPTIMISE_JSON).is_file()


def write_optimise_figure(folder: Path) -> Path:
    """Draw ``figures/optimise_history.png`` of a ``jumpgen optimise`` folder.

    The valid candidates' heights, the best so far and the hand-set baseline at the same caps;
    the invalid candidates at 0, those over a landing cap (history ``landing_caps_met`` false)
    apart from the rest, and the legend names what the candidates broke most.

    Raises:
        ResultsError: ``optimise.json`` or the history table is missing or malformed.
    """
    folder = Path(folder)
    try:
        info = json.loads((folder / OPTIMISE_JSON).read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise ResultsError(f"{folder / OPTIMISE_JSON}: unreadable ({exc})") from None
    rows = read_sweep_table(folder / HISTORY_PARQUET)
    fig, axes = new_figure(1, 1, 7.0, 4.2, legend_rows=0)
    ax = axes[0]
    best, best_so_far = math.nan, []
    for r in rows:
        h = -r["objective"] if r["objective"] < 0 else math.nan
        best = h if math.isnan(best) else max(best, h) if not math.isnan(h) else best
        best_so_far.append(best)
    xs = [r["evaluation"] for r in rows]
    valid = [(-r["objective"]) if r["objective"] < 0 else math.nan for r in rows]
    landing = [x for x, r in zip(xs, rows, strict=True) if r.get(CAPS_MET) is False]
    invalid = [
        x
        for x, r in zip(xs, rows, strict=True)
        if r["objective"] >= 0 and r.get(CAPS_MET) is not False
    ]
    ax.plot(xs, valid, "o", ms=3, color="#1f77b4", label="valid candidate")
    ax.plot(invalid, [0.0] * len(invalid), "x", ms=3, color="#d62728", label="invalid (at 0)")
    if landing:
        ax.plot(
            landing,
            [0.0] * len(landing),
            "s",
            ms=4,
            mfc="none",
            color="#9467bd",
            label="over a landing cap (at 0)",
        )
    ax.plot(xs, best_so_far, color="k", linewidth=1.4, label="best so far")
    baseline = info.get("baseline", {})
    base = baseline.get("jump_height_m")
    if base is not None:
        note = "" if baseline.get("valid") else f" - invalid: {baseline.get('reason', '')}"
        ax.axhline(base, color="#ff7f0e", linestyle="--", label=f"hand-set, same caps{note}")
    ax.set_xlabel("evaluation", fontsize=FONT_SIZE)
    ax.set_ylabel("jump height [m]", fontsize=FONT_SIZE)
    title = f"optimise {info.get('problem', '')}: {info.get('scenario', '')}"
    broken = info.get("broken_most") or {}
    if isinstance(broken, dict) and broken:
        name, count = next(iter(broken.items()))
        title += f"\nbroken most: {name} ({count} of {len(rows)})"
    ax.set_title(title, fontsize=11)
    ax.legend(fontsize=FONT_SIZE - 1, loc="lower right")
    return save(fig, folder / "figures" / "optimise_history.png")
