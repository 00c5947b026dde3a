"""Whole-body joint trajectory from the task-space references (§II-F).

`resolve_wholebody` integrates the reduced sagittal state from the stance to take-off
(`ground_phase`): at every step one KKT solve (`kkt.KKTSolver`) meets the toe (Eq. 5) and
angular-momentum (Eq. 4) rows exactly, the COM rows (Eq. 7) with damping, both with feedback on
the accumulated position errors, and the arm (Eq. 9) and foot-pitch (Eq. 10) rows in the null
space. The flight part holds the take-off posture (`flight`); `trajectory_assembly` builds
the `JointTrajectory`.
"""

from __future__ import annotations

from jumpgen.config import JumpgenConfig
from jumpgen.planning.references import References
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot
from jumpgen.wholebody.ground_phase import integrate_ground
from jumpgen.wholebody.problem import build_problem
from jumpgen.wholebody.reference_samples import sample_references
from jumpgen.wholebody.trajectory import JointTrajectory
from jumpgen.wholebody.trajectory_assembly import assemble_trajectory


def resolve_wholebody(robot: Robot, refs: References, cfg: JumpgenConfig) -> JointTrajectory:
    """Resolve the references of one scenario into a whole-body joint trajectory.

    Args:
        robot: The robot (its stance is the initial posture).
        refs: Task-space references from `jumpgen.planning.plan_references`.
        cfg: Configuration (``wholebody`` section: rate, gains, damping, flight part).

    Returns:
        The joint trajectory from the stance to take-off plus the flight part, with residuals.
        Add Swing is the No Swing resolution with the arm references simply added.
    """
    problem = build_problem(robot, cfg)
    add_swing = refs.scenario is Scenario.ADD_SWING
    hold = refs.scenario is not Scenario.ARM_SWING
    rs = sample_references(refs, cfg.wholebody.rate_hz, hold_arms=hold)
    ground = integrate_ground(problem, cfg, rs)
    arm_refs = (
        sample_references(refs, cfg.wholebody.rate_hz, hold_arms=False) if add_swing else None
    )
    return assemble_trajectory(problem, cfg, rs, ground, arm_refs)
