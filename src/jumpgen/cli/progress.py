"""What the commands show on stderr: live progress, the command's wall time, a summary table.

The library reports through callbacks (`jumpgen.experiments.scenario_run.ProgressFn`: a line
or a `CalibrationStep`; `jumpgen.experiments.optimise.SearchProgress`); this module draws
them with rich. The summary table's headline comes from `jumpgen.report.verdict`, the same
words as tables.md, report.html and the viewer.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from jumpgen.experiments.scenario_run import ProgressEvent

SUMMARY_COLUMNS = (
    "scenario",
    "status",
    "broken limits",
    "jump height [m]",
    "knee peak [W]",
    "calibration",
)
"""Columns of the closing summary table."""

_clock: dict[str, float] = {"start": time.perf_counter()}


def start_command_clock() -> None:
    """Mark the start of the command (`jumpgen.cli.main.main` calls it first)."""
    _clock["start"] = time.perf_counter()


def command_elapsed_s() -> float:
    """Wall time since the command started [s] (since this module was imported, if unmarked)."""
    return time.perf_counter() - _clock["start"]


def event_line(event: ProgressEvent) -> tuple[str, str]:
    """(row, text) of one progress event: calibration steps get one row per scenario."""
    from jumpgen.experiments.scenario_run import CalibrationStep

    if isinstance(event, CalibrationStep):
        return f"calibration {event.scenario}", str(event)
    return "", str(event)


@contextmanager
def progress_display(label: str) -> Iterator[Callable[[ProgressEvent], None]]:
    """Show live progress lines on stderr; yield the ``progress(event)`` callback.

    One line for the current step; each scenario being calibrated gets a line of its own
    with its latest run (run number, parameter value, outcome, knee peak against the
    target). Drawn only on a terminal (nothing is left behind in a log).

    Args:
        label: Shown before every message, e.g. ``reproduce``.
    """
    from rich.console import Console
    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    with Progress(
        SpinnerColumn(),
        TextColumn("{task.description}"),
        TimeElapsedColumn(),
        console=Console(stderr=True),
        transient=True,
    ) as bar:
        rows = {"": bar.add_task(label, total=None)}

        def update(event: ProgressEvent) -> None:
            row, text = event_line(event)
            if row not in rows:
                rows[row] = bar.add_task(row, total=None)
            bar.update(rows[row], description=f"{label}: {text}")

        yield update


def counting_bar(*extra: Any, transient: bool = False) -> Any:
    """A rich progress bar on stderr: what, the bar, done of all, `extra` columns, time left.

    Args:
        extra: More rich columns, after the count (e.g. the failed runs of a sweep).
        transient: Remove the bar when it closes.
    """
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    return Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        *extra,
        TimeElapsedColumn(),
        TextColumn("left"),
        TimeRemainingColumn(),
        console=Console(stderr=True),
        transient=transient,
    )


@contextmanager
def search_display(label: str, budget: int) -> Iterator[Callable[[Any], None]]:
    """A progress bar of an optimisation: evaluations of the budget, generation, best, time left.

    Args:
        label: Shown first, e.g. ``optimise small``.
        budget: The most evaluations the search makes.

    Yields:
        ``update(SearchProgress)`` for each finished generation, and ``update(str)`` for
        the steps after the search.
    """
    from jumpgen.experiments.optimise import SearchProgress

    with counting_bar(transient=True) as bar:
        task = bar.add_task(f"{label}: starting the cluster", total=budget)

        def update(event: Any) -> None:
            if isinstance(event, SearchProgress):
                bar.update(task, completed=event.evaluations, description=f"{label}: {event}")
            else:
                bar.update(task, description=f"{label}: {event}")

        yield update


def _fmt(x: Any, spec: str) -> str:
    return "-" if x is None else format(x, spec)


def summary_rows(
    summary: Mapping[str, Any], plans: Mapping[str, Mapping[str, Any]] | None = None
) -> list[tuple[str, ...]]:
    """One row per scenario: status and broken limits, jump height, knee peak, calibration.

    Args:
        summary: ``summary.json``.
        plans: Scenario key -> its ``plan.json`` (the plan's verdict; else the summary's copy).
    """
    from jumpgen.report.verdict import summary_verdicts

    verdicts = summary_verdicts(summary, plans)
    rows: list[tuple[str, ...]] = []
    for key, s in summary["scenarios"].items():
        cal = s["calibration"]
        v = verdicts[key]
        calibration = "-"
        if cal is not None:
            reached = "reached" if cal.get("reached", True) else "not reached"
            calibration = (
                f"{cal['parameter']} = {cal['value']:.5g} ({cal['iterations']} runs, {reached})"
            )
        rows.append(
            (
                key,
                v.headline,
                v.limits_text(sep="\n"),
                _fmt(s["jump_height_m"], ".3f"),
                _fmt(s["peak_power_w"].get("knee"), ".0f"),
                calibration,
            )
        )
    return rows


def _summary_method(summary: Mapping[str, Any]) -> str:
    from jumpgen.report.methods import summary_method

    return summary_method(summary)


def timing_line(summary: Mapping[str, Any], command_s: float) -> str:
    """Which time is which: the whole command's, then the experiment's (in the library)."""
    from jumpgen.report.durations import format_duration
    from jumpgen.report.html import experiment_time_s

    return (
        f"wall time of the command {format_duration(command_s)} (of which planning, "
        f"simulation and calibration {format_duration(experiment_time_s(summary))})"
    )


def print_summary(summary: Mapping[str, Any], out: Path, timing: bool = True) -> None:
    """Print the summary table (one row per scenario, every broken limit) and the timing line.

    One table per method, its title naming the method (`jumpgen.report.methods.method_label`).

    The plans' verdicts are read from ``out/<scenario>/plan.json`` (the folder in place).

    Args:
        summary: ``summary.json``.
        out: The results folder.
        timing: Also print `timing_line` (the command prints its own otherwise).
    """
    from rich.console import Console
    from rich.table import Table
    from rich.text import Text

    from jumpgen.report.methods import is_methods_summary, method_folders, method_label
    from jumpgen.report.verdict import read_plans

    if is_methods_summary(summary):
        folders = method_folders(out, summary)
        parts = {m: (entry, folders[m]) for m, entry in summary["methods"].items() if m in folders}
    else:
        parts = {_summary_method(summary): (summary, out)}
    tables = []
    for method, (entry, folder) in parts.items():
        plans = read_plans(folder, list(entry["scenarios"]))
        table = Table(title=f"{folder}: {method_label(method)}")
        for col in SUMMARY_COLUMNS:
            table.add_column(col)
        for row in summary_rows(entry, plans):
            table.add_row(*(Text(cell) for cell in row))
        tables.append(table)
    console = Console(stderr=True)
    for table in tables:
        console.print(table)
    if timing:
        console.print(timing_line(summary, command_elapsed_s()), highlight=False)
