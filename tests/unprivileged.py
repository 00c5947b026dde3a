"""Permission tests as a user that file modes apply to (root ignores them).

`unprivileged()` runs its body with the effective user and group ids of ``nobody`` when the
tests run as root (the real ids stay root, so they can be restored), and as they are
otherwise; it skips the test, with the reason, where neither can be arranged.
`shared_folder()` makes a folder such a user may enter (pytest's tmp_path is private).
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest

NOBODY = 65534


@contextlib.contextmanager
def unprivileged(enabled: bool = True) -> Iterator[None]:
    """Run the body as ``nobody`` when running as root (as is, when `enabled` is false)."""
    if not enabled or os.geteuid() != 0:
        yield
        return
    if not hasattr(os, "seteuid"):
        pytest.skip("running as root without os.seteuid: permissions cannot be tested")
    try:
        os.setegid(NOBODY)
        os.seteuid(NOBODY)
    except OSError as exc:
        os.setegid(0)
        pytest.skip(f"running as root and cannot drop to uid {NOBODY}: {exc}")
    try:
        yield
    finally:
        os.seteuid(0)
        os.setegid(0)


@contextlib.contextmanager
def shared_folder(prefix: str) -> Iterator[Path]:
    """A new folder every user may enter, removed afterwards whatever its modes became."""
    folder = Path(tempfile.mkdtemp(prefix=prefix))
    folder.chmod(0o777)
    try:
        yield folder
    finally:
        for p in [folder, *folder.rglob("*")]:
            if not p.is_symlink():
                p.chmod(0o755)
        shutil.rmtree(folder)
