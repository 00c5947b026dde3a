"""Task-space planning (§II-A to §II-E): COM, angular momentum, arm and foot references.

numpy/scipy only: this layer never imports pinocchio, mujoco or jumpgen.robot.
"""

from jumpgen.planning.body import ArmSegments, PlanningBody
from jumpgen.planning.foot_rule import FootState, FootTarget, foot_target
from jumpgen.planning.phase_plan import PhasePlan, Segment, SegmentKind
from jumpgen.planning.references import References, plan_references, references_table
from jumpgen.planning.scenarios import Scenario, parse_scenario
from jumpgen.planning.slip import SlipSolution, solve_slip
from jumpgen.planning.trajectory import Samples, Trajectory

__all__ = [
    "ArmSegments",
    "FootState",
    "FootTarget",
    "PhasePlan",
    "PlanningBody",
    "References",
    "Samples",
    "Scenario",
    "Segment",
    "SegmentKind",
    "SlipSolution",
    "Trajectory",
    "foot_target",
    "parse_scenario",
    "plan_references",
    "references_table",
    "solve_slip",
]
