"""In flight no joint delivers more power than at its ground-phase peak: ``|τ_j q̇_j| ≤ P_j``.

The plan's own check (`jumpgen.dynamics.feasibility`, ``flight_power``) compares each joint's
planned flight power with its ground-phase peak (the larger of the joint and its mirror); at
the current rates the power is linear in ``x``, two rows per joint.
"""

from __future__ import annotations

import numpy as np

from jumpgen.robot.model import BASE_NV
from jumpgen.wholebody.dynamic.constraints.torque_limit import TorqueLimit
from jumpgen.wholebody.dynamic.terms import StepTerms
from jumpgen.wholebody.limits.limit import Constraint

#: Added to a joint's peak when its rows are scaled by it [W].
POWER_SCALE_FLOOR_W = 1.0
#: The scaled rows times this: a soft row's slack of 1 % of the peak then costs as much as a
#: braking row's of 1 rad/s² (`jumpgen.wholebody.dynamic.qp.SLACK_WEIGHT` on both).
POWER_ROW_SCALE = 100.0


class FlightPower:
    """``±q̇_j τ_j(x) ≤ P_j`` per joint.

    Args:
        torque: The torque rows (`TorqueLimit.torque_rows`).
    """

    def __init__(self, torque: TorqueLimit) -> None:
        self._torque = torque
        self._peak = np.zeros(0)

    def set_target(self, peak_w: np.ndarray) -> None:
        """Per joint, the largest power allowed [W] (the ground phase's peak)."""
        self._peak = np.asarray(peak_w, dtype=float)

    def compute_qp_inequalities(self, terms: StepTerms) -> Constraint:
        """Two rows per joint, each times ``POWER_ROW_SCALE / (P_j + POWER_SCALE_FLOOR_W)``.

        A soft row's slack is then a share of the joint's own peak: an arm that hardly moved
        on the ground is not let off by the watts a leg needs.
        """
        T, tau0 = self._torque.torque_rows(terms)
        scale = POWER_ROW_SCALE / (self._peak + POWER_SCALE_FLOOR_W)
        w = terms.v[BASE_NV:] * scale
        rows = w[:, None] * T
        p0 = w * tau0
        peak = self._peak * scale
        return Constraint(np.concatenate((rows, -rows)), np.concatenate((peak - p0, peak + p0)))
