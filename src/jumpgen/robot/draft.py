"""``jumpgen robot init``: a first robot spec drafted from a maker's URDF or MJCF.

The draft is a guess for the user to check, written as commented TOML:

* **roles**: those named by ``--role``, the others from the kinematic tree and the joints'
  axes in the world at the zero posture (`jumpgen.robot.role_tree`), never from a name;
* **feet**: the lowest body below the ankle pitch joint;
* **toe and heel points**: from the foot's colliding geometry (every geom of the foot when
  none collides): the front and back of its extent along the world's x at the zero posture,
  on the sole, half-way across, one sphere radius inside (the radius of the foot's own
  collision spheres when it has them);
* **stance**: the knee bent by ``knee_rad`` in its flexion direction (the longer side of its
  range), the trunk at 0, ``ankle = "flat"`` and ``hip = "com_over_foot"``: solved on every
  load (`jumpgen.robot.stance`) for flat soles and the whole-body COM over the middle of the
  foot.

The draft is then loaded like any spec (conversion, Pinocchio check, flat soles), so a draft
that is written is one that loads; it names its configuration, the paper's experiment scaled
to the robot (`jumpgen.robot.draft_config`), written beside it.
"""

from __future__ import annotations

import logging
import math
import os
import re
import tempfile
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import numpy.typing as npt

from jumpgen.config.io import config_from_dict
from jumpgen.config.tomlfile import not_a_file
from jumpgen.errors import JumpgenError, RobotSpecError
from jumpgen.robot.checks import geom_box_corners
from jumpgen.robot.draft_config import ScaledConfig, config_file_name, config_text, scaled_config
from jumpgen.robot.loading import robot_from_spec
from jumpgen.robot.model import Robot
from jumpgen.robot.model_import import maker_spec
from jumpgen.robot.packages import installed_package_roots, is_urdf, resolve_package_url
from jumpgen.robot.role_tree import PITCH_AXIS_MIN, axis_text, axis_y, tree_roles
from jumpgen.robot.spec import OPTIONAL_ROLES, ROLES, SIDES, check_utf8_path, load_spec
from jumpgen.robot.stance import com_over_foot
from jumpgen.robot.urdf import NO_REPAIRS, Repairs

logger = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]

DEFAULT_RADIUS_M = 0.01
MODEL_SUFFIXES = (".urdf", ".xml", ".mjcf")
DEFAULT_KNEE_RAD = 0.75


@dataclass(frozen=True)
class RoleGuess:
    """The joints guessed for one pitch role.

    Attributes:
        role: The role (see `ROLES`).
        left: Left (or central) joint name.
        right: Right (or central) joint name.
        axis_y: The smallest ``|axis · y|`` of the two at the zero posture.
    """

    role: str
    left: str
    right: str
    axis_y: float


@dataclass(frozen=True)
class FootGuess:
    """The foot links and the toe/heel points in them.

    Attributes:
        left: Left foot link (body) name.
        right: Right foot link name.
        toe_m: Toe sphere centre in the left foot link frame [m].
        heel_m: Heel sphere centre in the left foot link frame [m].
        radius_m: Contact sphere radius [m].
        source: What the points were taken from (for the comment).
    """

    left: str
    right: str
    toe_m: tuple[float, float, float]
    heel_m: tuple[float, float, float]
    radius_m: float
    source: str


@dataclass(frozen=True)
class Draft:
    """A drafted spec: its text and what it was drafted from.

    Attributes:
        text: The TOML text.
        roles: The guessed roles.
        feet: The guessed feet and contact points.
        stance_rad: trunk, hip, knee, ankle of the solved stance [rad].
        com_over_foot: Where the stance COM stands, 0 heel, 1 toe.
        config: The robot's configuration (`jumpgen.robot.draft_config`): the paper's
            experiment scaled by mass and the arm joints' signs.
        config_text: Its TOML text, written beside the spec, which names it.
    """

    text: str
    roles: tuple[RoleGuess, ...]
    feet: FootGuess
    stance_rad: dict[str, float]
    com_over_foot: float
    config: ScaledConfig
    config_text: str


def _side(name: str) -> str | None:
    low = name.lower()
    for side, short in (("left", "l"), ("right", "r")):
        if side in low or re.search(rf"(^|[_\-.]){short}([_\-.]|$)", low):
            return side
    return None


