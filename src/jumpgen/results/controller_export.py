"""A planned motion as a controller consumes it (``jumpgen export``).

From a results folder's saved files only (``<scenario>/trajectory.csv``, ``references.csv``,
``plan.json``, ``config.toml`` and the robot copy in ``robot/``), resampled to the
controller's rate (docs/results-format.md, "Controller export"):

* joint and base positions by a cubic spline through the plan's samples (not-a-knot), whose
  first and second derivatives are the velocities and accelerations; the base orientation by
  a cubic rotation spline (`scipy.spatial.transform.RotationSpline`), whose derivatives are
  the base angular velocity and acceleration; every base rate in the world frame;
* the plan's feed-forward joint torques and contact forces by shape-preserving (PCHIP)
  interpolation, which passes through every planned sample and does not overshoot at the
  take-off;
* the contact points' positions by forward kinematics (MuJoCo) of the exported pose;
* the COM and centroidal angular momentum references of ``references.csv`` up to the
  planned take-off, then the ballistic parabola the plan's flight follows (the take-off
  momentum kept); for a plan with a planned landing (absorption, recovery, standing) the
  plan's own COM, COM velocity and centroidal angular momentum after the take-off instead,
  through the flight and the landing, by MuJoCo's forward kinematics of the exported pose
  and rates (the references end at the take-off);
* the phase and the contact schedule (which contact point carries load: planned floor force
  > 0) as they hold at each time (the last planned sample at or before it).

The plan's dynamics verdict (``plan.json``), the servo gains the simulation verified it with
(``config.toml``: the servos of the jump, their damping's rule, the landing's), the landing
(planned: its touchdown and phases; else why the plan ends in flight), the robot's limits and
the contact intervals travel in a sidecar JSON (csv) or inside the file (npz). An infeasible
plan's torques are refused unless asked for.
"""

from __future__ import annotations

import dataclasses
import json
import math
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import numpy.typing as npt
from scipy.interpolate import CubicSpline, PchipInterpolator
from scipy.spatial.transform import Rotation, RotationSpline

from jumpgen.config import JumpgenConfig, load_config
from jumpgen.errors import JumpgenError, ResultsError
from jumpgen.results.csvfile import read_csv, write_csv
from jumpgen.results.outfile import EXPORT_WRITER, OutFile, atomic_file, atomic_files
from jumpgen.results.robot_files import saved_spec_path
from jumpgen.results.schema import (
    CONFIG_TOML,
    CONTROLLER_CSV,
    PLAN_JSON,
    REFERENCES_CSV,
    TRAJECTORY_CSV,
    site_force_columns,
)
from jumpgen.robot import Robot, load_robot
from jumpgen.robot.info import joint_limits
from jumpgen.vocabulary import Phase, ViolationKind, violation_unit

FloatArray = npt.NDArray[np.float64]
FORMATS = ("csv", "npz")
EXPORT_VERSION = 3
"""3: the landing (``landing``, ``phases``, ``servo.landing``, ``servo.servo_damping``, the
plan's own COM and ``L_y`` from the touchdown); 2 ended the references ballistic."""
MAX_VALUES = 5_000_000
"""Memory budget of one export: samples × columns (4.7 million values peaked at 0.49 GB
resident while the CSV text was built); a rate that would need more is refused before
anything is built."""
RATE_ALLOWED = (
    f"a finite rate > 0 [Hz], at most the plan's own (or --upsample) and within the export's "
    f"budget of {MAX_VALUES:,} values (samples x columns)"
)
"""What ``--rate`` accepts, in words."""
RATE_TOLERANCE = 1e-6
"""A rate up to this share above the plan's own counts as the plan's rate."""
REFERENCE_COLUMNS = ("com_x", "com_z", "com_vx", "com_vz", "L_y")
"""The references.csv columns the export carries (same names, same units)."""
LANDING_PHASES = (Phase.LANDING, Phase.RECOVERY, Phase.STANDING)
"""The planned landing's phases, in order."""
SAMPLED_DAMPING_JOINTS = "the hip, knee and ankle pitch servos (their left and right joints)"
"""Which servos' damping is sampled (`jumpgen.sim.setup.SAMPLED_DAMPING_ROLES`)."""
SERVO_LAW = (
    "tau = kp (q_ref - q) + kd (v_ref - v) + tau_ff, the total clipped to "
    "+-torque_limit_nm; q_ref, v_ref, tau_ff linear between samples at the physics timestep"
)


