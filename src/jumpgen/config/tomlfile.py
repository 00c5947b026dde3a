"""Reading a TOML input file (robot spec, study, optimise problem) with one-line errors."""

from __future__ import annotations

import stat
import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Any

_KINDS = (
    (stat.S_ISDIR, "a folder"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISFIFO, "a named pipe"),
    (stat.S_ISSOCK, "a socket"),
    (stat.S_ISREG, "a file"),
)


def what_is(path: Path) -> str:
    """What is at `path`, in words: ``"not found"``, ``"a folder"``, ``"a file"``, ...

    Links are followed (a broken link is "not found").

    Raises:
        OSError: The path cannot be examined (e.g. under an unreadable folder).
    """
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        return "not found"
    except NotADirectoryError:
        return "not found (a part of the path is a file)"
    return next((kind for test, kind in _KINDS if test(mode)), "not a regular file")


def not_a_file(path: Path, expected: str) -> str | None:
    """None if `path` is a regular file, else one line saying what it is and what was expected.

    E.g. ``"file not found"``, ``"is a folder, not a TOML file"``.

    Raises:
        OSError: The path cannot be examined.
    """
    kind = what_is(path)
    if kind == "a file":
        return None
    if kind.startswith("not found"):
        return "file " + kind
    return f"is {kind}, not {expected}"


def read_toml(
    path: Path, fail: Callable[[str], Exception], expected: str = "a TOML file"
) -> tuple[str, dict[str, Any]]:
    """The text and the parsed table of a TOML file.

    Args:
        path: The file.
        fail: Builds the error to raise from a one-line reason ("file not found", ...).
        expected: What the file should be, for the reason ("is a folder, not a TOML file").

    Raises:
        Exception: ``fail(reason)``: the file is missing, not a regular file, unreadable,
            not UTF-8 or not TOML.
    """
    try:  # stat() too raises on a path under an unreadable folder
        problem = not_a_file(path, expected)
        if problem is not None:
            raise fail(problem)
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise fail(f"not a UTF-8 text file ({exc.reason})") from None
    except OSError as exc:
        raise fail(f"cannot be read ({exc.strerror or type(exc).__name__})") from None
    try:
        return text, tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise fail(f"not valid TOML ({' '.join(str(exc).split())})") from None
