"""The built-in robot described with four contact points per foot: a variant made in a folder.

Each of today's toe and heel spheres (and their sites) becomes two, ``CORNER_Y_M`` to either
side of it (the sole's corners, in the foot frame); the spec names the eight points
``front_out``, ``front_in``, ``back_out``, ``back_in`` (none is called toe or heel), the front
ones staying on the floor on the tiptoe. The tiptoe pivot (the mean of a foot's front points)
is then today's toe site itself, and the mean of its back points today's heel site.
"""

from __future__ import annotations

from pathlib import Path

from jumpgen.robot import BUILTIN_SPEC

CORNER_Y_M = 0.02
"""Half the distance between a front (or back) point pair across the foot [m]."""
OLD_POINTS = {"toe": "front", "heel": "back"}
"""Today's point -> the name stem of its two corners."""
POINT_NAMES = ("front_out", "front_in", "back_out", "back_in")
TIPTOE_NAMES = ("front_out", "front_in")
SPEC_SITES = """[sites]
front_out = { left = "l_front_out", right = "r_front_out", on_tiptoe = true }
front_in = { left = "l_front_in", right = "r_front_in", on_tiptoe = true }
back_out = { left = "l_back_out", right = "r_back_out", on_tiptoe = false }
back_in = { left = "l_back_in", right = "r_back_in", on_tiptoe = false }
"""
OLD_SITES = """[sites]
toe = { left = "l_toe", right = "r_toe" }
heel = { left = "l_heel", right = "r_heel" }
"""


def _corners(text: str, side: str, old: str, x: str, z: str) -> str:
    """The MJCF with one foot's `old` sphere and site replaced by its two corners."""
    prefix = side[0]
    sphere = f'<geom name="{prefix}_{old}" class="contact" pos="{x} 0 {z}"/>'
    site = f'<site name="{prefix}_{old}" pos="{x} 0 {z}" size="0.005"/>'
    assert sphere in text and site in text
    out = 1.0 if side == "left" else -1.0  # outward: +y on the left foot, -y on the right
    spheres, sites = [], []
    for where, sign in (("out", out), ("in", -out)):
        name = f"{prefix}_{OLD_POINTS[old]}_{where}"
        pos = f"{x} {sign * CORNER_Y_M:g} {z}"
        spheres.append(f'<geom name="{name}" class="contact" pos="{pos}"/>')
        sites.append(f'<site name="{name}" pos="{pos}" size="0.005"/>')
    return text.replace(sphere, "".join(spheres)).replace(site, "".join(sites))


def write_four_point_robot(folder: Path) -> Path:
    """Write the variant's MJCF and spec into `folder`; return the spec path."""
    src = BUILTIN_SPEC.parent
    text = (src / "wathlete.xml").read_text(encoding="utf-8")
    for side in ("left", "right"):
        for old in OLD_POINTS:
            text = _corners(text, side, old, "0.16" if old == "toe" else "-0.04", "-0.0463")
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "wathlete.xml").write_text(text, encoding="utf-8")
    spec = BUILTIN_SPEC.read_text(encoding="utf-8")
    assert OLD_SITES in spec
    (folder / "robot.toml").write_text(spec.replace(OLD_SITES, SPEC_SITES), encoding="utf-8")
    return folder / "robot.toml"