@dataclass(frozen=True)
class ControllerTrack:
    """A planned motion at a controller's rate.

    Attributes:
        t: Time [s], (n,), from the plan's start.
        base_pos_m: Base position, world [m], (n, 3).
        base_quat_wxyz: Base orientation quaternion, world, w first, (n, 4).
        base_vel_mps: Base linear velocity, world frame [m/s], (n, 3).
        base_omega_rad_s: Base angular velocity, world frame [rad/s], (n, 3).
        base_acc_mps2: Base linear acceleration, world frame [m/s²], (n, 3).
        base_omega_dot_rad_s2: Base angular acceleration, world frame [rad/s²], (n, 3).
        joint_names: The robot's joints, in its model's order.
        q_rad: Joint positions [rad], (n, nj).
        v_rad_s: Joint velocities [rad/s], (n, nj).
        a_rad_s2: Joint accelerations [rad/s²], (n, nj).
        tau_nm: Feed-forward joint torques of the plan [N·m], (n, nj).
        phase: Planned phase per sample, (n,).
        contact_points: Contact point names (site names), (m,).
        contact: Whether each point carries load in the plan, (n, m).
        contact_force_n: Planned force of the floor on each point, world x y z [N], (n, m, 3).
        contact_pos_m: Each point's position (its sphere's centre), world [m], (n, m, 3).
        com_m: COM reference, world x and z [m], (n, 2) (after the take-off of a plan with
            a planned landing: the plan's own COM).
        com_vel_mps: COM velocity reference, world x and z [m/s], (n, 2) (the same).
        angular_momentum_y: Centroidal angular momentum reference about y [kg·m²/s], (n,)
            (the same).
        meta: Rate, scenario, robot, limits per joint, verdict, servo gains (the jump's,
            the landing's, the damping's rule), the phases and the landing, contact
            intervals, units.
    """

    t: FloatArray
    base_pos_m: FloatArray
    base_quat_wxyz: FloatArray
    base_vel_mps: FloatArray
    base_omega_rad_s: FloatArray
    base_acc_mps2: FloatArray
    base_omega_dot_rad_s2: FloatArray
    joint_names: tuple[str, ...]
    q_rad: FloatArray
    v_rad_s: FloatArray
    a_rad_s2: FloatArray
    tau_nm: FloatArray
    phase: npt.NDArray[np.str_]
    contact_points: tuple[str, ...]
    contact: npt.NDArray[np.bool_]
    contact_force_n: FloatArray
    contact_pos_m: FloatArray
    com_m: FloatArray
    com_vel_mps: FloatArray
    angular_momentum_y: FloatArray
    meta: Mapping[str, Any]


ARRAYS = tuple(
    name
    for name in ControllerTrack.__dataclass_fields__
    if name not in ("joint_names", "contact_points", "meta")
)
"""The per-sample arrays of a track (the NPZ keys, beside the names and ``meta``)."""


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


def _phases(plan: Mapping[str, Any], t_src: FloatArray) -> npt.NDArray[np.str_]:
    """The phase of every trajectory sample: that of the last segment starting at or before it.

    The segments are plan.json ``phase_plan`` (the plan as resolved, its flight included).

    Raises:
        ResultsError: plan.json holds no phase plan.
    """
    segments = plan.get("phase_plan")
    if not isinstance(segments, list) or not segments:
        raise ResultsError(f"{PLAN_JSON} holds no phase_plan (written by an older jumpgen)")
    starts = np.array([float(s["t_start_s"]) for s in segments])
    names = np.array([str(s["phase"]) for s in segments])
    k = np.searchsorted(starts, t_src + 1e-9, side="right") - 1
    return np.asarray(names[np.clip(k, 0, len(names) - 1)]).astype(str)


def _limits(robot: Robot) -> dict[str, dict[str, Any]]:
    """The robot copy's name, mass and per-joint limits (as ``jumpgen robot info`` gives)."""
    return {
        "robot": {"name": robot.name, "mass_kg": robot.mass_kg},
        "joints": {j.pop("name"): j for j in joint_limits(robot)},
    }


def damping_sampled(cfg: JumpgenConfig) -> bool:
    """Whether the verification sampled the leg pitch servos' damping (``sim.servo_damping``).

    The rule of `jumpgen.sim.run.servo_damping_sampled` (results may not import sim; a test
    checks the two agree): ``sampled``, or ``auto`` for a dynamic plan with soft contacts.
    """
    mode = cfg.sim.servo_damping
    if mode == "auto":
        return cfg.wholebody.method == "dynamic" and cfg.dynamic.contact_model == "soft"
    return mode == "sampled"


