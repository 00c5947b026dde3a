"""A small, physically plausible results folder built from the real robot (no planning).

The robot stands, bends its knees (soles flat, toes fixed on the floor), rises onto its toes,
takes off and flies ballistically with the joints held; the arms swing in the swing scenarios.
Files follow docs/results-format.md: the CSV columns are those of `jumpgen.results.schema`
(a column the schema lists but the fixture does not build is a KeyError), written by the one
writer of `jumpgen.results`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from jumpgen.results import (
    BASE_COLUMNS,
    MARKER,
    PLAN_JSON,
    REFERENCES_CSV,
    SIM_CSV,
    SUMMARY_JSON,
    TRAJECTORY_CSV,
    CsvSchema,
    write_csv,
    write_json,
)
from jumpgen.results.robot_files import copy_robot_files
from jumpgen.robot import Robot

G = 9.81
RATE_HZ = 200.0
T_LOWEST, T_TIPTOE, T_TAKEOFF = 0.25, 0.35, 0.5
KNEE_BEND_RAD = 0.5
PLANTARFLEX_RAD = 0.45
TAKEOFF_VZ = {"no_swing": 0.7, "add_swing": 0.6, "arm_swing": 1.4}
ARM_SWING_RAD = {"no_swing": 0.0, "add_swing": -1.5, "arm_swing": -2.5}
SPHERES = ("l_toe", "r_toe", "l_heel", "r_heel")


@dataclass(frozen=True)
class Motion:
    """Sampled motion of one scenario."""

    t: np.ndarray
    qpos: np.ndarray
    com: np.ndarray
    sites: np.ndarray


def _bump(t: np.ndarray) -> np.ndarray:
    """0 at t=0, 1 at the lowest point, 0 again at take-off (smooth), held after it."""
    s = np.where(
        t < T_LOWEST,
        t / T_LOWEST,
        1.0 - (np.minimum(t, T_TAKEOFF) - T_LOWEST) / (T_TAKEOFF - T_LOWEST),
    )
    return np.asarray(0.5 - 0.5 * np.cos(np.pi * np.clip(s, 0.0, 1.0)))


def _joint_targets(robot: Robot, key: str, t: np.ndarray) -> np.ndarray:
    """(n, dof) joint angles of the ground phase pattern, held after take-off."""
    roles = robot.spec.roles
    q = np.tile(robot.stance_joints(0.0, -0.3), (t.size, 1))
    b = _bump(t)
    tip = np.clip((np.minimum(t, T_TAKEOFF) - T_TIPTOE) / (T_TAKEOFF - T_TIPTOE), 0.0, 1.0)
    arm = np.clip(np.minimum(t, T_TAKEOFF) / T_TAKEOFF, 0.0, 1.0) ** 2
    for side in ("left", "right"):
        q[:, robot.joint_index(getattr(roles["knee"], side))] += KNEE_BEND_RAD * b
        q[:, robot.joint_index(getattr(roles["hip"], side))] -= 0.5 * KNEE_BEND_RAD * b
        ankle = robot.joint_index(getattr(roles["ankle"], side))
        q[:, ankle] += -0.5 * KNEE_BEND_RAD * b + PLANTARFLEX_RAD * tip
        q[:, robot.joint_index(getattr(roles["shoulder"], side))] += ARM_SWING_RAD[key] * arm
    return q


def _kinematics(robot: Robot, qpos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    model = robot.mj_model
    data = mujoco.MjData(model)
    sids = [model.site(s).id for s in SPHERES]
    com, sites = np.zeros((len(qpos), 3)), np.zeros((len(qpos), 4, 3))
    for i, row in enumerate(qpos):
        data.qpos[:] = row
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        com[i] = data.subtree_com[1]
        sites[i] = data.site_xpos[sids]
    return com, sites


def motion(robot: Robot, key: str) -> Motion:
    """Sample the motion of one scenario (toes pinned on the ground, then ballistic)."""
    vz = TAKEOFF_VZ[key]
    t = np.arange(0.0, T_TAKEOFF + 1.7 * vz / G, 1.0 / RATE_HZ)
    qpos = np.tile(robot.stance_qpos(0.0, -0.3), (t.size, 1))
    qpos[:, 7:] = _joint_targets(robot, key, t)
    qpos[:, :3] = 0.0
    _, sites = _kinematics(robot, qpos)
    toe0 = sites[0, 0] - np.array([0.0, 0.0, robot.contact_radius_m])
    qpos[:, 0] = 0.12 - (sites[:, 0, 0] - sites[0, 0, 0])
    qpos[:, 2] = -np.minimum(sites[:, 0, 2], sites[:, 2, 2]) + robot.contact_radius_m
    del toe0
    air = t >= T_TAKEOFF
    i0 = int(np.argmax(air))
    dt = t[air] - t[i0]
    qpos[air, 2] = qpos[i0, 2] + vz * dt - 0.5 * G * dt**2
    com, sites = _kinematics(robot, qpos)
    return Motion(t, qpos, com, sites)


def _grf(m: Motion, mass: float) -> np.ndarray:
    """(n, 4, 3) sphere forces: weight shared flat, on the toes in tiptoe, zero in flight."""
    f = np.zeros((m.t.size, 4, 3))
    toe_share = np.where(m.t < T_TIPTOE, 0.5, 0.95)
    weight = mass * G * (1.0 + 0.6 * np.sin(np.pi * np.clip(m.t / T_TAKEOFF, 0, 1)))
    for k in range(4):
        share = toe_share if k < 2 else 1.0 - toe_share
        f[:, k, 2] = 0.5 * share * weight
        f[:, k, 0] = 0.05 * f[:, k, 2]
    f[m.t >= T_TAKEOFF] = 0.0
    return f


def in_schema_order(
    schema: CsvSchema,
    cols: dict[str, np.ndarray],
    joints: tuple[str, ...],
    sites: tuple[str, ...],
    points: tuple[str, ...] = (),
) -> dict[str, np.ndarray]:
    """`cols` in the order of the schema (KeyError when one of its columns is missing)."""
    return {name: cols[name] for name in schema.header(joints, sites, points)}


def sim_table(robot: Robot, m: Motion) -> dict[str, np.ndarray]:
    """The sim.csv columns of a motion."""
    cols: dict[str, np.ndarray] = {"t": m.t, "com_x": m.com[:, 0], "com_z": m.com[:, 2]}
    cols["com_vx"], cols["com_vz"] = np.gradient(m.com[:, 0], m.t), np.gradient(m.com[:, 2], m.t)
    for k, name in enumerate(BASE_COLUMNS):
        cols[name] = m.qpos[:, k]
    cols["L_y"] = 3.0 * np.sin(2 * np.pi * m.t / T_TAKEOFF) * (m.t < T_TAKEOFF)
    for j, joint in enumerate(robot.joint_names):
        q = m.qpos[:, 7 + j]
        v = np.gradient(q, m.t)
        cols[f"q:{joint}"], cols[f"v:{joint}"] = q, v
        cols[f"tau:{joint}"] = 40.0 * np.sin(3 * m.t + j) + 5.0 * v
    f = _grf(m, robot.mass_kg)
    cols["grf_toe_z"], cols["grf_heel_z"] = f[:, :2, 2].sum(1), f[:, 2:, 2].sum(1)
    for k, name in enumerate(SPHERES):
        cols[f"grf:{name}_x"], cols[f"grf:{name}_z"] = f[:, k, 0], f[:, k, 2]
    with np.errstate(invalid="ignore", divide="ignore"):
        zmp = (m.sites[:, :, 0] * f[:, :, 2]).sum(1) / f[:, :, 2].sum(1)
    cols["zmp_x"] = np.where(f[:, :, 2].sum(1) > 1.0, zmp, np.nan)
    cols["heel_z"], cols["toe_z"] = m.sites[:, 2, 2], m.sites[:, 0, 2]
    cols["foot_pitch"] = np.arctan2(
        m.sites[:, 2, 2] - m.sites[:, 0, 2], m.sites[:, 0, 0] - m.sites[:, 2, 0]
    )
    for k, name in enumerate(SPHERES):
        cols[f"pos:{name}_x"], cols[f"pos:{name}_z"] = m.sites[:, k, 0], m.sites[:, k, 2]
    cols["trunk_pitch"] = cols["base_pitch"] = np.zeros_like(m.t)
    cols["base_pitch_rate"] = np.zeros_like(m.t)
    return in_schema_order(SIM_CSV, cols, robot.joint_names, SPHERES, robot.foot.names)


def _planned(t: np.ndarray) -> np.ndarray:
    return np.asarray(t <= T_TAKEOFF + 1e-9)


def trajectory_table(robot: Robot, m: Motion) -> dict[str, np.ndarray]:
    """The trajectory.csv columns: the motion up to take-off, joints slightly off the sim."""
    rows = _planned(m.t)
    cols = {"t": m.t[rows]}
    for k, name in enumerate(BASE_COLUMNS):
        cols[name] = m.qpos[rows, k]
    for j, joint in enumerate(robot.joint_names):
        cols[joint] = 1.05 * m.qpos[rows, 7 + j]
        cols[f"tau:{joint}"] = 10.0 * np.sin(m.t[rows] + j)
    grf = _grf(m, robot.mass_kg)[rows]
    sites = tuple(sphere.site for sphere in robot.foot.points)
    for k, site in enumerate(sites):
        cols[f"grf:{site}_x"], cols[f"grf:{site}_z"] = grf[:, k, 0], grf[:, k, 2]
    return in_schema_order(TRAJECTORY_CSV, cols, robot.joint_names, sites)


def references_table(m: Motion, sim: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The references.csv columns (planned task space) of a motion."""
    rows = _planned(m.t)
    t = m.t[rows]
    phase = np.full(t.shape, "push_off", dtype=object)
    phase[t < T_LOWEST] = "sinking"
    phase[t >= T_TIPTOE] = "tiptoe"
    phase[-1] = "flight"
    cols = {
        "t": t,
        "com_x": m.com[rows, 0] + 0.005,
        "com_z": m.com[rows, 2] + 0.003,
        "com_vx": np.gradient(m.com[rows, 0], t),
        "com_vz": np.gradient(m.com[rows, 2], t),
        "L_y": 1.1 * sim["L_y"][rows],
        "shoulder_pitch": sim["q:l_shoulder_pitch"][rows],
        "elbow_pitch": sim["q:l_elbow"][rows],
        "foot_pitch": 0.9 * sim["foot_pitch"][rows],
        "phase": phase,
    }
    return in_schema_order(REFERENCES_CSV, cols, (), ())


