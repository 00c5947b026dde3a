"""The one reader and writer of the CSV files of a results folder (header row, one row per sample).

`write_csv` writes the columns of a `CsvSchema` in its order (numbers with the schema's
significant digits, undefined ones as ``nan``, text as it is); `read_csv` reads any of them
back, checking every cell, with one-line `ResultsError` messages naming the file.
"""

from __future__ import annotations

import csv
from collections.abc import Collection, Mapping, Sequence
from pathlib import Path

import numpy as np
import numpy.typing as npt

from jumpgen.errors import ResultsError
from jumpgen.results.schema import CSV_FILES, JOINT, POINT, SITE, CsvSchema
from jumpgen.results.values import format_numbers

Columns = dict[str, np.ndarray]
ArrayLike = npt.NDArray[np.generic] | Sequence[str] | Sequence[float]

TEXT_COLUMNS = frozenset().union(*(s.text_columns for s in CSV_FILES))
"""Columns jumpgen writes as text (the phase names of references.csv); all others are numbers."""

MAX_CELL_CHARS = 40
"""Longest cell shown in an error message (longer ones are cut)."""


def header_items(schema: CsvSchema, names: Sequence[str]) -> tuple[list[str], list[str]]:
    """The joints and sites a header names, checked against the schema.

    Args:
        schema: The file's schema.
        names: The header, in order.

    Returns:
        The joint names and the site names, in the order the header holds them.

    Raises:
        ValueError: The header is not the schema's columns for any joints and sites.
    """
    items: dict[str, list[str]] = {}
    k = 0
    for group in schema.groups:
        templates = [c.name for c in group.columns]
        placeholder = group.columns[0].placeholder
        if placeholder is None:
            if list(names[k : k + len(templates)]) != templates:
                break
            k += len(templates)
            continue
        found: list[str] = []
        while k + len(templates) <= len(names):
            item = _item(templates[0], placeholder, names[k])
            if item is None or [t.replace(placeholder, item) for t in templates] != list(
                names[k : k + len(templates)]
            ):
                break
            found.append(item)
            k += len(templates)
        items.setdefault(placeholder, found)  # a later group must repeat the same items
    joints, sites = items.get(JOINT, []), items.get(SITE, [])
    expected = schema.header(joints, sites, items.get(POINT, []))
    if list(names) != expected:
        at = next(
            (i for i, (a, b) in enumerate(zip(names, expected, strict=False)) if a != b),
            min(len(names), len(expected)),
        )
        got = names[at] if at < len(names) else "the end of the header"
        want = expected[at] if at < len(expected) else "no further column"
        raise ValueError(
            f"{schema.file_name}: column {at + 1} is {got!r}, docs/results-format.md "
            f"(jumpgen.results.schema) has {want!r} there"
        )
    return joints, sites


def _item(template: str, placeholder: str, name: str) -> str | None:
    """The joint or site that turns `template` into `name`, None if none does."""
    head, _, tail = template.partition(placeholder)
    if not (name.startswith(head) and name.endswith(tail)) or len(name) <= len(head) + len(tail):
        return None
    item = name[len(head) : len(name) - len(tail)]
    # A bare ``<joint>`` column is a joint's name itself; ``kind:...`` names belong to the
    # groups after it (``tau:<joint>``, ``grf:<site>_x``).
    return None if ":" in item else item


def write_csv(path: Path, schema: CsvSchema, columns: Mapping[str, ArrayLike]) -> Path:
    """Write the columns of one file of the schema, with a header row.

    Numbers are written with ``schema.digits`` significant digits (NaN as ``nan``), the
    schema's text columns as they are.

    Args:
        path: The file.
        schema: The file's columns; `columns` must be exactly these, in this order, for
            some joints and sites.
        columns: Equal-length columns.

    Returns:
        The path written.

    Raises:
        ValueError: The columns are not the schema's or differ in length (a writer's bug).
    """
    names = list(columns)
    header_items(schema, names)
    cols = [np.asarray(columns[n]) for n in names]
    lengths = {len(c) for c in cols}
    if len(lengths) > 1:
        raise ValueError(f"columns of {path.name} differ in length: {sorted(lengths)}")
    text = schema.text_columns
    cells = [
        [str(x) for x in c] if n in text else format_numbers(c, schema.digits)
        for n, c in zip(names, cols, strict=True)
    ]
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(names)
        w.writerows(zip(*cells, strict=True))
    return path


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


def read_csv(path: Path, text_columns: Collection[str] = TEXT_COLUMNS) -> Columns:
    """Read a CSV file written by `write_csv`.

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
    out: Columns = {}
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
