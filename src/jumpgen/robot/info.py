"""Data and human view of ``jumpgen robot info``."""

from __future__ import annotations

from typing import Any

from jumpgen.robot.model import Robot


def robot_info(robot: Robot) -> dict[str, Any]:
    """Return the robot summary as plain JSON-able data.

    Returns:
        A dict with keys ``name, mass_kg, height_m, dof, mjcf_path, joints``; each joint is
        ``{name, range_rad: [lo, hi], torque_limit_nm, velocity_limit_rad_s}``.
    """
    joints = [
        {
            "name": name,
            "range_rad": [float(lo), float(hi)],
            "torque_limit_nm": float(tau),
            "velocity_limit_rad_s": float(vel),
        }
        for name, (lo, hi), tau, vel in zip(
            robot.joint_names,
            robot.joint_ranges_rad,
            robot.torque_limits_nm,
            robot.velocity_limits_rad_s,
            strict=True,
        )
    ]
    return {
        "name": robot.name,
        "mass_kg": robot.mass_kg,
        "height_m": robot.standing_height_m,
        "dof": robot.dof,
        "mjcf_path": str(robot.mjcf_path),
        "urdf_path": None if robot.spec.urdf_path is None else str(robot.spec.urdf_path),
        "stance_rad": dict(robot.spec.stance),
        "joints": joints,
    }


def format_robot_info(info: dict[str, Any]) -> str:
    """Render `robot_info` output as a plain-text table for the terminal."""
    lines = [
        f"robot {info['name']}: {info['dof']} joints, mass {info['mass_kg']:.2f} kg, "
        f"standing height {info['height_m']:.3f} m",
        f"MJCF {info['mjcf_path']}",
        *([f"URDF {info['urdf_path']}"] if info.get("urdf_path") else []),
        "stance [rad]: "
        + ", ".join(f"{k} {v:+.4f}" for k, v in info.get("stance_rad", {}).items()),
        "",
    ]
    w = max([18, *(len(j["name"]) for j in info["joints"])])
    lines.append(
        f"{'joint':<{w}} {'range [rad]':>17} {'torque [N·m]':>13} {'velocity [rad/s]':>17}"
    )
    for j in info["joints"]:
        lo, hi = j["range_rad"]
        lines.append(
            f"{j['name']:<{w}} {f'[{lo:+.2f}, {hi:+.2f}]':>17} "
            f"{j['torque_limit_nm']:>13.0f} {j['velocity_limit_rad_s']:>17.1f}"
        )
    return "\n".join(lines)
