"""Robot spec: the TOML beside a robot's model naming the pitch roles, contacts and stance.

A spec file looks like ``data/wathlete/robot.toml``::

    name = "wathlete"
    mjcf = "wathlete.xml"            # relative to the spec file; or urdf = "package://..."
    [roles]                          # the six sagittal pitch roles, per side
    knee = { left = "l_knee", right = "r_knee" }   # ... shoulder, elbow, trunk, hip, knee, ankle
    [sites]                          # an MJCF written for jumpgen: its contact-sphere sites,
    toe = { left = "l_toe", right = "r_toe" }      # any number of named points per foot;
    heel = { left = "l_heel", right = "r_heel" }   # on_tiptoe = true/false: stays down on
                                                   # the tiptoe (default: toe yes, heel no)
    [stance]                         # rad; ankle may be "flat" (solved for flat soles)
    trunk = 0.18
    hip = -0.2
    knee = 0.45
    ankle = -0.25
    [limits]
    velocity_rad_s = { default = 15.0 }   # plus optional per-joint overrides
    torque_nm = { l_knee = 200.0 }        # optional per-joint overrides of the model's
    range_rad = { l_knee = [0.0, 2.3] }   # optional: a range for a joint the model leaves
                                          # unlimited (or a narrower one) [rad]
    [model]
    mass_scale = 1.2                      # optional: every body's mass and inertia x 1.2
                                          # in both models (a mass variant; default 1)
    balance_inertia = true                # optional: repair a URDF's physically invalid
                                          # inertias in both models (default false)
    fix_massless_joints = true            # optional: a URDF joint that moves no mass is
                                          # made fixed in both models (default false)
    turn_base = true                      # optional: a URDF base frame facing -x turned
                                          # half a turn in both models (default false)

A maker's model (a URDF, or an MJCF without jumpgen's sites and servos) gives ``[contacts]``
instead of ``[sites]``: named points in the foot link's frame (any number, each with its
``on_tiptoe``), from which the converted model gets its contact spheres
(`jumpgen.robot.model_import`). Keys and tables other than
these (e.g. a misspelt ``[limit]``) are rejected, like unknown keys of a configuration; every
error is one line naming the file.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any

import mujoco

from jumpgen.config.tomlfile import not_a_file, read_toml
from jumpgen.errors import RobotSpecError
from jumpgen.robot.model_import import ContactPoint, ConversionRequest, converted_mjcf
from jumpgen.robot.packages import installed_package_roots, is_urdf, resolve_package_url
from jumpgen.robot.urdf import NO_REPAIRS, Repairs, UrdfTree, read_urdf, urdf_velocity_limits
from jumpgen.vocabulary import ROLES as ROLES  # re-exported: the robot layer's role order
from jumpgen.vocabulary import Role

OPTIONAL_ROLES: tuple[Role, ...] = (Role.TRUNK,)
"""Roles a robot may lack: without a trunk pitch the torso moves with the pelvis."""
ROLE_NEEDED_FOR: dict[Role, str] = {
    Role.SHOULDER: "the arm swing (Add Swing, Arm Swing) and the arms' share of the momentum",
    Role.ELBOW: "the arm swing splines (shoulder and elbow keyframes, Fig. 4)",
    Role.HIP: "the leg that carries the COM height (Eqs. 1-2) and the COM Jacobian (Eq. 4)",
    Role.KNEE: "the leg that carries the COM height (Eqs. 1-2) and the 400 W power cap",
    Role.ANKLE: "the heel raise onto the tiptoe and the foot posture rules",
}
"""Why the method cannot do without each required role (the error message says so)."""
TIPTOE_DEFAULTS: Mapping[str, bool] = MappingProxyType({"toe": True, "heel": False})
"""``on_tiptoe`` of a contact point that does not say: the paper's toe stays on the floor on the
tiptoe, its heel is raised (today's two-point specs load unchanged); other names must say."""
POINT_KEYS: tuple[str, ...] = ("left", "right", "on_tiptoe")
CONTACT_POINT_KEYS: tuple[str, ...] = (*POINT_KEYS, "point_m")
POINT_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*")
"""A contact point name: it names CSV columns (``grf_<name>_z``) and converted sites."""
STANCE_KEYS: tuple[str, ...] = ("trunk", "hip", "knee", "ankle")
TOP_TABLES: tuple[str, ...] = ("roles", "sites", "contacts", "stance", "limits", "model")
TOP_KEYS: tuple[str, ...] = ("name", "mjcf", "urdf", "package_roots", "config", *TOP_TABLES)
"""The top-level keys and tables of a spec file; anything else is rejected."""
LIMIT_KEYS: tuple[str, ...] = ("velocity_rad_s", "torque_nm", "range_rad")
REPAIR_KEYS: tuple[str, ...] = ("balance_inertia", "fix_massless_joints", "turn_base")
"""The ``[model]`` switches of `jumpgen.robot.urdf.Repairs` (true or false)."""
MODEL_KEYS: tuple[str, ...] = ("mass_scale", *REPAIR_KEYS)
MASS_SCALE_BOUNDS: tuple[float, float] = (0.5, 2.0)
"""The bounds of ``[model] mass_scale`` (a variant of the robot, not another robot)."""
SIDES: tuple[str, ...] = ("left", "right")
BUILTIN_SPEC = Path(__file__).resolve().parent / "data" / "wathlete" / "robot.toml"


@dataclass(frozen=True)
class SidePair:
    """A name on the left and on the right side (the same name for a central joint)."""

    left: str
    right: str


@dataclass(frozen=True)
class RobotSpec:
    """What jumpgen needs to know about a robot beyond its model file.

    Attributes:
        name: Robot name.
        spec_path: The spec TOML file (absolute).
        mjcf_path: The MJCF file MuJoCo simulates (absolute): the spec's own, or the
            converted, cached model of `source_path`.
        roles: Role name (see `ROLES`) -> joints on the left and right.
        sites: Contact point name -> its contact-sphere centre sites on the left and right,
            in the spec's order (`jumpgen.robot.foot.FootModel` keeps it).
        stance: ``"trunk"``, ``"hip"``, ``"knee"``, ``"ankle"`` -> stance pitch angle [rad].
        velocity_default_rad_s: Velocity limit of every joint not overridden [rad/s].
        velocity_rad_s: Per-joint velocity limit overrides [rad/s].
        source_path: The maker's URDF or MJCF when the spec gives ``[contacts]``
            (``mjcf_path`` is then its conversion; Pinocchio loads this file), else None.
        velocity_model_rad_s: Velocity limits the URDF gives per joint [rad/s] (used where
            the spec sets none).
        stance_flat_ankle: The spec's ``stance.ankle = "flat"``: the ankle is solved so that
            toe and heel points are at one height (``stance["ankle"]`` holds 0 until then).
        torque_nm: Per-joint torque limit overrides [N·m] (the servos' force range).
        stance_balanced_hip: The spec's ``stance.hip = "com_over_foot"``: the hip is solved
            so that the stance COM stands over the middle of the foot.
        config_path: The robot's own configuration (the spec's ``config``), used by the
            commands when no ``--config`` is given (e.g. the experiment scaled to its mass).
        range_rad: Per-joint range overrides ``(lower, upper)`` [rad]: the range of a joint
            the model leaves unlimited (MJCF ``limited="false"`` or no ``range``, URDF
            ``continuous``), or a narrower one; both models get it at load.
        tiptoe_points: The contact point names that stay on the floor on the tiptoe (the
            others are raised), in `sites` order.
        mass_scale: The spec's ``[model] mass_scale``: every body's mass and rotational
            inertia in both models is the model file's times this factor (COM positions
            unchanged), within `MASS_SCALE_BOUNDS`; 1 leaves the model as it is.
        repairs: The spec's ``[model] balance_inertia`` and ``fix_massless_joints``
            (`jumpgen.robot.urdf.Repairs`), applied to a URDF in both models; the URDF's own
            ``<compiler balanceinertia="true"/>`` sets ``balance_inertia`` too.
        repaired_inertias: The inertias repaired: per link, one phrase (the link, what was
            wrong, its principal moments), in file order.
        fixed_joints: The joints made fixed (``fix_massless_joints``).
    """

    name: str
    spec_path: Path
    mjcf_path: Path
    roles: Mapping[str, SidePair]
    sites: Mapping[str, SidePair]
    stance: Mapping[str, float]
    velocity_default_rad_s: float
    velocity_rad_s: Mapping[str, float]
    source_path: Path | None = None
    velocity_model_rad_s: Mapping[str, float] = field(default_factory=dict)
    stance_flat_ankle: bool = False
    torque_nm: Mapping[str, float] = field(default_factory=dict)
    stance_balanced_hip: bool = False
    config_path: Path | None = None
    range_rad: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    tiptoe_points: tuple[str, ...] = ()
    mass_scale: float = 1.0
    repairs: Repairs = NO_REPAIRS
    repaired_inertias: tuple[str, ...] = ()
    fixed_joints: tuple[str, ...] = ()

    @property
    def urdf_path(self) -> Path | None:
        """The maker's URDF, when the model comes from one."""
        src = self.source_path
        return src if src is not None and is_urdf(src) else None

    def velocity_limit(self, joint: str) -> float:
        """Return the velocity limit of a joint [rad/s]: spec override, model, spec default."""
        if joint in self.velocity_rad_s:
            return self.velocity_rad_s[joint]
        return self.velocity_model_rad_s.get(joint, self.velocity_default_rad_s)

    @property
    def files(self) -> tuple[Path, ...]:
        """The files the robot loads from (spec, MJCF[, source]): never overwritten by a run."""
        extra = () if self.source_path is None else (self.source_path,)
        return (self.spec_path, self.mjcf_path, *extra)

    def role_joints(self, role: str) -> tuple[str, ...]:
        """The distinct joints a pitch role drives (none for a role the robot lacks).

        One for a central joint, left and right otherwise; see `OPTIONAL_ROLES`.
        """
        pair = self.roles.get(role)
        return () if pair is None else tuple(dict.fromkeys((pair.left, pair.right)))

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
    return read_toml(path, lambda reason: _fail(path, reason), "a robot spec (TOML) file")[1]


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


def _roles(path: Path, data: Mapping[str, Any]) -> dict[str, SidePair]:
    """The ``[roles]`` table: every role but the `OPTIONAL_ROLES` is required."""
    table = _table(path, data, "roles")
    for role in ROLES:
        if role not in table and role not in OPTIONAL_ROLES:
            raise _fail(
                path,
                f'missing roles.{role} = {{ left = "...", right = "..." }}: the method cannot '
                f"do without the {role} pitch ({ROLE_NEEDED_FOR[role]}); only "
                f"{', '.join(OPTIONAL_ROLES)} may be left out",
            )
    present = tuple(r for r in ROLES if r in table or r not in OPTIONAL_ROLES)
    extra = sorted(set(table) - set(ROLES))
    if extra:
        raise _fail(path, f"unknown roles {extra}; known: {', '.join(ROLES)}")
    return _pairs(path, data, "roles", present)


def non_utf8_shown(path: str | Path) -> str | None:
    """`path` with its undecodable bytes escaped if it is not valid UTF-8, else None.

    MuJoCo and Pinocchio open files by UTF-8 names, so such a path cannot be used.
    """
    try:
        str(path).encode("utf-8")
    except UnicodeEncodeError:
        return os.fsencode(path).decode("utf-8", "backslashreplace")
    return None


def check_utf8_path(path: Path, what: str) -> None:
    """Raise unless `path` is valid UTF-8: MuJoCo and Pinocchio open files by UTF-8 names.

    Raises:
        RobotSpecError: One line showing the path (undecodable bytes escaped).
    """
    shown = non_utf8_shown(path)
    if shown is not None:
        raise RobotSpecError(
            f"{what} {shown}: the path is not valid UTF-8 (MuJoCo and Pinocchio open model "
            "files by UTF-8 names); rename the folder or file"
        )


def _mjcf_names(path: Path, mjcf: Path) -> tuple[list[str], list[str]]:
    check_utf8_path(mjcf, f"robot spec {path}: MJCF")
    try:  # MuJoCo's own messages for a folder or an unreadable file are vaguer
        problem = not_a_file(mjcf, "an MJCF (XML) file")
        if problem is not None:
            raise _fail(path, f"mjcf = {str(mjcf)!r}: {problem}")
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


def _stance(path: Path, data: Mapping[str, Any]) -> tuple[dict[str, float], bool, bool]:
    """The stance angles [rad], and whether the ankle and the hip are to be solved.

    ``ankle = "flat"`` asks for flat soles, ``hip = "com_over_foot"`` (with a flat ankle) for
    the COM over the middle of the foot (`jumpgen.robot.stance`). Flat soles are checked on
    the model, not by an angle rule: joint origins may be rotated, so
    ``hip + knee + ankle = 0`` need not level the foot.
    """
    table = _table(path, data, "stance")
    _reject_unknown(path, table, STANCE_KEYS, "stance")
    stance = {}
    flat = table.get("ankle") == "flat"
    balanced = table.get("hip") == "com_over_foot"
    if balanced and not flat:
        raise _fail(path, 'stance.hip = "com_over_foot" needs stance.ankle = "flat"')
    roles = data.get("roles", {})
    for key in STANCE_KEYS:
        if key not in table and key in OPTIONAL_ROLES and key not in roles:
            stance[key] = 0.0  # a role the robot lacks: no joint takes the angle
            continue
        if key not in table:
            raise _fail(path, f"missing stance.{key} [rad]")
        if (key == "ankle" and flat) or (key == "hip" and balanced):
            stance[key] = 0.0  # solved on the model
            continue
        stance[key] = _number(path, table[key], f"stance.{key}")
    return stance, flat, balanced


def _joint_table(
    path: Path, limits: Mapping[str, Any], key: str, joints: list[str] | None, default: bool = False
) -> dict[str, float]:
    """``limits.<key>``: joint -> a positive number (``default`` too, if allowed).

    `joints` None skips the name check (before the model that has the names exists).
    """
    table = limits.get(key, {})
    if not isinstance(table, dict):
        raise _fail(path, f"limits.{key} must be a table {{ joint = value, ... }}")
    out = {}
    for name, value in table.items():
        named = name != "default" or not default
        if named and joints is not None and name not in joints:
            raise _fail(
                path,
                f"limits.{key}.{name} names joint {name!r}, which the model does not "
                f"have; joints: {', '.join(joints)}",
            )
        out[name] = _number(path, value, f"limits.{key}.{name}")
        if out[name] <= 0:
            raise _fail(path, f"limits.{key}.{name} = {out[name]:g} must be > 0")
    return out


def _range_table(
    path: Path, limits: Mapping[str, Any], joints: list[str]
) -> dict[str, tuple[float, float]]:
    """``limits.range_rad``: joint -> (lower, upper) [rad], two finite numbers, lower < upper."""
    table = limits.get("range_rad", {})
    if not isinstance(table, dict):
        raise _fail(path, "limits.range_rad must be a table { joint = [lower, upper], ... }")
    out = {}
    for name, value in table.items():
        where = f"limits.range_rad.{name}"
        if name not in joints:
            raise _fail(
                path,
                f"{where} names joint {name!r}, which the model does not have; "
                f"joints: {', '.join(joints)}",
            )
        if not isinstance(value, list) or len(value) != 2:
            raise _fail(path, f"{where} = {value!r}: give [lower, upper] [rad]")
        lo, hi = (_number(path, v, where) for v in value)
        if not lo < hi:
            raise _fail(
                path, f"{where} = [{lo:g}, {hi:g}]: the lower limit must be below the upper"
            )
        out[name] = (lo, hi)
    return out


def _limits(
    path: Path, data: Mapping[str, Any], joints: list[str]
) -> tuple[float, dict[str, float], dict[str, float], dict[str, tuple[float, float]]]:
    """Velocity default and overrides [rad/s], torque [N·m] and range [rad] overrides."""
    limits = data.get("limits", {})
    if not isinstance(limits, dict):
        raise _fail(path, "limits must be a table [limits]")
    _reject_unknown(path, limits, LIMIT_KEYS, "limits")
    velocity = _joint_table(path, limits, "velocity_rad_s", joints, default=True)
    default = velocity.pop("default", 15.0)
    torque = _joint_table(path, limits, "torque_nm", joints, default=False)
    return default, velocity, torque, _range_table(path, limits, joints)


def _model_table(path: Path, data: Mapping[str, Any]) -> Mapping[str, Any]:
    model = data.get("model", {})
    if not isinstance(model, dict):
        raise _fail(path, "model must be a table [model]")
    _reject_unknown(path, model, MODEL_KEYS, "model")
    return model


def _repairs(path: Path, data: Mapping[str, Any]) -> Repairs:
    """The ``[model]`` repair switches (each false without it)."""
    model = _model_table(path, data)
    values = {}
    for key in REPAIR_KEYS:
        value = model.get(key, False)
        if not isinstance(value, bool):
            raise _fail(path, f"model.{key} = {value!r} must be true or false")
        values[key] = value
    return Repairs(**values)


def _mass_scale(path: Path, data: Mapping[str, Any]) -> float:
    """The ``[model] mass_scale`` factor (1 without it), checked to lie in its bounds."""
    model = _model_table(path, data)
    if "mass_scale" not in model:
        return 1.0
    scale = _number(path, model["mass_scale"], "model.mass_scale")
    lo, hi = MASS_SCALE_BOUNDS
    if not lo <= scale <= hi:
        raise _fail(path, f"model.mass_scale = {scale:g} is outside [{lo:g}, {hi:g}]")
    return scale


def load_spec(path: str | Path | None = None) -> RobotSpec:
    """Load and validate a robot spec TOML against its model.

    Args:
        path: The spec file; ``None`` loads the built-in WATHLETE-class humanoid.

    Returns:
        The validated spec, with absolute paths; a maker's model (a ``urdf``, or an ``mjcf``
        with ``[contacts]``) is converted (or found in the cache) here.

    Raises:
        RobotSpecError: The file is missing, unreadable or not TOML, a key is missing or
            unknown (a misspelt table too), the model is unreadable or does not compile, or a
            role, site, link or limit names a joint, site or link that the model lacks (one
            line naming it and the file).
    """
    try:
        p = Path(path).resolve() if path is not None else BUILTIN_SPEC
    except (OSError, RuntimeError) as exc:  # e.g. a symlink loop
        raise RobotSpecError(_one_line(f"robot spec {path}: cannot be resolved ({exc})")) from None
    check_utf8_path(p, "robot spec")
    data = _read_toml(p)
    _reject_unknown(p, data, TOP_KEYS, "")
    name = _string(p, data, "name", "")
    if ("urdf" in data) == ("mjcf" in data):
        raise _fail(p, 'give exactly one of mjcf = "..." and urdf = "..."')
    if "urdf" in data and "sites" in data:
        raise _fail(p, "a URDF has no sites: give the foot contact points as [contacts]")
    if ("sites" in data) == ("contacts" in data) and "mjcf" in data:
        raise _fail(
            p,
            "give exactly one of [sites] (sites of an MJCF written for jumpgen) and "
            "[contacts] (points in the foot links of a maker's model)",
        )
    source: Path | None = None
    velocity_model: dict[str, float] = {}
    repairs = _repairs(p, data)
    repaired: tuple[str, ...] = ()
    fixed: tuple[str, ...] = ()
    if "contacts" in data:
        source, mjcf, sites, tiptoe = _converted_model(p, data, repairs)
        if is_urdf(source):
            tree = _read_urdf(p, source, repairs)
            velocity_model = urdf_velocity_limits(tree.root)
            repaired = tuple(problem.describe() for problem in tree.repaired)
            fixed = tree.fixed_joints
            if tree.balance_requested:
                repairs = replace(repairs, balance_inertia=True)
    else:
        mjcf = _model_path(p, data, "mjcf")
        sites, tiptoe = _sites(p, data)
    joints, site_names = _mjcf_names(p, mjcf)
    velocity_model = {k: v for k, v in velocity_model.items() if k in joints}
    roles = _roles(p, data)
    _check_names(p, roles, "roles", "joint", joints)
    _check_names(p, sites, "sites", "site", site_names)
    default, per_joint, torque, ranges = _limits(p, data, joints)
    stance, flat, balanced = _stance(p, data)
    mass_scale = _mass_scale(p, data)
    return RobotSpec(
        name=name,
        spec_path=p,
        mjcf_path=mjcf,
        roles=MappingProxyType(roles),
        sites=MappingProxyType(sites),
        stance=MappingProxyType(stance),
        velocity_default_rad_s=default,
        velocity_rad_s=MappingProxyType(per_joint),
        source_path=source,
        velocity_model_rad_s=MappingProxyType(velocity_model),
        stance_flat_ankle=flat,
        torque_nm=MappingProxyType(torque),
        stance_balanced_hip=balanced,
        config_path=_config_path(p, data),
        range_rad=MappingProxyType(ranges),
        tiptoe_points=tiptoe,
        mass_scale=mass_scale,
        repairs=repairs,
        repaired_inertias=repaired,
        fixed_joints=fixed,
    )


def _config_path(path: Path, data: Mapping[str, Any]) -> Path | None:
    """The spec's ``config = "..."`` (relative to the spec), checked to exist."""
    if "config" not in data:
        return None
    config = _model_path(path, data, "config")
    problem = not_a_file(config, "a TOML file")
    if problem is not None:
        raise _fail(path, f"config = {data['config']!r}: {problem}")
    return config


def _model_path(path: Path, data: Mapping[str, Any], key: str) -> Path:
    """The file of a ``mjcf = "..."`` key, relative to the spec."""
    name = _string(path, data, key, "")
    try:
        return (path.parent / name).resolve()
    except (OSError, RuntimeError) as exc:
        raise _fail(path, f"{key} = {name!r} cannot be resolved ({exc})") from None


def _read_urdf(path: Path, urdf: Path, repairs: Repairs) -> UrdfTree:
    try:
        return read_urdf(urdf, repairs)
    except RobotSpecError as exc:
        raise _fail(path, str(exc)) from None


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


def _point_entries(
    path: Path, table: Mapping[str, Any], section: str, keys: tuple[str, ...], form: str
) -> dict[str, Mapping[str, Any]]:
    """The named contact points of ``[sites]`` / ``[contacts]``, in the spec's order.

    Each entry is a table of `keys`; its name names CSV columns, so it is checked to be a
    plain identifier (`POINT_NAME`).
    """
    points = {k: v for k, v in table.items() if k != "radius_m" or section != "contacts"}
    if not points:
        raise _fail(path, f"[{section}] names no contact point; give e.g. toe = {form}")
    for name, entry in points.items():
        if not POINT_NAME.fullmatch(name):
            raise _fail(
                path,
                f"{section} point name {name!r} must be a letter then letters, digits or _ "
                "(it names the CSV columns of the point)",
            )
        if not isinstance(entry, dict):
            raise _fail(path, f"{section}.{name} must be a table {form}")
        _reject_unknown(path, entry, keys, f"{section}.{name}")
    return points


def _on_tiptoe(path: Path, entry: Mapping[str, Any], where: str, name: str) -> bool:
    """A point's ``on_tiptoe`` (default `TIPTOE_DEFAULTS` by name)."""
    value = entry.get("on_tiptoe", TIPTOE_DEFAULTS.get(name))
    if value is None:
        raise _fail(
            path,
            f"missing {where}.on_tiptoe: say whether the point stays on the floor on the "
            "tiptoe (true) or is raised (false)",
        )
    if not isinstance(value, bool):
        raise _fail(path, f"{where}.on_tiptoe = {value!r} must be true or false")
    return value


def _tiptoe_points(path: Path, section: str, on_tiptoe: Mapping[str, bool]) -> tuple[str, ...]:
    """The names that stay down on the tiptoe; at least one stays and one is raised."""
    stays = tuple(n for n, v in on_tiptoe.items() if v)
    if not stays or len(stays) == len(on_tiptoe):
        which = "none" if not stays else "every point"
        raise _fail(
            path,
            f"[{section}]: {which} has on_tiptoe = true; the tiptoe keeps at least one point "
            "of each foot on the floor (true) and raises at least one (false)",
        )
    return stays


def _sites(path: Path, data: Mapping[str, Any]) -> tuple[dict[str, SidePair], tuple[str, ...]]:
    """The ``[sites]`` table: point name -> its sites, and the names that stay on the tiptoe."""
    form = '{ left = "...", right = "...", on_tiptoe = true }'
    table = _table(path, data, "sites")
    points = _point_entries(path, table, "sites", POINT_KEYS, form)
    pairs = {
        name: SidePair(
            _string(path, entry, "left", f"sites.{name}."),
            _string(path, entry, "right", f"sites.{name}."),
        )
        for name, entry in points.items()
    }
    on_tiptoe = {n: _on_tiptoe(path, e, f"sites.{n}", n) for n, e in points.items()}
    _check_distinct_sites(path, pairs)
    return pairs, _tiptoe_points(path, "sites", on_tiptoe)


def _check_distinct_sites(path: Path, pairs: Mapping[str, SidePair]) -> None:
    """Raise when one site serves two points (or both sides of one)."""
    seen: dict[str, str] = {}
    for name, pair in pairs.items():
        for side in SIDES:
            site = getattr(pair, side)
            if site in seen:
                raise _fail(
                    path,
                    f"sites.{name}.{side} names site {site!r}, already {seen[site]}: each "
                    "contact point needs a site of its own on each foot",
                )
            seen[site] = f"sites.{name}.{side}"


def _contact_points(
    path: Path, data: Mapping[str, Any]
) -> tuple[list[ContactPoint], float, tuple[str, ...]]:
    """The ``[contacts]`` points (left, then right mirrored), their radius and tiptoe names."""
    form = '{ left = "...", right = "...", point_m = [x, y, z], on_tiptoe = true }'
    table = _table(path, data, "contacts")
    radius = _number(path, table.get("radius_m"), "contacts.radius_m")
    if not 0 < radius < 0.1:
        raise _fail(path, f"contacts.radius_m = {radius:g} must be in (0, 0.1) m")
    entries = _point_entries(path, table, "contacts", CONTACT_POINT_KEYS, form)
    points = []
    for key, entry in entries.items():
        xyz = entry.get("point_m")
        if not isinstance(xyz, list) or len(xyz) != 3:
            raise _fail(
                path, f"contacts.{key}.point_m must be [x, y, z] in the foot link frame [m]"
            )
        x, y, z = (_number(path, v, f"contacts.{key}.point_m") for v in xyz)
        for side, sign in (("left", 1.0), ("right", -1.0)):
            link = _string(path, entry, side, f"contacts.{key}.")
            points.append(ContactPoint(key, side, link, (x, sign * y, z)))
    on_tiptoe = {n: _on_tiptoe(path, e, f"contacts.{n}", n) for n, e in entries.items()}
    return points, radius, _tiptoe_points(path, "contacts", on_tiptoe)


def _source(path: Path, data: Mapping[str, Any], roots: list[Path]) -> Path:
    """The maker's file of a converted spec: ``urdf`` (``package://`` resolved) or ``mjcf``."""
    key = "urdf" if "urdf" in data else "mjcf"
    name = _string(path, data, key, "")
    if key == "urdf":
        source = resolve_package_url(name, roots, f"robot spec {path}: urdf")
        source = source if source.is_absolute() else (path.parent / source).resolve()
    else:
        source = _model_path(path, data, key)
    problem = not_a_file(source, "a URDF file" if key == "urdf" else "an MJCF (XML) file")
    if problem is not None:
        raise _fail(path, f"{key} = {name!r}: {problem}")
    return source


def _converted_model(
    path: Path, data: Mapping[str, Any], repairs: Repairs
) -> tuple[Path, Path, dict[str, SidePair], tuple[str, ...]]:
    """The maker's file, its converted MJCF, its contact sites and its tiptoe point names."""
    roots = _package_roots(path, data)
    source = _source(path, data, roots)
    points, radius, tiptoe = _contact_points(path, data)
    limits = data.get("limits", {})
    torque = _joint_table(path, limits, "torque_nm", None) if isinstance(limits, dict) else {}
    req = ConversionRequest(source, tuple(roots), tuple(points), radius, torque, repairs)
    try:
        mjcf = converted_mjcf(req)
    except RobotSpecError as exc:
        raise _fail(path, str(exc)) from None
    names = dict.fromkeys(p.name for p in points)
    sites = {n: SidePair(*(p.site for p in points if p.name == n)) for n in names}
    return source, mjcf, sites, tiptoe