def _hinges(model: mujoco.MjModel) -> list[int]:
    return [j for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE]


def guess_roles(
    model: mujoco.MjModel, named: Mapping[str, Mapping[str, str]] | None = None
) -> tuple[RoleGuess, ...]:
    """The six pitch roles: those `named` by the user, the others from the tree and axes.

    An optional role (the trunk) that no joint fits is left out: the robot lacks it. Every
    role's joints must rotate about the lateral axis y in the world at the zero posture.

    Raises:
        RobotSpecError: No joint fits a required role (naming the role and the joints seen),
            or a named joint is not a hinge of the model or does not rotate about y (naming
            the joint and its axis).
    """
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    hinges = _hinges(model)
    tree = tree_roles(model, data)
    out = []
    for role in ROLES:
        if named and role in named:
            out.append(_named_pair(model, data, hinges, role, named[role]))
            continue
        if role in tree.joints:
            left, right = tree.joints[role]
            axis = min(axis_y(data, left), axis_y(data, right))
            out.append(RoleGuess(role, model.joint(left).name, model.joint(right).name, axis))
        elif role in OPTIONAL_ROLES:
            logger.info("robot init: no %s pitch joint; the role is left out", role)
        else:
            raise RobotSpecError(tree.problems[role])
    return tuple(out)


MIRRORS: tuple[tuple[str, str], ...] = (
    ("left", "right"),
    ("Left", "Right"),
    ("LEFT", "RIGHT"),
    ("l_", "r_"),
    ("_l", "_r"),
    ("L", "R"),
)
"""Name parts swapped to find the other side's joint (Talos ``arm_left_2_joint``, iCub
``l_elbow``, Romeo ``LShoulderPitch``), tried in order."""


def mirrored_joint(name: str, joints: Sequence[str]) -> str | None:
    """The other side's joint of `name`: the first swap of `MIRRORS` that names a joint."""
    for a, b in MIRRORS:
        for old, new in ((a, b), (b, a)):
            for candidate in (name.replace(old, new, 1), _swap_last(name, old, new)):
                if candidate != name and candidate in joints:
                    return candidate
    return None


def _swap_last(name: str, old: str, new: str) -> str:
    i = name.rfind(old)
    return name if i < 0 else name[:i] + new + name[i + len(old) :]


def _named_pair(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    hinges: list[int],
    role: str,
    named: Mapping[str, str],
) -> RoleGuess:
    """The joints the user named for a role (``--role``), checked to be lateral hinges."""
    names = [model.joint(j).name for j in hinges]
    left, right = named.get("left"), named.get("right")
    if "both" in named:
        one = named["both"]
        other = mirrored_joint(one, names)
        if other is None and role not in OPTIONAL_ROLES and one in names:
            raise RobotSpecError(
                f"robot init: --role {role}={one}: no joint mirrors {one!r} on the other "
                f"side; name both: --role {role}.left=JOINT --role {role}.right=JOINT"
            )
        other = other or one
        side = _side(one)
        if side is None and one in names:  # by where it is: the robot's left is +y
            side = "left" if float(data.xanchor[hinges[names.index(one)], 1]) >= 0 else "right"
        left, right = (other, one) if side == "right" else (one, other)
    if left is None or right is None:
        missing = "right" if right is None else "left"
        raise RobotSpecError(
            f"robot init: --role {role}.{'left' if left else 'right'} given without "
            f"--role {role}.{missing}"
        )
    for side, name in (("left", left), ("right", right)):
        if name not in names:
            raise RobotSpecError(
                f"robot init: --role {role}: {name!r} is not a hinge joint of the model; "
                f"hinges: {', '.join(names)}"
            )
        j = hinges[names.index(name)]
        if axis_y(data, j) < PITCH_AXIS_MIN:
            raise RobotSpecError(
                f"robot init: --role {role}: joint {name!r} ({side}) rotates about "
                f"{axis_text(data, j)} in the world at the zero posture, not the lateral "
                f"axis y (|axis.y| {axis_y(data, j):.2f} < {PITCH_AXIS_MIN}); the {role} "
                "pitch role needs a joint that rotates about y"
            )
    axis = min(axis_y(data, hinges[names.index(n)]) for n in (left, right))
    return RoleGuess(role, left, right, axis)


