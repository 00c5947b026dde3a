"""The one formatter of durations shown to a user (timing lines, the report header)."""

from __future__ import annotations

import math


def format_duration(seconds: float | None) -> str:
    """A duration as a person reads it: ``0.84 s``, ``14.5 s``, ``2 min 20 s``, ``1 h 02 min``.

    Args:
        seconds: The duration [s]; None, NaN or negative gives ``–``.
    """
    if seconds is None or not math.isfinite(seconds) or seconds < 0:
        return "–"
    if seconds < 10:
        return f"{seconds:.2f} s"
    if seconds < 60:
        return f"{seconds:.1f} s"
    whole = round(seconds)
    if whole < 3600:
        return f"{whole // 60} min {whole % 60:02d} s"
    minutes = round(seconds / 60)
    return f"{minutes // 60} h {minutes % 60:02d} min"
