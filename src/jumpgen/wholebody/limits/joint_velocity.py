"""Joint velocity limit: every pitch-role rate within its joints' velocity limit."""

from __future__ import annotations

import numpy as np

from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.layout import JOINT_PART, SHOULDER
from jumpgen.wholebody.limits.limit import Constraint, Limit


class JointVelocityLimit(Limit):
    """``|θ̇_role| ≤ v_max,role`` (the smallest velocity limit of the role's joints).

    Args:
        rate_limit_rad_s: Per role (shoulder … ankle) [rad/s], (6,).
    """

    def __init__(self, rate_limit_rad_s: np.ndarray) -> None:
        # (column of ṡ, lower, upper) per role, plain floats for the per-step check
        self._checks = [
            (SHOULDER + j, -vmax, vmax) for j, vmax in enumerate(rate_limit_rad_s.tolist())
        ]
        vmax = np.asarray(rate_limit_rad_s, dtype=float)
        self._constraint = Constraint.rate_bounds(
            range(JOINT_PART.start, JOINT_PART.stop), -vmax, vmax
        )

    def is_satisfied(self, kin: SagittalKinematics, rates: list[float]) -> bool:
        """Whether every role rate is within its velocity limit."""
        # a plain loop: cheaper than all() over a generator, and this runs at every step
        for j, lo, hi in self._checks:  # noqa: SIM110
            if not lo <= rates[j] <= hi:
                return False
        return True

    def compute_qp_inequalities(self, kin: SagittalKinematics) -> Constraint:
        """``-v_max ≤ θ̇ ≤ v_max`` per role as rows of ṡ (the same at every state)."""
        return self._constraint