def _servo(
    cfg: JumpgenConfig, robot: Robot, phases: list[dict[str, Any]], takeoff_s: float
) -> dict[str, Any]:
    """The servo controller that verified the plan (config.toml ``[sim]``), per joint.

    With its damping's rule (``servo_damping``), the landing's control from the apex on
    (``landing``, ``sim.landing = "controlled"``) and the gains of every planned phase.
    """
    sim = cfg.sim
    joints = robot.joint_names
    controlled = sim.landing == "controlled"
    landing_kp, landing_kd = (
        (sim.landing_kp_nm_per_rad, sim.landing_kv_nms_per_rad)
        if controlled
        else (sim.kp_nm_per_rad, sim.kv_nms_per_rad)
    )
    by_phase = {
        str(p["phase"]): {
            "kp_nm_per_rad": landing_kp if p["phase"] in LANDING_PHASES else sim.kp_nm_per_rad,
            "kd_nms_per_rad": landing_kd if p["phase"] in LANDING_PHASES else sim.kv_nms_per_rad,
        }
        for p in phases
    }
    sampled = damping_sampled(cfg)
    return {
        "law": SERVO_LAW,
        "kp_nm_per_rad": {j: sim.kp_nm_per_rad for j in joints},
        "kd_nms_per_rad": {j: sim.kv_nms_per_rad for j in joints},
        "feedforward": sim.feedforward,
        "timestep_s": sim.timestep_s,
        "servo_damping": {
            "setting": sim.servo_damping,
            "applied": "sampled" if sampled else "implicit",
            "sampled_joints": SAMPLED_DAMPING_JOINTS if sampled else "none",
            "until_s": takeoff_s if sampled else None,
            "rule": (
                "sampled: kd (v_ref - v) of those servos from each physics step's velocity, "
                "up to the take-off (the plan's first flight sample), MuJoCo's implicit "
                "damping from there and on every other servo; implicit: MuJoCo's implicitfast "
                "step integrates every servo's damping (docs/simulation.md 'Servo damping')"
            ),
        },
        "landing": {
            "mode": sim.landing,
            "kp_nm_per_rad": {j: landing_kp for j in joints},
            "kd_nms_per_rad": {j: landing_kd for j in joints},
            "from": "the measured touchdown" if controlled else "-",
            "control": (
                "from the flight's apex + sim.apex_margin_s the verification ran the landing "
                "controller: the dynamic resolution's QP on the measured state at the plan's "
                "rate, its torques fed forward through servos with these gains from the "
                "measured touchdown, its references the planned landing retimed to the "
                "measured touchdown (else a spring-damper from it); docs/simulation.md "
                "'Landing'"
                if controlled
                else "none: the verification tracked the plan with the servos to its end "
                "(sim.landing = none)"
            ),
        },
        "by_phase": by_phase,
        "source": (
            f"{CONFIG_TOML} [sim] kp_nm_per_rad, kv_nms_per_rad, feedforward, timestep_s, "
            "servo_damping, landing, landing_kp_nm_per_rad, landing_kv_nms_per_rad"
        ),
    }


def _phase_spans(plan: Mapping[str, Any], t0_s: float, t_end_s: float) -> list[dict[str, Any]]:
    """Every planned phase's span in export time: ``phase``, ``t_start_s``, ``t_end_s``.

    From plan.json ``phase_plan``; the last one ends at the plan's last sample.
    """
    segments = plan.get("phase_plan") or []
    out = []
    for k, seg in enumerate(segments):
        end = float(seg["t_end_s"]) if k + 1 < len(segments) else t_end_s
        out.append(
            {
                "phase": str(seg["phase"]),
                "t_start_s": float(seg["t_start_s"]) - t0_s,
                "t_end_s": min(end, t_end_s) - t0_s,
            }
        )
    return out


def landing_meta(
    plan: Mapping[str, Any], phases: list[dict[str, Any]], cfg: JumpgenConfig
) -> dict[str, Any]:
    """The export's ``landing`` entry: the planned landing, or why the plan ends in flight.

    Args:
        plan: plan.json.
        phases: `_phase_spans` (export time).
        cfg: The results folder's configuration (its ``[landing]``: ``params``).

    Returns:
        ``planned`` (bool); with a landing: ``touchdown_s`` (export time, the first landing
        sample), ``touchdown_planned_s`` (the ballistic touchdown), ``lowest_s``,
        ``recovered_s``, ``end_s``, ``phases`` (the landing's spans in order) and ``params``
        (config.toml ``[landing]``); without: ``failure`` (plan.json ``landing.failure``, or
        None) and ``note``.
    """
    summary = plan.get("landing")
    spans = [p for p in phases if p["phase"] in LANDING_PHASES]
    if isinstance(summary, Mapping) and "failure" not in summary and spans:
        shift = float(spans[0]["t_start_s"]) - float(summary["touchdown_s"])
        return {
            "planned": True,
            "touchdown_s": float(spans[0]["t_start_s"]),
            "touchdown_planned_s": float(summary["touchdown_planned_s"]) + shift,
            "lowest_s": float(summary["lowest_s"]) + shift,
            "recovered_s": float(summary["recovered_s"]) + shift,
            "end_s": float(spans[-1]["t_end_s"]),
            "phases": spans,
            "params": dataclasses.asdict(cfg.landing),
            "note": (
                "the plan goes on from the touchdown into the planned landing (absorption, "
                "recovery, standing) to its standstill; after the take-off com, com_vel and "
                "L_y are the plan's own (forward kinematics of the exported pose and rates)"
            ),
        }
    failure = summary.get("failure") if isinstance(summary, Mapping) else None
    why = (
        f"its landing plan failed ({PLAN_JSON} landing.failure: {failure})"
        if failure
        else "no landing was planned (the kinematic method, or landing.planned = false)"
    )
    return {
        "planned": False,
        "failure": failure,
        "note": f"the plan ends in flight: {why}; the export holds what exists",
    }


