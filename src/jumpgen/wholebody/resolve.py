"""Transitional alias of `jumpgen.wholebody.resolution` (`resolve_wholebody` moved there).

Kept only for tests outside ``tests/wholebody`` that still import this name; delete it once
they import `jumpgen.wholebody.resolution`.
"""

from __future__ import annotations

from jumpgen.wholebody.resolution import resolve_wholebody

__all__ = ["resolve_wholebody"]