def metrics(robot: Robot, key: str, m: Motion, sim: dict[str, np.ndarray]) -> dict:
    """The summary.json entry of one scenario."""
    air = m.t >= T_TAKEOFF
    apex = int(np.argmax(np.where(air, m.com[:, 2], -np.inf)))
    ground = ~air
    peaks = {}
    for role, pair in robot.spec.roles.items():
        p = [np.abs(sim[f"tau:{j}"] * sim[f"v:{j}"])[ground] for j in (pair.left, pair.right)]
        peaks[role] = float(np.max(np.maximum(*p)))
    return {
        "status": "jumped",
        "jump_height_m": float(m.com[apex, 2] - m.com[0, 2]),
        "foot_clearance_m": float(m.sites[apex, :, 2].min() - robot.contact_radius_m),
        "flight_time_s": 2 * float(m.t[apex] - T_TAKEOFF),
        "takeoff_time_s": T_TAKEOFF,
        "takeoff_velocity_mps": TAKEOFF_VZ[key],
        "sink_depth_m": float(m.com[0, 2] - m.com[ground, 2].min()),
        "peak_power_w": peaks,
        "peak_power_flight_w": dict.fromkeys(peaks, 1.0),
        "tiptoe_fraction": 0.3,
        "heel_penetration_m": 0.0004,
        "zmp_in_support": True,
        "takeoff_pitch_rate_rad_s": None if key == "add_swing" else 0.05,
        "calibration": {
            "parameter": "slip.stroke_amplitude_m",
            "value": 0.065,
            "iterations": 6,
            "knee_peak_w": peaks["knee"],
            "reached": True,
            "message": "",
        },
        "planned": {
            "takeoff_time_s": T_TAKEOFF,
            "takeoff_velocity_mps": TAKEOFF_VZ[key] + 0.1,
            "jump_height_m": 0.2,
        },
        "residuals": {"com_max_m": 1e-4, "joint_limit_violations": []},
    }


