"""Column tables (dict of equal-length arrays) to and from CSV files with a header row."""

from __future__ import annotations

import csv
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from jumpgen.errors import ResultsError


def write_csv(path: Path, columns: Mapping[str, np.ndarray | list[str]]) -> None:
    """Write equal-length columns to a CSV file with a header row.

    Numbers are written with 10 significant digits; string columns as they are.

    Raises:
        ValueError: The columns have different lengths.
    """
    names = list(columns)
    cols = [np.asarray(columns[n]) for n in names]
    n = {len(c) for c in cols}
    if len(n) > 1:
        raise ValueError(f"columns of {path.name} differ in length: {sorted(n)}")
    text_cols = [
        [f"{x:.10g}" for x in c] if c.dtype.kind in "fiub" else [str(x) for x in c] for c in cols
    ]
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(names)
        w.writerows(zip(*text_cols, strict=True))


def read_csv(path: Path) -> dict[str, np.ndarray]:
    """Read a CSV written by `write_csv`; numeric columns become float arrays.

    Raises:
        ResultsError: The file is missing, empty, or has rows of the wrong length.
    """
    if not path.is_file():
        raise ResultsError(f"missing file {path}")
    with path.open(newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    if not rows:
        raise ResultsError(f"{path}: empty file, expected a header row")
    header, body = rows[0], rows[1:]
    if any(len(r) != len(header) for r in body):
        raise ResultsError(f"{path}: a row does not have {len(header)} fields")
    out: dict[str, np.ndarray] = {}
    for j, name in enumerate(header):
        col = [r[j] for r in body]
        try:
            out[name] = np.array([float(x) for x in col])
        except ValueError:
            out[name] = np.array(col, dtype=object)
    return out
