"""A maker's URDF or MJCF as the MJCF jumpgen simulates: converted once by MuJoCo, cached.

MuJoCo compiles the maker's file itself (``MjSpec.from_file``; a URDF's ``package://`` meshes
are staged beside it first), and this module adds what such a file does not carry and the
simulation needs: the free joint of the base (unless it has one), the floor (unless it has
one), a light and the side camera, one colliding sphere (and a site of the same name) at each
contact point the spec gives in the foot link's frame, and a force-limited position servo
per joint in place of the maker's actuators. The servo's force range is the spec's override,
else the model's own joint limit (URDF ``effort``, MJCF ``actuatorfrcrange``), else the
maker's actuator (``forcerange``, or a motor's ``ctrlrange`` times its gear). Every other
geom is visual only. The result and its meshes are written to a cache folder keyed by the
source text and the additions, so the conversion runs once per robot; `jumpgen.robot.checks`
checks that the MuJoCo model agrees with Pinocchio's model of the maker's file itself.
"""

from __future__ import annotations

import hashlib
import math
import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from jumpgen.errors import RobotSpecError
from jumpgen.robot.packages import is_urdf, resolve_package_url

CONVERTER_VERSION = "5"
"""Bumped whenever the conversion changes, so that stale cached models are not reused."""
MJCF_NAME = "robot.xml"
MESH_DIR = "meshes"
CONTACT_SOLREF = (0.01, 1.0)
CONTACT_SOLIMP = (0.9, 0.95, 0.001, 0.5, 2.0)
FRICTION = (1.0, 0.005, 0.0001)
SERVO_KP = 3000.0
"""Placeholder stiffness: the simulation sets every servo's gains from ``sim.kp/kv``."""


@dataclass(frozen=True)
class ContactPoint:
    """A named foot contact point (`jumpgen.robot.foot`), in a foot link's frame.

    Attributes:
        name: The point's name (the same on both feet, e.g. ``"toe"``).
        side: ``"left"`` or ``"right"``.
        link: The URDF link (MJCF body) it is fixed to.
        point_m: (x, y, z) of the sphere centre in the link frame [m].
    """

    name: str
    side: str
    link: str
    point_m: tuple[float, float, float]

    @property
    def site(self) -> str:
        """Name of the site and sphere geom added for this point (e.g. ``toe_left``)."""
        return f"{self.name}_{self.side}"


@dataclass(frozen=True)
class ConversionRequest:
    """What a maker's model gets added, and from where its package paths resolve.

    Attributes:
        source: The maker's URDF (``.urdf``) or MJCF file.
        roots: Folders holding the packages a URDF's ``package://`` paths name.
        contacts: The foot contact points (each point left, then right).
        radius_m: Radius of the contact spheres [m].
        torque_limits_nm: Per-joint servo force range overrides [N·m].
    """

    source: Path
    roots: tuple[Path, ...]
    contacts: tuple[ContactPoint, ...]
    radius_m: float
    torque_limits_nm: Mapping[str, float] = field(default_factory=dict)

    @property
    def is_urdf(self) -> bool:
        """Whether the source is a URDF (else an MJCF)."""
        return is_urdf(self.source)

    def key(self) -> str:
        """Cache key: the converter version, the source text and every addition."""
        h = hashlib.sha256(CONVERTER_VERSION.encode())
        h.update(self.source.read_bytes())
        added = (
            sorted((c.name, c.side, c.link, c.point_m) for c in self.contacts),
            self.radius_m,
            sorted(self.torque_limits_nm.items()),
        )
        h.update(repr(added).encode())
        return h.hexdigest()[:16]


