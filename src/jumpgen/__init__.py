"""jumpgen: whole-body vertical-jumping motions for humanoid robots, verified in MuJoCo."""

from __future__ import annotations

import os

from jumpgen.errors import JumpgenError

__version__ = "0.1.0"

GL_BACKENDS: tuple[str, ...] = ("egl", "osmesa", "glfw")
"""The MuJoCo rendering backends a user may name in ``MUJOCO_GL`` (egl: headless)."""
_MUJOCO_ACCEPTS = frozenset(
    {*GL_BACKENDS, "glx", "enable", "enabled", "on", "true", "1", "", "disable", "disabled"}
    | {"off", "false", "0"}
)
"""Every value MuJoCo's import accepts on Linux (it raises on any other)."""
_REFUSED_GL: str | None = None


def _screen_mujoco_gl() -> None:
    """Keep a bad ``MUJOCO_GL`` from breaking ``import mujoco`` (its import raises on one).

    Only rendering needs the backend, so the bad value is set aside (``MUJOCO_GL=disable``
    while jumpgen runs) and `check_gl_backend` reports it where a command renders.
    """
    global _REFUSED_GL
    value = os.environ.get("MUJOCO_GL")
    if value is not None and value.lower().strip() not in _MUJOCO_ACCEPTS:
        _REFUSED_GL = value
        os.environ["MUJOCO_GL"] = "disable"


def check_gl_backend() -> None:
    """Raise where rendering is needed and ``MUJOCO_GL`` names no backend.

    Raises:
        JumpgenError: One line naming ``MUJOCO_GL``, its value and the allowed values.
    """
    if _REFUSED_GL is not None:
        raise JumpgenError(
            f"MUJOCO_GL = {_REFUSED_GL!r}: not a MuJoCo rendering backend; allowed: "
            f"{', '.join(GL_BACKENDS)} (egl renders without a display; the report's frames "
            "need one of them)"
        )


_screen_mujoco_gl()

__all__ = ["GL_BACKENDS", "JumpgenError", "__version__", "check_gl_backend"]
