"""Compare two results folders number by number: summary.json and every <scenario>/plan.json.

Usage: python scripts/compare_results.py BEFORE AFTER [--tol 1e-9] [--method M]

A two-method folder of ``jumpgen reproduce`` (summary.json ``layout = "methods"``, one
results folder per method, ``<method>/``) is compared through one method's folder: ``--method``
(default ``kinematic``, the paper's) picks it on either side, so a one-method folder of an
earlier version compares with the same method's part of a two-method one. Two two-method
folders without ``--method`` are compared whole (the top summary.json and every method's
files).

Every number (and every string, list length and key of BEFORE) of the JSON files must agree; numbers
to ``--tol``, absolute or relative to the larger magnitude. Wall-clock keys (``*wall*``,
``*duration*`` of the command) differ from run to run and are skipped. Exit 0 when equal,
1 with one line per difference otherwise.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

NEW = "new key (not compared): "
"""Prefix of a key only in the second folder: a new output, listed, not a difference."""
SKIPPED_KEYS = ("wall", "elapsed", "created", "version", "command_line", "out_dir", "path")


def _skipped(key: str) -> bool:
    return any(s in key.lower() for s in SKIPPED_KEYS)


def differences(a: Any, b: Any, where: str, tol: float) -> list[str]:
    """Every place where ``a`` and ``b`` differ (numbers beyond ``tol``)."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for key in sorted(set(a) | set(b)):
            if _skipped(str(key)):
                continue
            if key not in b:
                out.append(f"{where}.{key}: only in before (removed)")
            elif key not in a:
                out.append(f"{NEW}{where}.{key}")
            else:
                out += differences(a[key], b[key], f"{where}.{key}", tol)
        return out
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{where}: length {len(a)} != {len(b)}"]
        return [
            d
            for i, (x, y) in enumerate(zip(a, b, strict=True))
            for d in differences(x, y, f"{where}[{i}]", tol)
        ]
    numbers = (int, float)
    if isinstance(a, numbers) and isinstance(b, numbers) and not isinstance(a, bool):
        if math.isnan(a) and math.isnan(b):
            return []
        if abs(a - b) <= tol * max(1.0, abs(a), abs(b)):
            return []
        return [f"{where}: {a!r} != {b!r} (diff {b - a:.3g})"]
    return [] if a == b else [f"{where}: {a!r} != {b!r}"]


def json_files(folder: Path) -> list[Path]:
    """summary.json and the plan.json of each scenario, relative to ``folder``."""
    names = [p.relative_to(folder) for p in sorted(folder.glob("*/plan.json"))]
    if (folder / "summary.json").exists():
        names.insert(0, Path("summary.json"))
    return names


def methods_of(folder: Path) -> list[str] | None:
    """The methods of a two-method folder (their sub-folder names), None for a folder of one."""
    try:
        summary = json.loads((folder / "summary.json").read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(summary, dict) or summary.get("layout") != "methods":
        return None
    return [str(e.get("folder", m)) for m, e in summary.get("methods", {}).items()]


def method_folder(folder: Path, method: str) -> Path:
    """`folder` itself for a folder of one method, else its `method` sub-folder."""
    methods = methods_of(folder)
    if methods is None:
        return folder
    if method not in methods:
        raise SystemExit(f"{folder}: no method {method!r} (it holds {', '.join(methods)})")
    return folder / method


def all_json_files(folder: Path) -> list[Path]:
    """`json_files` of a folder and, for a two-method one, of each method's folder."""
    names = json_files(folder)
    for m in methods_of(folder) or []:
        names += [m / n for n in json_files(folder / m)]
    return names


def sides(before: Path, after: Path, method: str | None) -> tuple[Path, Path]:
    """The two folders to compare (each a method's folder, or both two-method folders)."""
    if method is None and methods_of(before) is not None and methods_of(after) is not None:
        return before, after
    return method_folder(before, method or "kinematic"), method_folder(after, method or "kinematic")


def main() -> int:
    """Compare the folders of the command line; print the differences; 1 if any."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before", type=Path)
    parser.add_argument("after", type=Path)
    parser.add_argument("--tol", type=float, default=1e-9)
    parser.add_argument(
        "--method",
        default=None,
        help="the method's folder of a two-method folder (default kinematic; two two-method "
        "folders: all)",
    )
    args = parser.parse_args()
    args.before, args.after = sides(args.before, args.after, args.method)
    before, after = all_json_files(args.before), all_json_files(args.after)
    diffs = (
        [f"files: {sorted(map(str, before))} != {sorted(map(str, after))}"]
        if before != after
        else []
    )
    count = 0
    for name in before:
        if not (args.after / name).exists():
            continue
        a = json.loads((args.before / name).read_text())
        b = json.loads((args.after / name).read_text())
        diffs += differences(a, b, str(name), args.tol)
        count += 1
    for line in diffs:
        print(line)
    diffs = [d for d in diffs if not d.startswith(NEW)]
    print(f"{count} files compared, {len(diffs)} differences (tol {args.tol:g})")
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())