def cache_root() -> Path:
    """Folder of converted models: ``$JUMPGEN_CACHE`` or ``$XDG_CACHE_HOME/jumpgen``."""
    if os.environ.get("JUMPGEN_CACHE"):
        return Path(os.environ["JUMPGEN_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "jumpgen"


def _urdf_mesh_files(root: ET.Element, roots: Sequence[Path], urdf: Path) -> dict[str, Path]:
    """Every mesh ``filename`` the URDF names -> the file on disk (``package://`` resolved)."""
    out: dict[str, Path] = {}
    for mesh in root.iter("mesh"):
        name = mesh.get("filename")
        if name is None or name in out:
            continue
        path = resolve_package_url(name, roots, f"mesh {name!r} of {urdf}")
        path = path if path.is_absolute() else (urdf.parent / path).resolve()
        if not path.is_file():
            raise RobotSpecError(f"URDF {urdf}: mesh file not found: {name}")
        out[name] = path
    return out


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


CONTINUOUS_PLACEHOLDER_RAD = math.pi
"""The range a ``continuous`` joint is given in Pinocchio's model only so that it is one
revolute coordinate (not cos/sin); jumpgen replaces it by the spec's range or none."""


def pinocchio_urdf_text(urdf: Path) -> tuple[str, tuple[str, ...]]:
    """The URDF's text with every ``continuous`` joint made ``revolute``, and their names.

    Pinocchio models a continuous joint with two coordinates (cos, sin), MuJoCo with one
    angle; as a revolute joint both see one angle. The placeholder range
    (`CONTINUOUS_PLACEHOLDER_RAD`) is replaced at load (`jumpgen.robot.loading`).

    Raises:
        RobotSpecError: The file is not valid XML.
    """
    try:
        root = ET.parse(urdf).getroot()
    except ET.ParseError as exc:
        raise RobotSpecError(f"URDF {urdf}: not valid XML ({exc})") from None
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


def _copy_asset(path: Path, folder: Path, source: Path) -> str:
    """Copy an asset flat into ``folder/meshes``; return its new (base) name."""
    target = folder / MESH_DIR / path.name
    if target.exists() and target.read_bytes() != path.read_bytes():
        raise RobotSpecError(f"model {source}: two different asset files named {path.name}")
    target.parent.mkdir(exist_ok=True)
    shutil.copyfile(path, target)
    return path.name


def _urdf_spec(req: ConversionRequest, folder: Path) -> mujoco.MjSpec:
    """MuJoCo's model of the URDF, its meshes staged flat in ``folder/meshes``."""
    try:
        root = ET.parse(req.source).getroot()
    except ET.ParseError as exc:
        raise RobotSpecError(f"URDF {req.source}: not valid XML ({exc})") from None
    if root.tag != "robot":
        raise RobotSpecError(f"URDF {req.source}: no <robot> element")
    check_urdf_limits(root, req.source)
    files = _urdf_mesh_files(root, req.roots, req.source)
    for mesh in root.iter("mesh"):
        name = mesh.get("filename")
        if name is not None:
            mesh.set("filename", _copy_asset(files[name], folder, req.source))
    # keep the visual meshes (drawn in the report) and every link as a body (no fused
    # inertias: the written numbers stay the URDF's own)
    extension = ET.Element("mujoco")
    ET.SubElement(
        extension,
        "compiler",
        meshdir=MESH_DIR,
        discardvisual="false",
        fusestatic="false",
    )
    root.insert(0, extension)
    staged = folder / "source.urdf"
    ET.ElementTree(root).write(staged, encoding="unicode")
    try:
        return mujoco.MjSpec.from_file(str(staged))
    except ValueError as exc:
        raise RobotSpecError(
            f"URDF {req.source} does not compile in MuJoCo: {str(exc).strip()}"
        ) from None
    finally:
        staged.unlink()


def _mjcf_spec(req: ConversionRequest, folder: Path) -> mujoco.MjSpec:
    """MuJoCo's model of the MJCF, its mesh and texture files copied flat to ``folder``.

    The model then compiles from ``folder`` (``modelfiledir``), as the written file will.
    """
    try:
        spec = mujoco.MjSpec.from_file(str(req.source))
    except ValueError as exc:
        raise RobotSpecError(
            f"MJCF {req.source} does not compile in MuJoCo: {str(exc).strip()}"
        ) from None
    base = Path(spec.modelfiledir or req.source.parent)
    for assets, subdir in ((spec.meshes, spec.meshdir), (spec.textures, spec.texturedir)):
        for asset in assets:
            if not asset.file:
                continue
            path = Path(asset.file)
            path = path if path.is_absolute() else base / (subdir or "") / path
            if not path.is_file():
                raise RobotSpecError(f"MJCF {req.source}: asset file not found: {asset.file}")
            asset.file = _copy_asset(path.resolve(), folder, req.source)
    spec.meshdir = spec.texturedir = MESH_DIR
    spec.modelfiledir = str(folder)
    return spec


def _ensure_free_base(spec: mujoco.MjSpec) -> None:
    """Give the first body a free joint ``root`` unless it has one (keyframes go with it)."""
    base = spec.worldbody.first_body()
    if base is None:
        raise RobotSpecError("the model has no body")
    joint = base.first_joint()
    if joint is None or joint.type != mujoco.mjtJoint.mjJNT_FREE:
        base.add_freejoint(name="root")
    for key in list(spec.keys):  # sized for the maker's qpos; jumpgen sets its own states
        spec.delete(key)


def _has_floor(spec: mujoco.MjSpec) -> bool:
    return any(g.type == mujoco.mjtGeom.mjGEOM_PLANE for g in spec.worldbody.geoms)


def _add_scene(spec: mujoco.MjSpec) -> None:
    world = spec.worldbody
    world.add_light(
        name="jumpgen_sun",
        pos=[0, -2, 4],
        dir=[0, 0.4, -1],
        type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
    )
    if not _has_floor(spec):
        world.add_geom(
            name="floor",
            type=mujoco.mjtGeom.mjGEOM_PLANE,
            size=[10, 10, 0.1],
            contype=1,
            conaffinity=1,
            friction=list(FRICTION),
            rgba=[0.85, 0.85, 0.8, 1],
        )
    if spec.camera("side") is None:
        world.add_camera(name="side", pos=[0.3, -4.0, 1.0], xyaxes=[1, 0, 0, 0, 0, 1], fovy=45)
    spec.option.timestep = 0.0005
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.visual.global_.offwidth, spec.visual.global_.offheight = 1280, 720


def _body_geoms(spec: mujoco.MjSpec) -> list[mujoco.MjsGeom]:
    """Every geom of the robot's bodies (not the world's: a maker's floor stays a floor)."""
    return [g for g in spec.geoms if g.parent.name != spec.worldbody.name]


def _add_contacts(spec: mujoco.MjSpec, contacts: Sequence[ContactPoint], radius_m: float) -> None:
    for geom in _body_geoms(spec):  # the maker's collision shapes: kept, not drawn
        if geom.contype or geom.conaffinity:
            geom.group = 3
        geom.contype, geom.conaffinity = 0, 0
    for pair in list(spec.pairs):  # explicit pairs would collide whatever contype says
        spec.delete(pair)
    for c in contacts:
        body = spec.body(c.link)
        if body is None:
            raise RobotSpecError(
                f"contacts.{c.name}.{c.side} names link {c.link!r}, which the model does not have"
            )
        body.add_site(name=c.site, pos=list(c.point_m), size=[0.005, 0.005, 0.005])
        body.add_geom(
            name=c.site,
            type=mujoco.mjtGeom.mjGEOM_SPHERE,
            size=[radius_m, 0, 0],
            pos=list(c.point_m),
            contype=1,
            conaffinity=1,
            condim=3,
            friction=list(FRICTION),
            solref=list(CONTACT_SOLREF),
            solimp=list(CONTACT_SOLIMP),
            rgba=[0.15, 0.15, 0.15, 1],
            group=2,
            mass=0.0,
        )


def model_torque_limits(model: mujoco.MjModel) -> dict[str, float]:
    """Joint -> the torque limit the compiled maker's model gives it [N·m].

    The joint's own ``actuatorfrcrange`` (URDF ``effort``) first, else the largest bound of
    an actuator on the joint: its ``forcerange``, or, for a motor (fixed gain, no bias), its
    ``ctrlrange`` times the gear. Joints with neither are absent.
    """
    out: dict[str, float] = {}
    for a in range(model.nu):
        if model.actuator_trntype[a] != mujoco.mjtTrn.mjTRN_JOINT:
            continue
        name = model.joint(int(model.actuator_trnid[a, 0])).name
        gear = abs(float(model.actuator_gear[a, 0]))
        bound = math.inf
        if model.actuator_forcelimited[a]:
            bound = float(np.max(np.abs(model.actuator_forcerange[a]))) * gear
        elif (
            model.actuator_ctrllimited[a]
            and model.actuator_gaintype[a] == mujoco.mjtGain.mjGAIN_FIXED
            and model.actuator_biastype[a] == mujoco.mjtBias.mjBIAS_NONE
        ):
            bound = (
                float(np.max(np.abs(model.actuator_ctrlrange[a])))
                * gear
                * abs(float(model.actuator_gainprm[a, 0]))
            )
        if math.isfinite(bound) and bound > 0:
            out[name] = max(out.get(name, 0.0), bound)
    for j in range(model.njnt):
        effort = float(np.max(np.abs(model.jnt_actfrcrange[j])))
        if model.jnt_actfrclimited[j] and effort > 0:
            out[model.joint(j).name] = effort
    return out


def _add_servos(spec: mujoco.MjSpec, req: ConversionRequest) -> None:
    """Replace the maker's actuators by one force-limited position servo per hinge joint."""
    plain = spec.compile()
    limits = {**model_torque_limits(plain), **req.torque_limits_nm}
    for act in list(spec.actuators):
        spec.delete(act)
    for j in range(plain.njnt):
        if plain.jnt_type[j] != mujoco.mjtJoint.mjJNT_HINGE:
            continue
        name = plain.joint(j).name
        if name not in limits:
            raise RobotSpecError(
                f"model {req.source}: joint {name!r} has no torque limit (no effort, "
                f"actuatorfrcrange or actuator force range); give limits.torque_nm.{name}"
            )
        act = spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=SERVO_KP)
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [-limits[name], limits[name]]


def maker_spec(source: Path, roots: Sequence[Path], folder: Path) -> mujoco.MjSpec:
    """MuJoCo's model of a maker's URDF or MJCF as it comes, with a free base.

    Its meshes and textures are copied flat into ``folder/meshes`` (the model compiles from
    there); nothing else is added.

    Raises:
        RobotSpecError: A mesh is missing or MuJoCo cannot compile the model.
    """
    req = ConversionRequest(Path(source), tuple(roots), (), 0.0)
    spec = _urdf_spec(req, folder) if req.is_urdf else _mjcf_spec(req, folder)
    _ensure_free_base(spec)
    return spec


def _build(req: ConversionRequest, folder: Path) -> None:
    spec = maker_spec(req.source, req.roots, folder)
    kind = "URDF" if req.is_urdf else "MJCF"
    try:
        _add_servos(spec, req)
    except ValueError as exc:
        raise RobotSpecError(f"{kind} {req.source} does not compile: {str(exc).strip()}") from None
    _add_contacts(spec, req.contacts, req.radius_m)
    _add_scene(spec)
    try:
        spec.compile()
    except ValueError as exc:
        raise RobotSpecError(
            f"{kind} {req.source}: the converted model does not compile: {str(exc).strip()}"
        ) from None
    (folder / MJCF_NAME).write_text(full_precision_xml(spec), encoding="utf-8")


def _numbers(values: Sequence[float]) -> str:
    return " ".join(repr(float(v)) for v in values)


def full_precision_xml(spec: mujoco.MjSpec) -> str:
    """``spec.to_xml()`` with the kinematics and inertias written at full double precision.

    MuJoCo's XML writer prints 6 significant digits, which moves masses by ~1e-7 kg and the
    centroidal momentum matrix by ~1e-6; the bodies' and joints' numbers are rewritten here
    from the spec itself (``repr`` round-trips exactly). Inertias the maker left to MuJoCo
    (no explicit ``<inertial>``) are left as written.
    """
    root = ET.fromstring(spec.to_xml())
    for el in root.iter("body"):
        body = spec.body(el.get("name", ""))
        if body is None:
            continue
        for attr in ("euler", "axisangle", "xyaxes", "zaxis"):
            el.attrib.pop(attr, None)
        el.set("pos", _numbers(body.pos))
        el.set("quat", _numbers(body.quat))
        inertial = el.find("inertial")
        if inertial is None or not body.explicitinertial:
            continue
        inertial.set("mass", repr(float(body.mass)))
        inertial.set("pos", _numbers(body.ipos))
        full = list(body.fullinertia)
        for attr in ("quat", "euler", "axisangle", "xyaxes", "zaxis"):
            inertial.attrib.pop(attr, None)
        if all(math.isfinite(v) for v in full) and any(full):
            inertial.attrib.pop("diaginertia", None)
            inertial.set("fullinertia", _numbers(full))
        else:
            inertial.attrib.pop("fullinertia", None)
            inertial.set("quat", _numbers(body.iquat))
            inertial.set("diaginertia", _numbers(body.inertia))
    for el in root.iter("joint"):
        joint = spec.joint(el.get("name", ""))
        if joint is not None and joint.type == mujoco.mjtJoint.mjJNT_HINGE:
            el.set("pos", _numbers(joint.pos))
            el.set("axis", _numbers(joint.axis))
            el.set("range", _numbers(joint.range))
    return ET.tostring(root, encoding="unicode")


def converted_mjcf(req: ConversionRequest, cache: Path | None = None) -> Path:
    """The jumpgen MJCF of a maker's model, converted on first use and reused after.

    Args:
        req: The maker's file and what it gets added.
        cache: Cache folder (default `cache_root`).

    Returns:
        Path of the converted MJCF (its meshes in ``meshes/`` beside it).

    Raises:
        RobotSpecError: A mesh or link is missing, a joint has no torque limit, or MuJoCo
            cannot compile the model.
    """
    kind = "urdf" if req.is_urdf else "mjcf"
    if req.is_urdf:  # checked on every load, not only when converted
        try:
            check_urdf_limits(ET.parse(req.source).getroot(), req.source)
        except ET.ParseError as exc:
            raise RobotSpecError(f"URDF {req.source}: not valid XML ({exc})") from None
    root = (cache or cache_root()) / kind
    folder = root / f"{req.source.stem}-{req.key()}"
    if (folder / MJCF_NAME).is_file():
        return folder / MJCF_NAME
    root.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".convert-", dir=root))
    try:
        _build(req, tmp)
        try:
            tmp.rename(folder)
        except OSError:  # another process converted it meanwhile
            if not (folder / MJCF_NAME).is_file():
                raise
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return folder / MJCF_NAME
