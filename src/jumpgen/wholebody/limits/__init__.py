"""Limits of the whole-body step, one per file, each giving its rows ``G ṡ ≤ h``.

To add a limit: write its `Limit` subclass in a new file (`is_satisfied`, the fast check, and
`compute_qp_inequalities`) and add it to `jumpgen.wholebody.ground_phase.step_limits`.
"""

from __future__ import annotations

from jumpgen.wholebody.limits.joint_range import JointRangeLimit
from jumpgen.wholebody.limits.joint_velocity import JointVelocityLimit
from jumpgen.wholebody.limits.limit import Constraint, Limit

__all__ = ["Constraint", "JointRangeLimit", "JointVelocityLimit", "Limit"]
