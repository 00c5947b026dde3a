"""The tidy table of a sweep: one row per point and scenario, written as Parquet.

Columns, in order: the run's identity (``point``, ``run_id``, ``shared_with``, ``robot``,
``scenario``, ``calibrate``; ``shared_with`` is null for a run computed for its row, else the
run id of the computed run whose row it shares), the swept keys (named as in ``jumpgen
config``), ``status`` and ``message``, then every entry of the scenario's summary.json, nested
keys joined by dots (``peak_power_w.knee``, ``calibration.value``, with a simulated landing
``landing.peak_force_bw``, ``landing.peak_power_w.<joint>``). In a study with landing caps,
``landing_caps_met`` and ``landing_caps_broken`` follow ``message``. A failed run has ``status =
"failed"``, the error as its message and nulls elsewhere. Integers are int64, other numbers
float64, flags bool, the rest text (lists as JSON). Wall-clock times are not in the table (they
differ between identical runs); the sweep's sidecar JSON holds them.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from jumpgen.errors import ResultsError

SWEEP_PARQUET = "sweep.parquet"
SWEEP_JSON = "sweep.json"
OPTIMISE_JSON = "optimise.json"
"""``jumpgen optimise``'s description of its search (beside the best point's results)."""
HISTORY_PARQUET = "optimise_history.parquet"
"""``jumpgen optimise``'s every candidate, in this module's table format."""
IDENTITY = ("point", "run_id", "shared_with", "robot", "scenario", "calibrate")
OUTCOME = ("status", "message")
CAPS_MET = "landing_caps_met"
"""Whether a run met every landing cap of its study (only in a study with caps), and in
``jumpgen optimise``'s history whether a candidate met the problem's landing caps."""
CAPS_BROKEN = "landing_caps_broken"
"""The caps a run broke, ``name: what happened`` joined by ``; `` (empty when met)."""
CAPS = (CAPS_MET, CAPS_BROKEN)
TEXT = ("run_id", "shared_with", "robot", "scenario", "status", "message", CAPS_BROKEN)
"""Columns that are text even when every cell is null."""


def flatten(data: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested mappings to one level, keys joined by dots (lists are kept as lists)."""
    out: dict[str, Any] = {}
    for key, value in data.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            out.update(flatten(value, name + "."))
        else:
            out[name] = value
    return out


def _kind(values: Sequence[Any]) -> str:
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return "bool"
    if present and all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        return "int"
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in present):
        return "float"
    return "text"


def _cell(value: Any, kind: str) -> Any:
    if value is None:
        return None
    if kind == "float":
        return None if not math.isfinite(float(value)) else float(value)
    if kind in ("bool", "int"):
        return value
    return value if isinstance(value, str) else json.dumps(value)


def column_order(rows: Sequence[Mapping[str, Any]], keys: Sequence[str]) -> list[str]:
    """Identity, swept keys, outcome, the caps (when the rows have them), then the metrics."""
    caps = [c for c in CAPS if any(c in row for row in rows)]
    head = [*IDENTITY, *keys, *OUTCOME, *caps]
    rest = dict.fromkeys(c for row in rows for c in row if c not in head)
    return [*head, *rest]


def write_sweep_table(path: Path, rows: Sequence[Mapping[str, Any]], keys: Sequence[str]) -> Path:
    """Write the rows (already in table order) as Parquet.

    Raises:
        ResultsError: pyarrow is missing or the file cannot be written.
    """
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError as exc:  # a declared dependency: only a broken install gets here
        raise ResultsError(f"writing {path} needs pyarrow ({exc})") from None
    columns = column_order(rows, keys)
    arrays = {}
    for name in columns:
        values = [row.get(name) for row in rows]
        kind = "text" if name in TEXT else _kind(values)
        typ = {"float": pa.float64(), "int": pa.int64(), "bool": pa.bool_(), "text": pa.string()}[
            kind
        ]
        arrays[name] = pa.array([_cell(v, kind) for v in values], type=typ)
    try:
        pq.write_table(pa.table(arrays), path)
    except OSError as exc:
        raise ResultsError(f"cannot write {path}: {exc}") from None
    return path


def read_sweep_table(path: Path) -> list[dict[str, Any]]:
    """The rows of a sweep table, as dicts (nulls as None).

    Raises:
        ResultsError: The file is missing or not a Parquet table.
    """
    import pyarrow.parquet as pq

    try:
        return list(pq.read_table(path).to_pylist())
    except (OSError, ValueError) as exc:
        raise ResultsError(f"{path}: not a readable sweep table ({exc})") from None
