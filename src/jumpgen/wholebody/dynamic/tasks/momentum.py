"""The angular momentum of Eq. 3 (centroidal L_y) through its rate."""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from jumpgen.wholebody.dynamic.tasks.task import (
    AccelerationError,
    AccelerationTask,
    acceleration_rows,
)
from jumpgen.wholebody.dynamic.terms import StepTerms


class MomentumRateTask(AccelerationTask):
    """``A_Ly q̈ = L̇_ref + k (L_ref − L_y) − (Ȧ_G q̇)_Ly`` [N·m] (first order, ``k`` = the gain)."""

    name: ClassVar[str] = "angular_momentum"

    def __init__(self, cost: float, gain_1_s: float) -> None:
        super().__init__(cost, gain_1_s)
        self._L, self._dL = 0.0, 0.0

    def set_target(self, L: float, L_rate: float) -> None:
        """The planned L_y [kg·m²/s] and its rate [N·m]."""
        self._L, self._dL = L, L_rate

    def compute_jacobian(self, terms: StepTerms) -> np.ndarray:
        """The L_y row of the centroidal momentum matrix."""
        return acceleration_rows(terms, terms.momentum_row[None])

    def compute_error(self, terms: StepTerms) -> AccelerationError:
        """L_y error [kg·m²/s] and the commanded rate less the drift."""
        err = terms.L_y - self._L
        cmd = self._dL - self.frequency_rad_s * err - terms.momentum_drift
        return AccelerationError(np.array([err]), np.array([cmd]))
