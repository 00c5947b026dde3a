"""The whole-body method of a results folder: its headline words and the two-method layout.

`jumpgen reproduce` writes one folder per method (``<method>/``, each a complete results
folder) under a top folder whose summary.json has ``layout = "methods"`` and ``methods`` ->
each method's scenarios (docs/results-format.md). Every headline names the method with
`method_label`.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from jumpgen.errors import ResultsError

METHOD_LABELS = {
    "kinematic": "paper's method (kinematic, Eqs. 4–10)",
    "dynamic": "dynamic resolution (this project's extension)",
}
"""The words that name each ``wholebody.method`` in every headline."""
SHORT_LABELS = {"kinematic": "paper's (kinematic)", "dynamic": "dynamic"}
"""The short names of the methods in table columns."""
METHODS_LAYOUT = "methods"
"""summary.json ``layout`` of a folder holding one sub-folder per method."""
DEFAULT_METHOD = "kinematic"
"""The method of a folder that does not say (written before the methods were named)."""


def _mapping(x: Any) -> Mapping[str, Any]:
    return x if isinstance(x, Mapping) else {}


def summary_method(summary: Mapping[str, Any]) -> str:
    """The method of a one-method summary: ``method``, else its configuration's."""
    method = summary.get("method")
    if isinstance(method, str):
        return method
    configured = _mapping(_mapping(summary.get("config")).get("wholebody")).get("method")
    return configured if isinstance(configured, str) else DEFAULT_METHOD


def method_label(method: str) -> str:
    """The headline words of a method, e.g. ``paper's method (kinematic, Eqs. 4–10)``."""
    return METHOD_LABELS.get(method, f"method {method}")


def short_label(method: str) -> str:
    """A method's name in a table column, e.g. ``dynamic``."""
    return SHORT_LABELS.get(method, method)


def is_methods_summary(summary: Mapping[str, Any]) -> bool:
    """Whether a summary.json is the top of a two-method folder."""
    return summary.get("layout") == METHODS_LAYOUT and isinstance(summary.get("methods"), Mapping)


def method_folders(folder: Path, summary: Mapping[str, Any]) -> dict[str, Path]:
    """Method -> its folder, in the summary's order.

    Raises:
        ResultsError: ``methods`` is empty, or an entry names no folder below `folder`.
    """
    methods = _mapping(summary.get("methods"))
    if not methods:
        raise ResultsError(f"results folder {folder}: summary.json: empty 'methods' table")
    out = {}
    for method, entry in methods.items():
        sub = _mapping(entry).get("folder", method)
        path = Path(folder) / str(sub)
        if not isinstance(sub, str) or Path(sub).is_absolute() or ".." in Path(sub).parts:
            raise ResultsError(
                f"results folder {folder}: summary.json: methods.{method}.folder {sub!r} is "
                "not a sub-folder name"
            )
        out[str(method)] = path
    return out


def methods_hint(folder: Path, summary: Mapping[str, Any]) -> str:
    """What to name instead of a two-method folder where one method's folder is needed."""
    names = [str(Path(folder) / m) for m in _mapping(summary.get("methods"))]
    return (
        f"{folder} holds one results folder per method ({', '.join(names)}): name the "
        "method's folder"
    )


def read_methods_summary(folder: Path) -> Mapping[str, Any] | None:
    """The top summary.json of `folder` if it is a two-method folder, else None (no checks)."""
    import json

    try:
        data = json.loads((Path(folder) / "summary.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, Mapping) and is_methods_summary(data) else None


def expand_methods(folders: list[Path]) -> list[Path]:
    """`folders` with each two-method folder replaced by its methods' folders, in order.

    Raises:
        ResultsError: A two-method folder names a method folder that is not a sub-folder.
    """
    out: list[Path] = []
    for folder in folders:
        top = read_methods_summary(folder)
        out += list(method_folders(folder, top).values()) if top is not None else [folder]
    return out