def _segment(phase: str, t0: float, t1: float, contacts: list[str]) -> dict:
    """One plan.json ``phase_plan`` entry."""
    kind = "ground" if contacts else "flight"
    return {"phase": phase, "t_start_s": t0, "t_end_s": t1, "contacts": contacts, "kind": kind}


def plan_json(key: str) -> dict:
    """The plan.json of one scenario."""
    return {
        "scenario": key,
        "config": {"slip": {"stiffness_n_per_m": 5600.0}},
        "phase_times_s": {
            "start": 0.0,
            "lowest": T_LOWEST,
            "tiptoe": T_TIPTOE,
            "takeoff": T_TAKEOFF,
        },
        "phase_plan": [
            _segment("sinking", 0.0, T_LOWEST, ["heel", "toe"]),
            _segment("push_off", T_LOWEST, T_TIPTOE, ["heel", "toe"]),
            _segment("tiptoe", T_TIPTOE, T_TAKEOFF, ["toe"]),
            _segment("flight", T_TAKEOFF, T_TAKEOFF + 0.5, []),
        ],
        "takeoff_time_s": T_TAKEOFF,
        "takeoff_velocity_mps": {"x": 0.0, "z": 1.0},
        "planned_jump_height_m": 0.2,
        "residuals": {},
    }


