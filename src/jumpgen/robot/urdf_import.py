"""A maker's URDF as the MJCF jumpgen simulates: converted once by MuJoCo, cached, checked.

MuJoCo compiles the URDF itself (``MjSpec.from_file``, meshes copied beside the result); this
module adds what a URDF does not carry and the simulation needs: the free joint of the base,
the floor, a light and the side camera, one colliding sphere (and a site of the same name) at
each toe and heel point the spec gives in the foot link's frame, and a force-limited position
servo per joint whose force range is the URDF ``effort``. Every other geom is visual only.
The result is written to a cache folder keyed by the URDF text and the contact points, so the
conversion runs once per robot; `jumpgen.robot.model` checks that the MuJoCo model agrees with
Pinocchio's model of the URDF itself (mass, COM, centroidal momentum matrix).
"""

from __future__ import annotations

import hashlib
import math
import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import mujoco

from jumpgen.errors import RobotSpecError
from jumpgen.robot.packages import resolve_package_url

CONVERTER_VERSION = "4"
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
    """A toe or heel contact point, in a foot link's frame.

    Attributes:
        key: ``"toe"`` or ``"heel"``.
        side: ``"left"`` or ``"right"``.
        link: The URDF link it is fixed to.
        point_m: (x, y, z) of the sphere centre in the link frame [m].
    """

    key: str
    side: str
    link: str
    point_m: tuple[float, float, float]

    @property
    def site(self) -> str:
        """Name of the site and sphere geom added for this point (e.g. ``toe_left``)."""
        return f"{self.key}_{self.side}"


