"""A planned motion as a joint-level controller consumes it (``jumpgen export``).

From a results folder's saved files only (``<scenario>/trajectory.csv`` and
``references.csv``, and the robot copy in ``robot/``), resampled to the controller's rate:

* positions by a cubic spline through the plan's samples (not-a-knot), whose first and second
  derivatives are the velocity and acceleration; the base orientation by spherical linear
  interpolation of the quaternion;
* the plan's feed-forward joint torque by shape-preserving (PCHIP) interpolation, which
  passes through every planned sample and does not overshoot at the take-off;
* the phase and the contact schedule (which contact point carries load: planned floor force
  > 0) as they hold at each time (the last planned sample at or before it).

The robot's limits (range, velocity, torque per joint) and the contact intervals travel in a
sidecar JSON (csv) or inside the file (npz). docs/results-format.md describes both.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy.interpolate import CubicSpline, PchipInterpolator
from scipy.spatial.transform import Rotation, Slerp

from jumpgen.errors import ResultsError
from jumpgen.results.csvfile import read_csv, write_csv
from jumpgen.results.robot_files import saved_spec_path
from jumpgen.results.schema import (
    CONTROLLER_CSV,
    REFERENCES_CSV,
    TRAJECTORY_CSV,
    site_force_columns,
)
from jumpgen.robot import load_robot
from jumpgen.robot.info import joint_limits

FloatArray = npt.NDArray[np.float64]
FORMATS = ("csv", "npz")
EXPORT_VERSION = 1


@dataclass(frozen=True)
class ControllerTrack:
    """A planned motion at a controller's rate.

    Attributes:
        t: Time [s], (n,), from the plan's start.
        base_pos_m: Base position, world [m], (n, 3).
        base_quat_wxyz: Base orientation quaternion, world, w first, (n, 4).
        joint_names: The robot's joints, in its model's order.
        q_rad: Joint positions [rad], (n, nj).
        v_rad_s: Joint velocities [rad/s], (n, nj).
        a_rad_s2: Joint accelerations [rad/s²], (n, nj).
        tau_nm: Feed-forward joint torques of the plan [N·m], (n, nj).
        phase: Planned phase per sample, (n,).
        contact_points: Contact point names (site names), (m,).
        contact: Whether each point carries load in the plan, (n, m).
        meta: Rate, scenario, robot, limits per joint, contact intervals, units.
    """

    t: FloatArray
    base_pos_m: FloatArray
    base_quat_wxyz: FloatArray
    joint_names: tuple[str, ...]
    q_rad: FloatArray
    v_rad_s: FloatArray
    a_rad_s2: FloatArray
    tau_nm: FloatArray
    phase: npt.NDArray[np.str_]
    contact_points: tuple[str, ...]
    contact: npt.NDArray[np.bool_]
    meta: Mapping[str, Any]


def _intervals(t: FloatArray, on: npt.NDArray[np.bool_]) -> list[list[float]]:
    """[[start, end], ...] of the time spans where `on` holds (end: the last such sample)."""
    out, start = [], None
    for k, flag in enumerate(on):
        if flag and start is None:
            start = float(t[k])
        if not flag and start is not None:
            out.append([start, float(t[k - 1])])
            start = None
    if start is not None:
        out.append([start, float(t[-1])])
    return out


def _phases(refs: Mapping[str, Any], t_src: FloatArray) -> npt.NDArray[np.str_]:
    """The phase of every trajectory sample: the last reference sample's at or before it.

    The task-space references end at the spring's take-off; the joint trajectory goes on
    through the flight, whose samples are ``flight``.
    """
    t_ref = np.asarray(refs["t"], dtype=float)
    names = np.asarray(refs["phase"]).astype(str)
    k = np.searchsorted(t_ref, t_src + 1e-9, side="right") - 1
    out = np.where(t_src > t_ref[-1] + 1e-9, "flight", names[np.clip(k, 0, len(names) - 1)])
    return out.astype(str)


def _limits(folder: Path) -> dict[str, dict[str, Any]]:
    """The robot copy's name, mass and per-joint limits (as ``jumpgen robot info`` gives)."""
    robot = load_robot(saved_spec_path(folder))
    return {
        "robot": {"name": robot.name, "mass_kg": robot.mass_kg},
        "joints": {j.pop("name"): j for j in joint_limits(robot)},
    }