def plan_verdict(folder: Path, scenario: str) -> dict[str, Any]:
    """The dynamics verdict of a saved plan (plan.json ``dynamics``).

    Each violation gets the unit of its ``worst`` and ``limit``.

    Raises:
        ResultsError: plan.json is missing, malformed or holds no verdict.
    """
    path = folder / scenario / PLAN_JSON
    try:
        dyn = json.loads(path.read_text(encoding="utf-8"))["dynamics"]
        verdict = {
            "feasible": bool(dyn["feasible"]),
            "torque_ratio_max": dyn.get("torque_ratio_max"),
            "cop_margin_min_m": dyn.get("cop_margin_min_m"),
            "violations": [
                {**v, "unit": violation_unit(str(v["kind"]))} for v in dyn["violations"]
            ],
        }
    except OSError as exc:
        raise ResultsError(f"{path}: cannot read it ({exc.strerror or exc})") from None
    except (ValueError, KeyError, TypeError) as exc:
        raise ResultsError(f"{path}: no dynamics verdict ({type(exc).__name__}: {exc})") from None
    if verdict["feasible"] == bool(verdict["violations"]):
        raise ResultsError(f"{path}: dynamics.feasible contradicts its violations")
    return verdict


def broken_limits(verdict: Mapping[str, Any]) -> str:
    """The violations of a verdict in a few words per kind, for one line."""
    by_kind: dict[str, list[Mapping[str, Any]]] = {}
    for v in verdict["violations"]:
        by_kind.setdefault(str(v["kind"]), []).append(v)
    parts = []
    for kind, items in by_kind.items():
        worst = max(items, key=lambda v: abs(float(v["worst"]) - float(v["limit"])))
        unit = violation_unit(kind)
        where = str(worst["where"])
        if len(items) > 1:
            what = "points" if kind == ViolationKind.CLEARANCE else "joints"
            names = ", ".join(str(v["where"]) for v in items)
            where = f"{names if len(items) <= 3 else f'{len(items)} {what}'}, worst {where}"
        sign = "<" if float(worst["worst"]) < float(worst["limit"]) else ">"
        parts.append(
            f"{kind} ({where}: {float(worst['worst']):.4g} {unit} {sign} "
            f"{float(worst['limit']):.4g} {unit})"
        )
    return "; ".join(parts)


def plan_rate_hz(t_src: FloatArray) -> float:
    """The plan's own sample rate [Hz] (its median sample spacing)."""
    return round(float(1.0 / np.median(np.diff(t_src))), 6)


def _columns(n_joints: int, n_points: int) -> int:
    return len(CONTROLLER_CSV.header(["j"] * n_joints, ["p"] * n_points))