def role_guess(roles: Sequence[RoleGuess], role: str) -> RoleGuess:
    """The guess of one (present) role."""
    return next(r for r in roles if r.role == role)


def _subtree(model: mujoco.MjModel, body: int) -> list[int]:
    return [b for b in range(model.nbody) if _is_below(model, b, body)]


def _is_below(model: mujoco.MjModel, b: int, top: int) -> bool:
    while b > 0:
        if b == top:
            return True
        b = int(model.body_parentid[b])
    return False


def _geoms_of(model: mujoco.MjModel, body: int) -> list[int]:
    own = [g for g in range(model.ngeom) if model.geom_bodyid[g] == body]
    colliding = [g for g in own if model.geom_contype[g] or model.geom_conaffinity[g]]
    return colliding or own


def _lowest_body(model: mujoco.MjModel, data: mujoco.MjData, top: int) -> int:
    """The body below `top` (or `top`) whose geometry reaches lowest at the zero posture."""
    best, best_z = top, np.inf
    for b in _subtree(model, top):
        for g in _geoms_of(model, b):
            z = float(data.geom_xpos[g, 2]) - float(model.geom_rbound[g])
            if z < best_z:
                best, best_z = b, z
    return best


def _surface_points_world(
    model: mujoco.MjModel, data: mujoco.MjData, geoms: Sequence[int]
) -> FloatArray:
    """Points bounding the geoms' surfaces in the world: sphere extremes and box corners."""
    pts = []
    for g in geoms:
        R = data.geom_xmat[g].reshape(3, 3)
        if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_SPHERE:
            r = float(model.geom_size[g, 0])
            pts.append(data.geom_xpos[g] + r * np.vstack([np.eye(3), -np.eye(3)]))
            continue
        pts.append(data.geom_xpos[g] + geom_box_corners(model, g) @ R.T)
    return np.vstack(pts)


def guess_feet(model: mujoco.MjModel, ankle: RoleGuess) -> FootGuess:
    """The feet below the ankle joints and their toe/heel points (see the module text).

    Raises:
        RobotSpecError: The foot has no geometry.
    """
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    feet = []
    for name in (ankle.left, ankle.right):
        top = int(model.jnt_bodyid[model.joint(name).id])
        feet.append(_lowest_body(model, data, top))
    foot = feet[0]
    geoms = _geoms_of(model, foot)
    if not geoms:
        raise RobotSpecError(
            f"robot init: foot {model.body(foot).name!r} has no geometry to place toe and heel"
        )
    colliding = all(model.geom_contype[g] or model.geom_conaffinity[g] for g in geoms)
    radii = {
        round(float(model.geom_size[g, 0]), 9)
        for g in geoms
        if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_SPHERE
    }
    spheres_only = all(model.geom_type[g] == mujoco.mjtGeom.mjGEOM_SPHERE for g in geoms)
    radius = radii.pop() if spheres_only and len(radii) == 1 else DEFAULT_RADIUS_M
    pts = _surface_points_world(model, data, geoms)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    y_mid, z = 0.5 * (lo[1] + hi[1]), lo[2] + radius
    R, p = data.xmat[foot].reshape(3, 3), data.xpos[foot]

    def in_link(x: float) -> tuple[float, float, float]:
        local = R.T @ (np.array([x, y_mid, z]) - p)
        a, b, c = (round(float(v), 6) + 0.0 for v in local)  # + 0.0: no "-0.0"
        return (a, b, c)

    what = "collision" if colliding else "visual (the foot has no colliding geom)"
    return FootGuess(
        model.body(foot).name,
        model.body(feet[1]).name,
        in_link(hi[0] - radius),
        in_link(lo[0] + radius),
        radius,
        f"{len(geoms)} {what} geom(s) of {model.body(foot).name}",
    )


def _check_role_ranges(model: mujoco.MjModel, roles: Sequence[RoleGuess], source: Path) -> None:
    """Raise when a guessed pitch joint has no range in the maker's model (none to plan in)."""
    for r in roles:
        for name in dict.fromkeys((r.left, r.right)):
            jid = model.joint(name).id
            if not model.jnt_limited[jid]:
                urdf = is_urdf(source)
                why = "continuous in the URDF" if urdf else 'limited="false" or no range'
                fix = "type revolute with <limit lower upper>" if urdf else "an MJCF range"
                raise RobotSpecError(
                    f"robot init: joint {name!r} of {source} (guessed as the {r.role} pitch) "
                    f"has no range ({why}); the method plans every pitch joint within its "
                    f"range: give the joint one ({fix}), then run robot init again"
                )


