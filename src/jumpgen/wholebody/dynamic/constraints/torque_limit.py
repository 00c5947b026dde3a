"""Every joint torque within its limit: ``|S (M q̈ + h − J_fᵀ f)| ≤ τ_max``."""

from __future__ import annotations

import numpy as np

from jumpgen.robot.model import BASE_NV
from jumpgen.wholebody.dynamic.terms import StepTerms
from jumpgen.wholebody.limits.limit import Constraint


#: The QP keeps each torque within this share of its limit, so that the plan's check (which
#: splits the same centroidal wrench over the points by its own least squares) finds it within.
TORQUE_MARGIN = 0.995


class TorqueLimit:
    """Two rows per joint on the torque the equation of motion gives (`TORQUE_MARGIN`).

    Args:
        limits_nm: Per joint (MJCF order), the actuator's force range bound [N·m].
    """

    def __init__(self, limits_nm: np.ndarray) -> None:
        self._limit = TORQUE_MARGIN * np.asarray(limits_nm, dtype=float)

    def torque_rows(self, terms: StepTerms) -> tuple[np.ndarray, np.ndarray]:
        """``(T, τ_0)`` with ``τ = T x + τ_0`` [N·m]: the joint rows of the equation of motion."""
        lay = terms.layout
        T = np.zeros((lay.nv - BASE_NV, lay.n_x))
        T[:, lay.acc] = terms.M[BASE_NV:]
        T[:, lay.forces] = -terms.force_jacobian[:, BASE_NV:].T
        return T, terms.h[BASE_NV:]

    def compute_qp_inequalities(self, terms: StepTerms) -> Constraint:
        """``τ ≤ τ_max`` and ``−τ ≤ τ_max``."""
        T, tau0 = self.torque_rows(terms)
        return Constraint(
            np.vstack((T, -T)), np.concatenate((self._limit - tau0, self._limit + tau0))
        )
