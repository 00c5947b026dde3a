"""Column tables (dict of equal-length arrays) to and from CSV files with a header row."""

from __future__ import annotations

import csv
from collections.abc import Collection, Mapping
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


TEXT_COLUMNS = ("phase",)
"""Columns jumpgen writes as text (the phase names of references.csv); all others are numbers."""

MAX_CELL_CHARS = 40
"""Longest cell shown in an error message (longer ones are cut)."""


def _cell(x: str) -> str:
    """A cell as it appears in a one-line error message (quoted, escaped, cut)."""
    return repr(x if len(x) <= MAX_CELL_CHARS else x[:MAX_CELL_CHARS] + "…")


def _read_rows(path: Path) -> list[tuple[int, list[str]]]:
    """Non-blank rows of a CSV file with their line numbers (1-based).

    Raises:
        ResultsError: The file is missing, unreadable, not UTF-8 text or not CSV.
    """
    try:
        if not path.is_file():
            raise ResultsError(f"missing file {path}")
        with path.open(newline="", encoding="utf-8") as fh:
            reader = csv.reader(fh, strict=True)
            rows = [(reader.line_num, row) for row in reader if row]
    except UnicodeDecodeError as exc:
        raise ResultsError(f"{path}: not a CSV text file (byte {exc.start} is not UTF-8)") from None
    except csv.Error as exc:
        raise ResultsError(f"{path}: malformed CSV ({exc})") from None
    except OSError as exc:
        raise ResultsError(f"{path}: cannot read ({exc.strerror or exc})") from None
    binary = next((line for line, row in rows if any("\0" in cell for cell in row)), None)
    if binary is not None:
        raise ResultsError(f"{path}: not a CSV text file (NUL byte on line {binary})")
    return rows


def read_csv(path: Path, text_columns: Collection[str] = TEXT_COLUMNS) -> dict[str, np.ndarray]:
    """Read a CSV written by `write_csv` (or `jumpgen.sim.write_sim_csv`).

    Args:
        path: The file.
        text_columns: Columns kept as text (object arrays); every other column must hold
            numbers only (``nan`` and ``inf`` included) and becomes a float array.

    Raises:
        ResultsError: The file is missing, unreadable, not UTF-8 text, not CSV, empty, has a
            repeated column name or a row of the wrong length, or a cell of a numeric column
            is not a number. The message is one line naming the file.
    """
    rows = _read_rows(path)
    if not rows:
        raise ResultsError(f"{path}: empty file, expected a header row")
    (_, header), body = rows[0], rows[1:]
    repeated = sorted({name for name in header if header.count(name) > 1})
    if repeated:
        raise ResultsError(f"{path}: header repeats column {_cell(repeated[0])}")
    for line, row in body:
        if len(row) != len(header):
            raise ResultsError(
                f"{path}: line {line} has {len(row)} fields, the header has {len(header)}"
            )
    out: dict[str, np.ndarray] = {}
    for j, name in enumerate(header):
        col = [r[j] for _, r in body]
        if name in text_columns:
            out[name] = np.array(col, dtype=object)
            continue
        try:
            out[name] = np.array([float(x) for x in col], dtype=float)
        except ValueError:
            line, cell = next((ln, r[j]) for ln, r in body if not _is_number(r[j]))
            raise ResultsError(
                f"{path}: column {_cell(name)}, line {line}: {_cell(cell)} is not a number"
            ) from None
    return out


def _is_number(x: str) -> bool:
    try:
        float(x)
    except ValueError:
        return False
    return True