def write_results(
    robot: Robot, folder: Path, scenarios: tuple[str, ...] = ("no_swing", "add_swing", "arm_swing")
) -> Path:
    """Write a results folder of the given scenarios; returns ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / MARKER).write_text('{"written_by": "jumpgen", "files": []}\n')
    copy_robot_files(robot.spec, folder)
    summary: dict = {
        "robot": {
            "name": robot.name,
            "mass_kg": robot.mass_kg,
            "dof": robot.dof,
            "spec": "robot/robot.toml",
            "source_spec_path": str(robot.spec.spec_path),
        },
        "knee_power_target_w": 400.0,
        "experiment_wall_time_s": 1.0,
        "versions": {
            "jumpgen": "0.1.0",
            "python": "3.x",
            "numpy": np.__version__,
            "pinocchio": "3.x",
            "mujoco": mujoco.__version__,
        },
        "config": {
            "slip": {"stiffness_n_per_m": 5600.0, "stroke_amplitude_m": 0.05},
            "sim": {"rate_hz": RATE_HZ},
            "calibration": {"parameter": "slip.stroke_amplitude_m"},
        },
        "scenarios": {},
    }
    for key in scenarios:
        m = motion(robot, key)
        sim = sim_table(robot, m)
        sub = folder / key
        sub.mkdir(exist_ok=True)
        write_csv(sub / SIM_CSV.file_name, SIM_CSV, sim)
        write_csv(sub / TRAJECTORY_CSV.file_name, TRAJECTORY_CSV, trajectory_table(robot, m))
        write_csv(sub / REFERENCES_CSV.file_name, REFERENCES_CSV, references_table(m, sim))
        write_json(sub / PLAN_JSON, plan_json(key))
        summary["scenarios"][key] = metrics(robot, key, m, sim)
    write_json(folder / SUMMARY_JSON, summary)
    (folder / "config.toml").write_text("[slip]\nstiffness_n_per_m = 5600.0\n")
    return folder
