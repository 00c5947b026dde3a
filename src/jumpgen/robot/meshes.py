"""A maker's mesh and texture files staged beside the converted MJCF, as MuJoCo can read them.

The files keep their folder structure (relative to the deepest folder holding them all), so two
different files of one name in two folders (Talos' ``torso/base_link.STL`` and
``gripper/base_link.STL``, Romeo's ``visual/`` and ``collision/LAnkleRoll.dae``) stay two files.
A mesh in a format MuJoCo does not read (COLLADA ``.dae``, ``.ply``, ``.glb``, ..., an
ASCII STL) is converted to a binary STL by trimesh (COLLADA through pycollada): every
geometry of the file's scene, placed by its nodes' transforms, in one mesh, a COLLADA file's
unit and up axis applied (`collada_frame`). Conversions are
cached by the file's content (`converted_mesh`), so a robot's meshes are converted once per
machine.
"""

from __future__ import annotations

import hashlib
import logging
import os
import re
import shutil
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

import numpy as np
import numpy.typing as npt

from jumpgen.errors import RobotSpecError

logger = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]

MUJOCO_MESH_SUFFIXES: tuple[str, ...] = (".stl", ".obj", ".msh")
"""Mesh file suffixes MuJoCo decodes itself (any case); others are converted."""
MESH_CONVERTER_VERSION = "2"
"""Bumped whenever a conversion changes, so that stale cached meshes are not reused."""
CONVERTED_SUFFIX = ".stl"


@dataclass(frozen=True)
class StagedAsset:
    """One maker's file staged for MuJoCo.

    Attributes:
        source: The maker's file.
        relative: Its path below the staging folder (POSIX), what the MJCF names.
        converted: Whether the staged file is a conversion of `source` (not a copy).
    """

    source: Path
    relative: PurePosixPath
    converted: bool


STL_HEADER_BYTES = 84
STL_TRIANGLE_BYTES = 50


def _is_binary_stl(path: Path) -> bool:
    """Whether an ``.stl`` file is binary (MuJoCo reads no ASCII STL): its size fits its count."""
    size = path.stat().st_size
    if size < STL_HEADER_BYTES:
        return False
    with path.open("rb") as f:
        f.seek(80)
        count = int.from_bytes(f.read(4), "little")
    return size == STL_HEADER_BYTES + STL_TRIANGLE_BYTES * count


def needs_conversion(path: Path, is_mesh: bool = True) -> bool:
    """Whether MuJoCo cannot read the mesh file itself (textures are never converted).

    A suffix MuJoCo does not decode, or an ASCII STL (example-robot-data's simple humanoid).
    """
    if not is_mesh:
        return False
    suffix = path.suffix.lower()
    return suffix not in MUJOCO_MESH_SUFFIXES or (suffix == ".stl" and not _is_binary_stl(path))


COLLADA_UP_AXIS = re.compile(rb"<up_axis>\s*([XYZ])_UP\s*</up_axis>")
COLLADA_UNIT = re.compile(rb"<unit[^>]*\bmeter=\"([^\"]+)\"")
COLLADA_ASSET_BYTES = 16384
"""A COLLADA file's ``<asset>`` (up axis, unit) is read from its first this many bytes."""
_TO_Z_UP: dict[bytes, FloatArray] = {
    b"X": np.array([[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]]),  # x up -> z up
    b"Y": np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]),  # y up -> z up
    b"Z": np.eye(3),
}


def collada_frame(path: Path) -> FloatArray:
    """The 3x3 map of a COLLADA file's vertices to metres, z up (its ``<asset>``).

    trimesh reads the vertices as written; the file's ``<unit meter>`` and ``<up_axis>``
    (iCub's meshes are ``Y_UP``) are applied here, as ROS' mesh loaders apply them: a
    ``Y_UP`` mesh is turned +90° about x (its y becomes z).
    """
    with path.open("rb") as f:
        head = f.read(COLLADA_ASSET_BYTES)
    up = COLLADA_UP_AXIS.search(head)
    unit = COLLADA_UNIT.search(head)
    try:
        scale = float(unit.group(1)) if unit else 1.0
    except ValueError:
        scale = 1.0
    return scale * _TO_Z_UP[up.group(1) if up else b"Y"]


def _digest(path: Path) -> str:
    h = hashlib.sha256(MESH_CONVERTER_VERSION.encode())
    h.update(path.read_bytes())
    return h.hexdigest()[:24]


def converted_mesh(path: Path, cache: Path) -> Path:
    """The binary STL of a mesh MuJoCo cannot read, converted once per file content.

    Args:
        path: The maker's mesh file (e.g. a COLLADA ``.dae``).
        cache: Folder of converted meshes (``<sha256 of the content>.stl``).

    Raises:
        RobotSpecError: trimesh cannot read the file or finds no triangles in it.
    """
    target = cache / f"{_digest(path)}{CONVERTED_SUFFIX}"
    if target.is_file():
        return target
    import trimesh  # imported here: only models with such meshes need it

    try:
        mesh = trimesh.load(str(path), force="mesh", process=False)
    except Exception as exc:  # trimesh raises many kinds (pycollada, ValueError, KeyError)
        reason = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise RobotSpecError(
            f"mesh {path}: MuJoCo cannot read {path.suffix} files and trimesh cannot convert "
            f"this one ({reason}); convert it to .stl or .obj"
        ) from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise RobotSpecError(f"mesh {path}: no triangles to convert (trimesh found none)")
    if path.suffix.lower() == ".dae":
        frame = np.eye(4)
        frame[:3, :3] = collada_frame(path)
        mesh.apply_transform(frame)
    cache.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".mesh-", suffix=CONVERTED_SUFFIX, dir=cache)
    os.close(fd)
    try:
        mesh.export(tmp, file_type="stl")
        os.replace(tmp, target)
    finally:
        Path(tmp).unlink(missing_ok=True)
    logger.info("converted mesh %s (%d triangles) to %s", path, len(mesh.faces), target)
    return target


def _common_folder(files: list[Path]) -> Path:
    return Path(os.path.commonpath([str(f.parent) for f in files])) if files else Path()


def stage_assets(
    files: Mapping[str, Path], meshes: frozenset[str], folder: Path, cache: Path
) -> dict[str, StagedAsset]:
    """Copy (or convert) every file into `folder`, its folder structure kept.

    Args:
        files: What the model names (a URDF ``filename``, an MJCF asset's file) -> the file.
        meshes: The keys of `files` that are meshes (the others, textures, are copied as
            they are).
        folder: The staging folder (the converted MJCF's ``meshdir``).
        cache: Folder of converted meshes (`converted_mesh`).

    Returns:
        Per key, the staged file (relative to `folder`; a converted mesh gets ``.stl``
        appended to its name, so ``a.dae`` and an ``a.stl`` beside it stay apart).

    Raises:
        RobotSpecError: A mesh cannot be converted.
    """
    resolved = {key: path.resolve() for key, path in files.items()}
    common = _common_folder(list(resolved.values()))
    out = {}
    for key, path in resolved.items():
        relative = PurePosixPath(path.relative_to(common).as_posix())
        convert = needs_conversion(path, key in meshes)
        if convert:
            relative = relative.with_name(relative.name + CONVERTED_SUFFIX)
        target = folder / relative
        if not target.exists():
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(converted_mesh(path, cache) if convert else path, target)
        out[key] = StagedAsset(path, relative, convert)
    return out


__all__ = [
    "MUJOCO_MESH_SUFFIXES",
    "StagedAsset",
    "converted_mesh",
    "needs_conversion",
    "stage_assets",
]
