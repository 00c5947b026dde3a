"""Write a planned jump to a folder: references.csv, trajectory.csv and plan.json."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from jumpgen.config import JumpgenConfig, config_to_dict
from jumpgen.experiments.pipeline import PlannedJump
from jumpgen.experiments.tables import write_csv
from jumpgen.planning.references import references_table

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


def write_json(path: Path, data: Any) -> None:
    """Write indented JSON (NaN written as null)."""
    path.write_text(json.dumps(_nan_to_none(data), indent=2) + "\n", encoding="utf-8")


def _nan_to_none(x: Any) -> Any:
    if isinstance(x, float) and x != x:
        return None
    if isinstance(x, dict):
        return {k: _nan_to_none(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_nan_to_none(v) for v in x]
    return x


def write_plan(folder: Path, planned: PlannedJump, cfg: JumpgenConfig) -> None:
    """Write references.csv, trajectory.csv and plan.json of one planned scenario."""
    folder.mkdir(parents=True, exist_ok=True)
    write_csv(
        folder / "references.csv", references_table(planned.references, cfg.wholebody.rate_hz)
    )
    write_csv(folder / "trajectory.csv", planned.trajectory.mujoco_table())
    write_json(folder / "plan.json", plan_summary(planned, cfg))