def _knee_flexion_sign(model: mujoco.MjModel, knee: str) -> float:
    lo, hi = model.jnt_range[model.joint(knee).id]
    return 1.0 if abs(hi) >= abs(lo) else -1.0


FACING_TEST_RAD = 0.5
"""Knee flexion with which `_check_facing` sees where the foot swings [rad]."""


def _check_facing(model: mujoco.MjModel, knee: RoleGuess, foot: str) -> None:
    """Raise unless the robot faces +x: a knee flexed towards its range swings the foot back.

    jumpgen plans with the robot facing +x, its left at +y, from an upright base; a model
    whose base frame faces −x (iCub's ``root_link``) would jump backwards.
    """
    data = mujoco.MjData(model)
    jid = model.joint(knee.left).id
    data.qpos[model.jnt_qposadr[jid]] = _knee_flexion_sign(model, knee.left) * FACING_TEST_RAD
    mujoco.mj_kinematics(model, data)
    ahead_m = float(data.xpos[model.body(foot).id, 0] - data.xanchor[jid, 0])
    if ahead_m > 0:
        raise RobotSpecError(
            f"robot init: flexing the knee {knee.left!r} by {FACING_TEST_RAD} rad towards "
            f"the longer side of its range swings the foot {ahead_m:.3f} m forward (+x): the "
            "model's base frame faces -x; jumpgen plans with the robot facing +x (its left "
            "at +y): turn it with robot init --turn-base ([model] turn_base = true)"
        )


def _model_key(model_path: Path, out: Path, roots: Sequence[Path]) -> str:
    """How the spec names the model: ``package://`` inside a package root, else relative."""
    resolved = model_path.resolve()
    for root in roots:
        if resolved.is_relative_to(root):
            return f"package://{resolved.relative_to(root).as_posix()}"
    relative = Path(os.path.relpath(resolved, out.parent.resolve()))
    return (relative if relative.parts.count("..") <= 2 else resolved).as_posix()


def _toml_text(
    name: str,
    key: str,
    model_name: str,
    roles: Sequence[RoleGuess],
    feet: FootGuess,
    stance: dict[str, float],
    com_over_foot: float,
    repairs: Repairs = NO_REPAIRS,
) -> str:
    kind = "urdf" if key == "urdf" else "mjcf"

    def vec(v: tuple[float, float, float]) -> str:
        return "[" + ", ".join(repr(float(x) + 0.0) for x in v) + "]"

    lines = [
        f"# Robot spec drafted by `jumpgen robot init` from {model_name}.",
        "# Every value below is a guess: check it (`jumpgen robot info --robot <this file>`).",
        f'name = "{name}"',
        f'{kind} = "{model_name}"',
        "",
        "# The six sagittal pitch roles of the paper, per side: guessed from the kinematic tree",
        "# and the joints' axes in the world at the zero posture (|axis.y|: 1 is about y).",
        "# Joints outside these roles are held at their zero posture.",
        "[roles]",
    ]
    for r in roles:
        lines.append(
            f'{r.role} = {{ left = "{r.left}", right = "{r.right}" }}  # |axis.y| {r.axis_y:.2f}'
        )
    for role in sorted(set(ROLES) - {r.role for r in roles}):
        lines.append(f"# {role}: no joint looks like one; left out (the robot lacks it)")
    mirrored = "the right foot's y mirrored"
    lines += [
        "",
        f"# Foot contact sphere centres in the foot link frame [m] ({mirrored}),",
        f"# from {feet.source}:",
        "# its front and back along x, on the sole, half-way across; on_tiptoe: whether the",
        "# point stays on the floor on the tiptoe (any number of named points per foot).",
        "[contacts]",
        f"radius_m = {feet.radius_m!r}",
        f'toe = {{ left = "{feet.left}", right = "{feet.right}", point_m = {vec(feet.toe_m)}, '
        "on_tiptoe = true }",
        f'heel = {{ left = "{feet.left}", right = "{feet.right}", point_m = {vec(feet.heel_m)}, '
        "on_tiptoe = false }",
        "",
        "# Standing posture [rad]: the knee bent; solved on every load, the hip so that the",
        "# COM stands over the middle of the foot (arms at 0) and the ankle for flat soles:",
        f"# here hip {stance['hip']:+.6f}, ankle {stance['ankle']:+.6f} rad, the COM at "
        f"{com_over_foot * 100:.1f} % from heel to toe. Numbers in their place fix them.",
        "[stance]",
        *([f"trunk = {stance['trunk']!r}"] if any(r.role == "trunk" for r in roles) else []),
        'hip = "com_over_foot"',
        f"knee = {stance['knee']!r}",
        'ankle = "flat"',
        "",
        "# Limits come from the model (URDF effort/velocity, MJCF actuatorfrcrange or the",
        "# actuators); override them here, e.g.",
        "# [limits]",
        "# velocity_rad_s = { default = 15.0 }",
        f"# torque_nm = {{ {role_guess(roles, 'knee').left} = 100.0 }}",
    ]
    if repairs != NO_REPAIRS:
        lines += [
            "",
            "# Repairs of the maker's file, made alike in the Pinocchio and MuJoCo models",
            "# (robot init --balance-inertia / --fix-massless-joints / --turn-base; `robot info`",
            "# lists them).",
            "[model]",
            *(["balance_inertia = true"] if repairs.balance_inertia else []),
            *(["fix_massless_joints = true"] if repairs.fix_massless_joints else []),
            *(["turn_base = true"] if repairs.turn_base else []),
        ]
    return "\n".join(lines) + "\n"


