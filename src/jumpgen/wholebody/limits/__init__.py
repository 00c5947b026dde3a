"""Limits of the whole-body step on the pitch-role rates, one per file."""

from __future__ import annotations

from jumpgen.wholebody.limits.joint_range import JointRangeLimit
from jumpgen.wholebody.limits.joint_velocity import JointVelocityLimit
from jumpgen.wholebody.limits.limit import Limit, RateBounds

__all__ = ["JointRangeLimit", "JointVelocityLimit", "Limit", "RateBounds"]
