"""Atomic output folders: results are written to a temporary sibling, then renamed into place."""

from __future__ import annotations

import contextlib
import logging
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

from jumpgen.errors import JumpgenError

logger = logging.getLogger(__name__)


@contextlib.contextmanager
def atomic_dir(out: str | Path) -> Iterator[Path]:
    """Yield a fresh temporary folder that replaces ``out`` only if the block succeeds.

    On any exception the temporary folder is removed and an existing ``out`` is left exactly
    as it was; on success an existing ``out`` is replaced as a whole.

    Args:
        out: The final output folder.

    Raises:
        JumpgenError: ``out`` exists and is not a folder, or its parent cannot be created.
    """
    final = Path(out).resolve()
    if final.exists() and not final.is_dir():
        raise JumpgenError(f"--out {out}: exists and is not a folder")
    try:
        final.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise JumpgenError(f"--out {out}: cannot create its parent folder ({exc})") from None
    tmp = Path(tempfile.mkdtemp(prefix=f".{final.name}.tmp-", dir=final.parent))
    try:
        yield tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    _swap_into_place(tmp, final)


def _swap_into_place(tmp: Path, final: Path) -> None:
    backup = None
    if final.exists():
        backup = Path(tempfile.mkdtemp(prefix=f".{final.name}.old-", dir=final.parent))
        backup.rmdir()
        os.replace(final, backup)
    os.replace(tmp, final)
    if backup is not None:
        shutil.rmtree(backup, ignore_errors=True)
    logger.info("wrote %s", final)
