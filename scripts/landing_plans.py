"""Plan dynamic jumps with their landing and print what the landing asked for and got.

Usage: python scripts/landing_plans.py [--robot SPEC] [--config FILE] SCENARIO=STROKE ...

Each SCENARIO (``no_swing``, ``add_swing``, ``arm_swing``) is planned with
``wholebody.method = "dynamic"``, ``landing.planned = true`` and its SLIP stroke amplitude
STROKE [m] (e.g. the calibrated ones of ``jumpgen reproduce``), no simulation. One line per
plan: feasible by its own checks, the references' and the plan's peak ground force over the
body weight, the largest COM error on the landing and when the COM task gave way, the largest
landing torque over its limit per pitch role, and the end state over the feet (docs/method.md,
"The planned landing") and against the stance (base pitch, the joint farthest from it, the
largest generalized velocity). A landing that fell back to a plan ending in flight prints its
failure.
"""

from __future__ import annotations

import argparse
import dataclasses
import logging
import math

import numpy as np

from jumpgen.config import load_config
from jumpgen.experiments.pipeline import plan_jump
from jumpgen.planning.scenarios import parse_scenario
from jumpgen.robot import load_robot
from jumpgen.robot.freejoint import quat_xyzw_to_matrix
from jumpgen.robot.model import BASE_NQ
from jumpgen.vocabulary import ROLES
from jumpgen.wholebody.dynamic.setup import build_setup


def _pitch_rad(q: np.ndarray) -> float:
    """The base's pitch about world y of a Pinocchio configuration [rad]."""
    R = quat_xyzw_to_matrix(q[3:7])
    return math.atan2(R[0, 2], R[2, 2])


def main() -> None:
    """Parse the arguments, plan each scenario, print its landing line."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default=None)
    parser.add_argument("--config", default=None)
    parser.add_argument("plans", nargs="+", metavar="SCENARIO=STROKE")
    args = parser.parse_args()
    logging.basicConfig(level=logging.WARNING)
    robot = load_robot(args.robot)
    base = load_config(args.config)
    base = dataclasses.replace(
        base,
        wholebody=dataclasses.replace(base.wholebody, method="dynamic"),
        landing=dataclasses.replace(base.landing, planned=True),
    )
    for item in args.plans:
        name, stroke = item.split("=")
        cfg = dataclasses.replace(
            base, slip=dataclasses.replace(base.slip, stroke_amplitude_m=float(stroke))
        )
        planned = plan_jump(robot, cfg, parse_scenario(name))
        traj, land = planned.trajectory, planned.trajectory.landing
        head = f"{name} ({float(stroke):.6f} m): feasible {planned.feasibility.feasible}"
        if land is None:
            print(f"{head}; no landing: {traj.landing_failure}")
            continue
        bw = land.body_weight_n
        roles = []
        for role in ROLES:
            joints = robot.role_joint_names[role]
            if joints:
                ratio = max(land.torque_ratio_max[j] for j in joints)
                roles.append(f"{role} {ratio:.2f}")
        print(
            f"{head}; touchdown {land.touchdown_s:.4f} s (planned {land.touchdown_planned_s:.4f});"
            f" peak ref {land.reference_peak_force_n / bw:.2f} BW, plan"
            f" {land.peak_force_n / bw:.2f} BW; COM error max {land.com_error_max_m * 1e3:.1f} mm"
            f" at {land.com_error_max_time_s:.3f} s, gave way {land.com_gave_way_s:.3f} s"
            f" ({land.com_gave_way_from_s:.3f}-{land.com_gave_way_to_s:.3f}); torque/limit "
            + ", ".join(roles)
            + f"; end COM-target {land.end_com_offset_m * 1e3:.3f} mm,"
            f" speed {land.end_com_speed_mps:.2e} m/s, L_y {land.end_momentum:.3f}"
        )
        q0 = build_setup(robot, cfg, robot.contact_friction).q0  # the stance it ends in
        dq = traj.q[-1][BASE_NQ:] - q0[BASE_NQ:]
        j = int(np.argmax(np.abs(dq)))
        print(
            f"    end against the stance: base pitch {_pitch_rad(traj.q[-1]) - _pitch_rad(q0):+.4f}"
            f" rad, worst joint {traj.joint_names[j]} {dq[j]:+.4f} rad, largest |v|"
            f" {float(np.max(np.abs(traj.v[-1]))):.2e}"
        )
        if not planned.feasibility.feasible:
            for v in planned.feasibility.violations:
                print(
                    f"    {v.kind} at {v.where}: {v.time_s:.3f} s for {v.duration_s * 1e3:.0f} ms,"
                    f" worst {v.worst:.4g} against {v.limit:.4g}"
                )


if __name__ == "__main__":
    main()
