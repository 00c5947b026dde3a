"""Joint range limit as a velocity damper: each role slows down before its range limit."""

from __future__ import annotations

import numpy as np

from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.layout import JOINT_PART, SHOULDER
from jumpgen.wholebody.limits.limit import Constraint, Limit

#: The role columns of ṡ.
_ROLE_COLUMNS = range(JOINT_PART.start, JOINT_PART.stop)


class JointRangeLimit(Limit):
    """Toward a range limit, at most (distance to it) / ``approach_s`` per role.

    The joint then slows down exponentially before the stop instead of hitting it within a
    step (``wholebody.limit_approach_s``).

    Args:
        range_rad: Per role, the intersection of its joints' ranges [rad], (6, 2).
        approach_s: Time constant of the approach [s] (at least one step).
    """

    def __init__(self, range_rad: np.ndarray, approach_s: float) -> None:
        self._lower, self._upper = range_rad[:, 0].copy(), range_rad[:, 1].copy()
        # (column of ṡ, lower, upper) per role, plain floats for the per-step check
        self._checks = [
            (SHOULDER + j, lo, hi)
            for j, (lo, hi) in enumerate(
                zip(self._lower.tolist(), self._upper.tolist(), strict=True)
            )
        ]
        self._approach_s = approach_s

    def is_satisfied(self, kin: SagittalKinematics, rates: list[float]) -> bool:
        """Whether one approach time at these rates keeps every role within its range."""
        tau, s = self._approach_s, kin.state_list
        # a plain loop: cheaper than all() over a generator, and this runs at every step
        for j, lo, hi in self._checks:  # noqa: SIM110
            if not lo <= s[j] + tau * rates[j] <= hi:
                return False
        return True

    def compute_qp_inequalities(self, kin: SagittalKinematics) -> Constraint:
        """``(lower - θ) / τ ≤ θ̇ ≤ (upper - θ) / τ`` per role [rad/s], as rows of ṡ."""
        theta, tau = kin.state[JOINT_PART], self._approach_s
        return Constraint.rate_bounds(
            _ROLE_COLUMNS, (self._lower - theta) / tau, (self._upper - theta) / tau
        )
