"""A mass variant of the built-in robot: its spec with ``[model] mass_scale`` (test helper)."""

from __future__ import annotations

from pathlib import Path

from jumpgen.robot import BUILTIN_SPEC


def scaled_spec(folder: Path, scale: object) -> Path:
    """Write ``folder/robot.toml``: the built-in spec on the built-in MJCF, mass × `scale`.

    `scale` is written as given (a bad value is for the spec's errors).
    """
    text = BUILTIN_SPEC.read_text(encoding="utf-8").replace(
        'mjcf = "wathlete.xml"', f'mjcf = "{BUILTIN_SPEC.parent / "wathlete.xml"}"'
    )
    path = folder / "robot.toml"
    path.write_text(f"{text}\n[model]\nmass_scale = {scale}\n", encoding="utf-8")
    return path
