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
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import mujoco

from jumpgen.errors import RobotSpecError
from jumpgen.robot.packages import installed_package_roots, resolve_package_url
from jumpgen.robot.urdf_import import ContactPoint, converted_mjcf

ROLES: tuple[str, ...] = ("shoulder", "elbow", "trunk", "hip", "knee", "ankle")
"""The six sagittal pitch roles of the paper, in the order of every 6-vector of role values."""

SITES: tuple[str, ...] = ("toe", "heel")
STANCE_KEYS: tuple[str, ...] = ("trunk", "hip", "knee", "ankle")
TOP_TABLES: tuple[str, ...] = ("roles", "sites", "contacts", "stance", "limits")
TOP_KEYS: tuple[str, ...] = ("name", "mjcf", "urdf", "package_roots", *TOP_TABLES)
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
        urdf_path: The maker's URDF when the spec names one (``mjcf_path`` is then its
            converted, cached MJCF), else None.
        velocity_model_rad_s: Velocity limits the URDF gives per joint [rad/s] (used where
            the spec sets none).
        stance_flat_ankle: The spec's ``stance.ankle = "flat"``: the ankle is solved so that
            toe and heel points are at one height (``stance["ankle"]`` holds 0 until then).
    """

    name: str
    spec_path: Path
    mjcf_path: Path
    roles: Mapping[str, SidePair]
    sites: Mapping[str, SidePair]
    stance: Mapping[str, float]
    velocity_default_rad_s: float
    velocity_rad_s: Mapping[str, float]
    urdf_path: Path | None = None
    velocity_model_rad_s: Mapping[str, float] = field(default_factory=dict)
    stance_flat_ankle: bool = False

    def velocity_limit(self, joint: str) -> float:
        """Return the velocity limit of a joint [rad/s]: spec override, model, spec default."""
        if joint in self.velocity_rad_s:
            return self.velocity_rad_s[joint]
        return self.velocity_model_rad_s.get(joint, self.velocity_default_rad_s)

    @property
    def files(self) -> tuple[Path, ...]:
        """The files this robot is loaded from (spec, MJCF[, URDF]): never overwritten by a run."""
        extra = () if self.urdf_path is None else (self.urdf_path,)
        return (self.spec_path, self.mjcf_path, *extra)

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


def _stance(path: Path, data: Mapping[str, Any], urdf: bool) -> tuple[dict[str, float], bool]:
    """The stance angles [rad], and whether the ankle is to be solved for flat soles.

    An MJCF spec's soles are flat when ``hip + knee + ankle = 0`` (its pitch axes are parallel
    and its zero posture stands flat); a URDF spec may set ``ankle = "flat"`` instead, and its
    flatness is checked on the model (`jumpgen.robot.model`), joint origins may be rotated.
    """
    table = _table(path, data, "stance")
    _reject_unknown(path, table, STANCE_KEYS, "stance")
    stance = {}
    flat = urdf and table.get("ankle") == "flat"
    for key in STANCE_KEYS:
        if key not in table:
            raise _fail(path, f"missing stance.{key} [rad]")
        if key == "ankle" and flat:
            stance[key] = 0.0
            continue
        stance[key] = _number(path, table[key], f"stance.{key}")
    foot = stance["hip"] + stance["knee"] + stance["ankle"]
    if not urdf and abs(foot) > FLAT_SOLE_TOL_RAD:
        raise _fail(path, f"stance hip + knee + ankle = {foot:g} rad; it must be 0 (flat soles)")
    return stance, flat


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
    if ("urdf" in data) == ("mjcf" in data):
        raise _fail(p, 'give exactly one of mjcf = "..." and urdf = "..."')
    urdf: Path | None = None
    velocity_model: dict[str, float] = {}
    if "urdf" in data:
        urdf, mjcf, sites = _urdf_model(p, data)
        velocity_model = urdf_velocity_limits(urdf)
    else:
        mjcf_name = _string(p, data, "mjcf", "")
        try:
            mjcf = (p.parent / mjcf_name).resolve()
        except (OSError, RuntimeError) as exc:
            raise _fail(p, f"mjcf = {mjcf_name!r} cannot be resolved ({exc})") from None
        sites = _pairs(p, data, "sites", SITES)
    joints, site_names = _mjcf_names(p, mjcf)
    roles = _pairs(p, data, "roles", ROLES)
    _check_names(p, roles, "roles", "joint", joints)
    _check_names(p, sites, "sites", "site", site_names)
    default, per_joint = _velocities(p, data, joints)
    stance, flat = _stance(p, data, urdf is not None)
    return RobotSpec(
        name=name,
        spec_path=p,
        mjcf_path=mjcf,
        roles=MappingProxyType(roles),
        sites=MappingProxyType(sites),
        stance=MappingProxyType(stance),
        velocity_default_rad_s=default,
        velocity_rad_s=MappingProxyType(per_joint),
        urdf_path=urdf,
        velocity_model_rad_s=MappingProxyType(velocity_model),
        stance_flat_ankle=flat,
    )


def urdf_velocity_limits(urdf: Path) -> dict[str, float]:
    """Joint name -> the URDF's ``<limit velocity>`` [rad/s] (joints that give one > 0)."""
    out = {}
    for joint in ET.parse(urdf).getroot().iter("joint"):
        limit = joint.find("limit")
        value = None if limit is None else limit.get("velocity")
        if value is not None and float(value) > 0:
            out[joint.get("name", "")] = float(value)
    return out


