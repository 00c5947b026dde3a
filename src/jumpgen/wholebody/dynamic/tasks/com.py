"""The paper's COM trajectory (SLIP height, forward quintic) as an acceleration task."""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from jumpgen.wholebody.dynamic.tasks.task import (
    AccelerationError,
    AccelerationTask,
    acceleration_rows,
)
from jumpgen.wholebody.dynamic.terms import StepTerms

#: The x and z rows of the COM.
_XZ = slice(0, 3, 2)  # x and z (a view, not a copy)


class ComAccelerationTask(AccelerationTask):
    """``J_G,xz q̈ = a_ref + k_d (v_ref − v_G) + k_p (p_ref − p_G) − J̇_G q̇`` (x, z) [m/s²].

    Its error is the COM tracking error: where the hard limits cannot deliver the reference
    the COM task gives way, and the resolution records by how much.
    """

    name: ClassVar[str] = "com"

    def __init__(self, cost: float, frequency_rad_s: float) -> None:
        super().__init__(cost, frequency_rad_s)
        self._pos = self._vel = self._acc = np.zeros(2)

    def set_target(self, pos_m: np.ndarray, vel_mps: np.ndarray, acc_mps2: np.ndarray) -> None:
        """The planned COM (x, z) [m], velocity [m/s] and acceleration [m/s²]."""
        self._pos, self._vel, self._acc = pos_m, vel_mps, acc_mps2

    def compute_jacobian(self, terms: StepTerms) -> np.ndarray:
        """The COM Jacobian's x and z rows."""
        return acceleration_rows(terms, terms.com_jacobian[_XZ])

    def compute_error(self, terms: StepTerms) -> AccelerationError:
        """COM (x, z) error [m] and the commanded COM acceleration less the drift."""
        err = terms.com[_XZ] - self._pos
        verr = terms.com_velocity[_XZ] - self._vel
        cmd = self._acc - self.kd * verr - self.kp * err - terms.com_drift[_XZ]
        return AccelerationError(err, cmd)
