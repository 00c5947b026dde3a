"""jumpgen: whole-body vertical-jumping motions for humanoid robots, verified in MuJoCo."""

from __future__ import annotations

from jumpgen.errors import JumpgenError

__version__ = "0.1.0"

__all__ = ["JumpgenError", "__version__"]