def export_track(folder: Path, scenario: str, rate_hz: float) -> ControllerTrack:
    """Resample one scenario's plan of a results folder to `rate_hz`.

    Raises:
        ResultsError: The folder lacks the scenario's files or the robot copy, or the rate is
            not a positive number.
    """
    if not np.isfinite(rate_hz) or rate_hz <= 0:
        raise ResultsError(f"--rate = {rate_hz:g}: allowed: a rate > 0 [Hz]")
    folder = Path(folder)
    traj = read_csv(folder / scenario / TRAJECTORY_CSV.file_name)
    refs = read_csv(folder / scenario / REFERENCES_CSV.file_name)
    limits = _limits(folder)
    joints = tuple(limits["joints"])
    t_src = np.asarray(traj["t"], dtype=float)
    if len(t_src) < 4 or np.any(np.diff(t_src) <= 0):
        raise ResultsError(f"{folder / scenario}: trajectory.csv needs >= 4 increasing samples")
    phase_src = _phases(refs, t_src)
    n = int(np.floor((t_src[-1] - t_src[0]) * rate_hz + 1e-9)) + 1
    t = t_src[0] + np.arange(n) / rate_hz
    q_src = np.column_stack([traj[j] for j in joints])
    spline = CubicSpline(t_src, q_src, axis=0)
    base = CubicSpline(t_src, np.column_stack([traj[f"base_{c}"] for c in "xyz"]), axis=0)
    quat_xyzw = np.column_stack([traj[f"base_q{c}"] for c in "xyzw"])
    slerp = Slerp(t_src, Rotation.from_quat(quat_xyzw))
    tau = PchipInterpolator(t_src, np.column_stack([traj[f"tau:{j}"] for j in joints]), axis=0)
    sites = tuple(
        c[len("grf:") : -len("_z")] for c in traj if c.startswith("grf:") and c.endswith("_z")
    )
    loaded_src = np.column_stack([np.asarray(traj[site_force_columns(s)[-1]]) > 0 for s in sites])
    last = np.clip(np.searchsorted(t_src, t + 1e-12, side="right") - 1, 0, len(t_src) - 1)
    quat = slerp(t).as_quat()  # x y z w
    meta = {
        "format_version": EXPORT_VERSION,
        "rate_hz": float(rate_hz),
        "scenario": scenario,
        "source": str(folder.resolve()),
        **limits,
        "joint_names": list(joints),
        "contact_points": list(sites),
        "contact_intervals_s": {
            s: _intervals(t_src, loaded_src[:, k]) for k, s in enumerate(sites)
        },
        "units": {
            "t": "s",
            "base_pos": "m",
            "q": "rad",
            "v": "rad/s",
            "a": "rad/s^2",
            "tau": "N*m",
        },
        "frames": "world z up, x forward; base quaternion w x y z (MuJoCo order)",
    }
    return ControllerTrack(
        t=t - t_src[0],
        base_pos_m=base(t),
        base_quat_wxyz=quat[:, [3, 0, 1, 2]],
        joint_names=joints,
        q_rad=spline(t),
        v_rad_s=spline(t, 1),
        a_rad_s2=spline(t, 2),
        tau_nm=tau(t),
        phase=phase_src[last],
        contact_points=sites,
        contact=loaded_src[last],
        meta=meta,
    )


def _csv_columns(track: ControllerTrack) -> dict[str, Any]:
    """The `CONTROLLER_CSV` columns of a track, in the schema's order."""
    cols: dict[str, Any] = {"t": track.t}
    for k, c in enumerate("xyz"):
        cols[f"base_{c}"] = track.base_pos_m[:, k]
    for k, c in enumerate("wxyz"):
        cols[f"base_q{c}"] = track.base_quat_wxyz[:, k]
    for kind, values in (
        ("q", track.q_rad),
        ("v", track.v_rad_s),
        ("a", track.a_rad_s2),
        ("tau", track.tau_nm),
    ):
        for j, name in enumerate(track.joint_names):
            cols[f"{kind}:{name}"] = values[:, j]
    for k, site in enumerate(track.contact_points):
        cols[f"contact:{site}"] = track.contact[:, k].astype(float)
    cols["phase"] = track.phase
    return cols