def parse_role_options(options: Sequence[str]) -> dict[str, dict[str, str]]:
    """``robot init --role`` values -> role -> side (``"both"``, ``"left"``, ``"right"``) -> joint.

    ``shoulder=arm_left_2_joint`` names one side's joint (or a central one) and the other
    side's is found by mirroring the name; ``shoulder.left=...`` / ``shoulder.right=...``
    name each side.

    Raises:
        RobotSpecError: Not ``ROLE=JOINT`` / ``ROLE.SIDE=JOINT``, or an unknown role or side.
    """
    out: dict[str, dict[str, str]] = {}
    for option in options:
        key, sep, joint = option.partition("=")
        role, _, side = key.strip().partition(".")
        side = side or "both"
        if not sep or not joint.strip() or role not in ROLES or side not in ("both", *SIDES):
            raise RobotSpecError(
                f"robot init: --role {option!r}: give ROLE=JOINT or ROLE.SIDE=JOINT with ROLE "
                f"one of {', '.join(ROLES)} and SIDE left or right"
            )
        out.setdefault(role, {})[side] = joint.strip()
    return out


def draft_spec(
    model_path: str | Path,
    out: str | Path,
    package_roots: Sequence[str | Path] = (),
    knee_rad: float = DEFAULT_KNEE_RAD,
    role_options: Mapping[str, Mapping[str, str]] | None = None,
    repairs: Repairs = NO_REPAIRS,
) -> Draft:
    """Draft a robot spec for a maker's URDF or MJCF (see the module text) and prove it loads.

    Args:
        model_path: The maker's ``.urdf`` or MJCF file (or a ``package://`` URL).
        out: Where the spec will be written (model paths are written relative to it).
        package_roots: Folders holding the packages ``package://`` paths name.
        knee_rad: Knee bend of the stance [rad], in the knee's flexion direction.
        role_options: Roles named by the user (`parse_role_options`); the others are guessed.
        repairs: What to repair in a URDF (``[model]``, `jumpgen.robot.urdf.Repairs`),
            written into the draft.

    Returns:
        The draft; nothing is written (see `draft_file_text`).

    Raises:
        RobotSpecError: The model does not load, a role or the feet cannot be guessed, or
            the drafted spec does not load.
    """
    out = Path(out).absolute()
    roots = [Path(r).resolve() for r in package_roots] + list(installed_package_roots())
    source = resolve_package_url(str(model_path), roots, "robot init: MODEL")
    source = source.resolve()
    try:
        problem = not_a_file(source, "a URDF or MJCF file")
    except OSError as exc:
        problem = f"cannot be examined ({exc.strerror or exc})"
    if problem is not None:
        raise RobotSpecError(f"robot init: MODEL {model_path}: {problem}")
    check_utf8_path(source, "robot init: MODEL")
    check_utf8_path(out, "robot init: --out")
    if source.suffix.lower() not in MODEL_SUFFIXES:
        raise RobotSpecError(
            f"robot init: MODEL {model_path}: a {source.suffix or 'suffix-less'} file; "
            f"allowed: {', '.join(MODEL_SUFFIXES)} (a URDF or an MJCF)"
        )
    with tempfile.TemporaryDirectory(prefix="jumpgen-init-") as tmp:
        try:
            model = maker_spec(source, roots, Path(tmp), repairs).compile()
        except ValueError as exc:
            raise RobotSpecError(f"robot init: {source} does not compile: {exc}") from None
    roles = guess_roles(model, role_options)
    _check_role_ranges(model, roles, source)
    feet = guess_feet(model, role_guess(roles, "ankle"))
    _check_facing(model, role_guess(roles, "knee"), feet.left)
    knee = _knee_flexion_sign(model, role_guess(roles, "knee").left) * abs(knee_rad)
    key = "urdf" if is_urdf(source) else "mjcf"
    name = re.sub(r"[^A-Za-z0-9_-]+", "_", source.stem)
    model_name = _model_key(source, out, roots)
    unsolved = {"trunk": 0.0, "hip": math.nan, "knee": knee, "ankle": math.nan}
    text = _toml_text(name, key, model_name, roles, feet, unsolved, math.nan, repairs)
    robot = _load_text(text, out, package_roots)  # solves the stance
    stance, over = dict(robot.spec.stance), com_over_foot(robot)
    text = _toml_text(name, key, model_name, roles, feet, stance, over, repairs)
    robot = _load_text(text, out, package_roots)  # the final text loads as written
    config = scaled_config(robot)
    cfg_text = config_text(config, name)
    try:
        config_from_dict(tomllib.loads(cfg_text))  # the configuration loads as written
    except JumpgenError as exc:
        raise RobotSpecError(
            f"robot init: the drafted configuration does not load: {exc}"
        ) from None
    return Draft(text, roles, feet, stance, over, config, cfg_text)


