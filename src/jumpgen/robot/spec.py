"""Robot spec: the TOML beside the MJCF naming the pitch roles, contact sites and stance.

A spec file looks like ``data/wathlete/robot.toml``::

    name = "wathlete"
    mjcf = "wathlete.xml"            # relative to the spec file
    [roles]                          # the six sagittal pitch roles, per side
    knee = { left = "l_knee", right = "r_knee" }   # ... shoulder, elbow, trunk, hip, ankle
    [sites]
    toe = { left = "l_toe", right = "r_toe" }
    heel = { left = "l_heel", right = "r_heel" }
    [stance]                         # rad; hip + knee + ankle = 0 (soles flat)
    trunk = 0.18
    hip = -0.2
    knee = 0.45
    ankle = -0.25
    [limits]
    velocity_rad_s = { default = 15.0 }   # plus optional per-joint overrides

Keys and tables other than these (e.g. a misspelt ``[limit]``) are rejected, like unknown
keys of a configuration; every error is one line naming the file.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any

import mujoco

from jumpgen.errors import RobotSpecError

ROLES: tuple[str, ...] = ("shoulder", "elbow", "trunk", "hip", "knee", "ankle")
"""The six sagittal pitch roles of the paper, in the order of every 6-vector of role values."""

SITES: tuple[str, ...] = ("toe", "heel")
STANCE_KEYS: tuple[str, ...] = ("trunk", "hip", "knee", "ankle")
TOP_TABLES: tuple[str, ...] = ("roles", "sites", "stance", "limits")
TOP_KEYS: tuple[str, ...] = ("name", "mjcf", *TOP_TABLES)
"""The top-level keys and tables of a spec file; anything else is rejected."""
LIMIT_KEYS: tuple[str, ...] = ("velocity_rad_s",)
SIDES: tuple[str, ...] = ("left", "right")
BUILTIN_SPEC = Path(__file__).resolve().parent / "data" / "wathlete" / "robot.toml"
FLAT_SOLE_TOL_RAD = 1e-6


@dataclass(frozen=True)
class SidePair:
    """A name on the left and on the right side (the same name for a central joint)."""

    left: str
    right: str


@dataclass(frozen=True)
class RobotSpec:
    """What jumpgen needs to know about a robot beyond its MJCF.

    Attributes:
        name: Robot name.
        spec_path: The spec TOML file (absolute).
        mjcf_path: The MJCF file (absolute).
        roles: Role name (see `ROLES`) -> joints on the left and right.
        sites: ``"toe"`` / ``"heel"`` -> contact-sphere centre sites on the left and right.
        stance: ``"trunk"``, ``"hip"``, ``"knee"``, ``"ankle"`` -> stance pitch angle [rad].
        velocity_default_rad_s: Velocity limit of every joint not overridden [rad/s].
        velocity_rad_s: Per-joint velocity limit overrides [rad/s].
    """

    name: str
    spec_path: Path
    mjcf_path: Path
    roles: Mapping[str, SidePair]
    sites: Mapping[str, SidePair]
    stance: Mapping[str, float]
    velocity_default_rad_s: float
    velocity_rad_s: Mapping[str, float]

    def velocity_limit(self, joint: str) -> float:
        """Return the velocity limit of a joint [rad/s]."""
        return self.velocity_rad_s.get(joint, self.velocity_default_rad_s)

    @property
    def files(self) -> tuple[Path, Path]:
        """The files this robot is loaded from (spec, MJCF): never to be overwritten by a run."""
        return (self.spec_path, self.mjcf_path)

    def role_joints(self, role: str) -> tuple[str, ...]:
        """The distinct joints a pitch role drives: one (a central joint) or left and right."""
        pair = self.roles[role]
        return tuple(dict.fromkeys((pair.left, pair.right)))

    @property
    def pitch_joints(self) -> tuple[str, ...]:
        """The joints of every pitch role, in `ROLES` order, without repeats."""
        return tuple(dict.fromkeys(n for role in ROLES for n in self.role_joints(role)))


def _one_line(text: str) -> str:
    """Join the non-empty lines of a (library's) message with ``"; "`` (``" "`` after a colon)."""
    out = ""
    for line in (part.strip() for part in str(text).splitlines()):
        if line:
            out += ("" if not out else " " if out.endswith(":") else "; ") + line
    return out


def _fail(path: Path, msg: str) -> RobotSpecError:
    return RobotSpecError(_one_line(f"robot spec {path}: {msg}"))


def _os_reason(exc: OSError) -> str:
    return exc.strerror or type(exc).__name__


def _read_toml(path: Path) -> dict[str, Any]:
    try:  # is_file() too raises on a path under an unreadable folder
        if not path.is_file():
            raise _fail(path, "file not found")
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise _fail(path, f"not a UTF-8 text file ({exc.reason})") from None
    except OSError as exc:
        raise _fail(path, f"cannot be read ({_os_reason(exc)})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise _fail(path, f"not valid TOML ({exc})") from None


def _reject_unknown(
    path: Path, table: Mapping[str, Any], known: tuple[str, ...], section: str
) -> None:
    """Raise on the first key of `table` not in `known` (`section`: ``""`` at the top level)."""
    for key, value in table.items():
        if key in known:
            continue
        if not section:
            what = f"table [{key}]" if isinstance(value, dict) else f"key {key}"
            shown = (f"[{k}]" if k in TOP_TABLES else k for k in known)
            raise _fail(path, f"unknown {what}; known keys and tables: {', '.join(shown)}")
        raise _fail(path, f"unknown key {section}.{key}; known: {', '.join(known)}")


def _table(path: Path, data: Mapping[str, Any], key: str) -> Mapping[str, Any]:
    value = data.get(key)
    if not isinstance(value, dict):
        raise _fail(path, f"missing table [{key}]")
    return value


def _string(path: Path, data: Mapping[str, Any], key: str, where: str) -> str:
    value = data.get(key)
    if not isinstance(value, str) or not value:
        raise _fail(path, f"missing or non-string key {where}{key}")
    return value


def _number(path: Path, value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise _fail(path, f"{where} = {value!r} is not a finite number")
    return float(value)


def _pairs(
    path: Path, data: Mapping[str, Any], section: str, keys: tuple[str, ...]
) -> dict[str, SidePair]:
    table = _table(path, data, section)
    out = {}
    for key in keys:
        entry = table.get(key)
        if not isinstance(entry, dict):
            raise _fail(path, f'missing {section}.{key} = {{ left = "...", right = "..." }}')
        _reject_unknown(path, entry, SIDES, f"{section}.{key}")
        out[key] = SidePair(
            _string(path, entry, "left", f"{section}.{key}."),
            _string(path, entry, "right", f"{section}.{key}."),
        )
    extra = sorted(set(table) - set(keys))
    if extra:
        raise _fail(path, f"unknown {section} {extra}; known: {', '.join(keys)}")
    return out


def _mjcf_names(path: Path, mjcf: Path) -> tuple[list[str], list[str]]:
    try:  # MuJoCo's own messages for a folder or an unreadable file are vaguer
        if not mjcf.is_file():
            raise _fail(path, f"mjcf = {str(mjcf)!r}: file not found")
        with mjcf.open("rb"):
            pass
    except OSError as exc:
        raise _fail(path, f"MJCF {mjcf} cannot be read ({_os_reason(exc)})") from None
    try:
        model = mujoco.MjModel.from_xml_path(str(mjcf))
    except ValueError as exc:  # MuJoCo's message spans lines: one line of it, "; "-joined
        raise _fail(path, f"MJCF {mjcf} does not compile: {exc}") from None
    joints = [
        model.joint(i).name
        for i in range(model.njnt)
        if model.jnt_type[i] != mujoco.mjtJoint.mjJNT_FREE
    ]
    sites = [model.site(i).name for i in range(model.nsite)]
    return joints, sites


def _check_names(
    path: Path, pairs: Mapping[str, SidePair], section: str, kind: str, known: list[str]
) -> None:
    for key, pair in pairs.items():
        for side in ("left", "right"):
            name = getattr(pair, side)
            if name not in known:
                raise _fail(
                    path,
                    f"{section}.{key}.{side} names {kind} {name!r}, which the "
                    f"MJCF does not have; {kind}s: {', '.join(known)}",
                )


def _stance(path: Path, data: Mapping[str, Any]) -> dict[str, float]:
    table = _table(path, data, "stance")
    _reject_unknown(path, table, STANCE_KEYS, "stance")
    stance = {}
    for key in STANCE_KEYS:
        if key not in table:
            raise _fail(path, f"missing stance.{key} [rad]")
        stance[key] = _number(path, table[key], f"stance.{key}")
    foot = stance["hip"] + stance["knee"] + stance["ankle"]
    if abs(foot) > FLAT_SOLE_TOL_RAD:
        raise _fail(path, f"stance hip + knee + ankle = {foot:g} rad; it must be 0 (flat soles)")
    return stance


def _velocities(
    path: Path, data: Mapping[str, Any], joints: list[str]
) -> tuple[float, dict[str, float]]:
    limits = data.get("limits", {})
    if not isinstance(limits, dict):
        raise _fail(path, "limits must be a table [limits]")
    _reject_unknown(path, limits, LIMIT_KEYS, "limits")
    table = limits.get("velocity_rad_s", {})
    if not isinstance(table, dict):
        raise _fail(path, "limits.velocity_rad_s must be a table { default = ..., joint = ... }")
    default = _number(path, table.get("default", 15.0), "limits.velocity_rad_s.default")
    per_joint = {}
    for key, value in table.items():
        if key == "default":
            continue
        if key not in joints:
            raise _fail(
                path,
                f"limits.velocity_rad_s.{key} names joint {key!r}, which the "
                f"MJCF does not have; joints: {', '.join(joints)}",
            )
        per_joint[key] = _number(path, value, f"limits.velocity_rad_s.{key}")
    for key, value in [("default", default), *per_joint.items()]:
        if value <= 0:
            raise _fail(path, f"limits.velocity_rad_s.{key} = {value:g} must be > 0")
    return default, per_joint


def load_spec(path: str | Path | None = None) -> RobotSpec:
    """Load and validate a robot spec TOML against its MJCF.

    Args:
        path: The spec file; ``None`` loads the built-in WATHLETE-class humanoid.

    Returns:
        The validated spec, with absolute paths.

    Raises:
        RobotSpecError: The file is missing, unreadable or not TOML, a key is missing or
            unknown (a misspelt table too), the MJCF is unreadable or does not compile, or a
            role, site or limit names a joint or site that the MJCF lacks (one line naming
            it and the file).
    """
    try:
        p = Path(path).resolve() if path is not None else BUILTIN_SPEC
    except (OSError, RuntimeError) as exc:  # e.g. a symlink loop
        raise RobotSpecError(_one_line(f"robot spec {path}: cannot be resolved ({exc})")) from None
    data = _read_toml(p)
    _reject_unknown(p, data, TOP_KEYS, "")
    name = _string(p, data, "name", "")
    mjcf_name = _string(p, data, "mjcf", "")
    try:
        mjcf = (p.parent / mjcf_name).resolve()
    except (OSError, RuntimeError) as exc:
        raise _fail(p, f"mjcf = {mjcf_name!r} cannot be resolved ({exc})") from None
    joints, site_names = _mjcf_names(p, mjcf)
    roles = _pairs(p, data, "roles", ROLES)
    sites = _pairs(p, data, "sites", SITES)
    _check_names(p, roles, "roles", "joint", joints)
    _check_names(p, sites, "sites", "site", site_names)
    default, per_joint = _velocities(p, data, joints)
    return RobotSpec(
        name=name,
        spec_path=p,
        mjcf_path=mjcf,
        roles=MappingProxyType(roles),
        sites=MappingProxyType(sites),
        stance=MappingProxyType(_stance(p, data)),
        velocity_default_rad_s=default,
        velocity_rad_s=MappingProxyType(per_joint),
    )
