"""Writing the JSON files of a results folder (``summary.json``, ``plan.json``)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from jumpgen.results.values import json_ready


def write_json(path: Path, data: Any) -> Path:
    """Write indented JSON, undefined numbers (NaN, ±inf) as ``null`` (`jumpgen.results.values`).

    Returns:
        The path written.
    """
    path.write_text(json.dumps(json_ready(data), indent=2) + "\n", encoding="utf-8")
    return path
