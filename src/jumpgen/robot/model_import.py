"""A maker's URDF or MJCF as the MJCF jumpgen simulates: converted once by MuJoCo, cached.

MuJoCo compiles the maker's file itself (``MjSpec.from_file``; a URDF as the tree both models
read, `jumpgen.robot.urdf`, its meshes staged beside it first in their own folders and
converted where MuJoCo cannot read them, `jumpgen.robot.meshes`), and this module adds what
such a file does not carry and the simulation needs: the free joint of the base (unless it has
one), the floor (unless it has one), a light and the side camera, one colliding sphere (and a
site of the same name) at each contact point the spec gives in the foot link's frame, and a
force-limited position servo per joint in place of the maker's actuators. The servo's force
range is the spec's override, else the model's own joint limit (URDF ``effort``, MJCF
``actuatorfrcrange``), else the maker's actuator (``forcerange``, or a motor's ``ctrlrange``
times its gear). Every other geom is visual only. The result and its meshes are written to a
cache folder keyed by the source text and the additions, so the conversion runs once per robot;
its joints are ordered as Pinocchio's (`order_joints_like`), and `jumpgen.robot.checks` checks
that the MuJoCo model agrees with Pinocchio's model of the maker's file itself.
"""

from __future__ import annotations

import hashlib
import math
import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from jumpgen.errors import RobotSpecError
from jumpgen.robot.meshes import stage_assets
from jumpgen.robot.packages import is_urdf, resolve_package_url
from jumpgen.robot.pinocchio_model import pinocchio_joint_names, pinocchio_model
from jumpgen.robot.urdf import NO_REPAIRS, Repairs, mujoco_extension, read_urdf

CONVERTER_VERSION = "9"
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
        repairs: What to repair in a URDF (`jumpgen.robot.urdf.Repairs`), as in
            Pinocchio's model of it.
    """

    source: Path
    roots: tuple[Path, ...]
    contacts: tuple[ContactPoint, ...]
    radius_m: float
    torque_limits_nm: Mapping[str, float] = field(default_factory=dict)
    repairs: Repairs = NO_REPAIRS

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
            self.repairs,
        )
        h.update(repr(added).encode())
        return h.hexdigest()[:16]


def cache_root() -> Path:
    """Folder of converted models: ``$JUMPGEN_CACHE`` or ``$XDG_CACHE_HOME/jumpgen``."""
    if os.environ.get("JUMPGEN_CACHE"):
        return Path(os.environ["JUMPGEN_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "jumpgen"


def mesh_cache(cache: Path | None = None) -> Path:
    """Folder of converted meshes (`jumpgen.robot.meshes`), inside the cache root."""
    return (cache or cache_root()) / "meshes"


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


def _urdf_spec(req: ConversionRequest, folder: Path, mesh_cache: Path) -> mujoco.MjSpec:
    """MuJoCo's model of the URDF tree both models read, its meshes staged in ``folder/meshes``.

    The meshes keep their folder structure and are converted where MuJoCo cannot read them
    (`jumpgen.robot.meshes`); the URDF's own ``<mujoco>`` extension is kept.
    """
    root = read_urdf(req.source, req.repairs).root
    files = _urdf_mesh_files(root, req.roots, req.source)
    staged = stage_assets(files, frozenset(files), folder / MESH_DIR, mesh_cache)
    for mesh in root.iter("mesh"):
        name = mesh.get("filename")
        if name is not None:
            mesh.set("filename", str(staged[name].relative))
    # keep the visual meshes (drawn in the report), every link as a body (no fused
    # inertias: the written numbers stay the URDF's own) and the meshes' folders
    mujoco_extension(
        root, meshdir=MESH_DIR, discardvisual="false", fusestatic="false", strippath="false"
    )
    staged_urdf = folder / "source.urdf"
    ET.ElementTree(root).write(staged_urdf, encoding="unicode")
    try:
        return mujoco.MjSpec.from_file(str(staged_urdf))
    except ValueError as exc:
        raise RobotSpecError(
            f"URDF {req.source} does not compile in MuJoCo: {mujoco_message(exc)}"
        ) from None
    finally:
        staged_urdf.unlink()


def mujoco_message(exc: Exception) -> str:
    """MuJoCo's (multi-line) error message on one line, its lines joined by ``"; "``."""
    return "; ".join(line.strip() for line in str(exc).splitlines() if line.strip())


