"""Compare two results folders number by number: summary.json and every <scenario>/plan.json.

Usage: python scripts/compare_results.py BEFORE AFTER [--tol 1e-9]

Every number (and every string, list length and key) of the JSON files must agree; numbers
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
            if key not in a or key not in b:
                out.append(f"{where}.{key}: only in {'after' if key in b else 'before'}")
            else:
                out += differences(a[key], b[key], f"{where}.{key}", tol)
        return out
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{where}: length {len(a)} != {len(b)}"]
        return [d for i, (x, y) in enumerate(zip(a, b, strict=True)) for d in differences(x, y, f"{where}[{i}]", tol)]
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


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before", type=Path)
    parser.add_argument("after", type=Path)
    parser.add_argument("--tol", type=float, default=1e-9)
    args = parser.parse_args()
    before, after = json_files(args.before), json_files(args.after)
    diffs = [f"files: {sorted(map(str, before))} != {sorted(map(str, after))}"] if before != after else []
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
    print(f"{count} files compared, {len(diffs)} differences (tol {args.tol:g})")
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())
