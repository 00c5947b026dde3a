"""One scenario end to end without physics: references, then the whole-body joint trajectory."""

from __future__ import annotations

import logging
from dataclasses import dataclass

from jumpgen.config import JumpgenConfig
from jumpgen.planning.body import PlanningBody
from jumpgen.planning.references import References, plan_references
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.wholebody.body_model import planning_body
from jumpgen.wholebody.resolution import resolve_wholebody
from jumpgen.wholebody.trajectory import JointTrajectory

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class PlannedJump:
    """The plan of one scenario: the robot summary, task-space references, joint trajectory."""

    scenario: Scenario
    body: PlanningBody
    references: References
    trajectory: JointTrajectory


def plan_jump(robot: Robot, cfg: JumpgenConfig, scenario: Scenario) -> PlannedJump:
    """Plan one scenario: §II-B to §II-E references, then §II-F joint trajectory.

    Raises:
        ConfigError: A configuration value does not fit the robot (e.g. an arm keyframe).
        PlanError: The references cannot be planned (e.g. no take-off).
    """
    body = planning_body(robot, cfg)
    refs = plan_references(body, cfg, scenario)
    traj = resolve_wholebody(robot, refs, cfg)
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
    return PlannedJump(scenario, body, refs, traj)
