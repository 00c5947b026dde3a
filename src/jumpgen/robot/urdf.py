"""A maker's URDF as both models read it: one tree, checked and (on request) repaired once.

Pinocchio (`jumpgen.robot.loading`) and MuJoCo (`jumpgen.robot.model_import`) are given the
same tree (`read_urdf`), so whatever jumpgen changes in the maker's file changes both models
alike:

* a ``<limit>`` with lower above upper is refused (MuJoCo would drop it, Pinocchio keep it);
* a ``<mimic>`` element is dropped: jumpgen drives every joint by its own servo (a fixed
  joint's ``<limit>`` and ``<mimic>``, as on Talos' fingertips, mean nothing to either);
* a physically invalid inertia is refused, or repaired on request (`jumpgen.robot.inertia`);
* a joint that moves no mass (MuJoCo cannot simulate it) is refused, or made fixed on request;
* on request, a base frame that faces −x is turned half a turn under a new root link;
* the URDF's own ``<mujoco>`` extension (e.g. ``<compiler balanceinertia="true"/>``) is kept,
  and jumpgen's compiler settings are merged into it (`mujoco_extension`).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from jumpgen.errors import RobotSpecError
from jumpgen.robot.inertia import InertiaProblem, check_inertias

MOVING_JOINT_TYPES: tuple[str, ...] = ("revolute", "continuous", "prismatic")
"""URDF joint types that move (a ``fixed`` or ``floating`` joint's ``<limit>`` is ignored)."""
TURNED_BASE = "jumpgen_base"
"""The root link `Repairs.turn_base` adds (the free base of both models)."""
CONTINUOUS_PLACEHOLDER_RAD = math.pi
"""The range a ``continuous`` joint is given in Pinocchio's model only so that it is one
revolute coordinate (not cos/sin); jumpgen replaces it by the spec's range or none."""


@dataclass(frozen=True)
class Repairs:
    """What a spec asks jumpgen to repair in a maker's URDF (``[model]``), in both models.

    Attributes:
        balance_inertia: Replace physically invalid inertias by their isotropic mean
            (`jumpgen.robot.inertia`).
        fix_massless_joints: Make a joint that moves no mass fixed (`massless_joints`).
        turn_base: Put the maker's root link half a turn about z under a new massless root
            link `TURNED_BASE` (a model whose base frame faces −x, iCub's ``root_link``):
            jumpgen plans with the robot facing +x, its left at +y.
    """

    balance_inertia: bool = False
    fix_massless_joints: bool = False
    turn_base: bool = False


NO_REPAIRS = Repairs()


@dataclass(frozen=True)
class UrdfTree:
    """The maker's URDF as both models read it.

    Attributes:
        root: The ``<robot>`` element (mimics dropped, inertias repaired on request).
        repaired: The links whose inertias were repaired (``balance_inertia``).
        balance_requested: Whether the URDF's own ``<mujoco><compiler
            balanceinertia="true">`` asks for the repair.
        fixed_joints: The joints made fixed (``fix_massless_joints``: they move no mass).
    """

    root: ET.Element
    repaired: tuple[InertiaProblem, ...]
    balance_requested: bool
    fixed_joints: tuple[str, ...] = ()


def urdf_balance_requested(root: ET.Element) -> bool:
    """Whether the URDF's ``<mujoco><compiler balanceinertia="true"/>`` asks for the repair."""
    for ext in root.findall("mujoco"):
        for compiler in ext.findall("compiler"):
            if compiler.get("balanceinertia", "false").strip().lower() == "true":
                return True
    return False


def check_urdf_limits(root: ET.Element, urdf: Path) -> None:
    """Raise on a revolute or prismatic joint whose ``<limit>`` has lower above upper.

    MuJoCo would silently drop such a range (the joint becomes unlimited) and Pinocchio keep
    it inverted; neither is what the maker meant.
    """
    for joint in root.iter("joint"):
        limit = joint.find("limit")
        if joint.get("type") not in ("revolute", "prismatic") or limit is None:
            continue
        try:
            lo, hi = float(limit.get("lower", "0")), float(limit.get("upper", "0"))
        except ValueError:
            raise RobotSpecError(
                f"URDF {urdf}: joint {joint.get('name')!r}: <limit lower={limit.get('lower')!r} "
                f"upper={limit.get('upper')!r}> are not numbers"
            ) from None
        if lo > hi:
            unit = "rad" if joint.get("type") == "revolute" else "m"
            raise RobotSpecError(
                f'URDF {urdf}: joint {joint.get("name")!r} has <limit lower="{lo:g}" '
                f'upper="{hi:g}"> ({unit}): the lower limit is above the upper; swap them'
            )


def _drop_mimics(root: ET.Element) -> None:
    for joint in root.iter("joint"):
        for mimic in joint.findall("mimic"):
            joint.remove(mimic)


def _link_mass(link: ET.Element | None) -> float:
    inertial = None if link is None else link.find("inertial")
    mass = None if inertial is None else inertial.find("mass")
    try:
        return 0.0 if mass is None else abs(float(mass.get("value", "0")))
    except ValueError:
        return 0.0


def massless_joints(root: ET.Element) -> dict[str, tuple[str, ...]]:
    """Moving joint -> the links it moves, for every joint that moves no mass at all.

    MuJoCo cannot simulate a moving body whose subtree has no mass ("mass and inertia of
    moving bodies must be larger than mjMINVAL"; Romeo's finger links); Pinocchio accepts it.
    """
    links = {link.get("name", ""): link for link in root.iter("link")}
    children: dict[str, list[str]] = {}
    moving = []
    for joint in root.findall("joint"):
        parent, child = joint.find("parent"), joint.find("child")
        if parent is None or child is None:
            continue
        child_link = child.get("link", "")
        children.setdefault(parent.get("link", ""), []).append(child_link)
        if joint.get("type") in MOVING_JOINT_TYPES:
            moving.append((joint.get("name", ""), child_link))

    def subtree(link: str) -> list[str]:
        out, todo = [], [link]
        while todo:
            name = todo.pop()
            out.append(name)
            todo.extend(children.get(name, []))
        return out

    out = {}
    for name, child_link in moving:
        below = subtree(child_link)
        if not any(_link_mass(links.get(b)) > 0 for b in below):
            out[name] = tuple(below)
    return out


def _fix_massless(root: ET.Element, urdf: Path, fix: bool) -> tuple[str, ...]:
    """Make every joint that moves no mass fixed if `fix`, else raise on the first."""
    found = massless_joints(root)
    if not found:
        return ()
    if not fix:
        name, below = next(iter(found.items()))
        others = len(found) - 1
        more = f" (and {others} other joint{'s' if others > 1 else ''})" if others else ""
        raise RobotSpecError(
            f"URDF {urdf}: joint {name!r} moves only massless links ({', '.join(below)})"
            f"{more}; MuJoCo cannot simulate a moving body without mass: to make such joints "
            "fixed in both models, set [model] fix_massless_joints = true in the spec "
            "(robot init --fix-massless-joints)"
        )
    for joint in root.findall("joint"):
        if joint.get("name") in found:
            joint.set("type", "fixed")
    return tuple(found)


def _turn_base(root: ET.Element, urdf: Path) -> None:
    """Add `TURNED_BASE` holding the maker's root link half a turn about z (fixed joint)."""
    children = {c.get("link") for j in root.findall("joint") if (c := j.find("child")) is not None}
    tops = [
        link.get("name", "") for link in root.findall("link") if link.get("name") not in children
    ]
    if len(tops) != 1:
        raise RobotSpecError(f"URDF {urdf}: {len(tops)} root links ({', '.join(tops)}); one needed")
    ET.SubElement(root, "link", name=TURNED_BASE)
    joint = ET.SubElement(root, "joint", name=f"{TURNED_BASE}_turn", type="fixed")
    ET.SubElement(joint, "parent", link=TURNED_BASE)
    ET.SubElement(joint, "child", link=tops[0])
    ET.SubElement(joint, "origin", xyz="0 0 0", rpy=f"0 0 {math.pi!r}")


def read_urdf(urdf: Path, repairs: Repairs = NO_REPAIRS) -> UrdfTree:
    """Parse and check a maker's URDF into the tree both models read.

    Args:
        urdf: The maker's file.
        repairs: The spec's repairs (`Repairs`); the URDF's own ``<compiler
            balanceinertia="true"/>`` asks for ``balance_inertia`` too.

    Raises:
        RobotSpecError: Not valid XML, no ``<robot>``, an inverted limit or (without the
            repairs) a physically invalid inertia or a joint that moves no mass; one line.
    """
    try:
        root = ET.parse(urdf).getroot()
    except ET.ParseError as exc:
        raise RobotSpecError(f"URDF {urdf}: not valid XML ({exc})") from None
    if root.tag != "robot":
        raise RobotSpecError(f"URDF {urdf}: no <robot> element")
    check_urdf_limits(root, urdf)
    _drop_mimics(root)
    fixed = _fix_massless(root, urdf, repairs.fix_massless_joints)
    if repairs.turn_base:
        _turn_base(root, urdf)
    requested = urdf_balance_requested(root)
    repaired = check_inertias(root, urdf, repairs.balance_inertia or requested)
    return UrdfTree(root, repaired, requested, fixed)


def pinocchio_urdf_text(urdf: Path, repairs: Repairs = NO_REPAIRS) -> tuple[str, tuple[str, ...]]:
    """The URDF's text for Pinocchio (`read_urdf`, every ``continuous`` joint made ``revolute``).

    Pinocchio models a continuous joint with two coordinates (cos, sin), MuJoCo with one
    angle; as a revolute joint both see one angle. The placeholder range
    (`CONTINUOUS_PLACEHOLDER_RAD`) is replaced at load (`jumpgen.robot.loading`).

    Returns:
        The text and the names of the continuous joints.

    Raises:
        RobotSpecError: As `read_urdf`.
    """
    root = read_urdf(urdf, repairs).root
    continuous = []
    for joint in root.iter("joint"):
        if joint.get("type") != "continuous":
            continue
        continuous.append(joint.get("name", ""))
        joint.set("type", "revolute")
        limit = joint.find("limit")
        if limit is None:
            limit = ET.SubElement(joint, "limit", effort="0", velocity="0")
        limit.set("lower", repr(-CONTINUOUS_PLACEHOLDER_RAD))
        limit.set("upper", repr(CONTINUOUS_PLACEHOLDER_RAD))
    return ET.tostring(root, encoding="unicode"), tuple(continuous)


def mujoco_extension(root: ET.Element, **compiler: str) -> None:
    """Set jumpgen's ``<mujoco><compiler>`` attributes, merged into the URDF's own if it has one.

    MuJoCo reads one ``<mujoco>`` element of a URDF ("repeated element" otherwise); the
    maker's other settings in it are kept, jumpgen's attributes win where both set one.
    """
    ext = root.find("mujoco")
    if ext is None:
        ext = ET.Element("mujoco")
        root.insert(0, ext)
    element = ext.find("compiler")
    if element is None:
        element = ET.SubElement(ext, "compiler")
    for key, value in compiler.items():
        element.set(key, value)


def urdf_velocity_limits(root: ET.Element) -> dict[str, float]:
    """Moving joint -> the URDF's ``<limit velocity>`` [rad/s] (those that give one > 0).

    A fixed joint's ``<limit>`` is ignored: the joint is in neither model.
    """
    out = {}
    for joint in root.findall("joint"):
        limit = joint.find("limit")
        value = None if limit is None else limit.get("velocity")
        if joint.get("type") not in MOVING_JOINT_TYPES or value is None:
            continue
        try:
            velocity = float(value)
        except ValueError:
            raise RobotSpecError(
                f"URDF joint {joint.get('name')!r}: <limit velocity={value!r}> is not a number"
            ) from None
        if velocity > 0:
            out[joint.get("name", "")] = velocity
    return out


__all__ = [
    "CONTINUOUS_PLACEHOLDER_RAD",
    "NO_REPAIRS",
    "Repairs",
    "UrdfTree",
    "check_urdf_limits",
    "massless_joints",
    "mujoco_extension",
    "pinocchio_urdf_text",
    "read_urdf",
    "urdf_balance_requested",
    "urdf_velocity_limits",
]
