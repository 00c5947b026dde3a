"""The standing posture solved on the model: flat soles and the COM over the middle of the foot.

A spec gives the stance as angles, or asks for them: ``ankle = "flat"`` (the foot's contact
points at one height: its tiptoe points level with its raised ones) and
``hip = "com_over_foot"`` (the whole-body COM over the middle of the foot, between its raised
and its tiptoe points, with the arms at 0). Either way the soles are checked
flat on the model (`solved_stance`): joint origins may be rotated, so no angle rule is used.
"""

from __future__ import annotations

import dataclasses
from types import MappingProxyType

import numpy as np
import pinocchio as pin
from scipy.optimize import brentq

from jumpgen.errors import RobotSpecError
from jumpgen.robot.model import BASE_NQ, Robot
from jumpgen.robot.roles import apply_roles
from jumpgen.robot.spec import ROLES, SIDES

FLAT_TOL_M = 1e-5
"""Soles count as flat when their contact points differ in height by at most this [m] (iCub's
legs are mirror images to 3.2 µm: its right sole, with the ankle solved for the left, is
3.2 µm out of level)."""
HIP_SEARCH_RAD = 1.5
"""The balanced hip is searched within the hip's range and ``|hip| <=`` this [rad]."""


def with_stance(robot: Robot, **angles: float) -> Robot:
    """`robot` with some stance angles replaced [rad] (nothing is re-solved)."""
    stance = MappingProxyType(dict(robot.spec.stance, **angles))
    return dataclasses.replace(robot, spec=dataclasses.replace(robot.spec, stance=stance))


def sole_tilt_m(robot: Robot, ankle_rad: float, side: int) -> float:
    """Tiptoe minus raised points' mean height [m] of one foot (0 left, 1 right).

    At the given ankle pitch; the default robot's: toe minus heel height.
    """
    st = dict(robot.spec.stance, ankle=ankle_rad)
    roles = np.array([0.0, 0.0, st["trunk"], st["hip"], st["knee"], st["ankle"]])
    q = pin.neutral(robot.pin_model)
    q[BASE_NQ:] = apply_roles(np.zeros(robot.dof), roles, robot.role_indices)
    pts = robot.contact_points_world(q)
    mine, stays = robot.foot.side_mask(SIDES[side]), robot.foot.stays_on_tiptoe
    return float(pts[mine & stays, 2].mean() - pts[mine & ~stays, 2].mean())


def sole_spread_m(robot: Robot, side: int) -> float:
    """Highest minus lowest contact point of one foot (0 left, 1 right) in the stance [m]."""
    q = pin.neutral(robot.pin_model)
    q[BASE_NQ:] = robot.stance_joints(0.0, 0.0)
    z = robot.contact_points_world(q)[robot.foot.side_mask(SIDES[side]), 2]
    return float(z.max() - z.min())


def flat_ankle_rad(robot: Robot) -> float:
    """The ankle pitch [rad] at which the stance's tiptoe and raised points are at one height.

    Raises:
        RobotSpecError: No ankle angle within the ankle's range makes the left sole flat.
    """
    lo, hi = robot.role_ranges_rad[ROLES.index("ankle")]
    grid = np.linspace(lo, hi, 41)
    f = np.array([sole_tilt_m(robot, a, 0) for a in grid])
    sign = np.flatnonzero(np.sign(f[:-1]) != np.sign(f[1:]))
    if sign.size == 0:
        raise RobotSpecError(
            f'robot spec {robot.spec.spec_path}: stance.ankle = "flat": no ankle pitch in '
            f"[{lo:.3f}, {hi:.3f}] rad levels the sole with hip {robot.spec.stance['hip']:g}, "
            f"knee {robot.spec.stance['knee']:g} rad"
        )
    i = int(sign[np.argmin(np.abs(grid[sign]))])
    return float(brentq(lambda a: sole_tilt_m(robot, a, 0), grid[i], grid[i + 1], xtol=1e-12))