def _mjcf_spec(req: ConversionRequest, folder: Path, mesh_cache: Path) -> mujoco.MjSpec:
    """MuJoCo's model of the MJCF, its mesh and texture files staged in ``folder/meshes``.

    The files keep their folder structure and meshes MuJoCo cannot read are converted
    (`jumpgen.robot.meshes`). The model then compiles from ``folder`` (``modelfiledir``), as
    the written file will.
    """
    try:
        spec = mujoco.MjSpec.from_file(str(req.source))
    except ValueError as exc:
        raise RobotSpecError(
            f"MJCF {req.source} does not compile in MuJoCo: {mujoco_message(exc)}"
        ) from None
    base = Path(spec.modelfiledir or req.source.parent)
    assets: dict[str, mujoco.MjsMesh | mujoco.MjsTexture] = {}
    files: dict[str, Path] = {}
    for kind, group, subdir in (
        ("mesh", spec.meshes, spec.meshdir),
        ("texture", spec.textures, spec.texturedir),
    ):
        for i, asset in enumerate(group):
            if not asset.file:
                continue
            path = Path(asset.file)
            path = path if path.is_absolute() else base / (subdir or "") / path
            if not path.is_file():
                raise RobotSpecError(f"MJCF {req.source}: asset file not found: {asset.file}")
            assets[f"{kind}:{i}"], files[f"{kind}:{i}"] = asset, path
    meshes = frozenset(k for k in files if k.startswith("mesh:"))
    staged = stage_assets(files, meshes, folder / MESH_DIR, mesh_cache)
    for key, asset in assets.items():
        asset.file = str(staged[key].relative)
        if staged[key].converted and isinstance(asset, mujoco.MjsMesh):
            asset.content_type = ""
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


def maker_spec(
    source: Path,
    roots: Sequence[Path],
    folder: Path,
    repairs: Repairs = NO_REPAIRS,
    cache: Path | None = None,
) -> mujoco.MjSpec:
    """MuJoCo's model of a maker's URDF or MJCF as it comes, with a free base.

    Its meshes and textures are staged into ``folder/meshes``, their folder structure kept
    and unreadable meshes converted (the model compiles from there); nothing else is added.

    Args:
        source: The maker's file.
        roots: Package roots of its ``package://`` paths.
        folder: Where the model's files are staged.
        repairs: What to repair in a URDF (`jumpgen.robot.urdf.Repairs`).
        cache: Cache root (default `cache_root`): converted meshes are kept there.

    Raises:
        RobotSpecError: A mesh is missing or cannot be converted, an inertia is invalid, or
            MuJoCo cannot compile the model.
    """
    req = ConversionRequest(Path(source), tuple(roots), (), 0.0, {}, repairs)
    meshes = mesh_cache(cache)
    spec = _urdf_spec(req, folder, meshes) if req.is_urdf else _mjcf_spec(req, folder, meshes)
    _ensure_free_base(spec)
    return spec


def _build(req: ConversionRequest, folder: Path, cache: Path | None) -> None:
    spec = maker_spec(req.source, req.roots, folder, req.repairs, cache)
    kind = "URDF" if req.is_urdf else "MJCF"
    try:
        _add_servos(spec, req)
    except ValueError as exc:
        raise RobotSpecError(
            f"{kind} {req.source} does not compile: {mujoco_message(exc)}"
        ) from None
    _add_contacts(spec, req.contacts, req.radius_m)
    _add_scene(spec)
    try:
        spec.compile()
    except ValueError as exc:
        raise RobotSpecError(
            f"{kind} {req.source}: the converted model does not compile: {mujoco_message(exc)}"
        ) from None
    root = ET.fromstring(full_precision_xml(spec))
    order = pinocchio_joint_names(pinocchio_model(req.source, req.repairs))
    order_joints_like(root, order)
    (folder / MJCF_NAME).write_text(ET.tostring(root, encoding="unicode"), encoding="utf-8")