def cache_root() -> Path:
    """Folder of converted models: ``$JUMPGEN_CACHE`` or ``$XDG_CACHE_HOME/jumpgen``."""
    if os.environ.get("JUMPGEN_CACHE"):
        return Path(os.environ["JUMPGEN_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "jumpgen"


def _mesh_files(text: str, roots: Sequence[Path], urdf: Path) -> dict[str, Path]:
    """Every ``filename`` the URDF names -> the file on disk (``package://`` resolved)."""
    out: dict[str, Path] = {}
    for token in text.split('filename="')[1:]:
        name = token.split('"', 1)[0]
        if name in out:
            continue
        path = resolve_package_url(name, roots, f"mesh {name!r} of {urdf}")
        path = path if path.is_absolute() else (urdf.parent / path).resolve()
        if not path.is_file():
            raise RobotSpecError(f"URDF {urdf}: mesh file not found: {name}")
        out[name] = path
    return out


def _staged_urdf(urdf: Path, roots: Sequence[Path], folder: Path) -> Path:
    """Copy the URDF and its meshes into `folder` (meshes flat in ``meshes/``) for MuJoCo."""
    text = urdf.read_text(encoding="utf-8")
    meshes = _mesh_files(text, roots, urdf)
    (folder / MESH_DIR).mkdir()
    for name, path in meshes.items():
        target = folder / MESH_DIR / path.name
        if target.exists() and target.read_bytes() != path.read_bytes():
            raise RobotSpecError(f"URDF {urdf}: two different meshes named {path.name}")
        shutil.copyfile(path, target)
        text = text.replace(f'filename="{name}"', f'filename="{path.name}"')
    # keep the visual meshes (drawn in the report) and every link as a body (no fused
    # inertias: the written numbers stay the URDF's own)
    compiler = f'meshdir="{MESH_DIR}" discardvisual="false" fusestatic="false"'
    option = f"<mujoco><compiler {compiler}/></mujoco>"
    start = text.find("<robot")
    if start < 0:
        raise RobotSpecError(f"URDF {urdf}: no <robot> element")
    end = text.index(">", start) + 1
    staged = folder / "source.urdf"
    staged.write_text(text[:end] + option + text[end:], encoding="utf-8")
    return staged


def _add_scene(spec: mujoco.MjSpec) -> None:
    world = spec.worldbody
    world.add_light(
        name="sun", pos=[0, -2, 4], dir=[0, 0.4, -1], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
    )
    world.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[10, 10, 0.1],
        contype=1,
        conaffinity=1,
        friction=list(FRICTION),
        rgba=[0.85, 0.85, 0.8, 1],
    )
    world.add_camera(name="side", pos=[0.3, -4.0, 1.0], xyaxes=[1, 0, 0, 0, 0, 1], fovy=45)
    spec.option.timestep = 0.0005
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.visual.global_.offwidth, spec.visual.global_.offheight = 1280, 720


def _add_contacts(spec: mujoco.MjSpec, contacts: Sequence[ContactPoint], radius_m: float) -> None:
    for geom in spec.geoms:  # the URDF's collision shapes: kept for reference, not drawn
        if geom.contype or geom.conaffinity:
            geom.group = 3
        geom.contype, geom.conaffinity = 0, 0
    for c in contacts:
        body = spec.body(c.link)
        if body is None:
            raise RobotSpecError(
                f"contacts.{c.key}.{c.side} names link {c.link!r}, which the URDF does not have"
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


def _add_servos(spec: mujoco.MjSpec, model: mujoco.MjModel, urdf: Path) -> None:
    for j in range(model.njnt):
        if model.jnt_type[j] != mujoco.mjtJoint.mjJNT_HINGE:
            continue
        name = model.joint(j).name
        effort = float(max(abs(model.jnt_actfrcrange[j, 0]), abs(model.jnt_actfrcrange[j, 1])))
        if not model.jnt_actfrclimited[j] or effort <= 0.0:
            raise RobotSpecError(f"URDF {urdf}: joint {name!r} has no effort limit")
        act = spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=SERVO_KP)
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [-effort, effort]


def _build(
    urdf: Path,
    roots: Sequence[Path],
    contacts: Sequence[ContactPoint],
    radius_m: float,
    folder: Path,
) -> None:
    staged = _staged_urdf(urdf, roots, folder)
    try:
        spec = mujoco.MjSpec.from_file(str(staged))
        spec.worldbody.first_body().add_freejoint(name="root")
        plain = spec.compile()
    except ValueError as exc:
        raise RobotSpecError(
            f"URDF {urdf} does not compile in MuJoCo: {str(exc).strip()}"
        ) from None
    _add_contacts(spec, contacts, radius_m)
    _add_scene(spec)
    _add_servos(spec, plain, urdf)
    try:
        spec.compile()
    except ValueError as exc:
        raise RobotSpecError(
            f"URDF {urdf}: the converted model does not compile: {str(exc).strip()}"
        ) from None
    (folder / MJCF_NAME).write_text(_full_precision_xml(spec), encoding="utf-8")
    staged.unlink()


def _numbers(values: Sequence[float]) -> str:
    return " ".join(repr(float(v)) for v in values)


def _full_precision_xml(spec: mujoco.MjSpec) -> str:
    """``spec.to_xml()`` with the kinematics and inertias written at full double precision.

    MuJoCo's XML writer prints 6 significant digits, which moves masses by ~1e-7 kg and the
    centroidal momentum matrix by ~1e-6; the bodies' and joints' numbers are rewritten here
    from the spec itself (``repr`` round-trips exactly).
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
        if inertial is None:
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


def _key(urdf: Path, contacts: Sequence[ContactPoint], radius_m: float) -> str:
    h = hashlib.sha256(CONVERTER_VERSION.encode())
    h.update(urdf.read_bytes())
    h.update(
        repr((sorted((c.key, c.side, c.link, c.point_m) for c in contacts), radius_m)).encode()
    )
    return h.hexdigest()[:16]


def converted_mjcf(
    urdf: Path,
    roots: Sequence[Path],
    contacts: Sequence[ContactPoint],
    radius_m: float,
    cache: Path | None = None,
) -> Path:
    """The jumpgen MJCF of a URDF, converted on first use and reused from the cache after.

    Args:
        urdf: The maker's URDF.
        roots: Folders holding the packages its ``package://`` paths name.
        contacts: The four toe/heel points.
        radius_m: Radius of the contact spheres [m].
        cache: Cache folder (default `cache_root`).

    Returns:
        Path of the converted MJCF (its meshes in ``meshes/`` beside it).

    Raises:
        RobotSpecError: A mesh or link is missing, a joint has no effort limit, or MuJoCo
            cannot compile the URDF.
    """
    root = (cache or cache_root()) / "urdf"
    folder = root / f"{urdf.stem}-{_key(urdf, contacts, radius_m)}"
    if (folder / MJCF_NAME).is_file():
        return folder / MJCF_NAME
    root.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".convert-", dir=root))
    try:
        _build(urdf, roots, contacts, radius_m, tmp)
        try:
            tmp.rename(folder)
        except OSError:  # another process converted it meanwhile
            if not (folder / MJCF_NAME).is_file():
                raise
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return folder / MJCF_NAME
