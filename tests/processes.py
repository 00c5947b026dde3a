"""Processes a test started, found from /proc: what must be gone when the test ends."""

from __future__ import annotations

from pathlib import Path


def session_members(sid: int) -> list[int]:
    """Live processes (not zombies) of the session or process group `sid` (from /proc)."""
    members = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if fields[0] not in "ZX" and sid in (int(fields[2]), int(fields[3])):
            members.append(int(stat.parent.name))
    return members
