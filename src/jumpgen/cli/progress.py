"""What the `run` and `reproduce` commands show on stderr: a live progress line, a summary table."""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any

SUMMARY_COLUMNS = ("scenario", "status", "jump height [m]", "knee peak [W]", "calibration")
"""Columns of the closing summary table."""


@contextmanager
def progress_display(label: str) -> Iterator[Callable[[str], None]]:
    """Show a transient spinner line on stderr; yield the ``progress(message)`` callback.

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
        task = bar.add_task(label, total=None)

        def update(message: str) -> None:
            bar.update(task, description=f"{label}: {message}")

        yield update


def _fmt(x: Any, spec: str) -> str:
    return "-" if x is None else format(x, spec)


def summary_rows(summary: Mapping[str, Any]) -> list[tuple[str, str, str, str, str]]:
    """One row per scenario of a summary: status, jump height, knee peak, calibration."""
    rows = []
    for key, s in summary["scenarios"].items():
        cal = s["calibration"]
        rows.append(
            (
                key,
                s["status"],
                _fmt(s["jump_height_m"], ".3f"),
                _fmt(s["peak_power_w"].get("knee"), ".0f"),
                "-"
                if cal is None
                else f"{cal['parameter']} = {cal['value']:.5g} ({cal['iterations']} runs)",
            )
        )
    return rows


def print_summary(summary: Mapping[str, Any], out: Path) -> None:
    """Print one row per scenario (status, jump height, knee peak, calibration) to stderr."""
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"{out} ({summary['wall_time_s']:.1f} s)")
    for col in SUMMARY_COLUMNS:
        table.add_column(col)
    for row in summary_rows(summary):
        table.add_row(*row)
    Console(stderr=True).print(table)
