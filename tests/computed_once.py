"""One expensive computation per test session, shared by every pytest-xdist worker.

pytest-xdist's documented pattern for a session fixture that must run once: a folder that every
worker of the session sees (the parent of the workers' base temporary folders), a file lock,
and a result written there by the first worker that asks; a worker that asks later waits for
the lock and reads the result. Without xdist the folder is the session's own base temporary
folder, and the computation runs on first use.

A computation that raises leaves no result: the next worker that asks runs it again (and fails
the same way, where it fails), so an error is never read back as a result.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import shutil
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

RESULT = "result.json"
"""The computation's returned value, written into its folder when it finished."""


def session_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The folder every worker of this test session sees (xdist: the workers' common parent)."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base


@contextlib.contextmanager
def _locked(path: Path) -> Iterator[None]:
    with path.open("a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def computed_once(
    tmp_path_factory: pytest.TempPathFactory,
    name: str,
    compute: Callable[[Path], dict[str, Any]],
) -> tuple[Path, dict[str, Any]]:
    """`compute(folder)` run once per session, in `folder`; its folder and its JSON result.

    Args:
        tmp_path_factory: The session's temporary folders.
        name: The computation's folder name, unique in the session.
        compute: Writes what it makes into the folder it is given and returns a JSON-able dict.

    Returns:
        The folder and the dict `compute` returned (read back from JSON by later callers).
    """
    root = session_folder(tmp_path_factory)
    folder = root / name
    with _locked(root / f"{name}.lock"):
        if (folder / RESULT).is_file():
            return folder, json.loads((folder / RESULT).read_text(encoding="utf-8"))
        if folder.exists():  # a computation that raised
            shutil.rmtree(folder)
        folder.mkdir()
        result = compute(folder)
        (folder / f".{RESULT}").write_text(json.dumps(result), encoding="utf-8")
        (folder / f".{RESULT}").replace(folder / RESULT)
        return folder, result
