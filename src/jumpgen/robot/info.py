"""Data and human view of ``jumpgen robot info``: what jumpgen will use of a robot."""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from jumpgen.robot.model import Robot
from jumpgen.robot.spec import ROLES
from jumpgen.robot.stance import tiptoe_span_x_m


def joint_limits(robot: Robot) -> list[dict[str, Any]]:
    """The limits jumpgen plans and simulates with, per joint in the model's order.

    Each: ``name``, ``range_rad`` [lo, hi] (None for a joint without a range: MJCF
    ``limited="false"`` or no ``range``, URDF ``continuous``), ``torque_limit_nm``,
    ``velocity_limit_rad_s``.
    """
    return [
        {
            "name": name,
            "range_rad": _range(lo, hi),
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


def _range(lo: float, hi: float) -> list[float] | None:
    """A joint range as JSON: [lower, upper] [rad], None when the joint is unlimited."""
    if not (np.isfinite(lo) or np.isfinite(hi)):
        return None
    return [float(lo), float(hi)]


def range_text(value: list[float] | None) -> str:
    """A range for the terminal: ``[+0.00, +2.30]`` [rad], ``unlimited`` for None."""
    if value is None:
        return "unlimited"
    lo, hi = value
    return f"[{lo:+.2f}, {hi:+.2f}]"


def _roles(robot: Robot) -> list[dict[str, Any]]:
    """Per pitch role: its joints and the limits the method plans with (the strictest side).

    A role the robot lacks has no joints and None for its limits.
    """
    out: list[dict[str, Any]] = []
    for k, role in enumerate(ROLES):
        names = robot.role_joint_names[role]
        if not names:
            out.append(
                {
                    "role": role,
                    "joints": [],
                    "range_rad": None,
                    "torque_limit_nm": None,
                    "velocity_limit_rad_s": None,
                }
            )
            continue
        lo, hi = robot.role_ranges_rad[k]
        out.append(
            {
                "role": role,
                "joints": list(names),
                "range_rad": [float(lo), float(hi)],
                "torque_limit_nm": min(
                    float(robot.torque_limits_nm[robot.joint_index(n)]) for n in names
                ),
                "velocity_limit_rad_s": float(robot.role_velocity_limits_rad_s[k]),
            }
        )
    return out


def _contacts(robot: Robot, q: np.ndarray) -> list[dict[str, Any]]:
    """Each contact sphere: its link, centre in the link frame and in the world in the stance."""
    model = robot.mj_model
    world = robot.contact_points_world(q)  # in the foot model's order
    return [
        {
            "point": f"{s.name}_{s.side}",
            "on_tiptoe": s.stays_on_tiptoe,
            "link": model.body(int(model.site_bodyid[s.site_id])).name,
            "point_link_m": [float(v) for v in model.site_pos[s.site_id]],
            "point_world_m": [float(v) for v in world[k]],
            "radius_m": s.radius_m,
        }
        for k, s in enumerate(robot.foot.points)
    ]


def _stance_com(robot: Robot, q: np.ndarray) -> dict[str, float]:
    """The stance COM [m] and where it stands over the foot.

    0 at the mean x of the points the tiptoe raises, 1 at the mean x of those that stay down.
    """
    com = pin.centerOfMass(robot.pin_model, robot.pin_model.createData(), q)
    front_x, back_x = tiptoe_span_x_m(robot, q)
    return {
        "com_x_m": float(com[0]),
        "com_y_m": float(com[1]),
        "com_z_m": float(com[2]),
        "tiptoe_points_x_m": front_x,
        "raised_points_x_m": back_x,
        "com_over_foot": (float(com[0]) - back_x) / (front_x - back_x),
    }


def robot_info(robot: Robot) -> dict[str, Any]:
    """Return the robot summary as plain JSON-able data.

    The stance is taken with both arms at 0 rad (shoulder and elbow).

    Returns:
        A dict with keys ``name, mass_kg, height_m, dof, mjcf_path, source_path, urdf_path,
        config_path, repairs, stance_rad, stance_com, roles, contacts, joints``
        (``repairs``: ``{balance_inertia, fix_massless_joints, turn_base, inertias,
        fixed_joints}``,
        what was repaired in the maker's file, alike in both models); each joint is
        ``{name, range_rad: [lo, hi], torque_limit_nm, velocity_limit_rad_s}``.
    """
    q = robot.stance_q(0.0, 0.0)
    source = robot.spec.source_path
    return {
        "name": robot.name,
        "mass_kg": robot.mass_kg,
        "height_m": robot.standing_height_m,
        "dof": robot.dof,
        "mjcf_path": str(robot.mjcf_path),
        "source_path": None if source is None else str(source),
        "urdf_path": None if robot.spec.urdf_path is None else str(robot.spec.urdf_path),
        "config_path": None if robot.spec.config_path is None else str(robot.spec.config_path),
        "repairs": {
            "balance_inertia": robot.spec.repairs.balance_inertia,
            "fix_massless_joints": robot.spec.repairs.fix_massless_joints,
            "turn_base": robot.spec.repairs.turn_base,
            "inertias": list(robot.spec.repaired_inertias),
            "fixed_joints": list(robot.spec.fixed_joints),
        },
        "stance_rad": dict(robot.spec.stance),
        "stance_com": _stance_com(robot, q),
        "roles": _roles(robot),
        "contacts": _contacts(robot, q),
        "joints": joint_limits(robot),
    }


def _vec(values: list[float]) -> str:
    return "[" + ", ".join(f"{v:+.4f}" for v in values) + "]"


def _repair_lines(repairs: dict[str, Any]) -> list[str]:
    """One line per repair of the maker's file (none without repairs)."""
    inertias, fixed = repairs.get("inertias", []), repairs.get("fixed_joints", [])
    turned = (
        ["base turned half a turn about z ([model] turn_base)"] if repairs.get("turn_base") else []
    )
    return [
        *turned,
        *(f"repaired ([model] balance_inertia): {what}" for what in inertias),
        *(
            [f"made fixed ([model] fix_massless_joints, they move no mass): {', '.join(fixed)}"]
            if fixed
            else []
        ),
    ]


def format_robot_info(info: dict[str, Any]) -> str:
    """Render `robot_info` output as a plain-text table for the terminal."""
    com = info["stance_com"]
    lines = [
        f"robot {info['name']}: {info['dof']} joints, mass {info['mass_kg']:.2f} kg, "
        f"standing height {info['height_m']:.3f} m",
        f"MJCF {info['mjcf_path']}",
        *([f"from {info['source_path']}"] if info.get("source_path") else []),
        *(
            [f"config {info['config_path']} (used without --config)"]
            if info.get("config_path")
            else []
        ),
        *_repair_lines(info.get("repairs", {})),
        "stance [rad]: " + ", ".join(f"{k} {v:+.4f}" for k, v in info["stance_rad"].items()),
        f"stance COM (arms at 0): x {com['com_x_m']:+.4f}, z {com['com_z_m']:.4f} m; "
        f"{com['com_over_foot'] * 100:.0f} % of the way from the raised points "
        f"({com['raised_points_x_m']:+.4f} m) to the tiptoe points "
        f"({com['tiptoe_points_x_m']:+.4f} m)",
        "",
        f"{'role':<9} {'range [rad]':>17} {'torque [N·m]':>13} {'velocity [rad/s]':>17}  joints",
    ]
    for r in info["roles"]:
        if not r["joints"]:
            lines.append(f"{r['role']:<9} none: the robot has no {r['role']} pitch joint")
            continue
        lines.append(
            f"{r['role']:<9} {range_text(r['range_rad']):>17} {r['torque_limit_nm']:>13.1f} "
            f"{r['velocity_limit_rad_s']:>17.1f}  {', '.join(r['joints'])}"
        )
    lines += [
        "",
        f"{'contact':<11} {'link':<24} {'in the link [m]':>27} {'stance world [m]':>27}"
        "  on the tiptoe",
    ]
    for c in info["contacts"]:
        lines.append(
            f"{c['point']:<11} {c['link']:<24} {_vec(c['point_link_m']):>27} "
            f"{_vec(c['point_world_m']):>27}  {'stays' if c['on_tiptoe'] else 'raised'}"
        )
    lines.append(f"contact sphere radius {info['contacts'][0]['radius_m']} m")
    w = max([18, *(len(j["name"]) for j in info["joints"])])
    lines += [
        "",
        f"{'joint':<{w}} {'range [rad]':>17} {'torque [N·m]':>13} {'velocity [rad/s]':>17}",
    ]
    for j in info["joints"]:
        lines.append(
            f"{j['name']:<{w}} {range_text(j['range_rad']):>17} "
            f"{j['torque_limit_nm']:>13.1f} {j['velocity_limit_rad_s']:>17.1f}"
        )
    return "\n".join(lines)
