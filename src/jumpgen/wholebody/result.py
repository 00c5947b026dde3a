"""Transitional alias of `jumpgen.wholebody.trajectory` (the containers moved there).

Kept only for tests outside ``tests/wholebody`` that still import this name; delete it once
they import `jumpgen.wholebody.trajectory`.
"""

from __future__ import annotations

from jumpgen.wholebody.trajectory import JointTrajectory, LimitViolation, Residuals, SpeedViolation

__all__ = ["JointTrajectory", "LimitViolation", "Residuals", "SpeedViolation"]