def _subtree_rank(body: ET.Element, rank: Mapping[str, int]) -> int | None:
    """The smallest rank of a joint in a body's subtree (None when it has none)."""
    ranks = [rank[j.get("name", "")] for j in body.iter("joint") if j.get("name") in rank]
    return min(ranks, default=None)


def _sort_children(parent: ET.Element, tag: str, key: Callable[[ET.Element], int | None]) -> None:
    """Stable-sort `parent`'s `tag` children that have a `key` among their own places.

    Children without a key (bodies without joints) and of other tags stay where they are, so
    a tree already in order is left exactly as it was.
    """
    children = list(parent)
    slots = [i for i, c in enumerate(children) if c.tag == tag and key(c) is not None]
    ordered = sorted((children[i] for i in slots), key=lambda c: key(c) or 0)
    for i, child in zip(slots, ordered, strict=True):
        children[i] = child
    parent[:] = children


def order_joints_like(root: ET.Element, order: Sequence[str]) -> None:
    """Reorder an MJCF tree's sibling bodies (and its actuators) so its joints come in `order`.

    MuJoCo numbers joints depth-first in the file's body order, Pinocchio in its parser's
    (Talos' URDF: MuJoCo ``torso_1_joint`` first, Pinocchio ``leg_left_1_joint``). Sorting
    each body's child bodies by the first joint of their subtree in Pinocchio's order makes
    MuJoCo's order Pinocchio's, so one joint vector means the same joints in both models
    (`jumpgen.robot.loading` checks it by name). The bodies' own content is unchanged.
    """
    rank = {name: i for i, name in enumerate(order)}
    for parent in [root.find("worldbody"), *root.iter("body")]:
        if parent is not None:
            _sort_children(parent, "body", lambda b: _subtree_rank(b, rank))
    for actuators in root.iter("actuator"):
        for tag in {child.tag for child in actuators}:
            _sort_children(actuators, tag, lambda a: rank.get(a.get("joint", "")))


def _numbers(values: Sequence[float]) -> str:
    return " ".join(repr(float(v)) for v in values)


def full_precision_xml(spec: mujoco.MjSpec) -> str:
    """``spec.to_xml()`` with the kinematics and inertias written at full double precision.

    MuJoCo's XML writer prints 6 significant digits, which moves masses by ~1e-7 kg and the
    centroidal momentum matrix by ~1e-6; the bodies' and joints' numbers are rewritten here
    from the spec itself (``repr`` round-trips exactly), or, for a full inertia in a rotated
    frame (a URDF ``<inertial>`` with an ``rpy``, Talos' ``rgbd_link``), from the compiled
    model's principal axes and moments. Inertias the maker left to MuJoCo (no explicit
    ``<inertial>``) are left as written.
    """
    root = ET.fromstring(spec.to_xml())
    compiled: mujoco.MjModel | None = None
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
        rotated = any(abs(v - w) > 0 for v, w in zip(body.iquat, (1, 0, 0, 0), strict=True))
        if all(math.isfinite(v) for v in full) and any(full) and rotated:
            # a URDF <inertial> with an rpy: MuJoCo's spec holds the inertia in that frame,
            # which fullinertia cannot say; the compiled principal axes and moments can
            compiled = compiled or spec.compile()
            inertial.attrib.pop("fullinertia", None)
            index = compiled.body(body.name).id
            inertial.set("quat", _numbers(compiled.body_iquat[index]))
            inertial.set("diaginertia", _numbers(compiled.body_inertia[index]))
        elif all(math.isfinite(v) for v in full) and any(full):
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
        read_urdf(req.source, req.repairs)
    root = (cache or cache_root()) / kind
    folder = root / f"{req.source.stem}-{req.key()}"
    if (folder / MJCF_NAME).is_file():
        return folder / MJCF_NAME
    root.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".convert-", dir=root))
    try:
        _build(req, tmp, cache)
        try:
            tmp.rename(folder)
        except OSError:  # another process converted it meanwhile
            if not (folder / MJCF_NAME).is_file():
                raise
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return folder / MJCF_NAME
