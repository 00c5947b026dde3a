"""Every joint torque within its limit: ``|S (M q̈ + h − J_fᵀ f)| ≤ τ_max``."""

from __future__ import annotations

import numpy as np

from jumpgen.robot.model import BASE_NV
from jumpgen.wholebody.dynamic.terms import StepTerms
from jumpgen.wholebody.limits.limit import Constraint


class TorqueLimit:
    """Two rows per joint on the torque the equation of motion gives.

    Args:
        limits_nm: Per joint (MJCF order), the torque the plan may use [N·m]: the actuator's
            force range times ``dynamic.torque_share`` (the rest is the servo's feedback).
    """

    def __init__(self, limits_nm: np.ndarray) -> None:
        self._limit = np.asarray(limits_nm, dtype=float)

    def torque_rows(self, terms: StepTerms) -> tuple[np.ndarray, np.ndarray]:
        """``(T, τ_0)`` with ``τ = T x + τ_0`` [N·m]: the joint rows of the equation of motion."""
        return terms.torque_map, terms.h[BASE_NV:]

    def compute_qp_inequalities(self, terms: StepTerms) -> Constraint:
        """``τ ≤ τ_max`` and ``−τ ≤ τ_max``."""
        T, tau0 = self.torque_rows(terms)
        return Constraint(
            np.concatenate((T, -T)), np.concatenate((self._limit - tau0, self._limit + tau0))
        )
