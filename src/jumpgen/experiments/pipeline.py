"""One scenario end to end without physics: references, then the whole-body joint trajectory."""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from jumpgen.config import JumpgenConfig
from jumpgen.dynamics.contact_dynamics import (
    PlannedDynamics,
    contact_schedule,
    plan_dynamics,
    planned_contacts,
)
from jumpgen.dynamics.feasibility import (
    DynamicFeasibility,
    JointLimits,
    TrunkTiltBound,
    check_dynamics,
)
from jumpgen.planning.body import PlanningBody
from jumpgen.planning.phase_plan import Pause
from jumpgen.planning.references import References, plan_references
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.robot.trunk import trunk_tilts_rad
from jumpgen.wholebody.body_model import planning_body
from jumpgen.wholebody.resolution import resolve_wholebody
from jumpgen.wholebody.trajectory import PLAN_FORCES_KEY, JointTrajectory

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class PlannedJump:
    """The plan of one scenario.

    Attributes:
        scenario: The scenario.
        body: The plain numbers about the robot the planner used.
        references: The task-space references.
        trajectory: The whole-body joint trajectory.
        dynamics: Its inverse dynamics: contact forces and joint torques.
        feasibility: Whether the floor and the joints can produce it, and where not.
        torque_limits_nm: The joints' torque limits (MJCF), trajectory joint order [N·m].
    """

    scenario: Scenario
    body: PlanningBody
    references: References
    trajectory: JointTrajectory
    dynamics: PlannedDynamics
    feasibility: DynamicFeasibility
    torque_limits_nm: np.ndarray


def planned_dynamics(
    robot: Robot, cfg: JumpgenConfig, traj: JointTrajectory
) -> tuple[PlannedDynamics, DynamicFeasibility]:
    """The inverse dynamics of a joint trajectory and its contact and torque checks.

    A point carries load where the phase plan closes it and it is on the floor
    (`contact_schedule`); a plan that carries its own contact forces (the dynamic resolution,
    ``extras["contact_forces_world_n"]``) is checked with those, the kinematic one with the
    split of its wrench (`plan_dynamics`). The trunk's tilt is checked against the
    simulation's fall bound ``sim.fall_tilt_rad``.
    """
    closed = planned_contacts(robot, traj.t, traj.phase, traj.phase_plan)
    loaded = contact_schedule(robot, traj.q, closed, cfg.foot.heel_contact_tolerance_m)
    dyn = plan_dynamics(
        robot, traj.t, traj.q, traj.v, traj.a, loaded, traj.extras.get(PLAN_FORCES_KEY)
    )
    feasibility = check_dynamics(
        dyn,
        robot.joint_names,
        robot.torque_limits_nm,
        cfg.feasibility,
        traj,
        tuple(robot.role_joint_names.values()),
        JointLimits(robot.joint_ranges_rad, robot.velocity_limits_rad_s),
        TrunkTiltBound(trunk_tilts_rad(robot, traj.q), cfg.sim.fall_tilt_rad),
    )
    return dyn, feasibility


def _log_infeasibility(scenario: Scenario, feasibility: DynamicFeasibility) -> None:
    # INFO, not WARNING: the calibration plans dozens of strokes; plan.json and the plan
    # command's summary line say it for the plan that is kept.
    for v in feasibility.violations:
        logger.info(
            "%s: plan infeasible (%s at %s) from t = %.3f s for %.3f s, worst %.4g (allowed %.4g)",
            scenario.key,
            v.kind,
            v.where,
            v.time_s,
            v.duration_s,
            v.worst,
            v.limit,
        )


def plan_jump(
    robot: Robot,
    cfg: JumpgenConfig,
    scenario: Scenario,
    pauses: Sequence[Pause] = (),
    until_touchdown: bool = False,
) -> PlannedJump:
    """Plan one scenario: §II-B to §II-E references, then §II-F joint trajectory.

    ``pauses`` are segments inserted into the phase plan where the motion is at rest
    (`jumpgen.planning.references.plan_references`). ``until_touchdown``: a planned landing
    is left out, the plan ending in flight before its touchdown (a calibration's probe,
    `jumpgen.wholebody.resolve_wholebody`).

    Raises:
        ConfigError: A configuration value does not fit the robot (e.g. an arm keyframe).
        PlanError: The references cannot be planned (e.g. no take-off).
    """
    body = planning_body(robot, cfg)
    refs = plan_references(body, cfg, scenario, pauses)
    traj = resolve_wholebody(robot, refs, cfg, until_touchdown)
    for v in traj.residuals.joint_limit_violations:
        logger.warning(
            "%s: joint %s leaves its range [%.3f, %.3f] at t = %.3f s (worst %.3f rad)",
            scenario.key,
            v.joint,
            *v.range_rad,
            v.time_s,
            v.value_rad,
        )
    for w in traj.residuals.joint_speed_violations:
        logger.warning(
            "%s: joint %s exceeds its velocity limit %.1f rad/s at t = %.3f s (worst %.1f rad/s)",
            scenario.key,
            w.joint,
            w.limit_rad_s,
            w.time_s,
            w.rate_rad_s,
        )
    dyn, feasibility = planned_dynamics(robot, cfg, traj)
    _log_infeasibility(scenario, feasibility)
    return PlannedJump(scenario, body, refs, traj, dyn, feasibility, robot.torque_limits_nm)
