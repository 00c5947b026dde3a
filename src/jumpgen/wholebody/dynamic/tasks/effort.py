"""The torque effort: the paper's weight matrix read as a weight per joint output.

``Σ_j w_j (τ_j / τ_max,j)²``: each torque over its joint's limit (the "differences of each
joint's output" of the paper's future work), times the role's ``wholebody.joint_weights``
(1 for a joint without a role). docs/method.md, "The dynamic resolution".
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from jumpgen.wholebody.dynamic.constraints.torque_limit import TorqueLimit
from jumpgen.wholebody.dynamic.tasks.task import AccelerationError, AccelerationTask
from jumpgen.wholebody.dynamic.terms import StepTerms


class TorqueEffortTask(AccelerationTask):
    """Rows ``D τ(x) ≈ 0`` with ``D = diag(√w_j / τ_max,j)`` (dimensionless).

    Args:
        torque: The torque rows of the equation of motion (`TorqueLimit.torque_rows`).
        limits_nm: Per joint, its torque limit [N·m].
        weights: Per joint, its weight [-].
        cost: See `AccelerationTask`.
    """

    name: ClassVar[str] = "effort"

    def __init__(
        self, torque: TorqueLimit, limits_nm: np.ndarray, weights: np.ndarray, cost: float
    ) -> None:
        super().__init__(cost, 0.0)
        self._torque = torque
        self._scale = np.sqrt(np.asarray(weights, dtype=float)) / np.asarray(limits_nm)

    def compute_jacobian(self, terms: StepTerms) -> np.ndarray:
        """The scaled torque rows against ``x``."""
        T, _ = self._torque.torque_rows(terms)
        return np.asarray(self._scale[:, None] * T)

    def compute_error(self, terms: StepTerms) -> AccelerationError:
        """No position error; the commanded rows cancel the torque's constant part."""
        _, tau0 = self._torque.torque_rows(terms)
        return AccelerationError(np.zeros(0), -self._scale * tau0)