def _with_roots(text: str, out: Path, package_roots: Sequence[str | Path]) -> str:
    if not package_roots:
        return text
    rel = [Path(os.path.relpath(Path(r).resolve(), out.parent)).as_posix() for r in package_roots]
    listed = ", ".join(f'"{r}"' for r in rel)
    return text.replace("\n\n# The six", f"\npackage_roots = [{listed}]\n\n# The six", 1)


def _load_text(text: str, out: Path, package_roots: Sequence[str | Path]) -> Robot:
    """Load a drafted spec text as if it were `out` (written beside it, then removed).

    Raises:
        RobotSpecError: The text does not load, or cannot be written beside `out`; the
            message names `out`, never the temporary file.
    """
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.jumpgen-tmp-", dir=out.parent)
    except OSError as exc:
        raise RobotSpecError(
            f"robot init: --out {out}: cannot write there ({exc.strerror})"
        ) from None
    path = Path(tmp)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(_with_roots(text, out, package_roots))
        return robot_from_spec(load_spec(path))
    except RobotSpecError as exc:
        raise RobotSpecError(str(exc).replace(str(path), str(out))) from None
    except OSError as exc:
        raise RobotSpecError(
            f"robot init: --out {out}: cannot write there ({exc.strerror})"
        ) from None
    finally:
        path.unlink(missing_ok=True)


def draft_file_text(draft: Draft, out: str | Path, package_roots: Sequence[str | Path] = ()) -> str:
    """The text of the spec file `out` for a draft (its package roots relative to `out`).

    It names the draft's configuration (``config = "<out stem>.config.toml"``, beside it),
    which the caller writes too (`Draft.config_text`).

    Writing it is the caller's (``jumpgen robot init`` writes it with the single-file rule
    of `jumpgen.results.outfile`: never the model itself, a results folder's file, a device
    or a link, an existing file only with ``--force``, atomically).
    """
    path = Path(out).absolute()
    text = _with_roots(draft.text, path, package_roots)
    line = f'config = "{config_file_name(path)}"  # the experiment scaled to this robot\n'
    return text.replace("\n\n# The six", f"\n{line}\n# The six", 1)


__all__ = [
    "Draft",
    "FootGuess",
    "RoleGuess",
    "draft_file_text",
    "draft_spec",
    "mirrored_joint",
    "parse_role_options",
]