def write_track(track: ControllerTrack, path: Path, fmt: str) -> list[Path]:
    """Write a track as CSV (plus ``<path>.json``) or NPZ (its meta inside); return the files.

    Raises:
        ResultsError: An unknown format, or the file cannot be written.
    """
    if fmt not in FORMATS:
        raise ResultsError(f"--format = {fmt!r}: allowed: {', '.join(FORMATS)}")
    path = Path(path)
    try:
        if fmt == "npz":
            np.savez(
                path,
                t=track.t,
                base_pos_m=track.base_pos_m,
                base_quat_wxyz=track.base_quat_wxyz,
                joint_names=np.asarray(track.joint_names),
                q_rad=track.q_rad,
                v_rad_s=track.v_rad_s,
                a_rad_s2=track.a_rad_s2,
                tau_nm=track.tau_nm,
                phase=track.phase,
                contact_points=np.asarray(track.contact_points),
                contact=track.contact,
                meta=np.asarray(json.dumps(track.meta)),
            )
            return [path]
        write_csv(path, CONTROLLER_CSV, _csv_columns(track))
        side = path.with_name(path.name + ".json")
        side.write_text(json.dumps(track.meta, indent=2) + "\n", encoding="utf-8")
        return [path, side]
    except OSError as exc:
        raise ResultsError(f"cannot write {path}: {exc.strerror or exc}") from None


def read_track(path: Path) -> ControllerTrack:
    """Read a track written by `write_track` (CSV with its sidecar, or NPZ).

    Raises:
        ResultsError: The file (or its sidecar) is missing or malformed.
    """
    path = Path(path)
    try:
        if path.suffix == ".npz":
            with np.load(path, allow_pickle=False) as z:
                return ControllerTrack(
                    t=z["t"],
                    base_pos_m=z["base_pos_m"],
                    base_quat_wxyz=z["base_quat_wxyz"],
                    joint_names=tuple(str(s) for s in z["joint_names"]),
                    q_rad=z["q_rad"],
                    v_rad_s=z["v_rad_s"],
                    a_rad_s2=z["a_rad_s2"],
                    tau_nm=z["tau_nm"],
                    phase=z["phase"].astype(str),
                    contact_points=tuple(str(s) for s in z["contact_points"]),
                    contact=z["contact"],
                    meta=json.loads(str(z["meta"])),
                )
        meta = json.loads(path.with_name(path.name + ".json").read_text(encoding="utf-8"))
    except (OSError, ValueError, KeyError) as exc:
        raise ResultsError(f"{path}: not a readable controller export ({exc})") from None
    col = read_csv(path, CONTROLLER_CSV.text_columns)

    def num(name: str) -> FloatArray:
        return np.asarray(col[name], dtype=float)

    joints = tuple(meta["joint_names"])
    sites = tuple(meta["contact_points"])
    return ControllerTrack(
        t=num("t"),
        base_pos_m=np.column_stack([num(f"base_{c}") for c in "xyz"]),
        base_quat_wxyz=np.column_stack([num(f"base_q{c}") for c in "wxyz"]),
        joint_names=joints,
        q_rad=np.column_stack([num(f"q:{j}") for j in joints]),
        v_rad_s=np.column_stack([num(f"v:{j}") for j in joints]),
        a_rad_s2=np.column_stack([num(f"a:{j}") for j in joints]),
        tau_nm=np.column_stack([num(f"tau:{j}") for j in joints]),
        phase=np.asarray(col["phase"], dtype=str),
        contact_points=sites,
        contact=np.column_stack([num(f"contact:{s}") > 0 for s in sites]),
        meta=meta,
    )