def _package_roots(path: Path, data: Mapping[str, Any]) -> list[Path]:
    roots = data.get("package_roots", [])
    if not isinstance(roots, list) or not all(isinstance(r, str) for r in roots):
        raise _fail(path, "package_roots must be a list of folder names")
    out = []
    for r in roots:
        folder = (path.parent / r).resolve()
        if not folder.is_dir():
            raise _fail(path, f"package_roots entry {r!r}: folder {folder} not found")
        out.append(folder)
    return [*out, *installed_package_roots()]


def _contact_points(path: Path, data: Mapping[str, Any]) -> tuple[list[ContactPoint], float]:
    table = _table(path, data, "contacts")
    _reject_unknown(path, table, ("radius_m", *SITES), "contacts")
    radius = _number(path, table.get("radius_m"), "contacts.radius_m")
    if not 0 < radius < 0.1:
        raise _fail(path, f"contacts.radius_m = {radius:g} must be in (0, 0.1) m")
    points = []
    for key in SITES:
        entry = table.get(key)
        if not isinstance(entry, dict):
            raise _fail(
                path,
                f'missing contacts.{key} = {{ left = "...", right = "...", point_m = [x, y, z] }}',
            )
        _reject_unknown(path, entry, (*SIDES, "point_m"), f"contacts.{key}")
        xyz = entry.get("point_m")
        if not isinstance(xyz, list) or len(xyz) != 3:
            raise _fail(
                path, f"contacts.{key}.point_m must be [x, y, z] in the foot link frame [m]"
            )
        x, y, z = (_number(path, v, f"contacts.{key}.point_m") for v in xyz)
        for side, sign in (("left", 1.0), ("right", -1.0)):
            link = _string(path, entry, side, f"contacts.{key}.")
            points.append(ContactPoint(key, side, link, (x, sign * y, z)))
    return points, radius


def _urdf_model(path: Path, data: Mapping[str, Any]) -> tuple[Path, Path, dict[str, SidePair]]:
    """The URDF, its converted MJCF and the contact sites of a ``urdf = ...`` spec."""
    roots = _package_roots(path, data)
    name = _string(path, data, "urdf", "")
    urdf = resolve_package_url(name, roots, f"robot spec {path}: urdf")
    urdf = urdf if urdf.is_absolute() else (path.parent / urdf).resolve()
    if not urdf.is_file():
        raise _fail(path, f"urdf = {name!r}: file not found")
    points, radius = _contact_points(path, data)
    try:
        mjcf = converted_mjcf(urdf, roots, points, radius)
    except RobotSpecError as exc:
        raise _fail(path, str(exc)) from None
    sites = {key: SidePair(*(p.site for p in points if p.key == key)) for key in SITES}
    return urdf, mjcf, sites
