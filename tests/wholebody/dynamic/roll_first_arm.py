"""The built-in robot with each shoulder's roll joint before its pitch joint: a variant in a folder.

The built-in shoulder is pitch, then roll, then yaw, about one point; the variant swaps the
first two joints (the pitch joint's body now hangs from the roll joint's), so the arm's first
joint is a roll and the shoulder pitch role is the chain's second joint. At the stance (every
roll at zero) the arm's geometry is the built-in's.
"""

from __future__ import annotations

from pathlib import Path

from jumpgen.robot import BUILTIN_SPEC


def _joint_line(text: str, name: str) -> str:
    start = text.index(f'<joint name="{name}"')
    return text[start : text.index("/>", start) + 2]


def write_roll_first_robot(folder: Path) -> Path:
    """Write the variant's MJCF and spec into ``folder``; return the spec path."""
    src = BUILTIN_SPEC.parent
    text = (src / "wathlete.xml").read_text(encoding="utf-8")
    for side in ("l", "r"):
        pitch = _joint_line(text, f"{side}_shoulder_pitch")
        roll = _joint_line(text, f"{side}_shoulder_roll")
        text = text.replace(pitch, "@PITCH@").replace(roll, pitch).replace("@PITCH@", roll)
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "wathlete.xml").write_text(text, encoding="utf-8")
    (folder / "robot.toml").write_text(BUILTIN_SPEC.read_text(encoding="utf-8"), encoding="utf-8")
    return folder / "robot.toml"