def check_rate(
    rate_hz: float, t_src: FloatArray, n_joints: int, n_points: int, upsample: bool
) -> int:
    """The number of samples at `rate_hz`, after checking it against the budget and the plan.

    Raises:
        ResultsError: The rate is not a finite number > 0, the export would exceed
            `MAX_VALUES`, or the rate is above the plan's own without `upsample`.
    """
    if not math.isfinite(rate_hz) or rate_hz <= 0:
        raise ResultsError(f"--rate = {rate_hz:g}: allowed: {RATE_ALLOWED}")
    duration = float(t_src[-1] - t_src[0])
    cols = _columns(n_joints, n_points)
    span = duration * rate_hz  # may be inf (1e308 Hz): compared as a float, never allocated
    if not span * cols <= MAX_VALUES:
        most = (MAX_VALUES // cols - 1) / duration
        raise ResultsError(
            f"--rate = {rate_hz:g} Hz: {span + 1:.3g} samples x {cols} columns over the "
            f"{duration:.3f} s plan exceed the export's budget of {MAX_VALUES:,} values "
            f"(about 0.5 GB); allowed: up to {most:.0f} Hz"
        )
    samples = math.floor(span + 1e-9) + 1
    own = plan_rate_hz(t_src)
    if rate_hz > own * (1 + RATE_TOLERANCE) and not upsample:
        raise ResultsError(
            f"--rate = {rate_hz:g} Hz is above the plan's own rate of {own:g} Hz; allowed: up "
            f"to {own:g} Hz, or pass --upsample for the spline between the plan's samples"
        )
    return samples


def _reference_track(
    refs: Mapping[str, Any], takeoff_s: float, t: FloatArray, gravity_mps2: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """COM (x, z), its velocity and L_y at `t`.

    references.csv up to the take-off, then ballistic (constant horizontal velocity,
    vertical acceleration -g, L_y kept), as the plan's flight.
    """
    t_ref = np.asarray(refs["t"], dtype=float)
    keep = t_ref <= takeoff_s + 1e-9
    if keep.sum() < 4:
        raise ResultsError("references.csv holds fewer than 4 samples before the take-off")
    values = np.column_stack([np.asarray(refs[c], dtype=float)[keep] for c in REFERENCE_COLUMNS])
    spline = CubicSpline(t_ref[keep], values, axis=0)
    t_off = float(t_ref[keep][-1])
    out = spline(np.minimum(t, t_off))
    off = spline(t_off)
    dt = np.maximum(t - t_off, 0.0)
    flying = t > t_off
    out[flying, 0] = off[0] + off[2] * dt[flying]
    out[flying, 1] = off[1] + off[3] * dt[flying] - 0.5 * gravity_mps2 * dt[flying] ** 2
    out[flying, 2] = off[2]
    out[flying, 3] = off[3] - gravity_mps2 * dt[flying]
    out[flying, 4] = off[4]
    return out[:, [0, 1]], out[:, [2, 3]], out[:, 4]


def _contact_positions(
    robot: Robot, sites: tuple[str, ...], base: FloatArray, quat_wxyz: FloatArray, q: FloatArray
) -> FloatArray:
    """World positions of the contact spheres' centres at every pose, (n, m, 3) [m]."""
    model = robot.mj_model
    data = mujoco.MjData(model)
    adr = np.array([model.joint(j).qposadr[0] for j in robot.joint_names])
    site_ids = [model.site(s).id for s in sites]
    out = np.empty((len(base), len(sites), 3))
    for k in range(len(base)):
        data.qpos[:3], data.qpos[3:7], data.qpos[adr] = base[k], quat_wxyz[k], q[k]
        mujoco.mj_kinematics(model, data)
        out[k] = data.site_xpos[site_ids]
    return out


@dataclass(frozen=True)
class _Centroidal:
    """The plan's own COM and centroidal angular momentum at some samples.

    Attributes:
        com_m: COM x, z, world [m], (n, 2).
        com_vel_mps: COM velocity x, z, world [m/s], (n, 2).
        angular_momentum_y: Centroidal angular momentum about world y [kg·m²/s], (n,).
    """

    com_m: FloatArray
    com_vel_mps: FloatArray
    angular_momentum_y: FloatArray


def _plan_centroidal(
    robot: Robot,
    base: FloatArray,
    quat_wxyz: FloatArray,
    q: FloatArray,
    base_vel_world: FloatArray,
    omega_world: FloatArray,
    v: FloatArray,
) -> _Centroidal:
    """COM, its velocity and L_y of the exported poses and rates, by MuJoCo.

    MuJoCo's free joint takes the base's linear velocity in the world frame and its angular
    velocity in the base frame; the whole robot's subtree COM, COM velocity and angular
    momentum about the COM (world frame) are its ``subtree_com``, ``subtree_linvel`` and
    ``subtree_angmom`` of the root body.
    """
    model = robot.mj_model
    data = mujoco.MjData(model)
    jnt = [model.joint(j) for j in robot.joint_names]
    adr = np.array([j.qposadr[0] for j in jnt])
    dof = np.array([j.dofadr[0] for j in jnt])
    root = int(model.jnt_bodyid[np.nonzero(model.jnt_type == mujoco.mjtJoint.mjJNT_FREE)[0][0]])
    n = len(base)
    com, vel, momentum = np.empty((n, 2)), np.empty((n, 2)), np.empty(n)
    local = Rotation.from_quat(quat_wxyz[:, [1, 2, 3, 0]]).inv().apply(omega_world)
    for k in range(n):
        data.qpos[:3], data.qpos[3:7], data.qpos[adr] = base[k], quat_wxyz[k], q[k]
        data.qvel[:3], data.qvel[3:6], data.qvel[dof] = base_vel_world[k], local[k], v[k]
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        mujoco.mj_comVel(model, data)
        mujoco.mj_subtreeVel(model, data)
        com[k] = data.subtree_com[root, [0, 2]]
        vel[k] = data.subtree_linvel[root, [0, 2]]
        momentum[k] = data.subtree_angmom[root, 1]
    return _Centroidal(com, vel, momentum)


def export_track(
    folder: Path,
    scenario: str,
    rate_hz: float,
    *,
    allow_infeasible: bool = False,
    upsample: bool = False,
) -> ControllerTrack:
    """Resample one scenario's plan of a results folder to `rate_hz`.

    Args:
        folder: The results folder.
        scenario: The scenario's key (``arm_swing``).
        rate_hz: The controller's rate [Hz].
        allow_infeasible: Export the torques of a plan whose dynamics verdict is infeasible.
        upsample: Allow a rate above the plan's own (the spline between its samples).

    Raises:
        ResultsError: The folder lacks the scenario's files or the robot copy, the rate is
            refused (`check_rate`), or the plan is infeasible without `allow_infeasible`.
    """
    if not math.isfinite(rate_hz) or rate_hz <= 0:
        raise ResultsError(f"--rate = {rate_hz:g}: allowed: {RATE_ALLOWED}")
    folder = Path(folder)
    traj = read_csv(folder / scenario / TRAJECTORY_CSV.file_name)
    refs = read_csv(folder / scenario / REFERENCES_CSV.file_name)
    t_src = np.asarray(traj["t"], dtype=float)
    if len(t_src) < 4 or np.any(np.diff(t_src) <= 0):
        raise ResultsError(f"{folder / scenario}: trajectory.csv needs >= 4 increasing samples")
    sites = tuple(
        c[len("grf:") : -len("_z")] for c in traj if c.startswith("grf:") and c.endswith("_z")
    )
    joint_cols = [c for c in traj if c.startswith("tau:")]
    n = check_rate(rate_hz, t_src, len(joint_cols), len(sites), upsample)
    verdict = plan_verdict(folder, scenario)
    if not verdict["feasible"] and not allow_infeasible:
        raise ResultsError(
            f"{scenario}'s plan is infeasible ({PLAN_JSON}): {broken_limits(verdict)}; its "
            "torques are exported only with --allow-infeasible"
        )
    try:
        robot = load_robot(saved_spec_path(folder))
    except JumpgenError as exc:
        raise ResultsError(f"{folder}: the robot copy does not load ({exc})") from None
    joints = robot.joint_names
    missing = [j for j in joints if j not in traj or f"tau:{j}" not in traj]
    if missing:
        raise ResultsError(f"{folder / scenario}: trajectory.csv lacks joints {missing[:3]}")
    plan = json.loads((folder / scenario / PLAN_JSON).read_text(encoding="utf-8"))
    takeoff_s = float(plan["takeoff_time_s"])
    phase_src = _phases(plan, t_src)
    phases = _phase_spans(plan, float(t_src[0]), float(t_src[-1]))
    cfg = load_config(folder / CONFIG_TOML)
    landing = landing_meta(plan, phases, cfg)
    flight_s = next((p["t_start_s"] for p in phases if p["phase"] == Phase.FLIGHT), takeoff_s)
    t = t_src[0] + np.arange(n) / rate_hz
    q_src = np.column_stack([traj[j] for j in joints])
    spline = CubicSpline(t_src, q_src, axis=0)
    base = CubicSpline(t_src, np.column_stack([traj[f"base_{c}"] for c in "xyz"]), axis=0)
    quat_xyzw = np.column_stack([traj[f"base_q{c}"] for c in "xyzw"])
    rot = RotationSpline(t_src, Rotation.from_quat(quat_xyzw))
    tau = PchipInterpolator(t_src, np.column_stack([traj[f"tau:{j}"] for j in joints]), axis=0)
    force_src = np.stack(
        [
            np.column_stack([traj[x], np.zeros(len(t_src)), traj[z]])
            for x, z in (site_force_columns(s) for s in sites)
        ],
        axis=1,
    )
    force = PchipInterpolator(t_src, force_src, axis=0)
    loaded_src = force_src[:, :, 2] > 0
    last = np.clip(np.searchsorted(t_src, t + 1e-12, side="right") - 1, 0, len(t_src) - 1)
    rotation = rot(t)
    matrix = rotation.as_matrix()
    quat = rotation.as_quat()  # x y z w
    quat_wxyz = quat[:, [3, 0, 1, 2]]
    base_pos, q = base(t), spline(t)
    gravity = float(-robot.mj_model.opt.gravity[2])
    com, com_vel, momentum = _reference_track(refs, takeoff_s, t, gravity)
    base_vel, v = base(t, 1), spline(t, 1)
    omega = np.einsum("nij,nj->ni", matrix, rot(t, 1))
    if landing["planned"]:  # after the take-off: the plan's own COM and L_y
        on = t > takeoff_s + 1e-9
        own = _plan_centroidal(
            robot, base_pos[on], quat_wxyz[on], q[on], base_vel[on], omega[on], v[on]
        )
        com[on], com_vel[on], momentum[on] = own.com_m, own.com_vel_mps, own.angular_momentum_y
    meta = {
        "written_by": EXPORT_WRITER,
        "format_version": EXPORT_VERSION,
        "rate_hz": float(rate_hz),
        "plan_rate_hz": plan_rate_hz(t_src),
        "scenario": scenario,
        "source": str(folder.resolve()),
        "verdict": {**verdict, "exported_anyway": not verdict["feasible"]},
        **_limits(robot),
        "servo": _servo(cfg, robot, phases, flight_s),
        "phases": phases,
        "landing": landing,
        "joint_names": list(joints),
        "contact_points": list(sites),
        "contact_radius_m": robot.contact_radius_m,
        "contact_intervals_s": {
            s: _intervals(t_src, loaded_src[:, k]) for k, s in enumerate(sites)
        },
        "takeoff_time_s": takeoff_s,
        "touchdown_time_s": landing.get("touchdown_s"),
        "references": (
            f"com, com_vel, L_y: {REFERENCES_CSV.file_name} up to takeoff_time_s, then "
            "ballistic (vertical acceleration -gravity_mps2, L_y kept)"
            if not landing["planned"]
            else f"com, com_vel, L_y: {REFERENCES_CSV.file_name} up to takeoff_time_s, then "
            "the plan's own through its flight and landing (forward kinematics of the "
            "exported pose and rates)"
        ),
        "gravity_mps2": gravity,
        "units": {
            "t": "s",
            "base_pos": "m",
            "base_vel": "m/s",
            "base_omega": "rad/s",
            "base_acc": "m/s^2",
            "base_omega_dot": "rad/s^2",
            "q": "rad",
            "v": "rad/s",
            "a": "rad/s^2",
            "tau": "N*m",
            "contact_force": "N",
            "contact_pos": "m",
            "com": "m",
            "com_vel": "m/s",
            "L_y": "kg*m^2/s",
            "kp": "N*m/rad",
            "kd": "N*m*s/rad",
        },
        "frames": (
            "world z up, x forward; base quaternion w x y z (MuJoCo order); base linear and "
            "angular velocity and acceleration in the world frame (a Pinocchio local twist "
            "is R^T times them); contact forces: the floor on the robot, world; contact "
            "positions: the sphere centres, world (the floor point is radius below)"
        ),
    }
    return ControllerTrack(
        t=t - t_src[0],
        base_pos_m=base_pos,
        base_quat_wxyz=quat_wxyz,
        base_vel_mps=base_vel,
        base_omega_rad_s=omega,
        base_acc_mps2=base(t, 2),
        base_omega_dot_rad_s2=np.einsum("nij,nj->ni", matrix, rot(t, 2)),
        joint_names=joints,
        q_rad=q,
        v_rad_s=v,
        a_rad_s2=spline(t, 2),
        tau_nm=tau(t),
        phase=phase_src[last],
        contact_points=sites,
        contact=loaded_src[last],
        contact_force_n=force(t),
        contact_pos_m=_contact_positions(robot, sites, base_pos, quat_wxyz, q),
        com_m=com,
        com_vel_mps=com_vel,
        angular_momentum_y=momentum,
        meta=meta,
    )


def _csv_columns(track: ControllerTrack) -> dict[str, Any]:
    """The `CONTROLLER_CSV` columns of a track, in the schema's order."""
    cols: dict[str, Any] = {"t": track.t}
    for k, c in enumerate("xyz"):
        cols[f"base_{c}"] = track.base_pos_m[:, k]
    for k, c in enumerate("wxyz"):
        cols[f"base_q{c}"] = track.base_quat_wxyz[:, k]
    for prefix, values in (
        ("base_v", track.base_vel_mps),
        ("base_w", track.base_omega_rad_s),
        ("base_a", track.base_acc_mps2),
        ("base_wd", track.base_omega_dot_rad_s2),
    ):
        for k, c in enumerate("xyz"):
            cols[f"{prefix}{c}"] = values[:, k]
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
    for kind, values in (("grf", track.contact_force_n), ("pos", track.contact_pos_m)):
        for k, site in enumerate(track.contact_points):
            for i, c in enumerate("xyz"):
                cols[f"{kind}:{site}_{c}"] = values[:, k, i]
    refs = np.column_stack([track.com_m, track.com_vel_mps, track.angular_momentum_y])
    for k, name in enumerate(REFERENCE_COLUMNS):
        cols[name] = refs[:, k]
    cols["phase"] = track.phase
    return cols


def write_track(track: ControllerTrack, target: OutFile, fmt: str) -> list[Path]:
    """Write a track as CSV (with its sidecar ``<target>.json``) or NPZ; return the files.

    Each file is written whole into a temporary file before it takes its name.

    Args:
        track: The track.
        target: The checked output file (`jumpgen.results.outfile.check_out_file`); for
            CSV, the sidecar must have been checked too (`sidecar_of`).
        fmt: ``csv`` or ``npz``.

    Raises:
        ResultsError: An unknown format.
        OutputDirError: A file cannot be written (the message names it).
    """
    if fmt not in FORMATS:
        raise ResultsError(f"--format = {fmt!r}: allowed: {', '.join(FORMATS)}")
    meta_text = json.dumps(track.meta, indent=2) + "\n"
    if fmt == "npz":
        with atomic_file(target) as tmp, tmp.open("wb") as fh:
            np.savez(
                fh,
                **{name: getattr(track, name) for name in ARRAYS},
                joint_names=np.asarray(track.joint_names),
                contact_points=np.asarray(track.contact_points),
                meta=np.asarray(meta_text),
            )
        return [target.path]
    side = sidecar_of(target)
    with atomic_files((target, side)) as (tmp_csv, tmp_side):
        write_csv(tmp_csv, CONTROLLER_CSV, _csv_columns(track))
        tmp_side.write_text(meta_text, encoding="utf-8")
    return [target.path, side.path]


def sidecar_of(target: OutFile) -> OutFile:
    """The CSV's sidecar target ``<file>.json`` (checked by the caller with the same rule)."""
    return OutFile(
        target.path.with_name(target.path.name + ".json"),
        target.given + ".json",
        target.option,
        target.force,
        target.protected,
    )


def _num(col: Mapping[str, Any], name: str) -> FloatArray:
    return np.asarray(col[name], dtype=float)


def read_track(path: Path) -> ControllerTrack:
    """Read a track written by `write_track` (CSV with its sidecar, or NPZ).

    Raises:
        ResultsError: The file (or its sidecar) is missing, malformed or of another format
            version.
    """
    path = Path(path)
    if path.is_dir():
        raise ResultsError(f"{path}: a folder, not a controller export file")
    try:
        if _is_zip(path):
            return _read_npz(path)
        side = path.with_name(path.name + ".json")
        if path.is_file() and not side.exists():
            raise ResultsError(
                f"{path}: not a controller export: no sidecar {side.name} beside it (a CSV "
                "export comes with one; an NPZ holds it)"
            )
        meta = json.loads(side.read_text(encoding="utf-8"))
        _check_version(path, meta)
        col = read_csv(path, CONTROLLER_CSV.text_columns)
        joints = tuple(meta["joint_names"])
        sites = tuple(meta["contact_points"])

        def xyz(prefix: str) -> FloatArray:
            return np.column_stack([_num(col, f"{prefix}{c}") for c in "xyz"])

        def per_point(kind: str) -> FloatArray:
            return np.stack(
                [np.column_stack([_num(col, f"{kind}:{s}_{c}") for c in "xyz"]) for s in sites],
                axis=1,
            )

        return ControllerTrack(
            t=_num(col, "t"),
            base_pos_m=np.column_stack([_num(col, f"base_{c}") for c in "xyz"]),
            base_quat_wxyz=np.column_stack([_num(col, f"base_q{c}") for c in "wxyz"]),
            base_vel_mps=xyz("base_v"),
            base_omega_rad_s=xyz("base_w"),
            base_acc_mps2=xyz("base_a"),
            base_omega_dot_rad_s2=xyz("base_wd"),
            joint_names=joints,
            q_rad=np.column_stack([_num(col, f"q:{j}") for j in joints]),
            v_rad_s=np.column_stack([_num(col, f"v:{j}") for j in joints]),
            a_rad_s2=np.column_stack([_num(col, f"a:{j}") for j in joints]),
            tau_nm=np.column_stack([_num(col, f"tau:{j}") for j in joints]),
            phase=np.asarray(col["phase"], dtype=str),
            contact_points=sites,
            contact=np.column_stack([_num(col, f"contact:{s}") > 0 for s in sites]),
            contact_force_n=per_point("grf"),
            contact_pos_m=per_point("pos"),
            com_m=np.column_stack([_num(col, "com_x"), _num(col, "com_z")]),
            com_vel_mps=np.column_stack([_num(col, "com_vx"), _num(col, "com_vz")]),
            angular_momentum_y=_num(col, "L_y"),
            meta=meta,
        )
    except OSError as exc:
        where = exc.filename or path
        raise ResultsError(f"{where}: cannot read it ({exc.strerror or exc})") from None
    except (ValueError, KeyError, TypeError, EOFError, zipfile.BadZipFile) as exc:
        raise ResultsError(
            f"{path}: not a readable controller export ({type(exc).__name__}: {exc})"
        ) from None


def _is_zip(path: Path) -> bool:
    """Whether a file starts as a ZIP archive (an NPZ), whatever its name."""
    with path.open("rb") as fh:
        return fh.read(4) == b"PK\x03\x04"


META_TYPES: dict[str, type | tuple[type, ...]] = {
    "rate_hz": (int, float),
    "scenario": str,
    "joint_names": list,
    "contact_points": list,
    "servo": dict,
    "verdict": dict,
    "robot": dict,
}
"""Sidecar entries a reader relies on, with their JSON types."""


def _check_meta(path: Path, meta: dict[str, Any]) -> None:
    for key, kind in META_TYPES.items():
        if not isinstance(meta.get(key), kind) or isinstance(meta.get(key), bool):
            raise ResultsError(
                f"{path}: the export's metadata has no valid {key!r} (got {meta.get(key)!r})"
            )


def _check_version(path: Path, meta: Any) -> None:
    if not isinstance(meta, dict) or meta.get("format_version") != EXPORT_VERSION:
        got = meta.get("format_version") if isinstance(meta, dict) else None
        raise ResultsError(
            f"{path}: controller export format version {got!r}; this jumpgen reads version "
            f"{EXPORT_VERSION} (export it again)"
        )
    _check_meta(path, meta)


def _read_npz(path: Path) -> ControllerTrack:
    with np.load(path, allow_pickle=False) as z:
        meta = json.loads(str(z["meta"]))
        _check_version(path, meta)
        arrays = {name: np.asarray(z[name]) for name in ARRAYS}
        arrays["phase"] = arrays["phase"].astype(str)
        return ControllerTrack(
            joint_names=tuple(str(s) for s in z["joint_names"]),
            contact_points=tuple(str(s) for s in z["contact_points"]),
            meta=meta,
            **arrays,
        )
