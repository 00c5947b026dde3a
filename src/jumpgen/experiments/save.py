"""Write a planned jump to a folder: references.csv, trajectory.csv and plan.json."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from jumpgen.config import JumpgenConfig, config_to_dict
from jumpgen.experiments.pipeline import PlannedJump
from jumpgen.planning.references import references_table
from jumpgen.results import PLAN_JSON, REFERENCES_CSV, TRAJECTORY_CSV, write_csv, write_json

G = 9.81


def plan_summary(planned: PlannedJump, cfg: JumpgenConfig) -> dict[str, Any]:
    """The content of plan.json: configuration, phase times, take-off, residuals."""
    tl = planned.references.timeline
    vx, vz = planned.references.takeoff_velocity.vx, planned.references.takeoff_velocity.vz
    return {
        "scenario": planned.scenario.key,
        "config": config_to_dict(cfg),
        "phase_times_s": {
            "start": tl.t_start,
            "lowest": tl.t_lowest,
            "tiptoe": tl.t_tiptoe,
            "takeoff": tl.t_takeoff,
        },
        "takeoff_time_s": tl.t_takeoff,
        "takeoff_velocity_mps": {"x": vx, "z": vz},
        "planned_jump_height_m": (
            planned.references.com_z.pos(tl.t_takeoff)
            - planned.body.com_z_m
            + max(vz, 0.0) ** 2 / (2 * G)
        ),
        "residuals": planned.trajectory.residuals.to_dict(),
    }


def write_plan(folder: Path, planned: PlannedJump, cfg: JumpgenConfig) -> None:
    """Write references.csv, trajectory.csv and plan.json of one planned scenario.

    Raises:
        ValueError: A table's columns are not those of `jumpgen.results.schema` (a bug).
    """
    folder.mkdir(parents=True, exist_ok=True)
    refs = references_table(planned.references, cfg.wholebody.rate_hz)
    write_csv(folder / REFERENCES_CSV.file_name, REFERENCES_CSV, refs)
    write_csv(folder / TRAJECTORY_CSV.file_name, TRAJECTORY_CSV, planned.trajectory.mujoco_table())
    write_json(folder / PLAN_JSON, plan_summary(planned, cfg))
