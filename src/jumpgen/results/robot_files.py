"""The robot files travel with the results: a copy of the spec and its MJCF in ``robot/``.

A results folder is self-contained: ``robot/`` holds the spec TOML, the MJCF and the files
the MJCF names (includes, meshes, textures) at the same relative paths, so a folder moved to
another machine is redrawn on the robot that produced it, not on whatever robot is installed.
"""

from __future__ import annotations

import re
import shutil
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path, PurePosixPath

from jumpgen.errors import ResultsError, RobotSpecError
from jumpgen.robot import RobotSpec, load_spec

ROBOT_DIR = "robot"
"""Sub-folder of a results folder holding the robot files."""

SPEC_NAME = "robot.toml"
_ASSET_DIR_OF_TAG = {
    "mesh": "meshdir",
    "skin": "meshdir",
    "hfield": "meshdir",
    "texture": "texturedir",
}
_CONFIG_KEY = re.compile(r"""^config\s*=\s*("(?:[^"\\]|\\.)*"|'[^']*')\s*$""", re.MULTILINE)
_MJCF_KEY = re.compile(r"""^(mjcf\s*=\s*)("(?:[^"\\]|\\.)*"|'[^']*')""", re.MULTILINE)


def saved_spec_path(folder: Path) -> Path:
    """Where the copy of the robot spec lives in a results folder."""
    return Path(folder) / ROBOT_DIR / SPEC_NAME


def _asset_files(mjcf: Path) -> list[PurePosixPath]:
    """Relative paths (from the MJCF's folder) of the files the MJCF names."""
    try:
        root = ET.parse(mjcf).getroot()
    except (ET.ParseError, OSError) as exc:
        raise ResultsError(f"cannot copy robot MJCF {mjcf}: {exc}") from None
    compiler = root.find("compiler")
    dirs = {} if compiler is None else compiler.attrib
    files = []
    for element in root.iter():
        name = element.get("file")
        if name is None:
            continue
        base = "" if element.tag == "include" else dirs.get(_ASSET_DIR_OF_TAG.get(element.tag, ""))
        base = base or dirs.get("assetdir", "")
        rel = PurePosixPath(base) / name
        if rel.is_absolute() or ".." in rel.parts:
            continue  # absolute and outside-the-folder files load from where they are
        files.append(rel)
    return files


def _toml_str(value: str) -> str:
    return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _converted_spec_text(spec: RobotSpec, mjcf_name: str) -> str:
    """An MJCF spec for a converted maker's model: its sites, stance and limits.

    The copy names the converted MJCF (checked against Pinocchio's model of the maker's file
    when it was made) and writes the URDF's velocity limits out, since an MJCF carries none.
    """
    lines = [
        f"# Copy of {spec.spec_path} ({spec.source_path}), converted by jumpgen",
        f"name = {_toml_str(spec.name)}",
        f"mjcf = {_toml_str(mjcf_name)}",
        "[roles]",
        *(
            f"{k} = {{ left = {_toml_str(p.left)}, right = {_toml_str(p.right)} }}"
            for k, p in spec.roles.items()
        ),
        "[sites]",
        *(
            f"{k} = {{ left = {_toml_str(p.left)}, right = {_toml_str(p.right)}, "
            f"on_tiptoe = {'true' if k in spec.tiptoe_points else 'false'} }}"
            for k, p in spec.sites.items()
        ),
        "[stance]",
        *(f"{k} = {v!r}" for k, v in spec.stance.items()),
        "[limits.velocity_rad_s]",
        f"default = {spec.velocity_default_rad_s!r}",
        *(f"{k} = {v!r}" for k, v in {**spec.velocity_model_rad_s, **spec.velocity_rad_s}.items()),
        *(["[limits.torque_nm]"] if spec.torque_nm else []),
        *(f"{k} = {v!r}" for k, v in spec.torque_nm.items()),
        *(["[limits.range_rad]"] if spec.range_rad else []),
        *(f"{k} = [{lo!r}, {hi!r}]" for k, (lo, hi) in spec.range_rad.items()),
        *_model_lines(spec),
    ]
    return "\n".join(lines) + "\n"


def _model_lines(spec: RobotSpec) -> list[str]:
    """The spec's ``[model]`` for the copy: its mass scale and the maker's file's repairs.

    The mass scale is applied at load (the converted MJCF is unscaled); the repairs are
    already in the converted MJCF and are recorded here.
    """
    repairs = spec.repairs
    repaired = repairs.balance_inertia or repairs.fix_massless_joints or repairs.turn_base
    if not repaired and spec.mass_scale == 1.0:
        return []
    return [
        *(
            ["# The maker's file was repaired alike in both models (already in the MJCF):"]
            if repaired
            else []
        ),
        *(f"# inertia repaired: {what}" for what in spec.repaired_inertias),
        *(f"# joint made fixed (moves no mass): {name}" for name in spec.fixed_joints),
        "[model]",
        f"mass_scale = {spec.mass_scale!r}",
        f"balance_inertia = {'true' if repairs.balance_inertia else 'false'}",
        f"fix_massless_joints = {'true' if repairs.fix_massless_joints else 'false'}",
        f"turn_base = {'true' if repairs.turn_base else 'false'}",
    ]


def _spec_text(spec: RobotSpec, mjcf_name: str) -> str:
    """The spec's text, with its ``mjcf`` key pointing at `mjcf_name` beside it.

    A ``config`` key is dropped: the configuration in use is saved beside the results.
    """
    if spec.source_path is not None:
        return _converted_spec_text(spec, mjcf_name)
    text = _CONFIG_KEY.sub("", spec.spec_path.read_text(encoding="utf-8"))
    if tomllib.loads(text).get("mjcf") == mjcf_name:
        return text
    quoted = '"' + mjcf_name.replace("\\", "\\\\").replace('"', '\\"') + '"'
    new = _MJCF_KEY.sub(lambda m: m.group(1) + quoted, text, count=1)
    if tomllib.loads(new).get("mjcf") != mjcf_name:
        raise ResultsError(f"cannot rewrite the mjcf key of {spec.spec_path} for its copy")
    return new


def copy_robot_files(spec: RobotSpec, folder: Path) -> RobotSpec:
    """Copy the robot spec, its MJCF and the MJCF's relative assets into ``folder/robot``.

    Args:
        spec: The spec in use.
        folder: The results folder being written.

    Returns:
        The spec loaded from the copy (so the copy is known to compile).

    Raises:
        ResultsError: A file cannot be read or written, or the copy does not load.
    """
    dest = Path(folder) / ROBOT_DIR
    mjcf_dir = spec.mjcf_path.parent
    try:
        dest.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(spec.mjcf_path, dest / spec.mjcf_path.name)
        for rel in _asset_files(spec.mjcf_path):
            target = dest / rel
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(mjcf_dir / rel, target)
        saved_spec_path(folder).write_text(_spec_text(spec, spec.mjcf_path.name), encoding="utf-8")
    except OSError as exc:
        raise ResultsError(f"cannot copy the robot files into {dest}: {exc}") from None
    try:
        return load_spec(saved_spec_path(folder))
    except RobotSpecError as exc:
        raise ResultsError(f"the copy of the robot in {dest} does not load: {exc}") from None