def com_over_foot(robot: Robot) -> float:
    """Where the stance COM (arms at 0) stands along the foot.

    0 at the raised points' mean x (the heel), 1 at the tiptoe points' mean x (the toe).
    """
    q = robot.stance_q(0.0, 0.0)
    com = pin.centerOfMass(robot.pin_model, robot.pin_model.createData(), q)
    front, back = tiptoe_span_x_m(robot, q)
    return (float(com[0]) - back) / (front - back)


def tiptoe_span_x_m(robot: Robot, q: np.ndarray) -> tuple[float, float]:
    """Mean x [m] of the tiptoe points and of the raised points (both feet) at `q`."""
    pts = robot.contact_points_world(q)
    stays = robot.foot.stays_on_tiptoe
    return float(pts[stays, 0].mean()), float(pts[~stays, 0].mean())


def _flat_at(robot: Robot, hip_rad: float) -> Robot:
    robot = with_stance(robot, hip=hip_rad)
    return with_stance(robot, ankle=flat_ankle_rad(robot))


def balanced_hip_rad(robot: Robot) -> float:
    """The hip pitch [rad] that puts the stance COM over the middle of the foot.

    The ankle is re-solved flat at every hip angle; of the hip angles that balance within the
    hip's range (and `HIP_SEARCH_RAD`), the one nearest 0.

    Raises:
        RobotSpecError: No hip angle does.
    """
    lo, hi = robot.role_ranges_rad[ROLES.index("hip")]
    lo, hi = max(lo, -HIP_SEARCH_RAD), min(hi, HIP_SEARCH_RAD)

    def f(hip: float) -> float:
        try:
            return com_over_foot(_flat_at(robot, hip)) - 0.5
        except RobotSpecError:  # no flat ankle at this hip angle
            return np.nan

    grid = np.linspace(lo, hi, 61)
    vals = np.array([f(h) for h in grid])
    roots = [
        float(brentq(f, grid[i], grid[i + 1], xtol=1e-10))
        for i in range(len(grid) - 1)
        if np.isfinite(vals[i]) and np.isfinite(vals[i + 1]) and vals[i] * vals[i + 1] < 0
    ]
    if not roots:
        raise RobotSpecError(
            f'robot spec {robot.spec.spec_path}: stance.hip = "com_over_foot": no hip pitch in '
            f"[{lo:.3f}, {hi:.3f}] rad puts the COM over the middle of the foot with the knee "
            f"at {robot.spec.stance['knee']:g} rad"
        )
    return min(roots, key=abs)


def solved_stance(robot: Robot) -> Robot:
    """`robot` with the stance the spec asks for solved, and its soles checked flat.

    Raises:
        RobotSpecError: A solve has no solution, or the soles are not flat (10 µm).
    """
    spec = robot.spec
    if spec.stance_balanced_hip:
        robot = _flat_at(robot, balanced_hip_rad(robot))
    elif spec.stance_flat_ankle:
        robot = with_stance(robot, ankle=flat_ankle_rad(robot))
    for side, name in enumerate(SIDES):
        tilt = sole_tilt_m(robot, robot.spec.stance["ankle"], side)
        if abs(tilt) > FLAT_TOL_M and spec.stance_flat_ankle:
            raise RobotSpecError(
                f"robot spec {spec.spec_path}: with the ankle solved for the left foot's flat "
                f"sole, the {name} foot's tiptoe points are {tilt * 1e3:+.4f} mm above its "
                f"raised points (allowed {FLAT_TOL_M * 1e3:g} mm): the two feet are not "
                "mirror images at the stance (their links' frames or the contact points)"
            )
        if abs(tilt) > FLAT_TOL_M:
            raise RobotSpecError(
                f"robot spec {spec.spec_path}: in the stance the {name} foot's tiptoe points "
                f'are {tilt:+.4f} m above its raised points; set stance.ankle = "flat" to '
                "solve the ankle for flat soles"
            )
        spread = sole_spread_m(robot, side)
        if spread > FLAT_TOL_M:
            raise RobotSpecError(
                f"robot spec {spec.spec_path}: in the stance the {name} foot's contact points "
                f"differ by {spread:.4f} m in height; a flat sole has them at one height"
            )
    return robot
