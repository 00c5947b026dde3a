"""The one rule for undefined values in a results folder.

An undefined measure (a ZMP without foot load, a flight time without a flight) is NaN in
memory. On disk it is ``nan`` in a CSV cell and ``null`` in JSON (JSON has no NaN; infinities
are undefined there too and also become ``null``). Read back, a CSV ``nan`` is NaN again and a
JSON ``null`` is None; `number_or_none` turns either, and anything else that is not a finite
number, into None for code that shows or compares saved values.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def format_number(x: float, digits: int) -> str:
    """A CSV cell: `x` with `digits` significant digits, ``nan`` when undefined."""
    return f"{x:.{digits}g}"


def format_numbers(column: np.ndarray, digits: int) -> list[str]:
    """The CSV cells of a column: `format_number` of each value.

    A float column is formatted as Python floats (``tolist``: the same doubles, the same
    text, about three times faster than formatting each numpy scalar); any other dtype value
    by value.
    """
    if column.dtype == np.float64:
        spec = f".{digits}g"
        return [format(x, spec) for x in column.tolist()]
    return [format_number(x, digits) for x in column]


def json_ready(x: Any) -> Any:
    """`x` with every non-finite float (NaN, ±inf) replaced by None, containers recursed."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: json_ready(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [json_ready(v) for v in x]
    return x


def number_or_none(x: Any) -> float | None:
    """A saved value as a finite float, None when it is null, NaN, ±inf, a bool or not a number."""
    if isinstance(x, bool) or not isinstance(x, int | float) or not math.isfinite(x):
        return None
    return float(x)
