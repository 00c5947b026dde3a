"""Reading a TOML input file (robot spec, study, optimise problem) with one-line errors."""

from __future__ import annotations

import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Any


def read_toml(path: Path, fail: Callable[[str], Exception]) -> tuple[str, dict[str, Any]]:
    """The text and the parsed table of a TOML file.

    Args:
        path: The file.
        fail: Builds the error to raise from a one-line reason ("file not found", ...).

    Raises:
        Exception: ``fail(reason)``: the file is missing, unreadable, not UTF-8 or not TOML.
    """
    try:  # is_file() too raises on a path under an unreadable folder
        if not path.is_file():
            raise fail("file not found")
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise fail(f"not a UTF-8 text file ({exc.reason})") from None
    except OSError as exc:
        raise fail(f"cannot be read ({exc.strerror or type(exc).__name__})") from None
    try:
        return text, tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise fail(f"not valid TOML ({' '.join(str(exc).split())})") from None
