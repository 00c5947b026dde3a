"""The `jumpgen replay` command: a controller export simulated through the verifying servos."""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path
from typing import Any

logger = logging.getLogger(__name__)


def _export_folder(export: Path, meta: dict[str, Any]) -> Path | None:
    """The results folder an export came from: the one holding it, else its ``source``."""
    from jumpgen.results import written_by_jumpgen
    from jumpgen.results.outfile import results_folder_of

    holding = results_folder_of(export.resolve())
    if holding is not None:
        return holding
    source = Path(str(meta.get("source", "")))
    if source.is_absolute() and source.is_dir() and written_by_jumpgen(source):
        return source
    return None


def _robot_spec(args: argparse.Namespace, folder: Path | None, export: Path) -> Path:
    from jumpgen.errors import ResultsError
    from jumpgen.results.robot_files import saved_spec_path

    if args.robot is not None:
        return Path(args.robot)
    if folder is None:
        raise ResultsError(
            f"{export}: neither the results folder holding it nor its source is there, so "
            "the robot is unknown; pass --robot SPEC"
        )
    return saved_spec_path(folder)


def _export_landing(meta: dict[str, Any]) -> str:
    """The export's landing in a few words (its metadata's ``landing``)."""
    from jumpgen.cli.export_command import landing_line

    landing = meta.get("landing")
    if not isinstance(landing, dict):
        return "no landing entry (an export of format version 2 or older)"
    return landing_line(landing)


def _landing_lines(result: Any) -> list[str]:
    """The simulated landing's measurements in one line (none without a touchdown)."""
    m = result.landing
    if m is None:
        return []
    still = (
        f"still {m.time_to_standstill_s:.3f} s after it"
        if m.time_to_standstill_s == m.time_to_standstill_s
        else "never still"
    )
    return [
        f"landing: touchdown {m.touchdown_time_s:.3f} s at {m.touchdown_velocity_mps:.2f} m/s, "
        f"{still}, peak ground force {m.peak_force_bw:.1f} body weights, COM drift "
        f"{m.com_drift_m * 1000:.1f} mm, largest base pitch {m.max_base_pitch_rad:.3f} rad, "
        f"servo saturation {m.saturated_share * 100:.2f} %"
    ]


def cmd_replay(args: argparse.Namespace) -> int:
    """`jumpgen replay EXPORT [--robot SPEC] [--config FILE] [--out DIR] [--force]`."""
    from jumpgen.config import default_config, load_config
    from jumpgen.errors import ResultsError
    from jumpgen.experiments.replay import export_tracking, replay, replay_config
    from jumpgen.results import SIM_CSV, SUMMARY_JSON, atomic_dir, check_output, write_csv
    from jumpgen.results.controller_export import read_track
    from jumpgen.results.jsonfile import write_json
    from jumpgen.robot import load_robot

    export = Path(args.export)
    if not export.exists():
        raise ResultsError(f"EXPORT {export}: file not found")
    track = read_track(export)
    meta = dict(track.meta)
    folder = _export_folder(export, meta)
    spec = _robot_spec(args, folder, export)
    in_use = [export, export.with_name(export.name + ".json"), spec]
    if args.config is not None:
        in_use.append(Path(args.config))
    target = check_output(args.out, force=args.force, protected=in_use) if args.out else None
    robot = load_robot(spec)
    planned_for = meta.get("robot", {})
    if planned_for.get("name") != robot.name:
        logger.warning(
            "the export was planned for robot %s; replaying it on %s",
            planned_for.get("name"),
            robot.name,
        )
    if args.config is not None:
        cfg = load_config(args.config)
        gains = f"--config {args.config}"
    else:
        base = folder / "config.toml" if folder is not None else None
        cfg = replay_config(
            track, load_config(base) if base and base.is_file() else default_config()
        )
        gains = "the export's"
    result = replay(robot, track, cfg)
    tracking = export_tracking(result, track)
    m = result.metrics
    verdict = meta.get("verdict", {})
    feasible = "feasible" if verdict.get("feasible") else "INFEASIBLE"
    lines = [
        f"replay of {export} ({meta.get('scenario')}, {meta.get('rate_hz'):g} Hz, {feasible} "
        f"plan) on {robot.name}, servo gains {gains} (kp {cfg.sim.kp_nm_per_rad:g} N·m/rad, "
        f"kd {cfg.sim.kv_nms_per_rad:g} N·m·s/rad, feed-forward {cfg.sim.feedforward}, "
        f"damping {cfg.sim.servo_damping}, landing {cfg.sim.landing})",
        f"export: {_export_landing(meta)}",
        f"status: {result.status.value} ({result.reason})",
        *_landing_lines(result),
        f"jump height: {m.jump_height_m:.4f} m, take-off {m.takeoff_time_s:.3f} s, "
        f"take-off velocity {m.takeoff_velocity_mps:.3f} m/s",
        "peak power [W], ground: "
        + ", ".join(f"{k} {v:.0f}" for k, v in m.peak_power_w.items())
        + "; flight: "
        + ", ".join(f"{k} {v:.0f}" for k, v in m.peak_power_flight_w.items()),
        f"tracking against the export ({tracking.samples} samples): joint RMS "
        f"{tracking.joint_rms_error_rad:.4f} rad, max {tracking.joint_max_error_rad:.4f} rad "
        f"({tracking.joint_max_error_joint} at {tracking.joint_max_error_time_s:.3f} s), base "
        f"position max {tracking.base_pos_max_error_m * 1000:.1f} mm",
    ]
    if target is not None:
        summary = {
            "written_by": "jumpgen replay",
            "export": str(export.resolve()),
            "scenario": meta.get("scenario"),
            "rate_hz": meta.get("rate_hz"),
            "verdict": verdict,
            "robot": {"name": robot.name, "spec": str(spec.resolve())},
            "servo": {
                "kp_nm_per_rad": cfg.sim.kp_nm_per_rad,
                "kd_nms_per_rad": cfg.sim.kv_nms_per_rad,
                "feedforward": cfg.sim.feedforward,
                "timestep_s": cfg.sim.timestep_s,
                "from": gains,
            },
            "status": result.status.value,
            "reason": result.reason,
            "export_landing": meta.get("landing"),
            "landing": None if result.landing is None else result.landing.to_dict(),
            "metrics": m.to_dict(),
            "tracking": tracking.to_dict(),
        }
        with atomic_dir(target) as tmp:
            write_json(tmp / SUMMARY_JSON, summary)
            write_csv(tmp / SIM_CSV.file_name, SIM_CSV, result.table)
        lines.append(f"wrote {target.path} ({SUMMARY_JSON}, {SIM_CSV.file_name})")
    sys.stdout.write("\n".join(lines) + "\n")
    return 0
