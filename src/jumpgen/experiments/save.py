"""Write a planned jump to a folder: references.csv, trajectory.csv and plan.json."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from jumpgen.config import JumpgenConfig, config_to_dict
from jumpgen.experiments.pipeline import PlannedJump
from jumpgen.planning.references import references_table
from jumpgen.results import PLAN_JSON, REFERENCES_CSV, TRAJECTORY_CSV, write_csv, write_json
from jumpgen.results.schema import site_force_columns
from jumpgen.vocabulary import GRAVITY_M_S2 as G
from jumpgen.vocabulary import Phase


def plan_summary(planned: PlannedJump, cfg: JumpgenConfig) -> dict[str, Any]:
    """The content of plan.json: configuration, phase times and plan, take-off, residuals, dynamics.

    The take-off is the joint trajectory's (where the floor stops pushing, with the default
    ``wholebody.takeoff_rule``); the spring model's own unloading time is kept beside it.
    """
    return {
        "scenario": planned.scenario.key,
        "config": config_to_dict(cfg),
        **plan_outcome(planned),
    }


def plan_outcome(planned: PlannedJump) -> dict[str, Any]:
    """`plan_summary` without the configuration: what the plan gives (reads no setting)."""
    plan = planned.references.phase_plan
    traj = planned.trajectory
    vx, vz = traj.takeoff_com_velocity_mps
    landing = {} if traj.landing is None else {"landing": traj.landing.to_dict()}
    if traj.landing_failure is not None:
        landing = {"landing": {"failure": traj.landing_failure}}
    return {
        "phase_times_s": {
            "start": plan.t_start,
            "lowest": plan.t_lowest,
            str(Phase.TIPTOE): plan.t_tiptoe,  # its start
            "takeoff": traj.takeoff_time_s,
        },
        "phase_plan": traj.phase_plan.to_list(),
        "takeoff_time_s": traj.takeoff_time_s,
        "spring_takeoff_time_s": plan.t_takeoff,
        "takeoff_velocity_mps": {"x": vx, "z": vz},
        "planned_jump_height_m": (
            traj.takeoff_com_world[1] - planned.body.com_z_m + max(vz, 0.0) ** 2 / (2 * G)
        ),
        "residuals": traj.residuals.to_dict(),
        "dynamics": planned.feasibility.to_dict(),
        **landing,
    }


def trajectory_table(planned: PlannedJump) -> dict[str, Any]:
    """The columns of trajectory.csv: the joint trajectory, its torques and contact forces."""
    traj, dyn = planned.trajectory, planned.dynamics
    cols: dict[str, Any] = dict(traj.mujoco_table())
    for j, name in enumerate(traj.joint_names):
        cols[f"tau:{name}"] = dyn.joint_torques_nm[:, j]
    for i, site in enumerate(dyn.point_names):
        fx, fz = site_force_columns(site)
        cols[fx] = dyn.contact_forces_world_n[:, i, 0]
        cols[fz] = dyn.contact_forces_world_n[:, i, 2]
    return cols


def write_plan(folder: Path, planned: PlannedJump, cfg: JumpgenConfig) -> None:
    """Write references.csv, trajectory.csv and plan.json of one planned scenario.

    Raises:
        ValueError: A table's columns are not those of `jumpgen.results.schema` (a bug).
    """
    folder.mkdir(parents=True, exist_ok=True)
    refs = references_table(planned.references, cfg.wholebody.rate_hz)
    write_csv(folder / REFERENCES_CSV.file_name, REFERENCES_CSV, refs)
    write_csv(folder / TRAJECTORY_CSV.file_name, TRAJECTORY_CSV, trajectory_table(planned))
    write_json(folder / PLAN_JSON, plan_summary(planned, cfg))
